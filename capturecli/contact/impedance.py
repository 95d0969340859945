"""Position-based impedance on the relative force (eq 14), discretised exactly, and the relative command
law with eq 15's position/velocity mismatch fixed.

Everything is expressed in the master palm frame a, per axis [x, y, z, rx, ry, rz] (m and rad, N and N m).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.spatial import Array


class ImpedanceGains(NamedTuple):
    """Diagonal M_d, B_d, K_d (6,) of eq 14 and which axes are force-controlled (the others keep dx = 0)."""

    mass: Array
    damping: Array
    stiffness: Array
    force_controlled: Array  # (6,) bool


def impedance_force_input(F_r: Array, F_rd: Array) -> Array:
    """The input of eq 14. The paper writes dx_r = (F_r - F_rd) / (M s^2 + B s + K), which holds for F_r the
    environment's wrench ON the robot; our F_r (relative.py) is the wrench the slave APPLIES, so the input
    is F_rd - F_r: too little squeeze moves the palms together."""
    return F_rd - F_r


def _expm(A: Array) -> Array:
    """Matrix exponential of a small matrix by scaling and squaring a 20-term Taylor series (accurate to
    rounding for the 3x3 blocks here, tests/contact/test_impedance.py).

    Why not scipy.linalg.expm, which computes the same (to 3e-14 here) in about the same time (setup
    only; bench/bench_spatial.py): the closed-loop capture amplifies last-bit differences in these gains,
    and switching moved the simulated figures of the shipped scenarios by 0.1-3 % (box slip 0.1180 ->
    0.1216 mm; so does scaling Phi by 1 + 2.2e-16), where the project holds results equal to 1e-12."""
    norm = float(np.abs(A).sum(axis=1).max())
    k = max(0, int(np.ceil(np.log2(norm))) + 1) if norm > 0.5 else 0
    B = A / 2.0**k
    term, E = np.eye(A.shape[0]), np.eye(A.shape[0])
    for i in range(1, 21):
        term = term @ B / i
        E = E + term
    for _ in range(k):
        E = E @ E
    return E


def second_order_zoh(mass: float, damping: float, stiffness: float, dt_s: float) -> tuple[Array, Array]:
    """Exact zero-order-hold discretisation of m x'' + b x' + k x = u: the state [x, x'] advances as
    z+ = Phi z + Gamma u for an input held over dt_s. Returns Phi (2, 2), Gamma (2,)."""
    aug = np.zeros((3, 3))
    aug[:2, :2] = [[0.0, 1.0], [-stiffness / mass, -damping / mass]]
    aug[1, 2] = 1.0 / mass
    E = _expm(aug * dt_s)
    return E[:2, :2], E[:2, 2]


def discretise_impedance(gains: ImpedanceGains, dt_s: float) -> tuple[Array, Array]:
    """Eq 14 per axis, M dx'' + B dx' + K dx = u, discretised exactly (`second_order_zoh`).
    Returns Phi (n, 2, 2), Gamma (n, 2) for the n axes (6 here).

    (Forward Euler on the same law, the usual shortcut, is only first-order accurate and goes unstable for
    stiff gains at a 10 ms period; this matches the continuous response at every sample.)"""
    n = len(gains.mass)
    Phi, Gamma = np.empty((n, 2, 2)), np.empty((n, 2))
    for i, (m, b, k) in enumerate(zip(gains.mass, gains.damping, gains.stiffness, strict=True)):
        Phi[i], Gamma[i] = second_order_zoh(float(m), float(b), float(k), dt_s)
    return Phi, Gamma


class DiscreteImpedance:
    """Eq 14 as a filter: force error in, relative pose offset dx_r (6,) and its rate out."""

    def __init__(self, gains: ImpedanceGains, dt_s: float) -> None:
        self.Phi, self.Gamma = discretise_impedance(gains, dt_s)
        self.mask = np.asarray(gains.force_controlled, dtype=float)
        self.dx = np.zeros(6)
        self.dxdot = np.zeros(6)

    def step(self, force_input: Array) -> tuple[Array, Array]:
        """Advance one period with `force_input` (eq 14's input, see impedance_force_input) held over it;
        returns (dx_r, d(dx_r)/dt) at the end of the period."""
        u = self.mask * force_input
        P, G = self.Phi, self.Gamma
        dx = P[:, 0, 0] * self.dx + P[:, 0, 1] * self.dxdot + G[:, 0] * u
        self.dxdot = P[:, 1, 0] * self.dx + P[:, 1, 1] * self.dxdot + G[:, 1] * u
        self.dx = dx
        return self.dx.copy(), self.dxdot.copy()


def relative_pose_error(R_target: Array, p_target_m: Array, R_ab: Array, p_ab_m: Array) -> Array:
    """[p_target - p_ab; log3(R_target R_ab^T)] (6,), frame a: the error whose rate is J_r qdot's."""
    return np.concatenate([p_target_m - p_ab_m, pin.log3(R_target @ R_ab.T)])


def offset_relative_pose(R_rd: Array, p_rd_m: Array, dx_r: Array) -> tuple[Array, Array]:
    """x_rd + dx_r: the desired relative pose moved by the impedance offset (translation, then a small
    rotation about frame a's axes)."""
    return pin.exp3(dx_r[3:]) @ R_rd, p_rd_m + dx_r[:3]


def commanded_relative_velocity(xdot_rd: Array, dxdot_r: Array, gain_1_s: Array, pose_error: Array) -> Array:
    """Eq 15 fixed: xdot_c = xdot_rd + d(dx_r)/dt + K_p (x_rd + dx_r - x_r).

    Eq 15 as printed adds the position offset dx_r to a velocity; here its rate enters the velocity and the
    offset enters the pose error, with x_r evaluated on the commanded joint angles (closing the loop on
    the measured ones would wind the force up against the servos' compliance)."""
    return xdot_rd + dxdot_r + gain_1_s * pose_error
