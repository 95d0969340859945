"""simulate-contact as a library call: read the two input artifacts, check that the arms can carry the box along
the planned trajectory (arm_feasibility.py; Infeasible, exit 3, if not), run the closed loop, write the
simulation-log artifact (atomically, after the run), return the metrics."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from capturecli.artifacts import SIMULATION_LOG, ArtifactWriter
from capturecli.artifacts.postcontact_trajectory import PostcontactTrajectory, read_postcontact_trajectory
from capturecli.artifacts.precontact_plan import PrecontactPlan, read_precontact_plan
from capturecli.artifacts.simulation_log import write_simulation_channels
from capturecli.contact.arm_feasibility import CarriedCheck, check_carried_trajectory, infeasible_message
from capturecli.contact.metrics import CaptureMetrics, capture_metrics, goal_in_world
from capturecli.contact.references import check_trajectory_fits, frame_P_origin, grasp_from_posture
from capturecli.contact.simulate import SimulationLog, check_plan_fits, simulate_capture
from capturecli.errors import Infeasible
from capturecli.fileio import check_output_path
from capturecli.robot.model import load_dual_arm
from capturecli.scenario import Scenario
from capturecli.spatial import quat_wxyz_from_rotation


class ContactResult(NamedTuple):
    """What the command reports: the metrics, the log, and the summary written into the artifact."""

    metrics: CaptureMetrics
    log: SimulationLog
    summary: dict[str, Any]


def _summary(s: Scenario, log: SimulationLog, metrics: CaptureMetrics, post: PostcontactTrajectory,
             plan: PrecontactPlan, arms: CarriedCheck) -> dict[str, Any]:
    assert log.grasp is not None
    g = log.grasp
    timing = dict(log.timing)
    wall = timing["setup_s"] + timing["loop_s"] + timing["assemble_s"]
    timing["real_time_factor"] = timing["sim_time_s"] / wall if wall > 0 else float("nan")
    return {
        **metrics._asdict(),
        "postcontact_method": post.summary.get("method", "?"),
        "master": g.master,
        "grasp": {arm: {"roll_rad": g.roll_rad[arm], "palm_in_object_m": g.T_O_contact[arm].translation,
                        "palm_in_object_quat_wxyz": quat_wxyz_from_rotation(g.T_O_contact[arm].rotation)}
                  for arm in ("left", "right")},
        "frame_P_origin_world_m": goal_in_world(s, log) - np.asarray(s.postcontact.goal.position_m),
        "frame_P_origin_planned_world_m": frame_P_origin(s, post),
        "goal_world_m": goal_in_world(s, log),
        "closed_loop": s.senses_object,
        "world": dict(log.world.sample.values) if log.world is not None and s.world is not None else None,
        "retargets": sum(1 for e in log.events if e.kind == "retarget" and e.detail.startswith("re-targeted")),
        "retargets_refused": sum(1 for e in log.events if e.kind == "retarget" and "refused" in e.detail),
        "force_ramp_s": list(log.refs.t_ramp_s) if log.refs is not None else None,
        "events": [{"t_s": e.t_s, "kind": e.kind, "arm": e.arm, "detail": e.detail} for e in log.events],
        "timing": timing,
        "plan_min_clearance_m": plan.summary.get("min_clearance_m"),
        "arm_check": arms.summary(),
    }


def check_arms(s: Scenario, plan: PrecontactPlan, post: PostcontactTrajectory, source: str = "") -> CarriedCheck:
    """The nominal carried trajectory checked against the arms' limits from the plan's final posture; raises
    Infeasible (exit 3) naming the joint, the time and the excess when the arms cannot follow it."""
    check_plan_fits(s, plan)  # the inputs' own problems first (BadInput, exit 2)
    check_trajectory_fits(s, post.trajectory)
    arm_model = load_dual_arm(s.robot)
    grasp = grasp_from_posture(s, arm_model, plan.q_precontact_rad, check=not s.senses_object)
    check = check_carried_trajectory(s, arm_model, plan.q_precontact_rad, grasp.T_O_pre, post.trajectory)
    if not check.feasible:
        raise Infeasible(infeasible_message(check, s.phases.contact_end_s, source))
    return check


def run_simulate_contact(s: Scenario, pre_path: str | Path, post_path: str | Path, out_path: str | Path, *,
                         command: str | None = None, progress: Callable[[float], None] | None = None
                         ) -> ContactResult:
    """Read the precontact-plan and postcontact-trajectory artifacts made from `s` (BadInput if they are
    not), check the carried trajectory against the arms' limits (Infeasible if beyond them: nothing is
    simulated or written), simulate the capture, write the simulation-log artifact to out_path."""
    check_output_path(out_path)
    plan = read_precontact_plan(pre_path, s)
    post = read_postcontact_trajectory(post_path, s)
    arms = check_arms(s, plan, post, str(post_path))
    log = simulate_capture(s, plan, post, progress=progress)
    metrics = capture_metrics(s, log)
    summary = _summary(s, log, metrics, post, plan, arms)
    params = {"pre": str(pre_path), "post": str(post_path), "postcontact_method": summary["postcontact_method"],
              "period_s": s.controller.period_s, "timestep_s": s.simulation.timestep_s}
    with ArtifactWriter(out_path, SIMULATION_LOG, s, params=params, command=command) as w:
        write_simulation_channels(w, log)
        w.summary.update(summary)
    return ContactResult(metrics, log, summary)
