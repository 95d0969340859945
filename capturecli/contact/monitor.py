"""Failure detection for a closed-loop capture: contact made and lost, box dropped or slipping in the palms,
joint limits hit, collisions, simulation unstable. It reads the logged time series (the simulation only
stops early when it becomes unstable), so it is a pure function of the log."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from capturecli.contact.references import Phase
from capturecli.robot.model import DualArm, load_dual_arm
from capturecli.scenario import Scenario
from capturecli.spatial import Array

JOINT_LIMIT_MARGIN_RAD = 1e-3
UNSTABLE_SPEED = 50.0  # m/s or rad/s in any degree of freedom: nothing in a capture moves this fast
FAILURES = frozenset({"dropped", "slip", "contact_lost", "joint_limit", "unstable", "no_contact", "collision"})


class Event(NamedTuple):
    """Something that happened at t_s: kind (phase, contact_made, contact_released, contact_lost, no_contact,
    slip, dropped, joint_limit, collision, unstable), the arm concerned ('' if none), a sentence for the user."""

    t_s: float
    kind: str
    arm: str
    detail: str

    @property
    def is_failure(self) -> bool:
        return self.kind in FAILURES


class MonitorInput(NamedTuple):
    """What the detection reads, at the n control instants: times, phases, joint angles (n, nq), each palm's
    normal force on the box (N), the box centroid in the master palm frame (n, 3), how far the box is below
    its desired height (n,; m, post-contact rows only), and the robot's unwanted contacts (t, "geom / geom")."""

    t_s: Array
    phase: Array
    q_rad: Array
    normal_force_n: dict[str, Array]
    p_master_box_m: Array
    box_height_error_m: Array
    collisions: list[tuple[float, str]]


def contact_intervals(t_s: Array, force_n: Array, on_n: float, off_n: float, loss_s: float
                      ) -> list[tuple[float, float]]:
    """[(made, lost)] times of one palm's contact: made when the force first exceeds on_n, lost once it has
    stayed below off_n for loss_s (lost = inf while it lasts); hysteresis so contact chatter is not a loss."""
    out: list[tuple[float, float]] = []
    touching, made, below = False, 0.0, None
    for t, f in zip(t_s, force_n, strict=True):
        if not touching:
            if f > on_n:
                touching, made, below = True, float(t), None
        elif f < off_n:
            below = float(t) if below is None else below
            if t - below >= loss_s - 1e-9:
                out.append((made, below))
                touching = False
        else:
            below = None
    if touching:
        out.append((made, np.inf))
    return out


def detect_events(s: Scenario, x: MonitorInput, held_from_s: float, *, arm_model: DualArm | None = None
                  ) -> list[Event]:
    """Every event of a capture in time order. From held_from_s (the end of the force ramp) the box must stay
    held: both palms touching, no slip beyond simulation.slip_limit_m (box in the master palm frame, from
    its place at held_from_s), no drop beyond drop_limit_m below its desired height. arm_model: the robot
    whose joint limits apply (default: the scenario's, load_dual_arm)."""
    sim = s.simulation
    ev: list[Event] = []
    t = x.t_s
    for i in np.flatnonzero(np.r_[True, np.diff(x.phase) != 0]):
        ev.append(Event(float(t[i]), "phase", "", Phase(int(x.phase[i])).name.lower()))
    held = t >= held_from_s - 1e-9
    for arm, f in x.normal_force_n.items():
        spans = contact_intervals(t, f, sim.contact_force_n, sim.contact_force_n / 4.0, sim.contact_loss_s)
        for made, lost in spans:
            ev.append(Event(made, "contact_made", arm, f"{arm} palm touches the box"))
            if np.isfinite(lost):
                kind = "contact_lost" if lost >= held_from_s else "contact_released"
                ev.append(Event(lost, kind, arm, f"{arm} palm lost contact with the box"))
        if held.any():
            t_held = float(t[held][0])
            if not any(made <= t_held + 1e-9 and lost > t_held for made, lost in spans):
                ev.append(Event(t_held, "no_contact", arm, f"{arm} palm not touching the box when the squeeze "
                                "should be complete"))
    if held.any():
        k0 = int(np.flatnonzero(held)[0])
        slip = np.linalg.norm(x.p_master_box_m[k0:] - x.p_master_box_m[k0], axis=1)
        over = np.flatnonzero(slip > sim.slip_limit_m)
        if over.size:
            k = k0 + int(over[0])
            ev.append(Event(float(t[k]), "slip", "", f"the box slipped {slip[over[0]] * 1e3:.1f} mm in the palms"))
    post = (x.phase == Phase.POSTCONTACT) & (x.box_height_error_m > sim.drop_limit_m)
    if post.any():
        k = int(np.flatnonzero(post)[0])
        ev.append(Event(float(t[k]), "dropped", "", f"the box is {x.box_height_error_m[k] * 1e3:.0f} mm below "
                        "its trajectory"))
    arms = load_dual_arm(s.robot) if arm_model is None else arm_model
    lo, hi = arms.limits.position_min_rad, arms.limits.position_max_rad
    at_limit = (x.q_rad <= lo + JOINT_LIMIT_MARGIN_RAD) | (x.q_rad >= hi - JOINT_LIMIT_MARGIN_RAD)
    if at_limit.any():
        k, j = (int(v[0]) for v in np.nonzero(at_limit))
        arm, i = arms.arm_joint(j)  # the joint's index in its arm, base to palm
        ev.append(Event(float(t[k]), "joint_limit", arm, f"{arm} joint {i} reached its limit "
                        f"({x.q_rad[k, j]:.3f} rad)"))
    seen: set[str] = set()
    for tc, pair in x.collisions:
        if pair not in seen:
            seen.add(pair)
            arm = pair.split("_", 1)[0] if pair.startswith(("left_", "right_")) else ""
            ev.append(Event(tc, "collision", arm, f"the robot touches something other than the box: {pair}"))
    return sorted(ev, key=lambda e: e.t_s)
