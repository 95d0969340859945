"""Does a capture fit the arms' workspace? A check of the scenario alone, before anything is planned.

Each palm must reach its face of the object when the palms close (T, the end of pre-contact), while they ride
it to the end of contact, and along the carried path to the goal. Reach here is a bound that cannot be wrong in
one direction: the palm site is never farther from its shoulder (the arm's first joint, fixed on the base: a
UR5's shoulder pan) than the sum of the joint offsets
between them (`reach_bound_m`), so a palm target beyond it is out of reach whatever the IK. The bound is loose
(UR5 pair: 1.29 m, where the farthest of 3,000 random postures is 0.98 m, tests/robot/test_workspace.py): a
target inside it may still be unreachable, and plan-precontact's IK decides. At T, in contact and at the goal
a warning is never false. Between the end of contact and the goal the carried path is taken as the straight
line (frame P), which the optimised path only approximates: it also brakes the object's momentum, which can take
it farther (paper Fig 8: 20 kg at 1 m/s travels 0.3-0.6 m), so passing is necessary, not sufficient.
`capture validate` prints a warning (issue 11: a 1 m/s object that travels 5 m during a 5 s contact phase is
flagged before anything is planned).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.robot.grasp import palm_in_world
from capturecli.robot.mjcf import ARMS
from capturecli.scenario.env import object_pose_riding

if TYPE_CHECKING:
    from capturecli.robot.model import DualArm
    from capturecli.scenario import Scenario
    from capturecli.spatial import Array

RIDE_STEP_S = 0.1  # samples of the riding object (m/s objects move 0.1 m between samples)
CARRY_SAMPLES = 11  # points on the straight carried path, both ends included


class ReachShortfall(NamedTuple):
    """A palm target beyond its arm's reach: when (phase, t_s; `at` says it in words), which arm, its distance
    from the shoulder and the reach bound (m)."""

    phase: str  # "at T", "contact" or "carry"
    t_s: float  # carry: the time the straight line assumes
    arm: str
    distance_m: float
    reach_m: float
    at: str

    def describe(self) -> str:
        return (f"{self.at} the {self.arm} palm's target is {self.distance_m:.2f} m from its shoulder, beyond the "
                f"arm's reach of {self.reach_m:.2f} m")


def reach_bound_m(arms: DualArm, arm: str) -> float:
    """An upper bound on how far the palm site can be from the arm's shoulder (its first joint, fixed on the
    base): the sum of the joint offsets from there to the palm (m)."""
    m = arms.model
    first = m.getJointId(arms.joint_names[arm][0])
    last = m.frames[arms.palm_frame[arm]].parentJoint
    total = sum(float(np.linalg.norm(m.jointPlacements[j].translation)) for j in range(first + 1, last + 1))
    return total + float(np.linalg.norm(m.frames[arms.palm_frame[arm]].placement.translation))


def shoulder_position_m(arms: DualArm, arm: str) -> Array:
    """World position of the arm's shoulder, its first joint (3,), m (fixed on the base: any posture gives it)."""
    data = arms.new_data()
    pin.forwardKinematics(arms.model, data, pin.neutral(arms.model))
    return data.oMi[arms.model.getJointId(arms.joint_names[arm][0])].translation.copy()


def shoulder_distance_m(arms: DualArm, arm: str, p_world_m: Array) -> float:
    """Distance of a world point from the arm's shoulder (its first joint), m."""
    return float(np.linalg.norm(np.asarray(p_world_m) - shoulder_position_m(arms, arm)))


def capture_object_path(s: Scenario) -> list[tuple[str, float, pin.SE3, str]]:
    """(phase, t_s, T_W_O, when in words) of the object from T to the goal (module docstring): riding the platform
    from the end of pre-contact to the end of contact, then on the straight line to the goal, turning uniformly."""
    from scipy.spatial.transform import Rotation, Slerp

    T, t_c = s.phases.precontact_end_s, s.phases.contact_end_s
    t_ride = np.r_[np.arange(T, t_c, RIDE_STEP_S), t_c]
    p, R = object_pose_riding(s, t_ride)
    out = [("at T", float(t), pin.SE3(R[k], p[k]), f"at T (t = {t:.2f} s)") if k == 0 else
           ("contact", float(t), pin.SE3(R[k], p[k]), f"in contact (t = {t:.2f} s)") for k, t in enumerate(t_ride)]
    goal = s.postcontact.goal
    p_goal = p[-1] + goal.p  # frame P: origin at the object at the end of contact, axes of W
    turn = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([R[-1], goal.R])))
    t_end = t_c + s.phases.postcontact_duration_s
    for u in np.linspace(0.0, 1.0, CARRY_SAMPLES)[1:]:
        T_W_O = pin.SE3(turn(u).as_matrix(), (1.0 - u) * p[-1] + u * p_goal)
        out.append(("carry", float(t_c + u * (t_end - t_c)), T_W_O,
                    "at the goal" if u == 1.0 else f"{100 * u:.0f} % of the straight line to the goal"))
    return out


def reach_shortfalls(s: Scenario, arms: DualArm) -> list[ReachShortfall]:
    """Every sample of capture_object_path where a palm target (at the standoff at T, on the face after) is
    beyond its arm's reach bound, in time order."""
    reach = {a: reach_bound_m(arms, a) for a in ARMS}
    shoulder = {a: shoulder_position_m(arms, a) for a in ARMS}
    out = []
    for phase, t, T_W_O, at in capture_object_path(s):
        standoff = s.contact.standoff_m if phase == "at T" else 0.0
        for a in ARMS:
            d = float(np.linalg.norm(palm_in_world(s, a, T_W_O, standoff).translation - shoulder[a]))
            if d > reach[a]:
                out.append(ReachShortfall(phase, t, a, d, reach[a], at))
    return out


def workspace_warning(s: Scenario, arms: DualArm) -> str:
    """'' if every palm target of the capture is within reach, else one paragraph: the first and the farthest
    shortfall, and what to change."""
    short = reach_shortfalls(s, arms)
    if not short:
        return ""
    worst = max(short, key=lambda r: r.distance_m - r.reach_m)
    phases = sorted({r.phase for r in short}, key=["at T", "contact", "carry"].index)
    fails = ("plan-precontact will fail" if "at T" in phases else
             "simulate-contact will refuse it (exit 3)" if short[0].phase == "contact" or short[-1].at == "at the goal"
             else "the carried trajectory is likely to leave the reach, and simulate-contact then refuses it")
    return (f"the capture does not fit the arms' workspace ({', '.join(phases)}): {short[0].describe()}"
            + ("" if worst == short[0] else f"; farthest: {worst.describe()}")
            + f". {fails}; move {'the arm bases' if s.robot.is_dual_ur5 else 'the robot (its robot file)'}, the "
              "object's path or the goal, or shorten the contact phase (optimise-postcontact alone does not need the "
              "arms).")
