"""Relative Jacobian (eq 2) and relative operational force (eq 7-13) of two palms.

Frames: a = master palm, b = slave palm (sites `{arm}_palm`). `R_ab`, `p_ab` place b in a (T_ab = T_a^-1 T_b).
A wrench is [f (N); m (N m)]; `W_a` is the wrench palm a applies on the object, about a's origin, expressed
in frame a; `W_b` likewise about b's origin in frame b. Twists are [v; omega] in the palm's own frame, so
the power of W through a local twist V is W . V and the joint torques that apply W are J^T W (J local).
"""

from __future__ import annotations

import numpy as np

from capturecli.spatial import Array


def cross3(a: Array, b: Array) -> Array:
    """a x b for two 3-vectors (numpy's general `cross` costs ~20 us a call; this runs every control step)."""
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def psi(p_ab_m: Array) -> Array:
    """psi(p) = [[I, -skew(p)], [0, I]] (6x6): maps a's twist to the velocity it gives the point p."""
    x, y, z = float(p_ab_m[0]), float(p_ab_m[1]), float(p_ab_m[2])
    out = np.eye(6)
    out[:3, 3:] = [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]
    return out


def blk(R: Array) -> Array:
    """blkdiag(R, R) (6x6): re-expresses a twist or a wrench in a rotated frame."""
    out = np.zeros((6, 6))
    out[:3, :3] = R
    out[3:, 3:] = R
    return out


def relative_jacobian(J_a_local: Array, J_b_local: Array, R_ab: Array, p_ab_m: Array) -> Array:
    """Eq 2: J_r = [-psi(p_ab) J_a, blk(R_ab) J_b] (6 x (n_a + n_b)), with J_a (6 x n_a), J_b (6 x n_b) the
    palms' LOCAL-frame Jacobians over their arms' joints.

    J_r qdot = [d/dt p_ab ; omega_b - omega_a], everything expressed in the master palm frame a: the
    linear part is the time derivative of b's position as seen from a (not a body twist). The paper's
    `e^a psi_eb e^a Omega_oa J_a` is this with J_a in the world frame rotated into a (Omega_oa)."""
    out = np.empty((6, J_a_local.shape[1] + J_b_local.shape[1]))
    n = J_a_local.shape[1]
    out[:, :n] = -psi(p_ab_m) @ J_a_local
    out[:3, n:] = R_ab @ J_b_local[:3]
    out[3:, n:] = R_ab @ J_b_local[3:]
    return out


def wrench_in_master_frame(W: Array, R_a_frame: Array) -> Array:
    """Eq 7-8: ^rF = Omega F, a wrench (same reference point) re-expressed from its frame into frame a,
    R_a_frame being that frame's rotation in a (R_ab for palm b's local wrench, R_a^T for a world one)."""
    return np.concatenate([R_a_frame @ W[:3], R_a_frame @ W[3:]])


def transfer_to_b(W_at_a: Array, p_ab_m: Array) -> Array:
    """psi^-T W: the same wrench (frame a axes) with its moment taken about b's origin instead of a's."""
    f = W_at_a[:3]
    return np.concatenate([f, W_at_a[3:] - cross3(p_ab_m, f)])


def relative_operational_force(W_a: Array, W_b: Array, R_ab: Array, p_ab_m: Array) -> Array:
    """Eq 7-10 with the paper's factor fixed: F_r = 0.5 [-psi^-T, blk(R_ab)] [W_a; W_b] (6,), frame a.

    F_r is the wrench the slave palm applies at its origin while the master applies the exact reaction
    (the pair `internal_wrench_pair` returns); that is the F_r of the virtual-work relation tau = J_r^T F_r
    (eq 11-12). Eq 10 as printed has no 0.5: for an internal (squeeze) pair it returns twice F_r.
    Any pair = internal_wrench_pair(F_r) + a common-mode part (`common_mode_wrench`, a net push on the
    object such as carrying its weight), which F_r does not see."""
    return 0.5 * (wrench_in_master_frame(W_b, R_ab) - transfer_to_b(W_a, p_ab_m))


def relative_operational_force_as_printed(W_a: Array, W_b: Array, R_ab: Array, p_ab_m: Array) -> Array:
    """Eq 10 exactly as printed: ^rF_eb - (psi^T)^-1 ^rF_ea (kept to test against; see the fixed form)."""
    return wrench_in_master_frame(W_b, R_ab) - transfer_to_b(W_a, p_ab_m)


def common_mode_wrench(W_a: Array, W_b: Array, R_ab: Array, p_ab_m: Array) -> Array:
    """Half the net wrench the two palms apply on the object, about b's origin in frame a; the part of a
    pair that the relative force does not see (W_a = +psi^T F_c, W_b = F_c in frame a)."""
    return 0.5 * (wrench_in_master_frame(W_b, R_ab) + transfer_to_b(W_a, p_ab_m))


def internal_wrench_pair(F_r: Array, R_ab: Array, p_ab_m: Array) -> tuple[Array, Array]:
    """The pair whose joint torques are J_r^T F_r (eq 11-12, virtual work): the slave applies F_r at its
    origin (W_b = blk(R_ab)^T F_r, in frame b) and the master the equal and opposite wrench
    (W_a = -psi(p_ab)^T F_r, about a's origin in frame a)."""
    W_b = wrench_in_master_frame(F_r, R_ab.T)
    W_a = -psi(p_ab_m).T @ F_r
    return W_a, W_b


def joint_torques(J_r: Array, F_r: Array) -> Array:
    """Eq 12: tau = J_r^T F_r (n_a + n_b,), the joint torques that make the palms apply the internal pair of F_r.

    Eq 13 (J_r^T F_r = [J_a^T F_ea; J_b^T F_eb]) holds for that internal pair only, not for any pair:
    J_r^T [-psi^-T, blk(R_ab)] has rank 6 while the right-hand side spans the 12 dimensions of two wrenches."""
    return J_r.T @ F_r
