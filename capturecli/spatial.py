"""Rotations and rigid transforms used everywhere (numpy, vectorised over leading axes).

Conventions (one place for the whole project):
- `rpy_rad = [roll, pitch, yaw]` means R = Rz(yaw) @ Ry(pitch) @ Rx(roll): Z-Y-X Euler angles, the same
  as URDF's rpy and pinocchio's `rpy.rpyToMatrix`.
- Quaternions are `[w, x, y, z]` (MuJoCo's order) unless a name says `xyzw` (Foxglove, Rerun).
- A rotation `R_a_b` maps coordinates in frame b to frame a; `p_a_b` is the origin of b in a.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

Array = NDArray[np.float64]


def skew(v: ArrayLike) -> Array:
    """Cross-product matrix: skew(a) @ b == cross(a, b). Works on (..., 3)."""
    v = np.asarray(v, dtype=float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


# Library or own code: scipy's Rotation does what `rotation_from_rpy`, `rpy_from_rotation` and
# `rotation_log` do, but measured 5-9x, 7-38x and 2-15x slower on 1 to 2,001 rotations (it goes through
# quaternions; bench/bench_spatial.py), and the stages call them on whole trajectories and in the
# controller: these three stay closed-form numpy, tested against scipy (tests/test_spatial.py). The rest
# uses scipy, as fast or faster there.


def rotation_from_rpy(rpy_rad: ArrayLike) -> Array:
    """R = Rz(yaw) Ry(pitch) Rx(roll) from [roll, pitch, yaw] (rad), shape (..., 3) -> (..., 3, 3)."""
    rpy = np.asarray(rpy_rad, dtype=float)
    cr, sr = np.cos(rpy[..., 0]), np.sin(rpy[..., 0])
    cp, sp = np.cos(rpy[..., 1]), np.sin(rpy[..., 1])
    cy, sy = np.cos(rpy[..., 2]), np.sin(rpy[..., 2])
    R = np.empty(rpy.shape[:-1] + (3, 3))
    R[..., 0, 0] = cy * cp
    R[..., 0, 1] = cy * sp * sr - sy * cr
    R[..., 0, 2] = cy * sp * cr + sy * sr
    R[..., 1, 0] = sy * cp
    R[..., 1, 1] = sy * sp * sr + cy * cr
    R[..., 1, 2] = sy * sp * cr - cy * sr
    R[..., 2, 0] = -sp
    R[..., 2, 1] = cp * sr
    R[..., 2, 2] = cp * cr
    return R


def rpy_from_rotation(R: ArrayLike) -> Array:
    """Inverse of `rotation_from_rpy` with pitch in [-pi/2, pi/2]; shape (..., 3, 3) -> (..., 3)."""
    R = np.asarray(R, dtype=float)
    pitch = np.arcsin(np.clip(-R[..., 2, 0], -1.0, 1.0))
    roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)


def quat_wxyz_from_rotation(R: ArrayLike) -> Array:
    """Unit quaternions [w, x, y, z] with w >= 0 from rotation matrices (..., 3, 3), vectorised."""
    R = np.asarray(R, dtype=float)
    xyzw = Rotation.from_matrix(R.reshape(-1, 3, 3)).as_quat()
    q = np.concatenate([xyzw[:, 3:], xyzw[:, :3]], axis=1)
    q *= np.where(q[:, :1] < 0.0, -1.0, 1.0)
    return q.reshape(R.shape[:-2] + (4,))


def rotation_from_quat_wxyz(q: ArrayLike) -> Array:
    """Rotation matrices (..., 3, 3) from quaternions [w, x, y, z] (normalised here; not zero)."""
    q = np.asarray(q, dtype=float)
    return Rotation.from_quat(q.reshape(-1, 4), scalar_first=True).as_matrix().reshape(q.shape[:-1] + (3, 3))


def rotation_log(R: ArrayLike) -> Array:
    """Rotation vector (axis * angle, rad) of rotation matrices (..., 3, 3); the inverse of `rotation_exp`.

    The angle is atan2(|vee|, (tr R - 1) / 2), well conditioned everywhere, and the axis the antisymmetric
    part's; within 1e-3 rad of pi, where that part vanishes, scipy's quaternion-based log takes over."""
    R = np.asarray(R, dtype=float)
    vee = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1)
    s = 0.5 * np.linalg.norm(vee, axis=-1)
    c = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(s, c)
    small = s < 1e-7
    scale = np.where(small & (c > 0.0), 0.5 + angle**2 / 12.0, angle / (2.0 * np.where(s == 0.0, 1.0, s)))
    out = vee * scale[..., None]
    near_pi = (c < 0.0) & (s < 1e-3)
    if np.any(near_pi):
        out[near_pi] = Rotation.from_matrix(R[near_pi]).as_rotvec()
    return out


def rotation_exp(w: ArrayLike) -> Array:
    """Rotation matrices (..., 3, 3) from rotation vectors (..., 3) (Rodrigues' formula, scipy)."""
    w = np.asarray(w, dtype=float)
    return Rotation.from_rotvec(w.reshape(-1, 3)).as_matrix().reshape(w.shape[:-1] + (3, 3))


def transform(R: ArrayLike, p: ArrayLike) -> Array:
    """4x4 homogeneous transforms from rotations (..., 3, 3) and translations (..., 3)."""
    R, p = np.asarray(R, dtype=float), np.asarray(p, dtype=float)
    T = np.zeros(np.broadcast_shapes(R.shape[:-2], p.shape[:-1]) + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def euler_rate_matrix(rpy_rad: ArrayLike) -> Array:
    """E(rpy) with omega_world = E @ [roll_dot, pitch_dot, yaw_dot] for R = Rz(yaw) Ry(pitch) Rx(roll).

    Columns: the roll axis Rz Ry e_x, the pitch axis Rz e_y and the yaw axis e_z, all in the world frame.
    Singular at pitch = +-pi/2 (gimbal lock of Z-Y-X angles). pinocchio's `rpy.computeRpyJacobian(rpy, WORLD)`
    is the same map for one rpy (equal to the last bit, tests/test_spatial.py); this one is vectorised: on
    the 51-2,001 rows the stages pass, a loop over pinocchio measured 6x slower.
    """
    rpy = np.asarray(rpy_rad, dtype=float)
    cp, sp = np.cos(rpy[..., 1]), np.sin(rpy[..., 1])
    cy, sy = np.cos(rpy[..., 2]), np.sin(rpy[..., 2])
    E = np.zeros(rpy.shape[:-1] + (3, 3))
    E[..., 0, 0], E[..., 1, 0], E[..., 2, 0] = cy * cp, sy * cp, -sp
    E[..., 0, 1], E[..., 1, 1] = -sy, cy
    E[..., 2, 2] = 1.0
    return E


def euler_rate_matrix_dot(rpy_rad: ArrayLike, rpy_dot_rad_s: ArrayLike) -> Array:
    """dE/dt (..., 3, 3) of `euler_rate_matrix` along the Euler rates (E depends on pitch and yaw only); pinocchio's
    `rpy.computeRpyJacobianTimeDerivative(rpy, rpy_dot, WORLD)`, vectorised (as above)."""
    rpy, rd = np.asarray(rpy_rad, dtype=float), np.asarray(rpy_dot_rad_s, dtype=float)
    cp, sp = np.cos(rpy[..., 1]), np.sin(rpy[..., 1])
    cy, sy = np.cos(rpy[..., 2]), np.sin(rpy[..., 2])
    pd, yd = rd[..., 1], rd[..., 2]
    Ed = np.zeros(rpy.shape[:-1] + (3, 3))
    Ed[..., 0, 0] = -sy * cp * yd - cy * sp * pd
    Ed[..., 1, 0] = cy * cp * yd - sy * sp * pd
    Ed[..., 2, 0] = -cp * pd
    Ed[..., 0, 1] = -cy * yd
    Ed[..., 1, 1] = -sy * yd
    return Ed


def point_velocity(v_m_s: ArrayLike, w_rad_s: ArrayLike, r_m: ArrayLike) -> Array:
    """Velocity v + w x r of a point at offset r from a frame moving with twist (v, w), all in one frame."""
    return np.asarray(v_m_s, dtype=float) + np.cross(w_rad_s, r_m)
