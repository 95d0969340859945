"""The baseline of bench_precontact.py: a plain OMPL RRT-Connect on the project's own collision checker.

The same OMPL space-time state space (SpaceTimeStateSpace, the same vMax, time weight, joint bounds and
range), the same start and goal, the same MuJoCo checker (SceneChecker, holding each pair's clearance and
nothing more), and a directed motion validator as plainly as OMPL would do it: time must go forward, the
joints move linearly in time within their speed limits, and the motion is checked at fixed linear steps of
at most `STEP_RAD` in joint space (L2), in OMPL's coarse-to-fine order. 0.025 rad is the step at which this
baseline makes the number of checks per plan the issue's baseline made on obstacles_crossing (777; 778 here);
OMPL's default for this joint space, 1 % of its extent (0.41 rad), makes about 50 and leaves 0.4 m of palm
travel unchecked between states. No acceleration limits, no time law, no shortcutting, no
guarantee between the checked states: it is what the project's planner is measured against.
"""

from __future__ import annotations

import math
import time
from typing import NamedTuple

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from capturecli.precontact.collision import SceneChecker
from capturecli.scenario import Scenario

STEP_RAD = 0.025


class BaselineRun(NamedTuple):
    solved: bool
    planning_time_s: float  # OMPL's solve, wall clock
    collision_checks: int  # states checked (validity checks and motion steps)
    states: int
    planning_cpu_s: float  # this process's CPU time in the solve


def coarse_to_fine(n: int) -> np.ndarray:
    """Indices n, then 1 .. n-1 ordered by their largest power-of-two divisor (n/2-ish first): OMPL's
    bisection order for a motion's states."""
    k = np.arange(1, n)
    order = k[np.argsort(-(k & -k), kind="stable")]
    return np.concatenate([[n], order]).astype(int)


def baseline_checker(s: Scenario) -> SceneChecker:
    """The project's checker holding each pair's clearance and nothing more (a verdict, no distances)."""
    return SceneChecker(s, keep_m=0.0, look_ahead_m=0.0, tolerance_m=0.0)


def _joint_space(lower: np.ndarray, upper: np.ndarray) -> ob.RealVectorStateSpace:
    joints = ob.RealVectorStateSpace(len(lower))
    bounds = ob.RealVectorBounds(len(lower))
    for i, (lo, hi) in enumerate(zip(lower, upper, strict=True)):
        bounds.setLow(i, float(lo))
        bounds.setHigh(i, float(hi))
    joints.setBounds(bounds)
    return joints


def plan_baseline(s: Scenario, checker: SceneChecker, q_goal_rad: np.ndarray, *, timeout_s: float, seed: int
                  ) -> BaselineRun:
    """RRT-Connect from (q_init, 0) to (q_goal, T) with fixed linear steps (see the module docstring)."""
    lim, cfg = checker.arms.limits, s.precontact
    T = s.phases.precontact_end_s
    q0 = s.robot.q_init_rad
    v_max = lim.velocity_max_rad_s * cfg.speed_scale
    n = len(q0)
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) + 1)
    joints = _joint_space(lim.position_min_rad, lim.position_max_rad)
    space = ob.SpaceTimeStateSpace(joints, float(np.linalg.norm(v_max)), cfg.time_weight)
    space.setTimeBounds(0.0, T)
    si = ob.SpaceInformation(space)

    class Valid(ob.StateValidityChecker):
        def isValid(self, st: ob.State) -> bool:  # noqa: N802 - OMPL's name
            return checker.is_clear(np.array(st[0][0:n]), st[1].position)

    class Motion(ob.MotionValidator):
        def checkMotion(self, s1: ob.State, s2: ob.State) -> bool:  # noqa: N802 - OMPL's name
            qa, qb = np.array(s1[0][0:n]), np.array(s2[0][0:n])
            ta, tb = s1[1].position, s2[1].position
            dt, dq = tb - ta, qb - qa
            if dt <= 0.0 or np.any(np.abs(dq) > v_max * dt):
                return False
            k = max(1, math.ceil(float(np.linalg.norm(dq)) / STEP_RAD))
            tau = coarse_to_fine(k) / k
            return checker.first_collision(qa + tau[:, None] * dq, ta + tau * dt) < 0

    si.setStateValidityChecker(Valid(si))
    si.setMotionValidator(Motion(si))
    si.setup()
    start, goal = si.allocState(), si.allocState()
    for i in range(n):
        start[0][i], goal[0][i] = float(q0[i]), float(q_goal_rad[i])
    start[1].position, goal[1].position = 0.0, T
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    planner = og.RRTConnect(si)
    planner.setRange(cfg.planner_range)
    planner.setProblemDefinition(pdef)
    planner.setup()
    checks0 = checker.checks
    t0, c0 = time.perf_counter(), time.process_time()
    status = planner.solve(ob.timedPlannerTerminationCondition(timeout_s))
    elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    return BaselineRun(bool(status) and pdef.hasExactSolution(), elapsed, checker.checks - checks0,
                       int(data.numVertices()), cpu)
