"""Inverse kinematics of one palm: damped least squares on the palm's local twist, within joint limits."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.robot.model import DualArm, JointLimitArrays
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.scenario.models import JointLimits


# A solve whose error has not fallen by 1 % in 40 iterations is given up: in the re-target's posture searches
# four in five IK iterations were solves running to max_iterations at a constant error (about 0.1, held by the
# joint limits). Measured on 2,000 solves from random seeds with 0.3 rad steps: with 40, the same 634 converge,
# in 3.3x fewer iterations; with 20, 7 that converge after a plateau (33-59 iterations) are lost
# (tests/robot/test_ik_grasp.py). With 0.05 rad steps from far seeds (0.8 rad) a review lost 9 of 1,028 that
# converge (the error rises, then falls): only decisions, whose seeds are near and whose time is budgeted, use
# it (the V-A and Fig 7 studies gave the same outcomes, trial for trial, with it as without).
STALL_ITERATIONS = 40
STALL_FRACTION = 0.99


class IkResult(NamedTuple):
    """q_rad: the full configuration (nq,) with the solved arm's joints replaced; error: the norm of the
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
    limits: JointLimitArrays | JointLimits,
    *,
    tol: float = 1e-9,
    max_iterations: int = 200,
    damping: float = 1e-6,
    max_step_rad: float = 0.3,
    stall_iterations: int | None = None,
) -> IkResult:
    """Move `arm`'s joints (the other arm stays at q_seed) until its palm site is at T_world_target; `limits`: that
    arm's (DualArm.arm_limits; only the positions are read).

    Newton steps dq = J^T (J J^T + damping I)^-1 e on the error e = log6(T^-1 T_target) in the palm frame
    (J: local-frame palm Jacobian), each step clipped to max_step_rad and projected into the joint limits. Gives
    up (converged False) when the error has not fallen by 1 % in stall_iterations iterations (None: never), a solve
    held by the joint limits (see STALL_ITERATIONS)."""
    model, data, fid = arm_model.model, arm_model.scratch, arm_model.palm_frame[arm]
    q = np.array(q_seed_rad, dtype=float)
    sl = arm_model.q_slice[arm]
    lo, hi = np.asarray(limits.position_min_rad), np.asarray(limits.position_max_rad)
    q[sl] = np.clip(q[sl], lo, hi)
    damped = damping * np.eye(6)
    err = np.inf
    best_err, best_it = np.inf, 0
    # One kinematics pass per iteration gives both the placement and the Jacobian, and the clips are ufuncs:
    # the same iterates as palm_placement + palm_jacobian + np.clip, in 1.4x less time per iteration (measured:
    # 57 against 40 us; the re-target's posture searches are three quarters IK; tests/robot/test_ik_grasp.py).
    for it in range(max_iterations + 1):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacement(model, data, fid)
        e = pin.log6(data.oMf[fid].inverse() * T_world_target).vector
        err = math.sqrt(float(e @ e))
        if err <= tol:
            return IkResult(q, err, True, it)
        if err < STALL_FRACTION * best_err:
            best_err, best_it = err, it
        if it == max_iterations or (stall_iterations is not None and it - best_it >= stall_iterations):
            return IkResult(q, err, False, it)
        J = pin.getFrameJacobian(model, data, fid, pin.LOCAL)[:, sl]
        dq = J.T @ np.linalg.solve(J @ J.T + damped, e)
        q[sl] = np.minimum(np.maximum(q[sl] + np.minimum(np.maximum(dq, -max_step_rad), max_step_rad), lo), hi)
    return IkResult(q, err, False, max_iterations)  # pragma: no cover - the loop returns
