"""Can the arms still carry the box from a new pre-contact posture?

A re-target moves the pre-contact posture, and with it everything after: the palms close on the box where the
estimate puts it, ride with it to the end of contact, and carry it along the post-contact trajectory re-anchored
on it (postcontact_replan.py). A posture that is fine at T can lead the arms into a wrist singularity or a joint
limit while carrying (measured: a V-A trial whose box arrived 11 cm off the prediction re-targeted on the same
IK branch, then lost the box at 17.7 s with the right palm's smallest Jacobian singular value at 0.005).

`carry_problem` follows the predicted box path (`carried_box_path`: riding the platform at the estimated
velocity to the end of contact, then the post-contact plan's motion relative to its start) with both palms at
their contact placements, by small IK steps from the posture (the branch the controller's differential IK would
stay on), and says where it fails: no IK solution within the joint limits, or, while carrying (post-contact), a
palm Jacobian whose smallest singular value falls below CARRY_MIN_SINGULAR_VALUE or a joint that would have to
move faster than CARRY_SPEED_FRACTION of its speed limit on average between two samples (what following the box
through a singularity asks). Measured over post-contact: four successful V-A and Fig 7 trials kept both arms'
smallest singular values at 0.087 or more, three lost boxes went down to 0.009-0.012 (the slave cannot then hold
the relative force: 135-151 N measured against 66 N desired before the slip), and the test posture of
tests/closedloop, which carries its box, passes 0.0205: the threshold is a measured heuristic between these, not
a guarantee. While the palms ride the box on the platform nothing but reachability is judged: there the
controller's damping passes singular postures slowly (a successful trial's left arm went through 0.006 at 4 % of
its speed limits, where the exact path asked 0.4-0.8x). Measured on the logged box paths: the trial above needs
0.52x on the right wrist 0.4 s before the box was lost, another lost box 1.45x, and successful V-A and Fig 7
trials less than 0.15x over their whole paths; 0.3 sits between. The smallest singular value of the palm
Jacobians is no discriminator: successful trials pass 0.004 during contact, where the controller's damping
carries them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.contact.references import palm_roll
from capturecli.robot.grasp import palm_in_object
from capturecli.robot.ik import STALL_ITERATIONS, solve_palm_ik
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm, palm_jacobian
from capturecli.robot.redundancy import limit_avoiding_self_motion
from capturecli.spatial import Array, rotation_from_rpy

if TYPE_CHECKING:
    from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory
    from capturecli.closedloop.retarget import ObjectPrediction
    from capturecli.precontact.collision import SceneChecker
    from capturecli.scenario import Scenario

CONTACT_STEP_S = 0.5  # the box riding the platform moves little: a sample every half second
POST_STEP_S = 0.25  # the carried box: four samples a second (V-A lifts 0.2 m in 5 s: 1 cm apart)
IK_STEP_RAD = 0.05  # small Newton steps stay on the branch (as retarget.py)
IK_TOLERANCE = 1e-6
CARRY_MIN_SINGULAR_VALUE = 0.015  # of each palm Jacobian while carrying (see the module docstring)
# While riding and carrying, pairs are refused closer than this (not the planner's clearances: the path the
# controller takes differs from this IK path by millimetres, and the planner's 15 mm between an arm's own wrist
# and palm plate refused postures whose captures succeed).
CARRY_CLEARANCE_M = 0.005
CARRY_SPEED_FRACTION = 0.3  # of each joint's speed limit, averaged over a sample interval (peaks are higher)


def post_rows(post: ObjectTrajectory, step_s: float = POST_STEP_S) -> Array:
    """Indices of the post-contact trajectory's rows about step_s apart (s), from its first row (int, increasing)."""
    return np.unique(np.searchsorted(post.t_s, np.arange(post.t_s[0], post.t_s[-1] + 1e-9, step_s)).clip(
        0, post.t_s.size - 1))


def carried_box_path(s: Scenario, post: ObjectTrajectory, predict: ObjectPrediction, *,
                     post_step_s: float = POST_STEP_S) -> list[tuple[float, pin.SE3]]:
    """(t, T_W_O) of the box from the end of pre-contact to the end of post-contact, as the estimate predicts it
    (see the module docstring): riding every CONTACT_STEP_S to the end of contact, then the rows
    `post_rows(post, post_step_s)[1:]` of the post-contact trajectory."""
    T, t_c = s.phases.precontact_end_s, s.phases.contact_end_s
    t_ride = np.r_[np.arange(T, t_c, CONTACT_STEP_S), t_c]
    p, R = predict(t_ride)
    out = [(float(t), pin.SE3(R[k], p[k])) for k, t in enumerate(t_ride)]
    R_c, p_c = R[-1], p[-1]
    k_post = post_rows(post, post_step_s)
    R0_T = rotation_from_rpy(post.x[0, 3:6]).T
    for k in k_post[1:]:
        x = post.x[k]
        out.append((float(post.t_s[k]), pin.SE3(rotation_from_rpy(x[3:6]) @ R0_T @ R_c,
                                                p_c + x[:3] - post.x[0, :3])))
    return out


class PalmsOnBox(NamedTuple):
    """Both palms moved onto the box: the posture q_rad (nq,), or the arm whose IK did not converge ('' if none)
    with its pose error (m and rad; q_rad then holds that arm's last iterate, within the joint limits)."""

    q_rad: Array
    arm: str
    error: float


def contact_placements(s: Scenario, T_O_pre: dict[str, pin.SE3]) -> dict[str, pin.SE3]:
    """Each palm's contact placement in O (on its face's contact point) with the roll of its pre-contact one."""
    return {a: palm_in_object(s, a, 0.0, palm_roll(s, a, T_O_pre[a].rotation)) for a in ARMS}


def palms_on_box(s: Scenario, arm_model: DualArm, q_rad: Array, T_W_O: pin.SE3, contact: dict[str, pin.SE3], *,
                 stall_iterations: int | None = STALL_ITERATIONS) -> PalmsOnBox:
    """Both palms at T_W_O * contact[arm] by small IK steps from q_rad (the branch the controller's differential
    IK stays on), within the joint limits. stall_iterations: the IK's early stop (robot/ik.py), for a decision's
    time budget; None (the arm check before simulation) runs every solve out."""
    q = np.asarray(q_rad, dtype=float)
    for a in ARMS:
        r = solve_palm_ik(arm_model, a, T_W_O * contact[a], q, arm_model.arm_limits(a), tol=IK_TOLERANCE,
                          max_step_rad=IK_STEP_RAD, max_iterations=400, stall_iterations=stall_iterations)
        if not r.converged:
            return PalmsOnBox(r.q_rad, a, r.error)
        q = r.q_rad
    return PalmsOnBox(q, "", 0.0)


def carry_problem(s: Scenario, arm_model: DualArm, q_rad: Array, T_O_pre: dict[str, pin.SE3],
                  path: list[tuple[float, pin.SE3]], checker: SceneChecker | None = None) -> str:
    """'' if both palms can follow the box along `path` from posture q_rad (nq,) with the grasp T_O_pre (each
    palm's pre-contact placement in O), else where and why not. With a checker, the arms must also stay
    CARRY_CLEARANCE_M from everything but the object they hold at every sample (the platform, the obstacles and
    each other: a Fig 7 trial's upper arm hit the platform while riding)."""
    contact = contact_placements(s, T_O_pre)
    v_max = arm_model.limits.velocity_max_rad_s * CARRY_SPEED_FRACTION
    data, threshold = arm_model.new_data(), CARRY_MIN_SINGULAR_VALUE
    q = np.asarray(q_rad, dtype=float).copy()
    t_prev = None
    for t, T_W_O in path:
        q_prev = q.copy()
        carrying = t > s.phases.contact_end_s + 1e-9
        # the seed: a redundant arm's self-motion over the interval, as the controller's (robot/redundancy.py)
        seed = q if t_prev is None else limit_avoiding_self_motion(arm_model, q, t - t_prev)
        step = palms_on_box(s, arm_model, seed, T_W_O, contact)
        if step.arm:
            return (f"the {step.arm} palm cannot follow the box it carries at t = {t:.2f} s within the joint "
                    f"limits (pose error {step.error:.2g} in m and rad)")
        q = step.q_rad
        if checker is not None and checker.closest_without_object_m(q, t) < CARRY_CLEARANCE_M:
            hits = [c for c in checker.contacts(q, t)
                    if "object" not in (c.geom_a, c.geom_b) and c.distance_m < CARRY_CLEARANCE_M]
            if hits:
                return f"{'carrying' if carrying else 'riding with'} the box at t = {t:.2f} s: {hits[0].describe()}"
        for a in ARMS:
            sigma = float(np.linalg.svd(palm_jacobian(arm_model, data, q, a), compute_uv=False)[-1]) \
                if carrying else np.inf
            if sigma < threshold:
                return (f"carrying the box at t = {t:.2f} s, the {a} arm comes near a singularity (smallest "
                        f"singular value of its palm Jacobian {sigma:.3g}, below {threshold:g})")
        if carrying and t_prev is not None:
            need = np.abs(q - q_prev) / (t - t_prev) / v_max
            if need.max() > 1.0:
                j = int(np.argmax(need))
                arm, i = arm_model.arm_joint(j)
                return (f"carrying the box at t = {t:.2f} s, the {arm} arm's joint {i} would have to "
                        f"turn at {need[j] * CARRY_SPEED_FRACTION:.2f}x its speed limit (a singularity on the way)")
        t_prev = t
    return ""
