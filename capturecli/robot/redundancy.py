"""Redundant arms (more than 6 joints): how their self-motion is used while a palm is held in place.

The controller keeps a redundant arm away from its joint limits in the null space of its palm tasks
(contact/nullspace.py: qdot_0 = -k dH/dq of Chan and Dubey's limit cost, projected onto the exact null space). A
path followed by IK (the carried-path checks, closedloop/carried_path.py and contact/arm_feasibility.py) must take
the same self-motion, else it drifts along the self-motion manifold into a limit the controller avoids (measured on
valkyrie_va_5kg: the left shoulder roll ran into its limit 1.1 s into post-contact without it). A 6-joint arm
has no self-motion: nothing here changes it.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from capturecli.contact.nullspace import joint_limit_velocity, joint_null_space_basis
from capturecli.robot.ik import solve_palm_ik
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm, palm_jacobian
from capturecli.spatial import Array


def least_norm_joint_rates(J: Array, rate: Array) -> Array:
    """The joint rates that give a palm the 6-D rate `rate` through its Jacobian J (6 x n): J^-1 rate for a 6-joint
    arm, the least-norm J^T (J J^T)^-1 rate for a redundant one (its self-motion left out)."""
    if J.shape[0] == J.shape[1]:
        return np.linalg.solve(J, rate)
    return J.T @ np.linalg.solve(J @ J.T, rate)


def limit_avoiding_self_motion(arm_model: DualArm, q_rad: Array, dt_s: float, only: str | None = None) -> Array:
    """q (nq,) after dt_s (s) of each redundant arm's (or arm `only`'s) joint-limit avoidance in the null space of
    its palm Jacobian (the palms do not move, to first order); arms of 6 joints are left as they are."""
    q = np.array(q_rad, dtype=float)
    data = arm_model.scratch
    for arm in ARMS if only is None else (only,):
        sl = arm_model.q_slice[arm]
        if arm_model.n_joints(arm) <= 6:
            continue
        lim = arm_model.arm_limits(arm)
        V0 = joint_null_space_basis(palm_jacobian(arm_model, data, q, arm))
        wish = joint_limit_velocity(q[sl], lim.position_min_rad, lim.position_max_rad)
        q[sl] = np.clip(q[sl] + dt_s * (V0.T @ (V0 @ wish)), lim.position_min_rad, lim.position_max_rad)
    return q


RELAX_STEPS = 40  # self-motion steps of relax_posture
RELAX_STEP_S = 0.25  # each as long as this much of the controller's joint-limit avoidance


def relax_posture(arm_model: DualArm, arm: str, q_rad: Array, T_world_target: pin.SE3, tol: float) -> Array:
    """q (nq,) with `arm`'s self-motion run RELAX_STEPS x RELAX_STEP_S s of the joint-limit avoidance from q_rad,
    the palm brought back onto T_world_target (to tol) after each step; q_rad itself if the arm has 6 joints or a
    step's palm cannot be brought back. An IK solution of a redundant arm is one point of a self-motion manifold:
    from a random seed it often sits at a joint limit (Valkyrie's wrist pitch), where the carried path starts
    with no room to move."""
    if arm_model.n_joints(arm) <= 6:
        return q_rad
    lim = arm_model.arm_limits(arm)
    q = np.array(q_rad, dtype=float)
    for _ in range(RELAX_STEPS):
        seed = limit_avoiding_self_motion(arm_model, q, RELAX_STEP_S, arm)
        r = solve_palm_ik(arm_model, arm, T_world_target, seed, lim, tol=tol, max_iterations=20)
        if not r.converged:
            break
        q = r.q_rad
    return q
