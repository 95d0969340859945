"""Arriving moving (issue 11): the plan ends at T with both palms at their standoff placements *and moving with
the object*, so that a fast object is met, not waited for.

With `precontact.arrival.mode: moving` the planner plans, rest to rest as ever, to the ride start
(q_r, t_r = T - ride_s), from which the last ride_s is one quintic Hermite segment (arrival_law.py) to the
pre-contact posture q_T with the joint velocity qd_T = J(q_T)^-1 V_palm, V_palm the object's twist at each palm
(world axes at the palm origin; J the palm's 6x6 local-world-aligned Jacobian).

Where each palm starts: at its grasp placement (the posture's roll) on the object as it will be at
T - alpha ride_s, further out along its face's outward normal by lead_m, reached by IK from q_T. To first order
(the palm's Cartesian path is the image of the joint-space segment) the palm then travels alpha v ride_s while the
object travels v ride_s, and along the object's velocity v its gap to the face is, with u the fraction of the ride,
  - alpha = 1/2, a palm the object moves towards or along (v . n_out >= 0): standoff + v_n ride_s k(u),
    k = 1/2 - u + b/2 + h = (1 - u)^3 (1 + u) / 2 >= 0, and the joints' accelerations peak at 6 u (1 - u) w / dt^2,
    1.5 |w| / dt^2 (the least of any alpha; 3.94 for alpha = 1);
  - alpha = 1, a palm the object moves away from (v . n_out < 0, the trailing face): standoff - |v_n| ride_s g(u),
    g = b + h - u = -u (1 - u)^3 (3 u + 1) <= 0: it trails the object, its gap only grows. With alpha = 1/2 it
    would start v ride_s / 2 inside the object.
So neither palm closes on its face during the ride. lead_m also frees the trailing palm's ride start from the
object's wake earlier, and more lead (front_extra_m) gives the palm the object moves towards more room to reach its
ride start ahead of it. The segment itself is checked like every motion (limits exactly, clearance at every
instant: edges.py); when ride_s or lead_m is not given, plan.py tries the ladder of ArrivalConfig.candidates()
and keeps the first that plans.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from capturecli.errors import StageFailed
from capturecli.precontact.arrival_law import ArrivalSegment
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.postures import PrecontactPosture, closest_turn, object_placement_at
from capturecli.robot.grasp import palm_in_object
from capturecli.robot.ik import solve_palm_ik
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm, palm_jacobian, palm_placement
from capturecli.robot.redundancy import least_norm_joint_rates
from capturecli.scenario.env import object_twist_riding
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

LEADING_FRACTION = 0.5  # alpha of a palm the object moves towards or along (module docstring)
TRAILING_FRACTION = 1.0  # alpha of a palm the object moves away from
CONTINUATION_STEPS = 4  # IK from q_T to the ride start in this many steps of the object's motion
MIN_SINGULAR_VALUE = 1e-3  # a palm Jacobian at q_T worse than this cannot give the joint velocity


class MovingArrival(NamedTuple):
    """The arrival segment, each palm's travel fraction alpha, the lead (m) and the palm twists it ends with (world,
    [v; w])."""

    segment: ArrivalSegment
    travel_fraction: dict[str, float]
    lead_m: dict[str, float]
    palm_twist: dict[str, Array]


def palm_riding_twist(s: Scenario, t_s: float, p_world_palm_m: Array) -> Array:
    """[v; w] (6,) of a point riding the object at t_s, at the world point p_world_palm_m (world axes)."""
    v, w = (a[0] for a in object_twist_riding(s, t_s))
    p_o = object_placement_at(s, t_s).translation
    return np.r_[v + np.cross(w, np.asarray(p_world_palm_m) - p_o), w]


def arrival_joint_velocity(arms: DualArm, q_rad: Array, palm_twist: dict[str, Array]) -> Array:
    """qd (nq,) rad/s at q_rad that gives each palm its twist (world axes at the palm origin)."""
    qd = np.zeros(arms.nq)
    for arm in ARMS:
        J = palm_jacobian(arms, arms.new_data(), q_rad, arm, "local_world_aligned")
        sigma = np.linalg.svd(J, compute_uv=False)[-1]
        if sigma < MIN_SINGULAR_VALUE:
            raise StageFailed(f"the {arm} arm's pre-contact posture is singular (smallest singular value of its palm "
                              f"Jacobian {sigma:.2g}): it cannot move its palm with the object; use "
                              "precontact.arrival.mode: rest or another posture")
        qd[arms.q_slice[arm]] = least_norm_joint_rates(J, palm_twist[arm])
    return qd


def approach_speeds_m_s(s: Scenario) -> dict[str, float]:
    """v_n = v . n_out (m/s) at T per palm: > 0 the object moves towards the palm, < 0 away from it."""
    T = s.phases.precontact_end_s
    R_w_o = object_placement_at(s, T).rotation
    v = object_twist_riding(s, T).v_world_m_s[0]
    return {arm: float(v @ (-R_w_o @ palm_in_object(s, arm, 0.0).rotation[:, 2])) for arm in ARMS}  # z: inward


def travel_fractions(s: Scenario) -> dict[str, float]:
    """Each palm's alpha: the fraction of the object's travel over the ride that the palm travels (module docstring)."""
    return {arm: TRAILING_FRACTION if v_n < -1e-9 else LEADING_FRACTION for arm, v_n in approach_speeds_m_s(s).items()}


def moving_arrival(s: Scenario, arms: DualArm, checker: SceneChecker, posture: PrecontactPosture, ride_s: float,
                   lead_m: float, front_extra_m: float = 0.0) -> MovingArrival:
    """The ride start and the arrival segment of ride_s (s) to `posture`, each palm lead_m (m) further out, a palm the
    object moves towards front_extra_m more (module docstring). Raises StageFailed when a palm cannot reach its ride
    start, the ride start is in collision, or a posture is singular."""
    T = s.phases.precontact_end_s
    t_r = T - ride_s
    alpha = travel_fractions(s)
    leads = {arm: lead_m + (front_extra_m if v_n > 1e-9 else 0.0) for arm, v_n in approach_speeds_m_s(s).items()}
    twists = {arm: palm_riding_twist(s, T, posture.grasps[arm].T_world_palm.translation) for arm in ARMS}
    qd_T = arrival_joint_velocity(arms, posture.q_rad, twists)
    lo, hi = arms.limits.position_min_rad, arms.limits.position_max_rad
    q = posture.q_rad.copy()
    for arm in ARMS:
        roll = posture.grasps[arm].roll_rad
        for k in range(1, CONTINUATION_STEPS + 1):  # follow the object back, the lead growing with it
            f = k / CONTINUATION_STEPS
            t_target = T - f * alpha[arm] * ride_s
            target = object_placement_at(s, t_target) * palm_in_object(s, arm, s.contact.standoff_m + f * leads[arm],
                                                                          roll)
            r = solve_palm_ik(arms, arm, target, q, arms.arm_limits(arm), tol=1e-9)
            if not r.converged:
                where = np.round(target.translation, 3).tolist()
                raise StageFailed(
                    f"the moving arrival's ride start is out of the {arm} arm's reach: its palm target {where} m at "
                    f"t = {t_r:.3g} s (its placement on the object at t = {t_target:.3g} s, lead {leads[arm]:g} m) "
                    f"has no IK solution near the pre-contact posture (pose error {r.error:.3g})")
            q = r.q_rad
        sl = arms.q_slice[arm]
        q[sl] = closest_turn(q[sl], posture.q_rad[sl], lo[sl], hi[sl])
    if not checker.is_clear(q, t_r):
        worst = checker.contacts(q, t_r)
        raise StageFailed(
            f"the moving arrival's ride start (t = {t_r:.3g} s, {ride_s:g} s before T) is in collision or too "
            "close: " + ("; ".join(c.describe() for c in worst[:3]) or "a clearance is not kept")
            )
    segment = ArrivalSegment(float(t_r), q, float(T), posture.q_rad.copy(), qd_T)
    return MovingArrival(segment, alpha, leads, twists)


def palm_twist_errors(arms: DualArm, segment: ArrivalSegment, palm_twist: dict[str, Array]) -> tuple[float, float]:
    """The largest differences between a palm's twist at the segment's end and its target: linear (m/s) and
    angular (rad/s)."""
    data = arms.new_data()
    lin = ang = 0.0
    for arm in ARMS:
        J = palm_jacobian(arms, data, segment.q_b_rad, arm, "local_world_aligned")
        e = J @ segment.qd_b_rad_s[arms.q_slice[arm]] - palm_twist[arm]
        lin, ang = max(lin, float(np.linalg.norm(e[:3]))), max(ang, float(np.linalg.norm(e[3:])))
    return lin, ang


def palm_position_error_m(arms: DualArm, segment: ArrivalSegment, posture: PrecontactPosture) -> float:
    """The largest distance (m) between a palm at the segment's end and its pre-contact placement."""
    data = arms.new_data()
    return max(float(np.linalg.norm(palm_placement(arms, data, segment.q_b_rad, arm).translation
                                    - posture.grasps[arm].T_world_palm.translation)) for arm in ARMS)
