"""Pre-contact re-planning: a new collision-free motion from where the arms will be to the new posture.

When bending the rest of the motion onto a new pre-contact posture (retarget.py) would collide or break a
joint limit, the rest is planned again: from the commanded state at the re-plan's start t0 (a control
instant `lead_s` after the decision, the time the planning may take) to the new posture at T, with the
planner of plan-precontact (RRT-Connect in time-configuration space, planner.py; shortcuts and retiming,
shortcut.py) against the obstacles and the *estimated* object and platform (the checker's predicted
bodies). The planned path starts at rest; the motion's velocity and acceleration at t0 are carried by the
tail's fade (precontact_motion.py), and the whole new motion is then checked densely like a bend.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from capturecli.closedloop.precontact_motion import PrecontactMotion, Tail
from capturecli.precontact.edges import scenario_edge_checker
from capturecli.precontact.planner import plan_space_time
from capturecli.precontact.shortcut import rebalance_times, shortcut
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.precontact.collision import SceneChecker
    from capturecli.scenario import Scenario

FADE_S = 1.0  # the start state's velocity and acceleration fade out over this long (or what is left to T)
WALL_LIMIT_S = 30.0  # a safety net only: the work budget stops the planner first on any machine it was run on


class Replan(NamedTuple):
    """A re-plan's outcome: the tail (None if there is none), why not ('' if there is), the collision checks
    it spent and its wall time (s)."""

    tail: Tail | None
    reason: str
    checks: int
    wall_s: float


def replan_tail(s: Scenario, checker: SceneChecker, motion: PrecontactMotion, row0: int, q_goal_rad: Array,
                *, max_checks: int, max_motions: int, seed: int, timeout_s: float = WALL_LIMIT_S) -> Replan:
    """Plan the motion from plan row `row0` (its commanded state) to q_goal_rad at the end of pre-contact, within
    max_checks collision checks and max_motions motion checks of RRT-Connect (work budgets, so that a run is the
    same on any machine; the wall-time timeout_s is only a safety net)."""
    wall0, checks0 = time.perf_counter(), checker.checks
    T = s.phases.precontact_end_s
    t0 = float(motion.plan.t_s[row0])
    start = motion.at(np.array([row0]))
    q0 = start.q_rad[0]

    def done(tail: Tail | None, reason: str) -> Replan:
        return Replan(tail, reason, checker.checks - checks0, time.perf_counter() - wall0)

    if not checker.is_clear(q0, t0):
        return done(None, f"the re-plan's start at t = {t0:.2f} s is in collision with the estimated scene")
    if not checker.is_clear(q_goal_rad, T):
        return done(None, f"the new posture is in collision with the estimated scene at T = {T:g} s")
    cfg, lim = s.precontact, checker.arms.limits
    edges = scenario_edge_checker(s, checker)
    path, stats = plan_space_time(
        edges, q0, q_goal_rad, T, lim.position_min_rad, lim.position_max_rad,
        planner_range=cfg.planner_range, time_weight=cfg.time_weight, timeout_s=timeout_s, seed=seed,
        t_start_s=t0, max_checks=max_checks, max_motions=max_motions)
    if path is None:
        return done(None, f"no re-plan from t = {t0:.2f} s within {stats.collision_checks} collision checks and "
                    f"{stats.motions_checked} motions ({stats.states} states, {stats.planning_time_s:.2f} s)")
    path = rebalance_times(shortcut(path, edges, cfg.shortcut_rounds, np.random.default_rng(seed)), edges)
    trajectory = edges.law.trajectory(path.t_s, path.q_rad)
    if not trajectory.within_limits(edges.v_max, edges.a_max):
        return done(None, "the re-planned path cannot be timed within the joint acceleration limits")
    return done(Tail(t0, trajectory, start.qd_rad_s[0], start.qdd_rad_s2[0], min(FADE_S, T - t0)), "")
