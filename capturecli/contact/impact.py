"""The palms' impact on the box: how fast each palm closes on its face at touch, and the impulse it gives.

touch_normal_speed_m_s: at the last logged instant before the palm's first contact (event `contact_made`), the
palm origin's velocity (J(q) qd, measured joints) minus the velocity of the box's material point there (the box's
twist carried from its centroid), along the palm's normal (its z axis, out of the face, towards the box):
positive when closing. This is the speed at which the contact begins, to within one control period (the approach
closes the standoff over `controller.approach_duration_s`).

contact_impulse_n_s: the palm's normal contact impulse from its first contact over `simulation.impact_window_s`:
the touch sensor's normal force summed over the physics steps (simulate.py records it per control period).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from capturecli.spatial import rotation_from_quat_wxyz

if TYPE_CHECKING:
    from capturecli.contact.simulate import SimulationLog
    from capturecli.robot.model import DualArm


def first_touch_s(log: SimulationLog, arm: str) -> float:
    """When the arm's palm first touched the box (s; NaN if it never did)."""
    made = [e.t_s for e in log.events if e.kind == "contact_made" and e.arm == arm]
    return min(made) if made else float("nan")


def touch_normal_speed_m_s(arm_model: DualArm, log: SimulationLog, arm: str) -> float:
    """The palm's closing speed along its normal relative to the box just before its first contact (m/s, > 0
    closing; NaN if it never touched). See the module docstring."""
    from capturecli.contact.simulate import plan_palm_twist

    t_touch = first_touch_s(log, arm)
    if not np.isfinite(t_touch):
        return float("nan")
    k = max(int(np.searchsorted(log.t_s, t_touch - 1e-9)) - 1, 0)
    v_palm = plan_palm_twist(arm_model, log.q_rad[k], log.qd_rad_s[k], arm)[:3]
    p_palm = log.palm_position_m[arm][k]
    v_box, w_box = log.box_twist[k, :3], log.box_twist[k, 3:]
    v_point = v_box + np.cross(w_box, p_palm - log.box_position_m[k])
    normal = rotation_from_quat_wxyz(log.palm_quat_wxyz[arm][k])[:, 2]
    return float((v_palm - v_point) @ normal)


def contact_impulse_n_s(log: SimulationLog, arm: str, window_s: float) -> float:
    """The palm's normal contact impulse over [first touch, first touch + window_s] (N s; NaN if it never
    touched or the log has no impulse record)."""
    t_touch = first_touch_s(log, arm)
    imp = log.normal_impulse_n_s.get(arm)
    if not np.isfinite(t_touch) or imp is None or imp.size != log.t_s.size:
        return float("nan")
    # row k holds the impulse over [t_k, t_k + period]: the rows starting in the window, from the one that saw
    # the touch (contact_made is stamped at the instant after the step that made it)
    rows = (log.t_s >= t_touch - (log.t_s[1] - log.t_s[0]) - 1e-9) & (log.t_s < t_touch + window_s - 1e-9)
    return float(np.nansum(imp[rows]))
