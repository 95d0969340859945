"""The palms' impact on the box: how fast each palm closes on its face at touch, and the impulse it gives.

The touch: the first control period over which the palm's touch sensor (the normal force on the palm face, any
physics step of the period) is not zero; its first instant t_k is the last logged state before the touch.
(Not the `contact_made` event, which waits for simulation.contact_force_n: on V-A the palms touch 0.26 s
before it, closing at 0.5-0.9 mm/s, and a gravity-free squeeze of 1.2 N never reaches it.)

touch_normal_speed_m_s: at t_k, the palm origin's velocity (J(q) qd, measured joints) minus the velocity of the
box's material point there (the box's twist carried from its centroid), along the palm's normal (its z axis, out
of the face, towards the box): positive when closing. The approach closes the standoff over
`controller.approach_duration_s`.

contact_impulse_n_s: the palm's normal contact impulse over the window from t_k (the whole control periods that
cover it): the touch sensor's normal force summed over the physics steps (simulate.py records it per period).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from capturecli.spatial import rotation_from_quat_wxyz

if TYPE_CHECKING:
    from capturecli.contact.simulate import SimulationLog
    from capturecli.robot.model import DualArm


def first_touch_row(log: SimulationLog, arm: str) -> int:
    """The log row whose control period holds the palm's first touch (-1 if it never touched)."""
    f = log.peak_normal_force_n.get(arm)
    if f is None or f.size != log.t_s.size:
        return -1
    touched = np.flatnonzero(f > 0.0)
    return int(touched[0]) if touched.size else -1


def first_touch_s(log: SimulationLog, arm: str) -> float:
    """The start of the control period in which the arm's palm first touched (s; NaN if it never did)."""
    k = first_touch_row(log, arm)
    return float(log.t_s[k]) if k >= 0 else float("nan")


def touch_normal_speed_m_s(arm_model: DualArm, log: SimulationLog, arm: str) -> float:
    """The palm's closing speed along its normal relative to the box just before its first touch (m/s, > 0
    closing; NaN if it never touched). See the module docstring."""
    from capturecli.contact.simulate import plan_palm_twist

    k = first_touch_row(log, arm)
    if k < 0:
        return float("nan")
    v_palm = plan_palm_twist(arm_model, log.q_rad[k], log.qd_rad_s[k], arm)[:3]
    p_palm = log.palm_position_m[arm][k]
    v_box, w_box = log.box_twist[k, :3], log.box_twist[k, 3:]
    v_point = v_box + np.cross(w_box, p_palm - log.box_position_m[k])
    normal = rotation_from_quat_wxyz(log.palm_quat_wxyz[arm][k])[:, 2]
    return float((v_palm - v_point) @ normal)


def contact_impulse_n_s(log: SimulationLog, arm: str, window_s: float) -> float:
    """The palm's normal contact impulse over window_s from its first touch, in whole control periods (N s; NaN
    if it never touched or the log has no impulse record)."""
    k = first_touch_row(log, arm)
    imp = log.normal_impulse_n_s.get(arm)
    if k < 0 or imp is None or imp.size != log.t_s.size:
        return float("nan")
    period = float(log.t_s[1] - log.t_s[0]) if log.t_s.size > 1 else window_s
    return float(np.nansum(imp[k:k + max(int(np.ceil(window_s / period - 1e-9)), 1)]))
