"""The time-series part of a recording (entities under plots/ and the `events` text log).

plots/relative_force/{desired,actual}_n  the squeeze in the relative force, -F_r,z (N, frame a)
plots/tracking/box_error_mm              |box centroid - its reference| (mm, W); box_error_xyz_mm per axis
plots/tracking/relative_error_mm         relative palm position error (mm, frame a)
plots/palm_force/<arm>                   |f| sensed at each palm at the control instants (N); <arm>_peak: the
                                         largest over the physics steps of the period
plots/joints/{q,qd}/<arm>                measured joint angles (rad) and speeds (rad/s), simulation: one series
                                         per joint of the arm, named after it (the robot's joint names)
plots/phase                              phase code (0 pre-contact, 1 approach, 2 squeeze, 3 post-contact)
plots/plan/{q,qd}/<arm>                  the pre-contact plan
plots/post/<method>/...                  position_m (frame P), force_<arm>_n (frame O), squeeze_ramp_n
events                                   phase starts, contact events, failures, infeasibility verdicts
"""

from __future__ import annotations

import numpy as np

from capturecli.artifacts.joints import JointLayout, artifact_layout, robot_layout
from capturecli.artifacts.simulation_log import PHASE_NAMES
from capturecli.replay.columns import ColumnSender
from capturecli.replay.inputs import PostInput, ReplayInputs, SimInput
from capturecli.replay.tracks import ARMS, squeeze_n
from capturecli.spatial import Array

EVENTS = "events"
_XYZ = ("x", "y", "z")
_FAILURES = {"contact_lost", "no_contact", "slip", "dropped", "joint_limit", "collision", "unstable"}


def _joints(sender: ColumnSender, prefix: str, t: Array, q: Array, qd: Array, joints: JointLayout) -> None:
    """Each arm's joint angles (n, nq) and speeds as one series per joint, named after it."""
    for arm in ARMS:
        names, sl = joints.names[arm], joints.q_slice(arm)
        sender.scalars(f"{prefix}/q/{arm}", t, q[:, sl], [f"{n} (rad)" for n in names])
        sender.scalars(f"{prefix}/qd/{arm}", t, qd[:, sl], [f"{n} (rad/s)" for n in names])


def log_simulation(sender: ColumnSender, sim: SimInput, joints: JointLayout | None = None) -> None:
    """The simulation log's series; joints: its joint vectors' layout (default: the artifact's,
    artifacts.joints)."""
    joints = joints if joints is not None else artifact_layout(sim.artifact)
    r = sim.record
    t = r.t_s
    sender.scalars("plots/relative_force/desired_n", t, squeeze_n(r.F_rd), ["desired squeeze -F_rd,z (N)"],
                   colors=[(30, 30, 30)])
    sender.scalars("plots/relative_force/actual_n", t, squeeze_n(r.F_r), ["actual squeeze -F_r,z (N)"],
                   colors=[(220, 60, 40)])
    e_mm = r.box_position_error_m * 1e3
    sender.scalars("plots/tracking/box_error_mm", t, np.linalg.norm(e_mm, axis=1), ["|box error| (mm)"])
    sender.scalars("plots/tracking/box_error_xyz_mm", t, e_mm, [f"box error {c} (mm, W)" for c in _XYZ])
    sender.scalars("plots/tracking/relative_error_mm", t, r.relative_error[:, :3] * 1e3,
                   [f"relative error {c} (mm, frame a)" for c in _XYZ])
    for arm in ARMS:
        f = np.linalg.norm(r.wrench_measured[arm][:, :3], axis=1)
        sender.scalars(f"plots/palm_force/{arm}", t, f, [f"{arm} palm |f| (N)"])
        sender.scalars(f"plots/palm_force/{arm}_peak", t, r.peak_force_n[arm], [f"{arm} palm peak |f| (N)"])
    _joints(sender, "plots/joints", t, r.q_rad, r.qd_rad_s, joints)
    sender.scalars("plots/phase", t, r.phase.astype(float), ["phase (0 pre, 1 approach, 2 squeeze, 3 post)"])
    starts = np.flatnonzero(np.r_[True, np.diff(r.phase) != 0])
    texts = [f"phase: {PHASE_NAMES[int(r.phase[i])]} starts" for i in starts]
    times, levels = list(t[starts]), ["INFO"] * len(starts)
    for e in r.events:
        times.append(e.t_s)
        texts.append(f"{e.kind}{' (' + e.arm + ')' if e.arm else ''}: {e.detail}")
        levels.append("ERROR" if e.kind in _FAILURES else "INFO")
    sm = sim.summary
    times.append(float(t[-1]))
    texts.append("capture succeeded" if sm.get("success") else f"capture failed: {sm.get('failure', '?')}")
    levels.append("INFO" if sm.get("success") else "ERROR")
    order = np.argsort(np.asarray(times), kind="stable")
    sender.text_log(EVENTS, np.asarray(times)[order], [texts[i] for i in order], [levels[i] for i in order])


def log_post(sender: ColumnSender, post: PostInput) -> None:
    tr, sm, m = post.trajectory.trajectory, post.trajectory.summary, post.method
    prefix = f"plots/post/{m}"
    sender.scalars(f"{prefix}/position_m", tr.t_s, tr.x[:, :3], [f"{m} {c} (m, frame P)" for c in _XYZ])
    for arm, w in (("left", tr.wrench_left_object), ("right", tr.wrench_right_object)):
        sender.scalars(f"{prefix}/force_{arm}_n", tr.t_s, w[:, :3], [f"{m} {arm} f_{c} (N, frame O)" for c in _XYZ])
    sender.scalars(f"{prefix}/squeeze_ramp_n", post.trajectory.squeeze_t_s, post.trajectory.squeeze_force_n,
                   [f"{m} desired squeeze (N)"])
    text = (f"post-contact trajectory ({m}, {sm.get('status')}): peak force {sm.get('peak_force_n', 0):.1f} N, "
            f"squeeze {sm.get('squeeze_force_n', 0):.1f} N, integral F^2 {sm.get('cost_n2s', 0):.0f} N^2 s")
    sender.text_log(f"{EVENTS}/post/{m}", tr.t_s[:1], [text], ["INFO"])


def log_series(sender: ColumnSender, inp: ReplayInputs) -> None:
    """Every time series the given artifacts hold (joints named after the scenario's robot's)."""
    joints = robot_layout(inp.scenario.robot)  # the scene's robot (replay.inputs checks the artifacts')
    if inp.sim is not None:
        log_simulation(sender, inp.sim, joints)
    if inp.plan is not None:
        p = inp.plan.plan
        _joints(sender, "plots/plan", p.t_s, p.q_rad, p.qd_rad_s, joints)
        sender.text_log(f"{EVENTS}/plan", p.t_s[-1:], [
            f"plan: pre-contact posture reached (planned in {p.summary.get('planning_time_s', 0) * 1e3:.0f} ms, "
            f"min clearance {p.summary.get('min_clearance_m', 0) * 1e3:.1f} mm)"], ["INFO"])
    for post in inp.posts.values():
        log_post(sender, post)
    t_end_contact = inp.scenario.phases.contact_end_s
    for rep in inp.reports:
        text = f"post-contact problem infeasible: {rep.summary.get('diagnosis', '')} ({rep.summary.get('certificate')})"
        sender.text_log(f"{EVENTS}/post/infeasible", np.array([t_end_contact]), [text], ["ERROR"])
