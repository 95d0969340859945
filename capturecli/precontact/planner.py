"""Planning in time-configuration space (paper section II, eq 1): OMPL's SpaceTimeStateSpace and RRT-Connect.

States are (q, t): the joint angles of both arms and time. The start is (q_init, 0), the goal exactly
(q_T, T). RRT-Connect grows one tree forward from the start and one backward from the goal; every motion
goes through `EdgeChecker.motion_valid` (a directed MotionValidator: forward in time, within the joints'
average speed limits, keeping every clearance at every instant under the time law). SpaceTimeStateSpace's
own speed bound vMax (one scalar on the L2 norm of the average joint velocity; pairs it cannot connect are
at infinite distance) is ||v_max||, the largest average L2 speed within the per-joint limits: it prunes only
neighbours the validator would reject.

Raw edges are held to the average speed only, not to the time law's peak speed and acceleration: each of
them starts and ends at rest, which the final motion through the tree's short edges does not do; the
shortcutter and the retiming (shortcut.py) hold what they make to both limits, and the final trajectory is
verified against both. (Holding raw edges to the quintic's peak speed, 15/8 of the average, made the trees
grow slower: 275 motions instead of 30 for a plan of five_obstacles, seed 0.) Start and goal are checked
before planning; every other state is checked by the first motion that reaches it (lazily, with that
motion's first states).
"""

from __future__ import annotations

import math
import time
from typing import NamedTuple

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from capturecli.precontact.edges import EdgeChecker
from capturecli.spatial import Array


class SpaceTimePath(NamedTuple):
    """A solution of eq 1: waypoints t_s (m,) strictly increasing from the start time (0) to T, q_rad (m, nq)."""

    t_s: Array
    q_rad: Array


class PlannerStats(NamedTuple):
    """One RRT-Connect solve: whether it found a path, its wall time (s) and this process's CPU time in it (s),
    the trees' vertices, the collision passes and motions checked."""

    solved: bool
    planning_time_s: float
    states: int  # vertices of both trees
    collision_checks: int
    checks_per_s: float
    motions_checked: int
    planning_cpu_s: float


class _StateCheck(ob.StateValidityChecker):
    def __init__(self, si: ob.SpaceInformation, edges: EdgeChecker, n: int) -> None:
        super().__init__(si)
        self._edges, self._n = edges, n

    def isValid(self, state: ob.State) -> bool:  # noqa: N802 - OMPL's name
        # Lazy: every motion checks both of its ends (edges.py), so a state is checked with the first motion
        # that reaches it, together with that motion's first states, in one pass. Start and goal are checked
        # before planning.
        return not self._edges.out_of_time()


class _MotionCheck(ob.MotionValidator):
    def __init__(self, si: ob.SpaceInformation, edges: EdgeChecker, n: int) -> None:
        super().__init__(si)
        self._edges, self._n = edges, n

    def checkMotion(self, s1: ob.State, s2: ob.State) -> bool:  # noqa: N802 - OMPL's name
        n = self._n
        return self._edges.motion_valid(np.array(s1[0][0:n]), s1[1].position, np.array(s2[0][0:n]),
                                        s2[1].position, raw=True)


def _set(state: ob.State, q: Array, t: float) -> None:
    for i, v in enumerate(q):
        state[0][i] = float(v)
    state[1].position = float(t)


def plan_space_time(
    edges: EdgeChecker,
    q_start_rad: Array,
    q_goal_rad: Array,
    t_goal_s: float,
    lower_rad: Array,
    upper_rad: Array,
    *,
    planner_range: float,
    time_weight: float,
    timeout_s: float,
    seed: int,
    t_start_s: float = 0.0,
    max_checks: int | None = None,
    max_motions: int | None = None,
) -> tuple[SpaceTimePath | None, PlannerStats]:
    """RRT-Connect from (q_start, t_start) to exactly (q_goal, t_goal) within joint bounds [lower, upper],
    until solved, timeout_s has passed or (if given) max_checks collision checks or max_motions motion checks
    are spent (work budgets: unlike the timeout, they stop at the same point whatever the machine's load;
    motions refused by the joint limits alone cost no collision check, and a start close to T makes most so).

    Deterministic for a given seed (OMPL's global seed is set to seed + 1: OMPL refuses 0) as long as the
    planner finishes before the timeout. Returns (None, stats) if no path was found in time."""
    n = len(q_start_rad)
    ou.setLogLevel(ou.LOG_NONE)  # OMPL's chatter, and its warning that the global seed is set more than once
    ou.RNG.setSeed(int(seed) + 1)
    joints = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower_rad[i]))
        bounds.setHigh(i, float(upper_rad[i]))
    joints.setBounds(bounds)
    v_l2 = float(np.linalg.norm(edges.v_max))
    space = ob.SpaceTimeStateSpace(joints, v_l2, time_weight)
    space.setTimeBounds(float(t_start_s), float(t_goal_s))
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(_StateCheck(si, edges, n))
    si.setMotionValidator(_MotionCheck(si, edges, n))
    si.setup()
    start, goal = si.allocState(), si.allocState()
    _set(start, q_start_rad, t_start_s)
    _set(goal, q_goal_rad, t_goal_s)
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    planner = og.RRTConnect(si)
    planner.setRange(planner_range)
    planner.setProblemDefinition(pdef)
    planner.setup()
    checks0, motions0 = edges.checker.checks, edges.counters.motions
    t0, c0 = time.perf_counter(), time.process_time()
    stop = ob.timedPlannerTerminationCondition(timeout_s)
    if max_checks is not None or max_motions is not None:
        budget = checks0 + max_checks if max_checks is not None else math.inf
        motion_budget = motions0 + max_motions if max_motions is not None else math.inf
        tally, checker = edges.tally, edges.checker
        stop = ob.plannerOrTerminationCondition(
            stop, ob.PlannerTerminationCondition(lambda: checker.checks >= budget or tally[0] >= motion_budget))
    status = planner.solve(stop)
    del stop
    elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    solved = bool(status) and pdef.hasExactSolution()
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    checks = edges.checker.checks - checks0
    stats = PlannerStats(solved, elapsed, int(data.numVertices()), checks, checks / max(elapsed, 1e-9),
                         edges.counters.motions - motions0, cpu)
    if not solved:
        return None, stats
    path = pdef.getSolutionPath()
    m = path.getStateCount()
    t = np.array([path.getState(i)[1].position for i in range(m)])
    q = np.array([path.getState(i)[0][0:n] for i in range(m)])
    return SpaceTimePath(t, q), stats
