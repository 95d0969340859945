"""plan-precontact: from q_init at t = 0 to the pre-contact posture at T, collision-free against env(t).

Steps: the start must be clear at t = 0; the pre-contact posture (postures.py); RRT-Connect in
time-configuration space (planner.py); shortcuts and waypoint retiming (shortcut.py); the rest-to-rest
quintic trajectory sampled at the control period (timing.py); the independent dense re-check (recheck.py).
Any failure raises StageFailed with what went wrong; nothing is written here (see `write_precontact`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.artifacts import PRECONTACT_PLAN, ArtifactWriter
from capturecli.artifacts.precontact_plan import (
    PalmTrack,
    PrecontactPlan,
    write_palm_channels,
    write_plan_channels,
)
from capturecli.errors import Infeasible, StageFailed
from capturecli.fileio import check_output_path
from capturecli.precontact.arrival import ArrivalBlocked, blocked_arrival, rest_to_rest_reach_rad
from capturecli.precontact.arrival_law import ArrivalSegment, ArrivingTrajectory
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.deadline import DEFAULT_TIMEOUT_S, Deadline, TimedOut
from capturecli.precontact.edges import EdgeChecker, scenario_edge_checker
from capturecli.precontact.moving_arrival import (
    MovingArrival,
    approach_speeds_m_s,
    moving_arrival,
    palm_position_error_m,
    palm_twist_errors,
)
from capturecli.precontact.pairs import PairPolicy
from capturecli.precontact.planner import PlannerStats, plan_space_time
from capturecli.precontact.postures import PrecontactPosture, precontact_posture
from capturecli.precontact.recheck import RecheckReport, recheck
from capturecli.precontact.resolution import DISTANCE_TOLERANCE_M, check_margin_m
from capturecli.precontact.shortcut import rebalance_times, shortcut
from capturecli.precontact.timing import (
    PEAK_ACCELERATION_FACTOR,
    PEAK_SPEED_FACTOR,
    JointSamples,
    Trajectory,
)
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm, limits_field, load_dual_arm, palm_placement
from capturecli.robot.scene_conflicts import refuse_obstacle_hits
from capturecli.scenario.env import control_times
from capturecli.scenario.motion import Poses
from capturecli.spatial import Array, quat_wxyz_from_rotation

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

StepCallback = Callable[[str], None]
# Planned paths tried before giving up on timing one within the acceleration limits (each from a derived seed).
# 5 left 3 of 20 seeds of valkyrie_obstacles unplanned (its wrists' 1 rad/s and a 6 s window between a drone and a
# hook: a raw path's segment too short for the time law); with 12 all 20 plan (bench_precontact.py). An attempt
# that fails does so in about 0.05 s, and the stage's timeout bounds them all.
MAX_ATTEMPTS = 12
ATTEMPT_SEED_STRIDE = 7919  # a prime: attempt k plans with seed + k * stride


class PathPlan(NamedTuple):
    """The timed path from the start to the posture: the trajectory, the planner's waypoints before
    shortcutting, its statistics (of the attempt that succeeded), the attempts made, and the wall time (s)
    and collision checks of everything that made the path (RRT-Connect, shortcutting, timing; all attempts),
    and this process's CPU time in it (s)."""

    trajectory: Trajectory
    raw_waypoints: int
    stats: PlannerStats
    attempts: int
    path_time_s: float
    path_checks: int
    path_cpu_s: float


class PrecontactResult(NamedTuple):
    """Everything plan-precontact found: the sampled plan (the artifact's contract), the trajectory it samples,
    the posture, the palms' poses at the samples, the re-check and the planner's statistics."""

    plan: PrecontactPlan
    trajectory: Trajectory
    posture: PrecontactPosture
    palms: PalmTrack
    recheck: RecheckReport
    stats: PlannerStats
    path: PathPlan


def plan_times(s: Scenario) -> Array:
    """The control instants from 0 to T = phases.precontact_end_s, T included even off the period grid."""
    return control_times(s, s.phases.precontact_end_s)


def _start_clear(checker: SceneChecker, q0: Array) -> None:
    contacts = checker.contacts(q0, 0.0)
    if contacts:
        raise StageFailed(
            "the start configuration (robot.*.q_init_rad) is in collision at t = 0: "
            + "; ".join(c.describe() for c in contacts[:3])
            + ". Move the obstacle or the robot's start."
        )


def _pose(T: pin.SE3) -> dict[str, list[float]]:
    return {"position_m": T.translation.tolist(), "quat_wxyz": quat_wxyz_from_rotation(T.rotation).tolist()}


def palm_track(s: Scenario, q_rad: Array, t_s: Array) -> PalmTrack:
    """World poses of both palm sites at configurations q_rad (n, nq)."""
    arms = load_dual_arm(s.robot)
    data = arms.new_data()
    p = {a: np.empty((len(t_s), 3)) for a in ARMS}
    R = {a: np.empty((len(t_s), 3, 3)) for a in ARMS}
    for k, q in enumerate(q_rad):
        for a in ARMS:
            T = palm_placement(arms, data, q, a)
            p[a][k], R[a][k] = T.translation, T.rotation
    return PalmTrack(t_s, Poses(p["left"], R["left"]), Poses(p["right"], R["right"]))


def _limits_text(v_max: Array, a_max: Array) -> str:
    return (f"joint speeds up to {v_max.min():.3g}-{v_max.max():.3g} rad/s and accelerations up to "
            f"{a_max.min():.3g}-{a_max.max():.3g} rad/s^2")


def _impossible(s: Scenario, proof: ArrivalBlocked, v_max: Array, a_max: Array, t_goal_s: float) -> Infeasible:
    T = t_goal_s
    what = "pre-contact posture" if s.precontact.arrival.mode == "rest" else "moving arrival's ride start"
    gap = (f"{proof.distance_m:.4f} m apart" if proof.distance_m >= 0 else f"{-proof.distance_m:.4f} m deep")
    return Infeasible(
        f"impossible within the acceleration limits: at t = {proof.t_blocked_s:.2f} s the {what} is "
        f"blocked ({proof.geom_a} and {proof.geom_b}, {gap}), and so is every configuration from which the arms "
        f"could still arrive there at rest by T = {T:g} s, {proof.window_s:.2f} s later, with "
        f"{_limits_text(v_max, a_max)} (each joint at most {proof.box_rad.min():.3g}-{proof.box_rad.max():.3g} rad "
        f"away; proven over {proof.boxes} boxes of configurations). No planner and no --timeout can change "
        "this: free the pre-contact posture earlier, or allow larger joint accelerations "
        f"({limits_field(s.robot)}, precontact.speed_scale)."
    )


def plan_path(s: Scenario, edges: EdgeChecker, q0: Array, q_T: Array, deadline: Deadline,
              on_step: StepCallback | None = None, t_goal_s: float | None = None) -> PathPlan:
    """RRT-Connect from (q0, 0) to (q_T, T) (or t_goal_s: a moving arrival's ride start), shortcuts and retiming,
    re-planned from derived seeds when the result cannot be timed within the acceleration limits. Raises
    StageFailed (TimedOut on the deadline)."""
    step = on_step or (lambda _: None)
    cfg, lim = s.precontact, edges.checker.arms.limits
    T = s.phases.precontact_end_s if t_goal_s is None else t_goal_s
    v_max, a_max = edges.v_max, edges.a_max
    _refuse_out_of_time(s, edges.checker.arms, q0, q_T, T, v_max, a_max, t_goal_s is not None)
    edges.deadline = deadline.at
    t0, cpu0, checks0 = time.perf_counter(), time.process_time(), edges.checker.checks
    trajectory, raw_waypoints, stats, attempts, path, doing = None, 0, None, 0, None, "planning"
    # Raw planner edges are held to the average speed only (see planner.py); a path whose shortcuts and
    # retiming still break a limit is re-planned from the next derived seed, deterministically.
    while trajectory is None and attempts < MAX_ATTEMPTS:
        attempt_seed = s.seed + ATTEMPT_SEED_STRIDE * attempts
        attempts += 1
        doing = "planning (RRT-Connect)"
        path, stats = plan_space_time(
            edges, q0, q_T, T, lim.position_min_rad, lim.position_max_rad,
            planner_range=cfg.planner_range, time_weight=cfg.time_weight, timeout_s=max(deadline.remaining_s(), 0.0),
            seed=attempt_seed,
        )
        if path is None:
            break
        raw_waypoints = len(path.t_s)
        step("shortcutting")
        doing = "shortcutting and timing the planned path"
        path = shortcut(path, edges, cfg.shortcut_rounds, np.random.default_rng(attempt_seed))
        candidate = edges.law.trajectory(path.t_s, path.q_rad)
        if not candidate.within_limits(v_max, a_max):  # a raw segment is left that is too fast: retime
            path = rebalance_times(path, edges)
            candidate = edges.law.trajectory(path.t_s, path.q_rad)
        if edges.expired:
            break
        if candidate.within_limits(v_max, a_max):
            trajectory = candidate
    assert stats is not None
    if trajectory is None:
        if path is None or edges.expired:
            found = "a path, not yet shortened and timed" if path is not None else "no path yet"
            raise deadline.timed_out(doing, f"attempt {attempts}: {stats.states} states, {stats.collision_checks} "
                                            f"collision checks, {found}")
        raise StageFailed(
            f"none of {attempts} planned paths could be timed within the joint acceleration limits (a segment "
            "that neither a shortcut nor a retiming could fix); try another scenario seed or higher "
            f"acceleration limits ({limits_field(s.robot)})."
        )
    return PathPlan(trajectory, raw_waypoints, stats, attempts, time.perf_counter() - t0,
                    edges.checker.checks - checks0, time.process_time() - cpu0)


def plan_precontact(s: Scenario, *, timeout_s: float = DEFAULT_TIMEOUT_S, on_step: StepCallback | None = None
                    ) -> PrecontactResult:
    """Plan the pre-contact motion of scenario `s` (paper section II). Raises StageFailed on failure (TimedOut
    if the stage's timeout ran out, naming the step), Infeasible when arrival in time is proven impossible."""
    deadline = Deadline(timeout_s)
    step = on_step or (lambda _: None)
    cfg = s.precontact
    T = s.phases.precontact_end_s
    q0 = s.robot.q_init_rad

    step("collision model")
    refuse_obstacle_hits(s, f"scenario {s.name!r}")
    checker = SceneChecker(s)
    deadline.check("building the collision model")
    _start_clear(checker, q0)
    step("pre-contact posture")
    arms = load_dual_arm(s.robot)
    posture = precontact_posture(s, arms, checker, deadline)
    edges = scenario_edge_checker(s, checker)
    if cfg.arrival.mode == "moving":
        step("planning (moving arrival)")
        path, arrival = _plan_moving(s, arms, edges, checker, posture, q0, deadline, on_step)
    else:
        arrival = None
        _refuse_blocked(s, checker, edges, posture.q_rad, T)
        step("planning")
        path = plan_path(s, edges, q0, posture.q_rad, deadline, on_step)
    trajectory = path.trajectory

    step("re-check")
    t = plan_times(s)
    samples = trajectory.sample(t)
    report = recheck(s, trajectory, checker.policy, cfg.recheck_rate_hz, deadline)
    if not report.ok:
        c = report.min_clearance
        raise StageFailed(
            f"the independent re-check of the planned trajectory failed: {report.collisions} samples in "
            f"collision and {report.below_clearance} closer than allowed (closest {c.distance_m:.4f} m between "
            f"{c.geom_a} and {c.geom_b} at t = {c.t_s:.3f} s, which need {c.required_m:g} m). This is a bug in "
            "capture's planner; please report it."
        )
    palms = palm_track(s, samples.q_rad, t)
    summary = _summary(s, posture, path, samples, edges.v_max, edges.a_max, report, checker.policy)
    if arrival is not None:
        summary["arrival"] = _arrival_summary(arms, arrival, posture, edges)
    plan = PrecontactPlan(t, samples.q_rad, samples.qd_rad_s, samples.qdd_rad_s2, summary)
    return PrecontactResult(plan, trajectory, posture, palms, report, path.stats, path)


ARRIVAL_SCAN_SAMPLES = 401  # states of a refused arrival segment scanned for the pair to name


def _refuse_blocked(s: Scenario, checker: SceneChecker, edges: EdgeChecker, q_goal: Array, t_goal_s: float) -> None:
    """Infeasible (with its proof) when arriving at q_goal at rest by t_goal_s is impossible (arrival.py)."""
    lim = checker.arms.limits
    proof = blocked_arrival(checker, edges.lever_arms_T, q_goal, t_goal_s, edges.v_max, edges.a_max,
                            lim.position_min_rad, lim.position_max_rad)
    if proof is not None:
        raise _impossible(s, proof, edges.v_max, edges.a_max, t_goal_s)


def _out_of_time(arms: DualArm, q0: Array, q_T: Array, T_s: float, v_max: Array, a_max: Array, goal: str
                 ) -> str | None:
    """Why no motion can take the joints from q0 to q_T from rest to rest in T_s s within their limits
    (arrival.rest_to_rest_reach_rad), whatever the path; None if every joint can."""
    need = np.abs(np.asarray(q_T) - q0)
    can = rest_to_rest_reach_rad(T_s, v_max, a_max)
    j = int(np.argmax(need - can))
    if need[j] - can[j] <= 1e-9:
        return None
    return (f"{arms.joint_label(j)} must move {need[j]:.3g} rad from its start to {goal} "
            f"between t = 0 and {T_s:.3g} s, but from rest to rest it can move at most {can[j]:.3g} rad in that "
            f"time (speed {v_max[j]:.3g} rad/s, acceleration {a_max[j]:.3g} rad/s^2)")


def _refuse_out_of_time(s: Scenario, arms: DualArm, q0: Array, q_T: Array, T_s: float, v_max: Array, a_max: Array,
                        ride_start: bool) -> None:
    """Infeasible when `_out_of_time` has a reason: no planner or timeout can help."""
    goal = "the moving arrival's ride start" if ride_start else "the pre-contact posture"
    reason = _out_of_time(arms, q0, q_T, T_s, v_max, a_max, goal)
    if reason is None:
        return
    more = " (a later ride start: a shorter precontact.arrival.ride_s)" if ride_start else ""
    raise Infeasible(f"impossible within the joint limits: {reason}. No planner and no --timeout can change this: "
                     f"allow more time (phases.precontact_end_s{more}) or larger joint limits "
                     f"({limits_field(s.robot)}, precontact.speed_scale).")


def _arrival_problem(edges: EdgeChecker, checker: SceneChecker, segment: ArrivalSegment) -> str | None:
    """Why the arrival segment is refused (the limits, or the first state found not clear), or None if it is within
    the limits and clear at every instant."""
    usage = segment.usage(edges.v_max, edges.a_max)
    if usage > 1.0:
        qd, qdd = segment.peak_rates()
        j = int(np.argmax(np.maximum(qd / edges.v_max, qdd / edges.a_max)))
        return (f"needs {usage:.2f} times the joint limits ({checker.arms.joint_label(j)} peaks at "
                f"{qd[j]:.3g} rad/s, limit {edges.v_max[j]:.3g}, and {qdd[j]:.3g} rad/s^2, limit {edges.a_max[j]:.3g})")
    if edges.arrival_valid(segment):
        return None
    for tau in np.linspace(0.0, 1.0, ARRIVAL_SCAN_SAMPLES):
        q, t = segment.positions(np.array([tau]))[0], segment.t_a_s + tau * segment.dt_s
        contacts = checker.contacts(q, t)
        if contacts or not checker.is_clear(q, t):
            return f"not clear at t = {t:.3f} s: " + ("; ".join(c.describe() for c in contacts[:2])
                                                     or "a clearance is not kept")
    return "closer than a clearance between its checked states"


def _plan_moving(s: Scenario, arms: DualArm, edges: EdgeChecker, checker: SceneChecker, posture: PrecontactPosture,
                 q0: Array, deadline: Deadline, on_step: StepCallback | None) -> tuple[PathPlan, MovingArrival]:
    """The moving arrival: for each (ride, lead) of precontact.arrival.candidates() in turn, the ride start and its
    segment (moving_arrival.py), then the plan to the ride start; the first that plans. StageFailed lists why each
    failed; Infeasible when every candidate's ride start is provably out of time."""
    tried: list[str] = []
    proven = 0  # candidates refused as impossible within the joint limits
    candidates = s.precontact.arrival.candidates(s.phases.precontact_end_s)
    if max(approach_speeds_m_s(s).values()) <= 1e-9:  # no palm the object moves towards: no extra lead to try
        candidates = [c for c in candidates if c[2] == 0.0]
    for ride_s, lead_m, extra_m in candidates:
        deadline.check("the moving arrival", f"{len(tried)} of {len(candidates)} rides tried")
        label = f"ride {ride_s:g} s, lead {lead_m:g} m" + (f" (+{extra_m:g} m ahead)" if extra_m else "")
        try:
            arrival = moving_arrival(s, arms, checker, posture, ride_s, lead_m, extra_m)
        except StageFailed as e:
            tried.append(f"{label}: {e}")
            continue
        problem = _arrival_problem(edges, checker, arrival.segment)
        if problem is not None:
            tried.append(f"{label}: the ride {problem}")
            continue
        seg = arrival.segment
        late = _out_of_time(arms, q0, seg.q_a_rad, seg.t_a_s, edges.v_max, edges.a_max,
                            "the moving arrival's ride start")
        if late is not None:
            tried.append(f"{label}: {late}")
            proven += 1
            continue
        try:
            if len(candidates) == 1:
                _refuse_blocked(s, checker, edges, seg.q_a_rad, seg.t_a_s)
            path = plan_path(s, edges, q0, seg.q_a_rad, deadline, on_step, t_goal_s=seg.t_a_s)
        except TimedOut as e:
            raise TimedOut(f"{e}" + (f" (before it, {len(tried)} rides failed: " + "; ".join(tried) + ")"
                                     if tried else "")) from None
        except StageFailed as e:
            tried.append(f"{label}: {str(e).rstrip('.')}")
            continue
        return path._replace(trajectory=ArrivingTrajectory(path.trajectory, seg)), arrival
    advice = ("Set precontact.arrival.ride_s and lead_m, or use mode: rest" if len(candidates) > 1
              else "Try another precontact.arrival.ride_s or lead_m, or mode: rest")
    if proven == len(candidates):
        raise Infeasible("impossible within the joint limits: no moving arrival's ride start can be reached in time; "
                         + "; ".join(tried) + ". No planner and no --timeout can change this: allow more time "
                         "(phases.precontact_end_s, a shorter precontact.arrival.ride_s) or larger joint limits.")
    raise StageFailed("no moving arrival could be planned; " + "; ".join(tried) + f". {advice}.")


def _arrival_summary(arms: DualArm, arrival: MovingArrival, posture: PrecontactPosture, edges: EdgeChecker
                     ) -> dict[str, Any]:
    seg = arrival.segment
    lin, ang = palm_twist_errors(arms, seg, arrival.palm_twist)
    return {
        "mode": "moving",
        "ride_start_s": seg.t_a_s,
        "ride_s": round(seg.dt_s, 9),
        "q_ride_start_rad": seg.q_a_rad.tolist(),
        "qd_precontact_rad_s": seg.qd_b_rad_s.tolist(),
        "lead_m": arrival.lead_m,
        "travel_fraction": arrival.travel_fraction,
        "palm_twist_at_T": {a: arrival.palm_twist[a].tolist() for a in ARMS},
        "palm_speed_error_m_s": lin,
        "palm_angular_speed_error_rad_s": ang,
        "palm_position_error_m": palm_position_error_m(arms, seg, posture),
        "limit_usage": seg.usage(edges.v_max, edges.a_max),
    }


def _summary(s: Scenario, posture: PrecontactPosture, path: PathPlan, samples: JointSamples, v_max: Array,
             a_max: Array, report: RecheckReport, policy: PairPolicy) -> dict[str, Any]:
    """The artifact's summary: the posture and grasp, clearances, the planner's statistics (JSON values)."""
    cfg = s.precontact
    trajectory, stats = path.trajectory, path.stats
    rest = trajectory.plan if isinstance(trajectory, ArrivingTrajectory) else trajectory
    dq = np.diff(rest.q_rad, axis=0)
    dt = np.diff(rest.t_s)[:, None]
    speed_bound = float(np.max(PEAK_SPEED_FACTOR * np.abs(dq) / (v_max * dt))) if len(dq) else 0.0
    acc_bound = float(np.max(PEAK_ACCELERATION_FACTOR * np.abs(dq) / (a_max * dt**2))) if len(dq) else 0.0
    if isinstance(trajectory, ArrivingTrajectory):  # the arrival segment's exact peaks
        qd, qdd = trajectory.arrival.peak_rates()
        speed_bound, acc_bound = max(speed_bound, float(np.max(qd / v_max))), max(acc_bound, float(np.max(qdd / a_max)))
    return {
        "seed": s.seed,
        "t_end_s": float(trajectory.t_s[-1]),
        "q_init_rad": trajectory.q_rad[0].tolist(),
        "q_precontact_rad": posture.q_rad.tolist(),
        "palm_roll_rad": {a: posture.grasps[a].roll_rad for a in ARMS},
        "palm_in_object": {a: _pose(posture.grasps[a].T_object_palm) for a in ARMS},
        "palm_targets": {a: _pose(posture.grasps[a].T_world_palm) for a in ARMS},
        "object_at_precontact_end": _pose(posture.T_world_object),
        "standoff_m": s.contact.standoff_m,
        "ik_solutions": posture.candidates,
        "min_clearance_m": report.min_clearance.distance_m,
        "min_clearance_at": report.min_clearance.as_dict(),
        "min_object_clearance_m": report.min_object_clearance.distance_m,
        "min_object_clearance_at": report.min_object_clearance.as_dict(),
        "recheck": {"rate_hz": report.rate_hz, "samples": report.samples, "collisions": report.collisions,
                    "below_clearance": report.below_clearance, "library": "pinocchio + coal"},
        "clearance_m": cfg.clearance_m,
        "object_clearance_m": cfg.object_clearance_m,
        "edge_resolution_m": cfg.edge_resolution_m,
        "check_margin_m": check_margin_m(cfg.clearance_m, cfg.edge_resolution_m),
        "object_check_margin_m": check_margin_m(cfg.object_clearance_m, cfg.edge_resolution_m),
        "distance_tolerance_m": DISTANCE_TOLERANCE_M,
        "checked_pairs": len(policy.checked),
        "structural_pairs": [[a, b, d] for a, b, d in policy.structural],
        "planning_time_s": stats.planning_time_s,
        "states": stats.states,
        "collision_checks": stats.collision_checks,
        "checks_per_s": stats.checks_per_s,
        "motions_checked": stats.motions_checked,
        "path_time_s": path.path_time_s,
        "path_collision_checks": path.path_checks,
        "planning_attempts": path.attempts,
        "waypoints_planned": path.raw_waypoints,
        "waypoint_times_s": trajectory.t_s.tolist(),
        "peak_speed_fraction": float(np.max(np.abs(samples.qd_rad_s) / v_max)),
        "peak_acceleration_fraction": float(np.max(np.abs(samples.qdd_rad_s2) / a_max)),
        "peak_speed_bound_fraction": speed_bound,
        "peak_acceleration_bound_fraction": acc_bound,
    }


def run_plan_precontact(s: Scenario, output: str | Path, *, timeout_s: float = DEFAULT_TIMEOUT_S,
                        command: str | None = None, on_step: StepCallback | None = None) -> PrecontactResult:
    """The stage: check the output location, plan, then write the precontact-plan artifact."""
    check_output_path(output)
    result = plan_precontact(s, timeout_s=timeout_s, on_step=on_step)
    write_precontact(output, s, result, params={"timeout_s": timeout_s, "precontact": s.precontact.model_dump()},
                     command=command)
    return result


def write_precontact(path: str | Path, s: Scenario, result: PrecontactResult, params: dict[str, Any],
                     command: str | None = None) -> None:
    """Write the precontact-plan artifact (atomic: built results first, then one write)."""
    with ArtifactWriter(path, PRECONTACT_PLAN, s, params=params, command=command) as w:
        write_plan_channels(w, result.plan)
        write_palm_channels(w, result.palms)
        w.summary.update(result.plan.summary)
