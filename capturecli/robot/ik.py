"""Inverse kinematics of one palm: damped least squares on the palm's local twist, within joint limits."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.robot.model import DualArm, palm_jacobian, palm_placement
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.scenario.models import JointLimits


class IkResult(NamedTuple):
    """q_rad: the full configuration (12,) with the solved arm's joints replaced; error: the norm of the
    palm's pose error log6(T^-1 T_target) (m and rad mixed, 1e-9 means exact); converged: error <= tol."""

    q_rad: Array
    error: float
    converged: bool
    iterations: int


def solve_palm_ik(
    arm_model: DualArm,
    arm: str,
    T_world_target: pin.SE3,
    q_seed_rad: Array,
    limits: JointLimits,
    *,
    tol: float = 1e-9,
    max_iterations: int = 200,
    damping: float = 1e-6,
    max_step_rad: float = 0.3,
) -> IkResult:
    """Move `arm`'s six joints (the other arm stays at q_seed) until its palm site is at T_world_target.

    Newton steps dq = J^T (J J^T + damping I)^-1 e on the error e = log6(T^-1 T_target) in the palm frame
    (J: local-frame palm Jacobian), each step clipped to max_step_rad and projected into the joint limits."""
    data = arm_model.scratch
    q = np.array(q_seed_rad, dtype=float)
    sl = arm_model.q_slice[arm]
    lo, hi = np.asarray(limits.position_min_rad), np.asarray(limits.position_max_rad)
    q[sl] = np.clip(q[sl], lo, hi)
    err = np.inf
    for it in range(max_iterations + 1):
        T = palm_placement(arm_model, data, q, arm)
        e = pin.log6(T.inverse() * T_world_target).vector
        err = float(np.linalg.norm(e))
        if err <= tol:
            return IkResult(q, err, True, it)
        if it == max_iterations:
            break
        J = palm_jacobian(arm_model, data, q, arm, "local")
        dq = J.T @ np.linalg.solve(J @ J.T + damping * np.eye(6), e)
        q[sl] = np.clip(q[sl] + np.clip(dq, -max_step_rad, max_step_rad), lo, hi)
    return IkResult(q, err, False, max_iterations)
