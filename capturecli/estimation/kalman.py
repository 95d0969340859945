"""The object state estimator: constant-velocity Kalman filters on the sensed object's pose (world frame W).

Position: state [p (m), v (m/s)], p' = v, v' = white acceleration of spectral density q (m^2/s^3); a linear
Kalman filter (filterpy). Orientation: a multiplicative error-state filter on SO(3): the estimate is a
rotation R_hat and an angular velocity w_hat (W); the filter's state is the error [dtheta; dw] with
R = exp(dtheta) R_hat (a world rotation vector), reset to zero after each update. Its dynamics
dtheta' = dw + w_hat x dtheta, dw' = white angular acceleration; a measurement R_m gives
z = log(R_m R_hat^T) = dtheta + noise.

Latency: measurements arrive stamped with the time they were taken, in order. The filter's state lives at
the stamp of the last measurement it took; `predict_at(t)` extrapolates it (and its covariance) to any later
t without changing it, which is what the controller asks for at every control step.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin
from filterpy.common import Q_continuous_white_noise
from filterpy.kalman import KalmanFilter

from capturecli.estimation.sensors import PoseMeasurement
from capturecli.scenario.sensing_settings import FilterConfig
from capturecli.spatial import Array


class ObjectEstimate(NamedTuple):
    """The estimated object state at t_s (W): pose, twist of its centroid, and their covariances
    (P_position (6, 6) over [p, v]; P_orientation (6, 6) over [dtheta, dw])."""

    t_s: float
    p_world_m: Array
    R_world: Array
    v_world_m_s: Array
    w_world_rad_s: Array
    P_position: Array
    P_orientation: Array

    @property
    def position_std_m(self) -> Array:
        return np.sqrt(np.diag(self.P_position)[:3])

    @property
    def velocity_std_m_s(self) -> Array:
        return np.sqrt(np.diag(self.P_position)[3:])

    def position_std_ahead_m(self, dt_s: float) -> float:
        """The largest standard deviation (m, any direction) of the position predicted dt_s ahead by the
        constant-velocity model from what is known now (the state's covariance only: how well the current
        pose and velocity are known, not how much the velocity may still change)."""
        P = self.P_position
        Pp = P[:3, :3] + dt_s * (P[:3, 3:] + P[3:, :3]) + dt_s * dt_s * P[3:, 3:]
        return float(np.sqrt(np.linalg.eigvalsh(Pp)[-1]))


def _transition(dt: float, w_hat: Array) -> tuple[Array, Array]:
    """(F_position, F_orientation) over dt (6, 6 each)."""
    F = np.eye(6)
    F[:3, 3:] = dt * np.eye(3)
    Fo = np.eye(6)
    Fo[:3, :3] = pin.exp3(w_hat * dt)  # dtheta' = w_hat x dtheta, exactly over dt
    Fo[:3, 3:] = dt * np.eye(3)
    return F, Fo


class PoseFilter:
    """Constant-velocity filters on the object's position and orientation (module docstring).

    The prior: the velocity and angular velocity the scenario predicts (the robot's knowledge before it
    sees anything), with the configured standard deviations; the first measurement sets the pose."""

    def __init__(self, cfg: FilterConfig, position_noise_m: float, orientation_noise_rad: float,
                 v_prior_m_s: Array, w_prior_rad_s: Array) -> None:
        self.cfg = cfg
        sp = max(position_noise_m, cfg.measurement_floor_m)
        sr = max(orientation_noise_rad, cfg.measurement_floor_rad)
        self.kf_p = KalmanFilter(dim_x=6, dim_z=3)
        self.kf_p.H = np.hstack([np.eye(3), np.zeros((3, 3))])
        self.kf_p.R = sp * sp * np.eye(3)
        self.kf_o = KalmanFilter(dim_x=6, dim_z=3)
        self.kf_o.H = np.hstack([np.eye(3), np.zeros((3, 3))])
        self.kf_o.R = sr * sr * np.eye(3)
        self.v_prior = np.asarray(v_prior_m_s, dtype=float)
        self.w_prior = np.asarray(w_prior_rad_s, dtype=float)
        self.R_hat = np.eye(3)
        self.t_s: float | None = None
        self.updates = 0

    @property
    def initialised(self) -> bool:
        return self.t_s is not None

    def _init(self, z: PoseMeasurement) -> None:
        c = self.cfg
        self.kf_p.x = np.r_[z.p_world_m, self.v_prior]
        self.kf_p.P = np.diag(np.r_[np.full(3, self.kf_p.R[0, 0]), np.full(3, c.initial_velocity_std_m_s ** 2)])
        self.kf_o.x = np.r_[np.zeros(3), self.w_prior]
        self.kf_o.P = np.diag(np.r_[np.full(3, self.kf_o.R[0, 0]),
                                    np.full(3, c.initial_angular_velocity_std_rad_s ** 2)])
        self.R_hat = z.R_world.copy()
        self.t_s = z.t_s

    def _noise(self, dt: float) -> tuple[Array, Array]:
        c = self.cfg
        Qp = Q_continuous_white_noise(dim=2, dt=dt, spectral_density=c.acceleration_psd_m2_s3, block_size=3,
                                      order_by_dim=False)
        Qo = Q_continuous_white_noise(dim=2, dt=dt, spectral_density=c.angular_acceleration_psd_rad2_s3,
                                      block_size=3, order_by_dim=False)
        return Qp, Qo

    def _predict(self, dt: float) -> None:
        if dt <= 0.0:
            return
        w_hat = self.kf_o.x[3:]
        F, Fo = _transition(dt, w_hat)
        Qp, Qo = self._noise(dt)
        self.kf_p.predict(F=F, Q=Qp)
        self.R_hat = pin.exp3(w_hat * dt) @ self.R_hat
        self.kf_o.x[:3] = 0.0  # the nominal rotation carries the motion; the error stays zero-mean
        self.kf_o.predict(F=Fo, Q=Qo)
        self.kf_o.x[:3] = 0.0

    def update(self, z: PoseMeasurement) -> None:
        """Take one measurement (stamped no earlier than the last one)."""
        if self.t_s is None:
            self._init(z)
            self.updates += 1
            return
        if z.t_s < self.t_s - 1e-12:
            return  # out of order: never happens with a constant latency; ignore rather than rewind
        self._predict(z.t_s - self.t_s)
        self.t_s = z.t_s
        self.kf_p.update(z.p_world_m)
        self.kf_o.update(pin.log3(z.R_world @ self.R_hat.T))
        self.R_hat = pin.exp3(self.kf_o.x[:3]) @ self.R_hat  # inject the error, then reset it
        self.kf_o.x[:3] = 0.0
        self.updates += 1

    def predict_at(self, t_s: float) -> ObjectEstimate:
        """The estimate extrapolated to t_s >= the last measurement's stamp (the filter is unchanged)."""
        if self.t_s is None:
            raise RuntimeError("the filter has no measurement yet")
        dt = max(0.0, t_s - self.t_s)
        x, w = self.kf_p.x, self.kf_o.x[3:]
        F, Fo = _transition(dt, w)
        Qp, Qo = self._noise(dt) if dt > 0 else (np.zeros((6, 6)), np.zeros((6, 6)))
        return ObjectEstimate(
            t_s, x[:3] + dt * x[3:], pin.exp3(w * dt) @ self.R_hat, x[3:].copy(), w.copy(),
            F @ self.kf_p.P @ F.T + Qp, Fo @ self.kf_o.P @ Fo.T + Qo)
