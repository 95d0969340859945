"""The orientation policy `hold`: the object's orientation follows a fixed path instead of being optimised.

Why: with the orientation free inside Table I's +-pi, the optimum of eq 18 rolls the box about 86 degrees
and carries it on one palm (cheaper: a palm's normal force holds the weight instead of friction), which
is not what a capture should do and breaks the assumption that the contact points stay where the contact
phase put them. `hold` keeps the orientation on the cubic Hermite path from the start (Euler angles and
rates at the end of contact) to the goal (eq 19); when both rates are zero and the goal orientation is the
start's, that is a constant orientation. The palm wrenches must still produce this rotation through the
full Euler equation, so the problem stays eq 16-23 with the angles fixed, and it is convex.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from capturecli.postcontact.dynamics import body_angular_velocity
from capturecli.postcontact.hermite import boundary_hermite
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.spatial import Array, euler_rate_matrix, euler_rate_matrix_dot, rotation_from_rpy


class OrientationPath(NamedTuple):
    """The held orientation at n instants: Euler angles, rates, accelerations (n, 3); R_W_O (n, 3, 3);
    body angular velocity and acceleration expressed in O (n, 3)."""

    rpy: Array
    rpy_dot: Array
    rpy_ddot: Array
    R_W_O: Array
    w_object_rad_s: Array
    w_dot_object_rad_s2: Array


def held_orientation(pb: PostcontactProblem, tau_s: Array) -> OrientationPath:
    """The `hold` path at times tau_s (s from the start of post-contact): cubic Hermite in Euler angles."""
    rpy, rpy_dot, rpy_ddot = boundary_hermite(tau_s, pb.horizon_s, pb.x0[3:], pb.xdot0[3:], pb.xf[3:], pb.xdotf[3:])
    R = rotation_from_rpy(rpy)
    x, xd = np.c_[np.zeros_like(rpy), rpy], np.c_[np.zeros_like(rpy), rpy_dot]
    w_O = body_angular_velocity(x, xd)
    w_dot_W = (np.einsum("nij,nj->ni", euler_rate_matrix(rpy), rpy_ddot)
               + np.einsum("nij,nj->ni", euler_rate_matrix_dot(rpy, rpy_dot), rpy_dot))
    w_dot_O = np.einsum("nji,nj->ni", R, w_dot_W)
    return OrientationPath(rpy, rpy_dot, rpy_ddot, R, w_O, w_dot_O)


def required_body_torque(pb: PostcontactProblem, path: OrientationPath) -> Array:
    """The palms' total moment about the centroid, in O (n, 3), that keeps the object on the path (Euler's
    equation): I w_dot + w x (I w) - R^T tau_ext."""
    I = pb.inertia_object_kg_m2
    return (I * path.w_dot_object_rad_s2 + np.cross(path.w_object_rad_s, I * path.w_object_rad_s)
            - np.einsum("nji,j->ni", path.R_W_O, pb.wrench_ext_world[3:]))


def path_limit_problems(pb: PostcontactProblem, path: OrientationPath) -> list[str]:
    """Where the held path leaves the angle or angle-rate limits (eq 23), in words (empty: none)."""
    out = []
    names = ("roll", "pitch", "yaw")
    for i in range(3):
        lo, hi = pb.x_min[3 + i], pb.x_max[3 + i]
        if path.rpy[:, i].min() < lo - 1e-9 or path.rpy[:, i].max() > hi + 1e-9:
            out.append(f"the held {names[i]} path spans [{path.rpy[:, i].min():.4g}, {path.rpy[:, i].max():.4g}] "
                       f"rad, outside the state limits [{lo:.4g}, {hi:.4g}] rad")
        lo, hi = pb.xdot_min[3 + i], pb.xdot_max[3 + i]
        if path.rpy_dot[:, i].min() < lo - 1e-9 or path.rpy_dot[:, i].max() > hi + 1e-9:
            out.append(f"the held {names[i]} rate spans [{path.rpy_dot[:, i].min():.4g}, "
                       f"{path.rpy_dot[:, i].max():.4g}] rad/s, outside the rate limits [{lo:.4g}, {hi:.4g}]")
    return out
