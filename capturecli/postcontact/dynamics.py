"""Newton-Euler dynamics of the held object (paper eq 16) in Z-Y-X Euler-angle coordinates.

State x = [p (m, frame P = world axes), roll, pitch, yaw (rad)], rate xdot = [v (m/s), Euler rates (rad/s)].
The palms' total wrench enters at the centroid, expressed in O: w_O = [f_O (N); tau_O (N m)]; gravity and
the external wrench are in the world frame. Eq 16 as printed mixes frames and leaves the Euler-angle map
implicit; what is implemented (and tested against conservation laws) is

    m p_ddot   = R f_O + f_ext_W + m g_W
    I w_dot_O  = tau_O + R^T tau_ext_W - w_O x (I w_O)          (Euler's equation, body frame O)
    w_W = E(rpy) rpy_dot,  w_O = R^T w_W,  rpy_ddot = E^-1 (R w_dot_O - E_dot rpy_dot)

with E = capturecli.spatial.euler_rate_matrix. The numpy functions evaluate it; `acceleration_sx` builds
the same expression in casadi for the optimiser.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from capturecli.spatial import Array, euler_rate_matrix, euler_rate_matrix_dot, rotation_from_rpy


def body_angular_velocity(x: Array, xdot: Array) -> Array:
    """omega expressed in O (rad/s), (..., 3)."""
    R = rotation_from_rpy(x[..., 3:])
    w_W = np.einsum("...ij,...j->...i", euler_rate_matrix(x[..., 3:]), xdot[..., 3:])
    return np.einsum("...ji,...j->...i", R, w_W)


def acceleration(x: Array, xdot: Array, w_O: Array, mass_kg: float, inertia_O: Array, gravity_W: Array,
                 wrench_ext_world: Array) -> Array:
    """Forward dynamics: xddot (..., 6) from states (x, xdot) (..., 6) and the palms' total centroid wrenches
    w_O (..., 6) (vectorised over the leading axes)."""
    x, xdot, w_O = (np.asarray(a, float) for a in (x, xdot, w_O))
    R = rotation_from_rpy(x[..., 3:])
    E = euler_rate_matrix(x[..., 3:])
    w_body = np.einsum("...ji,...j->...i", R, np.einsum("...ij,...j->...i", E, xdot[..., 3:]))
    p_ddot = (np.einsum("...ij,...j->...i", R, w_O[..., :3]) + wrench_ext_world[:3]) / mass_kg + gravity_W
    tau = (w_O[..., 3:] + np.einsum("...ji,j->...i", R, wrench_ext_world[3:])
           - np.cross(w_body, inertia_O * w_body))
    w_dot_W = np.einsum("...ij,...j->...i", R, tau / inertia_O)
    rhs = w_dot_W - np.einsum("...ij,...j->...i", euler_rate_matrix_dot(x[..., 3:], xdot[..., 3:]), xdot[..., 3:])
    rpy_ddot = np.linalg.solve(E, rhs[..., None])[..., 0]
    return np.concatenate([p_ddot, rpy_ddot], axis=-1)


def required_wrench(x: Array, xdot: Array, xddot: Array, mass_kg: float, inertia_O: Array, gravity_W: Array,
                    wrench_ext_world: Array) -> Array:
    """Inverse dynamics: the palms' total centroid wrench w_O (..., 6) that produces xddot (vectorised)."""
    rpy, rd, rdd = x[..., 3:], xdot[..., 3:], xddot[..., 3:]
    R = rotation_from_rpy(rpy)
    E = euler_rate_matrix(rpy)
    w_W = np.einsum("...ij,...j->...i", E, rd)
    w_dot_W = np.einsum("...ij,...j->...i", E, rdd) + np.einsum(
        "...ij,...j->...i", euler_rate_matrix_dot(rpy, rd), rd)
    w_O = np.einsum("...ji,...j->...i", R, w_W)
    w_dot_O = np.einsum("...ji,...j->...i", R, w_dot_W)
    f_W = mass_kg * (xddot[..., :3] - gravity_W) - wrench_ext_world[:3]
    f_O = np.einsum("...ji,...j->...i", R, f_W)
    tau_O = (inertia_O * w_dot_O + np.cross(w_O, inertia_O * w_O)
             - np.einsum("...ji,...j->...i", R, np.broadcast_to(wrench_ext_world[3:], w_O.shape)))
    return np.concatenate([f_O, tau_O], axis=-1)


# ------------------------------------------------------------------------------------------------ casadi
def rotation_from_rpy_sx(rpy: ca.SX) -> ca.SX:
    """casadi R = Rz(yaw) Ry(pitch) Rx(roll) (same convention as capturecli.spatial.rotation_from_rpy)."""
    cr, sr, cp, sp, cy, sy = ca.cos(rpy[0]), ca.sin(rpy[0]), ca.cos(rpy[1]), ca.sin(rpy[1]), ca.cos(rpy[2]), \
        ca.sin(rpy[2])
    return ca.vertcat(
        ca.horzcat(cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        ca.horzcat(sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        ca.horzcat(-sp, cp * sr, cp * cr),
    )


def euler_rate_matrix_sx(rpy: ca.SX) -> ca.SX:
    """casadi E(rpy) with omega_W = E rpy_dot (same as capturecli.spatial.euler_rate_matrix)."""
    cp, sp, cy, sy = ca.cos(rpy[1]), ca.sin(rpy[1]), ca.cos(rpy[2]), ca.sin(rpy[2])
    return ca.vertcat(ca.horzcat(cy * cp, -sy, 0), ca.horzcat(sy * cp, cy, 0), ca.horzcat(-sp, 0, 1))


def acceleration_sx(x: ca.SX, xdot: ca.SX, w_O: ca.SX, mass_kg: ca.SX, inertia_O: ca.SX, gravity_W: ca.SX,
                    wrench_ext_world: ca.SX) -> ca.SX:
    """casadi version of `acceleration` (the optimiser's eq 16); E_dot comes from casadi's exact jtimes."""
    rpy, rd = x[3:], xdot[3:]
    R = rotation_from_rpy_sx(rpy)
    E = euler_rate_matrix_sx(rpy)
    w_body = R.T @ (E @ rd)
    p_ddot = (R @ w_O[:3] + wrench_ext_world[:3]) / mass_kg + gravity_W
    tau = w_O[3:] + R.T @ wrench_ext_world[3:] - ca.cross(w_body, inertia_O * w_body)
    E_dot_rd = ca.jtimes(E @ rd, rpy, rd)  # (dE/dt) rpy_dot, exactly
    rpy_ddot = euler_rates_from_omega_sx(rpy, R @ (tau / inertia_O) - E_dot_rd)
    return ca.vertcat(p_ddot, rpy_ddot)


def euler_rates_from_omega_sx(rpy: ca.SX, w_W: ca.SX) -> ca.SX:
    """E(rpy)^-1 w_W in closed form (singular at pitch = +-pi/2, like E)."""
    cp, sp, cy, sy = ca.cos(rpy[1]), ca.sin(rpy[1]), ca.cos(rpy[2]), ca.sin(rpy[2])
    roll_dot = (cy * w_W[0] + sy * w_W[1]) / cp
    return ca.vertcat(roll_dot, -sy * w_W[0] + cy * w_W[1], w_W[2] + sp * roll_dot)
