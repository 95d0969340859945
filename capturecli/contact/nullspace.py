"""Master tracking (eq 3) and the relative task in the master's null space (eq 4-6), with the compensation
term the paper leaves out; damped task inverses, a true (SVD) null-space projector; for redundant arms a
secondary task (joint-limit avoidance) in what both tasks leave free.

Joint velocities are qdot (n_a + n_b,) = [master arm (n_a), slave arm (n_b)]; `Jbar_a` = [J_a, 0]
(6 x (n_a + n_b)) maps them to the master palm's local twist, `J_r` (6 x (n_a + n_b), eq 2) to the relative
velocity in the master palm frame. Two 6-joint arms (the dual UR5) have no joint motion left once both 6-D
tasks are met; arms with more joints (Valkyrie: 7 + 7) have n_a + n_b - 12 dimensions of self-motion, where
`joint_limit_velocity` steers the joints away from their limits without moving either task.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.linalg import lapack

from capturecli.spatial import Array


def svd(J: Array) -> tuple[Array, Array, Array]:
    """Full SVD J = U diag(s) Vt (LAPACK gesdd directly: numpy's wrapper costs more than the 6 x nq
    factorisation itself, and this runs twice every control step)."""
    U, s, Vt, info = lapack.dgesdd(J)
    if info != 0:  # pragma: no cover - gesdd's rare convergence failure
        return np.linalg.svd(J)
    return U, s, Vt


def adaptive_damping(sigma_min: float, eps: float, lambda_max: float) -> float:
    """lambda^2 = lambda_max^2 (1 - (sigma_min / eps)^2) when sigma_min < eps, else 0 (damping that fades
    in only near a singularity)."""
    if sigma_min >= eps:
        return 0.0
    return lambda_max**2 * (1.0 - (sigma_min / eps) ** 2)


def _damped_inverse(U: Array, s: Array, Vt: Array, eps: float, lambda_max: float) -> Array:
    lam2 = adaptive_damping(float(s[-1]), eps, lambda_max)
    k = s.size
    return (Vt[:k].T * (s / (s * s + lam2))) @ U[:, :k].T  # lam2 = 0 only when every s >= eps > 0


def _projector(s: Array, Vt: Array, threshold: float) -> Array:
    V_r = Vt[: int(np.sum(s > threshold))]
    return np.eye(Vt.shape[1]) - V_r.T @ V_r


def damped_pseudoinverse(J: Array, eps: float, lambda_max: float) -> Array:
    """Damped least-squares inverse V diag(s / (s^2 + lambda^2)) U^T of J (m x n, m <= n), lambda from
    `adaptive_damping` on J's smallest singular value: the exact pseudo-inverse away from singularities."""
    U, s, Vt = svd(J)
    return _damped_inverse(U, s, Vt, eps, lambda_max)


def null_space_projector(J: Array, threshold: float = 1e-3) -> Array:
    """Eq 4: N = I - V_r V_r^T (n x n) with V_r the right singular vectors of J whose singular values
    exceed `threshold`: an exact orthogonal projector onto J's null space (damping here would make it
    leak, so none is used)."""
    _, s, Vt = svd(J)
    return _projector(s, Vt, threshold)


# The joint-limit avoidance: qdot_0 = -k dH/dq with Chan and Dubey's limit cost (IEEE T-RA 11(2), 1995)
# H = sum range^2 / (4 (q_max - q) (q - q_min)), 1 in the middle of a joint's range and unbounded at its limits:
# dH/dq = range^2 (2 q - q_max - q_min) / (4 (q_max - q)^2 (q - q_min)^2). The quadratic range cost
# 1/2 sum ((q - q_mid) / range)^2 was tried first and kept Valkyrie's left shoulder roll (2.8 rad of range)
# pinned at its limit while its wrist pitch (0.85 rad) sat mid-range: it weighs a wide joint at its limit like
# a narrow joint half-way, and the arm lost its box in the carried-path check (valkyrie_va_5kg). With k =
# JOINT_LIMIT_GAIN_RAD2_S a joint 5 % of its range from a limit is asked for 1.0 / range rad/s (0.36 rad/s at
# that shoulder roll), 20 % from it for 0.06 / range, the middle for nothing; each joint's wish is capped at
# JOINT_LIMIT_MAX_RAD_S. Only the part the null space of both tasks lets through acts (the speed scaling
# bounds the sum).
JOINT_LIMIT_GAIN_RAD2_S = 0.01
JOINT_LIMIT_MAX_RAD_S = 0.5


def joint_limit_cost(q_rad: Array, q_min_rad: Array, q_max_rad: Array) -> float:
    """Chan and Dubey's H = sum range^2 / (4 (q_max - q) (q - q_min)) (dimensionless; 1 per joint at mid-range)."""
    q, lo, hi = (np.asarray(x, dtype=float) for x in (q_rad, q_min_rad, q_max_rad))
    return float(np.sum((hi - lo) ** 2 / (4.0 * (hi - q) * (q - lo))))


def joint_limit_velocity(q_rad: Array, q_min_rad: Array, q_max_rad: Array,
                         gain_rad2_s: float = JOINT_LIMIT_GAIN_RAD2_S) -> Array:
    """The joint-limit avoidance's wish qdot_0 = -gain dH/dq (rad/s) of `joint_limit_cost`, each joint capped at
    JOINT_LIMIT_MAX_RAD_S (a joint at or beyond a limit is asked for the cap, away from it)."""
    q, lo, hi = (np.asarray(x, dtype=float) for x in (q_rad, q_min_rad, q_max_rad))
    span = hi - lo
    tiny = 1e-9 * span
    d_lo, d_hi = np.maximum(q - lo, tiny), np.maximum(hi - q, tiny)
    grad = span * span * (d_lo - d_hi) / (4.0 * d_hi * d_hi * d_lo * d_lo)
    return np.clip(-gain_rad2_s * grad, -JOINT_LIMIT_MAX_RAD_S, JOINT_LIMIT_MAX_RAD_S)


def joint_null_space_basis(J: Array) -> Array:
    """Orthonormal rows V_0 ((n - m) x n) spanning the exact null space of J (m x n, m < n): the right singular
    vectors beyond J's m rows (empty for m >= n). Directions where J only loses rank (a singular value near
    zero among the first m) are left out: motion along V_0 never changes J qdot, near a singularity too."""
    m, n = J.shape
    if m >= n:
        return np.zeros((0, n))
    _, _, Vt = svd(J)
    return Vt[m:]


class CoordinatedVelocities(NamedTuple):
    """qdot (n_a + n_b,) and its parts: master tracking (eq 3), the relative task in the null space (eq 6) and
    the secondary task in the null space of both (zeros without one, or with no joint motion left)."""

    qdot: Array
    qdot_master: Array
    qdot_relative: Array
    qdot_secondary: Array


def coordinated_joint_velocities(
    Jbar_a: Array,
    J_r: Array,
    xdot_ad: Array,
    xdot_rd: Array,
    *,
    eps: float,
    lambda_max: float,
    threshold: float = 1e-3,
    compensate: bool = True,
    qdot_wish: Array | None = None,
) -> CoordinatedVelocities:
    """Eq 3-6: qdot = pinv(Jbar_a) xdot_ad + pinv(J_r N_a) (xdot_rd - J_r pinv(Jbar_a) xdot_ad).

    The paper adds eq 3 and eq 6 directly (compensate=False): the master's tracking motion then leaks
    into the relative task by J_r pinv(Jbar_a) xdot_ad. With the compensation both tasks are met (the
    relative one exactly when J_r N_a has full row rank), and the null-space part never moves the master
    palm. For a 6-DoF master with a full 6-D task N_a = blkdiag(0, I6): the slave does the relative work.

    qdot_wish: a secondary task's joint velocity (e.g. joint_limit_velocity, master-slave order), added
    projected onto the exact null space of [Jbar_a; J_r] (joint_null_space_basis), so it changes neither
    task's velocity; ignored (qdot bit for bit as without it) when that null space is empty, as for two
    6-joint arms."""
    U, s, Vt = svd(Jbar_a)  # one SVD gives eq 3's inverse and eq 4's projector
    qdot_master = _damped_inverse(U, s, Vt, eps, lambda_max) @ xdot_ad  # eq 3
    N_a = _projector(s, Vt, threshold)  # eq 4
    J_rn = J_r @ N_a  # eq 5
    rhs = xdot_rd - J_r @ qdot_master if compensate else xdot_rd
    # eq 6; the final N_a keeps the master still even where J_rn loses rank (pinv's range is then loose)
    qdot_relative = N_a @ (damped_pseudoinverse(J_rn, eps, lambda_max) @ rhs)
    qdot = qdot_master + qdot_relative
    n_tasks = Jbar_a.shape[0] + J_r.shape[0]
    if qdot_wish is None or Jbar_a.shape[1] <= n_tasks:
        return CoordinatedVelocities(qdot, qdot_master, qdot_relative, np.zeros_like(qdot))
    V_0 = joint_null_space_basis(np.vstack([Jbar_a, J_r]))
    qdot_secondary = V_0.T @ (V_0 @ np.asarray(qdot_wish, dtype=float))
    return CoordinatedVelocities(qdot + qdot_secondary, qdot_master, qdot_relative, qdot_secondary)
