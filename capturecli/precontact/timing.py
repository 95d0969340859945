"""The time law of every motion the planner makes, behind a small interface (`TimeLaw`), and the one used now:
rest-to-rest quintic segments between timed waypoints.

A time law says how the arms move between two timed waypoints: whether a segment stays within the joint
limits and how much of them it uses, where the arms are at fractions tau of it, the progress along the
straight joint-space segment at fractions of it (the motion checks space their states by how far each
joint travels, edges.py), and the trajectory through a sequence of waypoints. The motion checks need every
joint to follow one monotone progress b(tau) from 0 to 1 along the straight segment (joint j then travels
exactly |dq_j| (b(tau_1) - b(tau_0)) between tau_0 and tau_1); a law that leaves the segment (e.g. one ending
at the object's velocity) needs per-joint travel bounds there instead.

The rest-to-rest quintic: between waypoints (t_a, q_a) and (t_b, q_b) the arms follow the straight joint-space
segment with the fifth-order blend b(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = (t - t_a) / (t_b - t_a):
q(t) = q_a + b(tau) (q_b - q_a). Velocity and acceleration are zero at every waypoint, so a sequence of
segments is twice continuously differentiable, and ends at rest. b is monotone, so joint j travels exactly
|dq_j| (b(tau_1) - b(tau_0)) between tau_0 and tau_1. The planner checks each edge under exactly this law,
so the trajectory it returns is the one that was checked.

Peak rates of one segment, per joint: |qd| <= (15/8) |dq| / dt (b' peaks at tau = 1/2) and
|qdd| <= (10 / sqrt 3) |dq| / dt^2 (b'' peaks at tau = (3 -+ sqrt 3) / 6).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np

from capturecli.interpolation import quintic_blend, quintic_blend_rates
from capturecli.spatial import Array

PEAK_SPEED_FACTOR = 15.0 / 8.0
PEAK_ACCELERATION_FACTOR = 10.0 / np.sqrt(3.0)


def segment_usage(dq_rad: Array, dt_s: float, v_max_rad_s: Array, a_max_rad_s2: Array) -> float:
    """The largest fraction of a joint's speed or acceleration limit a rest-to-rest quintic segment moving by
    dq_rad in dt_s uses (<= 1: within the limits)."""
    if dt_s <= 0.0:
        return np.inf
    dq = np.abs(dq_rad)
    return float(max(np.max(PEAK_SPEED_FACTOR * dq / (v_max_rad_s * dt_s)),
                     np.max(PEAK_ACCELERATION_FACTOR * dq / (a_max_rad_s2 * dt_s * dt_s))))


def segment_within_limits(dq_rad: Array, dt_s: float, v_max_rad_s: Array, a_max_rad_s2: Array) -> bool:
    """Whether a rest-to-rest quintic segment moving by dq_rad in dt_s stays within per-joint limits."""
    if dt_s <= 0.0:
        return False
    dq = np.abs(dq_rad)
    return bool(np.all(PEAK_SPEED_FACTOR * dq <= v_max_rad_s * dt_s)
                and np.all(PEAK_ACCELERATION_FACTOR * dq <= a_max_rad_s2 * dt_s * dt_s))


class JointSamples(NamedTuple):
    """Joint positions (n, nq) rad, velocities (n, nq) rad/s and accelerations (n, nq) rad/s^2 at t_s (n,)."""

    t_s: Array
    q_rad: Array
    qd_rad_s: Array
    qdd_rad_s2: Array


class Trajectory(Protocol):
    """Timed waypoints and the motion through them."""

    t_s: Array
    q_rad: Array

    def sample(self, t_s: Array) -> JointSamples: ...

    def within_limits(self, v_max_rad_s: Array, a_max_rad_s2: Array) -> bool: ...


class TimeLaw(Protocol):
    """How the arms move from (q_a, t_a) to (q_b, t_b); tau in [0, 1] is the fraction of the segment's time."""

    def within_limits(self, q_a: Array, t_a: float, q_b: Array, t_b: float, v_max_rad_s: Array,
                      a_max_rad_s2: Array) -> bool: ...

    def usage(self, q_a: Array, t_a: float, q_b: Array, t_b: float, v_max_rad_s: Array,
              a_max_rad_s2: Array) -> float:
        """The largest fraction of a joint speed or acceleration limit the segment uses (<= 1: within)."""
        ...

    def progress(self, tau: Array) -> Array:
        """b(tau) (n,) for fractions tau (n,) in [0, 1]: the arms are at q_a + b(tau) (q_b - q_a); b is monotone,
        b(0) = 0, b(1) = 1."""
        ...

    def trajectory(self, t_s: Array, q_rad: Array) -> Trajectory: ...


class RestToRestTrajectory(NamedTuple):
    """Timed waypoints t_s (m,) strictly increasing and q_rad (m, nq), joined by rest-to-rest quintics."""

    t_s: Array
    q_rad: Array

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1] - self.t_s[0])

    def sample(self, t_s: Array) -> JointSamples:
        """Positions, velocities and accelerations at times t_s (held at the ends outside the waypoints)."""
        t = np.clip(np.atleast_1d(np.asarray(t_s, dtype=float)), self.t_s[0], self.t_s[-1])
        k = np.clip(np.searchsorted(self.t_s, t, side="right") - 1, 0, len(self.t_s) - 2)
        dt = self.t_s[k + 1] - self.t_s[k]
        tau = (t - self.t_s[k]) / dt
        dq = self.q_rad[k + 1] - self.q_rad[k]
        db, ddb = quintic_blend_rates(tau)
        q = self.q_rad[k] + quintic_blend(tau)[:, None] * dq
        return JointSamples(np.atleast_1d(np.asarray(t_s, dtype=float)), q, (db / dt)[:, None] * dq,
                            (ddb / dt**2)[:, None] * dq)

    def within_limits(self, v_max_rad_s: Array, a_max_rad_s2: Array) -> bool:
        """Whether every segment keeps every joint within the speed and acceleration limits."""
        return all(
            segment_within_limits(self.q_rad[i + 1] - self.q_rad[i], float(self.t_s[i + 1] - self.t_s[i]),
                                  v_max_rad_s, a_max_rad_s2)
            for i in range(len(self.t_s) - 1)
        )


def _blend(tau: Array) -> Array:
    """quintic_blend for tau already within [0, 1] (the motion checks' hot path: no clipping)."""
    return tau * tau * tau * (10.0 + tau * (6.0 * tau - 15.0))


class RestToRestQuintic:
    """The rest-to-rest quintic time law (the module docstring)."""

    def within_limits(self, q_a: Array, t_a: float, q_b: Array, t_b: float, v_max_rad_s: Array,
                      a_max_rad_s2: Array) -> bool:
        return segment_within_limits(np.asarray(q_b) - np.asarray(q_a), t_b - t_a, v_max_rad_s, a_max_rad_s2)

    def usage(self, q_a: Array, t_a: float, q_b: Array, t_b: float, v_max_rad_s: Array,
              a_max_rad_s2: Array) -> float:
        return segment_usage(np.asarray(q_b) - np.asarray(q_a), t_b - t_a, v_max_rad_s, a_max_rad_s2)

    def progress(self, tau: Array) -> Array:
        return _blend(np.asarray(tau, dtype=float))

    def trajectory(self, t_s: Array, q_rad: Array) -> RestToRestTrajectory:
        return RestToRestTrajectory(np.asarray(t_s, dtype=float), np.asarray(q_rad, dtype=float))


REST_TO_REST = RestToRestQuintic()
