"""Summary figures of a closed-loop capture (what `simulate-contact` prints and records)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from capturecli.contact.impact import contact_impulse_n_s, touch_normal_speed_m_s
from capturecli.contact.references import Phase
from capturecli.contact.simulate import ARMS, SimulationLog
from capturecli.robot.model import load_dual_arm
from capturecli.scenario import Scenario
from capturecli.spatial import Array, rotation_from_quat_wxyz, rotation_from_rpy, rotation_log

SETTLE_FRACTION = 0.02  # the relative force has settled once within 2 % of its target (and stays there)
SWITCH_WINDOW_S = (-0.1, 1.0)  # around the end of contact: where a naive trajectory's impulse shows


class CaptureMetrics(NamedTuple):
    """Acceptance figures. Forces in N, lengths in mm, angles in deg, times in s (scenario time)."""

    success: bool
    failure: str  # the first failure, '' if none
    failure_kind: str  # what failed first: an event kind, 'incomplete', 'not_held' or a criterion of `success`
    completed: bool  # the simulation ran to the end of post-contact
    first_contact_s: float
    peak_impact_force_n: float  # largest palm force within simulation.impact_window_s of first contact
    # impact.py: each palm's closing speed along its normal relative to the box just before it touched (m/s)
    # and its normal contact impulse over simulation.impact_window_s from then (N s)
    touch_speed_left_m_s: float
    touch_speed_right_m_s: float
    contact_impulse_left_n_s: float
    contact_impulse_right_n_s: float
    squeeze_at_postcontact_n: float  # the relative force's normal component (measured) when post-contact begins
    relative_force_target_n: float  # |desired squeeze| at the end of the ramp (normal component of F_rd)
    relative_force_settle_tolerance_n: float
    relative_force_settled_s: float  # from then on |F_r,z - F_rd,z| stays within tolerance until contact ends
    relative_force_settling_time_s: float  # settled_s minus the first contact
    relative_force_rms_error_n: float  # normal component, after settling, to the end of contact
    relative_force_max_error_n: float  # normal component, from first contact to the end of contact
    relative_force_rms_error_post_n: float  # normal component during post-contact
    relative_force_max_error_post_n: float
    squeeze_max_error_n: float  # normal component, from the end of the force ramp to the end of post-contact
    peak_palm_force_n: float  # largest palm force (each palm's force norm, every physics step), contact + post
    peak_palm_force_switch_n: float  # the same, around the switch to post-contact
    max_box_tracking_error_post_mm: float
    rms_box_tracking_error_post_mm: float
    max_box_rotation_error_post_deg: float
    box_slip_mm: float  # largest motion of the box in the master palm frame while held
    final_box_position_error_mm: float  # vs the goal (frame P origin + postcontact.goal)
    final_box_orientation_error_deg: float
    held_at_end: bool
    platform_load_at_switch_n: float  # box-platform normal force at the end of contact (ground truth; 0: lifted clean)
    lift_offset_mm: float  # the load transfer's final offset of the master reference (world z)


def _peak(log: SimulationLog, mask: Array) -> float:
    if not mask.any():
        return float("nan")
    return float(max(np.nanmax(log.peak_force_n[a][mask]) for a in ARMS))


def _at(log: SimulationLog, series: Array, t_s: float) -> float:
    """A per-instant series at the logged instant nearest t_s (NaN if the log lacks it or does not reach t_s)."""
    t = log.t_s
    if series.size != t.size or not t[0] - 1e-6 <= t_s <= t[-1] + 1e-6:
        return float("nan")
    return float(series[int(np.argmin(np.abs(log.t_s - t_s)))])


def _rms(x: Array) -> float:
    return float(np.sqrt(np.mean(x * x))) if x.size else float("nan")


def goal_in_world(s: Scenario, log: SimulationLog) -> Array:
    """Where the box should end (W): frame P's origin, the box's centroid when post-contact starts (as it
    really is in the physics), plus the scenario's post-contact goal; NaN if the run never got there."""
    post = np.flatnonzero(log.phase == Phase.POSTCONTACT)
    if not post.size:
        return np.full(3, np.nan)
    return log.box_position_m[post[0]] + np.asarray(s.postcontact.goal.position_m)


def capture_metrics(s: Scenario, log: SimulationLog, p_world_goal_m: Array | None = None) -> CaptureMetrics:
    """The figures of a log against its scenario; p_world_goal_m: where the box should end (W; default
    `goal_in_world`)."""
    if p_world_goal_m is None:
        p_world_goal_m = goal_in_world(s, log)
    arm_model = load_dual_arm(s.robot)
    t, ph = log.t_s, log.phase
    events = log.events
    failures = [e for e in events if e.is_failure]
    completed = bool(abs(t[-1] - s.phases.postcontact_end_s) < 1e-6)
    contact_made = [e.t_s for e in events if e.kind == "contact_made"]
    t_first = min(contact_made) if contact_made else float("nan")
    in_contact = ph >= Phase.APPROACH
    impact = (t >= t_first) & (t <= t_first + s.simulation.impact_window_s) if contact_made else np.zeros_like(t, bool)

    # Relative force (normal component: the squeeze) during the contact phase.
    assert log.refs is not None
    t_ramp_end = log.refs.t_ramp_s[1]
    squeeze = (ph == Phase.SQUEEZE) | (ph == Phase.APPROACH)
    target = float(abs(np.interp(t_ramp_end, log.refs.t_s, log.refs.F_rd[:, 2])))
    tol = SETTLE_FRACTION * target
    err_z = log.F_r[:, 2] - log.F_rd[:, 2]
    window = squeeze & (t >= (t_first if contact_made else t_ramp_end))
    settled_s = float("nan")
    idx = np.flatnonzero(window)
    if idx.size:
        bad = idx[np.abs(err_z[idx]) > tol]
        if bad.size == 0:
            settled_s = float(t[idx[0]])
        elif bad[-1] != idx[-1]:
            settled_s = float(t[bad[-1] + 1])
    after = window & (t >= settled_s) if np.isfinite(settled_s) else np.zeros_like(t, bool)
    post = ph == Phase.POSTCONTACT

    # Box tracking during post-contact.
    e_p = np.linalg.norm(log.box_position_m - log.box_position_desired_m, axis=1)
    R = rotation_from_quat_wxyz(log.box_quat_wxyz)
    R_d = rotation_from_quat_wxyz(np.where(np.isnan(log.box_quat_desired_wxyz), [1.0, 0, 0, 0],
                                           log.box_quat_desired_wxyz))
    e_R = np.degrees(np.linalg.norm(rotation_log(np.swapaxes(R_d, 1, 2) @ R), axis=1))

    held = t >= t_ramp_end - 1e-9
    slip = np.linalg.norm(log.p_master_box_m[held] - log.p_master_box_m[held][0], axis=1) if held.any() else np.zeros(0)
    R_goal = rotation_from_rpy(s.postcontact.goal.rpy_rad)
    final_p = float(np.linalg.norm(log.box_position_m[-1] - p_world_goal_m)) * 1e3
    final_R = float(np.degrees(np.linalg.norm(rotation_log(R_goal.T @ R[-1]))))
    touching = {a: bool(log.wrench_contact[a][-1, 2] > s.simulation.contact_force_n) for a in ARMS}
    held_at_end = all(touching.values())
    switch = (t >= s.phases.contact_end_s + SWITCH_WINDOW_S[0]) & (t <= s.phases.contact_end_s + SWITCH_WINDOW_S[1])
    track_mm = float(np.max(e_p[post]) * 1e3) if post.any() else float("nan")
    squeeze_window = (t >= t_ramp_end - 1e-9) & (ph >= Phase.APPROACH)
    squeeze_err = float(np.max(np.abs(err_z[squeeze_window]))) if squeeze_window.any() else float("nan")
    touch = {a: touch_normal_speed_m_s(arm_model, log, a) for a in ARMS}
    kind, failure = _first_failure(s, failures, completed, t, held_at_end, final_p, final_R, track_mm, squeeze_err,
                                   target, touch)
    return CaptureMetrics(
        success=not kind,
        failure=failure,
        failure_kind=kind,
        completed=completed,
        first_contact_s=t_first,
        peak_impact_force_n=_peak(log, impact),
        touch_speed_left_m_s=touch["left"],
        touch_speed_right_m_s=touch["right"],
        contact_impulse_left_n_s=contact_impulse_n_s(log, "left", s.simulation.impact_window_s),
        contact_impulse_right_n_s=contact_impulse_n_s(log, "right", s.simulation.impact_window_s),
        squeeze_at_postcontact_n=float(abs(log.F_r[np.flatnonzero(post)[0], 2])) if post.any() else float("nan"),
        relative_force_target_n=target,
        relative_force_settle_tolerance_n=tol,
        relative_force_settled_s=settled_s,
        relative_force_settling_time_s=settled_s - t_first,
        relative_force_rms_error_n=_rms(err_z[after]),
        relative_force_max_error_n=float(np.max(np.abs(err_z[window]))) if window.any() else float("nan"),
        relative_force_rms_error_post_n=_rms(err_z[post]),
        relative_force_max_error_post_n=float(np.max(np.abs(err_z[post]))) if post.any() else float("nan"),
        squeeze_max_error_n=squeeze_err,
        peak_palm_force_n=_peak(log, in_contact),
        peak_palm_force_switch_n=_peak(log, switch),
        max_box_tracking_error_post_mm=track_mm,
        rms_box_tracking_error_post_mm=_rms(e_p[post]) * 1e3,
        max_box_rotation_error_post_deg=float(np.max(e_R[post])) if post.any() else float("nan"),
        box_slip_mm=float(np.max(slip) * 1e3) if slip.size else float("nan"),
        final_box_position_error_mm=final_p,
        final_box_orientation_error_deg=final_R,
        held_at_end=held_at_end,
        platform_load_at_switch_n=_at(log, log.platform_load_n, s.phases.contact_end_s),
        lift_offset_mm=_at(log, log.lift_offset_m, s.phases.contact_end_s) * 1e3,
    )


def _first_failure(s: Scenario, failures: list, completed: bool, t: Array, held_at_end: bool, final_mm: float,
                   final_deg: float, track_mm: float, squeeze_err_n: float, target_n: float,
                   touch_m_s: dict[str, float]) -> tuple[str, str]:
    """(kind, sentence) of the first unmet condition of success (scenario section `success`), ('', '') if
    every one is met. A palm's touch speed is judged when it touched within the log (a run that starts in
    contact has none)."""
    c = s.success
    if failures:
        return failures[0].kind, failures[0].detail
    if not completed:
        return "incomplete", f"the simulation stopped at t = {t[-1]:.2f} s"
    if not held_at_end:
        return "not_held", "the box is not held at the end"
    checks = (
        ("final_position", final_mm, c.final_position_m * 1e3, "mm", "the box ends {v:.1f} mm from its goal"),
        ("final_orientation", final_deg, np.degrees(c.final_orientation_rad), "deg",
         "the box ends {v:.2f} deg from its goal orientation"),
        ("tracking", track_mm, c.max_tracking_error_m * 1e3, "mm",
         "the box strays {v:.2f} mm from its trajectory during post-contact"),
        ("squeeze", squeeze_err_n, c.max_squeeze_error_fraction * target_n, "N",
         "the squeeze is off its target by up to {v:.1f} N"),
    )
    for kind, value, limit, unit, sentence in checks:
        if not np.isfinite(value) or value > limit:
            return kind, f"{sentence.format(v=value)} (success allows {limit:.3g} {unit})"
    for arm, v in touch_m_s.items():
        if np.isfinite(v) and v > c.max_touch_speed_m_s:
            return "touch_speed", (f"the {arm} palm closes on the box at {v * 1e3:.3g} mm/s when it touches (success "
                                   f"allows {c.max_touch_speed_m_s * 1e3:.3g} mm/s)")
    return "", ""
