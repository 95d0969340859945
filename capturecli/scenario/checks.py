"""Physical consistency checks across scenario sections (run when a Scenario is validated).

Each failed check names the field path it is about, so the loader can point at the YAML line.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from capturecli.scenario.budget import budget_problems
from capturecli.scenario.models import face_outward_normal
from capturecli.scenario.precontact_settings import precontact_work_problems
from capturecli.scenario.robot_checks import robot_file_problems
from capturecli.yamlio import FieldProblems

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

ON_PLATFORM_TOLERANCE_M = 2e-3


def check_scenario(s: Scenario) -> None:
    problems: list[tuple[tuple[str | int, ...], str]] = []
    problems += robot_file_problems(s)
    problems += _object_on_platform(s)
    problems += _unique_obstacle_names(s)
    problems += _timing(s)
    problems += _contact_points_on_faces(s)
    problems += _postcontact_limits(s)
    problems += _contact_schedule(s)
    problems += _world_keeps_object_on_platform(s)
    problems += _moving_arrival(s)
    problems += _free_floating(s)
    problems += precontact_work_problems(s)
    if not problems:  # the estimate needs a consistent timing
        problems += budget_problems(s)
    if problems:
        raise FieldProblems(problems)


def _object_on_platform(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    out: list[tuple[tuple[str | int, ...], str]] = []
    if not s.platform.solid:  # no body to rest on: the object only shares the platform motion's drift
        return _twist_of_the_drift(s)
    p_plat, R_plat = (a[0] for a in s.platform.motion.pose_at(0.0))
    R_rel = R_plat.T @ s.object.pose.R
    if abs(R_rel[2, 2] - 1.0) > 1e-6:
        out.append(
            (("object", "pose", "rpy_rad"),
             "the object must stand upright on the platform (only a yaw relative to it is allowed)")
        )
        return out
    c = R_plat.T @ (s.object.pose.p - p_plat)  # object centroid in the platform frame
    bottom = c[2] - s.object.size_m[2] / 2.0
    top = s.platform.size_m[2] / 2.0
    if abs(bottom - top) > ON_PLATFORM_TOLERANCE_M:
        z_needed = top + s.object.size_m[2] / 2.0
        out.append(
            (("object", "pose", "position_m"),
             f"the object must rest on the platform at t = 0: its bottom is {bottom - top:+.4f} m from the "
             f"platform top (centroid height above the platform centre should be {z_needed:.4f} m)")
        )
    half = np.asarray(s.platform.size_m[:2]) / 2.0
    if np.any(np.abs(c[:2]) > half):
        out.append(
            (("object", "pose", "position_m"),
             f"the object's centroid ({c[0]:.3f}, {c[1]:.3f}) m in the platform frame is outside the "
             f"platform's top (+-{half[0]:.3f}, +-{half[1]:.3f}) m")
        )
    return out + _twist_of_the_drift(s)


def _twist_of_the_drift(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    """An object twist given at t = 0 must be the one the platform's motion gives it."""
    out: list[tuple[tuple[str | int, ...], str]] = []
    p_plat = s.platform.motion.pose_at(0.0)[0][0]
    if s.object.twist is not None:
        v_plat, w_plat = (a[0] for a in s.platform.motion.twist_at(0.0))
        v_expected = v_plat + np.cross(w_plat, s.object.pose.p - p_plat)
        if np.abs(np.asarray(s.object.twist.linear_m_s) - v_expected).max() > 1e-6 or np.abs(
            np.asarray(s.object.twist.angular_rad_s) - w_plat
        ).max() > 1e-6:
            out.append(
                (("object", "twist"),
                 f"the object rides the platform, so its twist at t = 0 must be the platform's: linear "
                 f"{np.round(v_expected, 6).tolist()} m/s, angular {np.round(w_plat, 6).tolist()} rad/s "
                 "(or leave `twist` out)")
            )
    return out


def _unique_obstacle_names(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    seen: dict[str, int] = {}
    out: list[tuple[tuple[str | int, ...], str]] = []
    for i, o in enumerate(s.obstacles):
        if o.name in seen:
            out.append((("obstacles", i, "name"), f"obstacle name {o.name!r} is already used by obstacle "
                        f"{seen[o.name]}"))
        seen[o.name] = i
    return out


def _timing(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    out: list[tuple[tuple[str | int, ...], str]] = []
    period, dt = s.controller.period_s, s.simulation.timestep_s
    ratio = period / dt
    if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
        out.append(
            (("controller", "period_s"),
             f"the control period {period} s must be a whole multiple of the physics timestep {dt} s")
        )
    for name in ("precontact_end_s", "contact_end_s", "postcontact_end_s"):
        k = getattr(s.phases, name) / period
        if abs(k - round(k)) > 1e-6:
            out.append(
                (("phases", name),
                 f"{name} = {getattr(s.phases, name)} s must fall on a control step: a whole multiple of "
                 f"controller.period_s = {period} s (the controller changes phase at its steps)")
            )
    contact_s = s.phases.contact_end_s - s.phases.precontact_end_s
    need = s.controller.approach_duration_s + s.controller.force_ramp_duration_s
    if need > contact_s + 1e-9:
        out.append(
            (("controller", "approach_duration_s"),
             f"approach ({s.controller.approach_duration_s} s) plus force ramp "
             f"({s.controller.force_ramp_duration_s} s) must fit in the contact phase ({contact_s} s)")
        )
    return out


def _contact_points_on_faces(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    out: list[tuple[tuple[str | int, ...], str]] = []
    half = np.asarray(s.object.size_m) / 2.0
    for arm in ("left", "right"):
        palm = s.contact.palm(arm)
        if palm.point_m is None:
            continue
        n = face_outward_normal(palm.face)
        axis = int(np.argmax(np.abs(n)))
        p = np.asarray(palm.point_m)
        on_face = abs(p[axis] - n[axis] * half[axis]) < 1e-6
        inside = all(abs(p[i]) <= half[i] + 1e-9 for i in range(3) if i != axis)
        if not (on_face and inside):
            out.append(
                (("contact", arm, "point_m"),
                 f"the contact point {palm.point_m} (frame O) must lie on face {palm.face!r} of the "
                 f"{s.object.size_m} m box")
            )
    return out


def _postcontact_limits(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    """The goal, and the start (the object's state at the end of contact), must be inside eq 23's limits."""
    from capturecli.scenario.env import object_state_at_contact_end

    out: list[tuple[tuple[str | int, ...], str]] = []
    x_min, x_max, xd_min, xd_max = s.postcontact.state_limits.bounds()
    goal = np.r_[s.postcontact.goal.position_m, s.postcontact.goal.rpy_rad]
    bad = np.flatnonzero((goal < x_min - 1e-9) | (goal > x_max + 1e-9))
    if bad.size:
        out.append(
            (("postcontact", "goal"),
             f"the goal pose {np.round(goal, 4).tolist()} is outside the state limits in component(s) "
             f"{bad.tolist()} (x_min {x_min.tolist()}, x_max {x_max.tolist()})")
        )
    gd = np.asarray(s.postcontact.goal_xdot)
    bad = np.flatnonzero((gd < xd_min - 1e-9) | (gd > xd_max + 1e-9))
    if bad.size:
        out.append((("postcontact", "goal_xdot"), f"the goal rate is outside xdot limits in {bad.tolist()}"))
    x0, xd0 = object_state_at_contact_end(s)
    bad = np.flatnonzero((x0 < x_min - 1e-9) | (x0 > x_max + 1e-9))
    if bad.size:
        out.append(
            (("postcontact", "state_limits", "x_min"),
             f"the object's pose at the end of contact {np.round(x0, 4).tolist()} (frame P) is outside "
             f"the state limits in component(s) {bad.tolist()}")
        )
    bad = np.flatnonzero((xd0 < xd_min - 1e-9) | (xd0 > xd_max + 1e-9))
    if bad.size:
        out.append(
            (("postcontact", "state_limits", "xdot_min"),
             f"the object's rate at the end of contact {np.round(xd0, 4).tolist()} is outside the xdot "
             f"limits in component(s) {bad.tolist()}")
        )
    return out


def _contact_schedule(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    """The force ramp must end before the palms start taking the box's weight (controller.load_transfer_s
    before the end of contact), and the velocity match must fit in the approach."""
    c = s.controller
    ramp_end = s.phases.precontact_end_s + c.approach_duration_s + c.force_ramp_duration_s
    transfer_start = s.phases.contact_end_s - c.load_transfer_s
    out: list[tuple[tuple[str | int, ...], str]] = []
    if ramp_end > transfer_start + 1e-9 and ramp_end <= s.phases.contact_end_s + 1e-9:
        out.append((("controller", "load_transfer_s"),
                    f"the load transfer ({c.load_transfer_s} s before the end of contact, from t = "
                    f"{transfer_start:g} s) must start after the force ramp ends (t = {ramp_end:g} s)"))
    if c.velocity_match_s > c.approach_duration_s + 1e-9:
        out.append((("controller", "velocity_match_s"),
                    f"the velocity match ({c.velocity_match_s} s) must fit in the approach "
                    f"({c.approach_duration_s} s)"))
    return out



def _moving_arrival(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    """A moving arrival's ride fits in pre-contact, and is planned for the predicted object only."""
    out: list[tuple[tuple[str | int, ...], str]] = []
    cfg = s.precontact
    T = s.phases.precontact_end_s
    ride = cfg.arrival.ride_s
    if cfg.arrival.mode == "moving" and ride is not None and ride >= T:
        out.append((("precontact", "arrival", "ride_s"),
                    f"the moving arrival's ride ({ride:g} s) must end at T and start after t = 0, but pre-contact "
                    f"lasts {T:g} s"))
    elif cfg.arrival.mode == "moving" and not cfg.arrival.candidates(T):
        out.append((("precontact", "arrival"),
                    f"pre-contact (phases.precontact_end_s) lasts {T:g} s, shorter than every ride a moving arrival "
                    f"tries by itself (0.5-2 s: each must end at T and start after t = 0): give a ride_s of at least "
                    f"0.1 s and under {T:g} s, lengthen pre-contact, or use mode: rest"))
    if cfg.arrival.mode == "moving" and s.senses_object:
        out.append((("precontact", "arrival", "mode"),
                    "a moving arrival is planned for the predicted object only: the closed loop's re-targeting and "
                    "re-planning on a sensed object (sensing.object_pose with estimation) arrive at rest; use "
                    "mode: rest with a sensed object"))
    return out


def _free_floating(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    """A platform that is no body (solid: false) holds nothing up, only without gravity; and nothing steers the
    object, which drifts at its start velocity: the motion must be one (static or constant_velocity)."""
    if s.platform.solid:
        return []
    out: list[tuple[tuple[str | int, ...], str]] = []
    if s.postcontact.gravity:
        out.append((("platform", "solid"), "a platform that is no body (solid: false) leaves nothing under the object, "
                    "which gravity would pull down: set postcontact.gravity: false for a free-floating object, or "
                    "keep the platform solid"))
    if s.platform.motion.type not in ("static", "constant_velocity"):
        out.append((("platform", "motion", "type"), f"a free-floating object (platform.solid: false) drifts at its "
                    f"start velocity, so the stages' prediction of it must too: the motion must be static or "
                    f"constant_velocity, not {s.platform.motion.type}"))
    return out


def _world_keeps_object_on_platform(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    """Every draw of the object's start offset (section `world`) must leave its centroid on the platform top."""
    from capturecli.scenario.uncertainty import support

    if s.world is None or not s.platform.solid:
        return []
    p_plat, R_plat = (a[0] for a in s.platform.motion.pose_at(0.0))
    c = R_plat.T @ (s.object.pose.p - p_plat)
    (x0, x1), (y0, y1) = (support(q) for q in s.world.object.start_offset_m)
    half = np.asarray(s.platform.size_m[:2]) / 2.0
    for dx in (x0, x1):
        for dy in (y0, y1):
            cc = c[:2] + (R_plat.T @ np.array([dx, dy, 0.0]))[:2]
            if not np.all(np.abs(cc) <= half):
                return [(("world", "object", "start_offset_m"),
                         f"an offset of ({dx:g}, {dy:g}) m puts the object's centroid at ({cc[0]:.3f}, "
                         f"{cc[1]:.3f}) m in the platform frame, off the platform's top (+-{half[0]:.3f}, "
                         f"+-{half[1]:.3f}) m; narrow the distribution")]
    return []
