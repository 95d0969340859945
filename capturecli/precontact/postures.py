"""The pre-contact posture q_T (paper section II): both palms at the standoff from their contact points on the
object where it will be at T, facing the contact normals, collision-free at T, and as close to the start
as possible.

For a round palm the roll about the contact normal is free. Each arm's IK (capturecli.robot.ik) is solved
for `palm_rolls` rolls evenly spread over a turn, from the start posture and `ik_seeds - 1` random seeds
(drawn from the scenario's seed). Joint angles are moved by whole turns towards the start where the limits
allow. Pairs of left and right solutions are tried in order of their joint distance to the start (L2, rad)
until one is collision-free at T; then each arm's roll is refined continuously (bounded 1-D search around
the chosen roll) if that moves the arm less and stays collision-free.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.errors import StageFailed
from capturecli.robot.grasp import palm_in_object
from capturecli.robot.ik import STALL_ITERATIONS, solve_palm_ik
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm, palm_jacobian, palm_placement
from capturecli.robot.redundancy import relax_posture
from capturecli.robot.workspace import reach_bound_m, shoulder_distance_m
from capturecli.scenario.env import object_pose_riding
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.precontact.collision import SceneChecker
    from capturecli.precontact.deadline import Deadline
    from capturecli.scenario.models import Scenario

TWO_PI = 2.0 * np.pi
IK_TOL = 1e-9
ROLL_GAIN_RAD = 1e-9  # wrist-3 turns smaller than this are left alone


class PalmGrasp(NamedTuple):
    """One palm at the pre-contact posture: its roll about the contact normal (rad), its placement in the
    object frame O (T_O_palm) and in the world at T (T_W_palm)."""

    roll_rad: float
    T_object_palm: pin.SE3
    T_world_palm: pin.SE3


class PrecontactPosture(NamedTuple):
    """q_T (nq,) rad, the palms' placements, the object at T, how many IK solutions were compared, and those
    solutions per arm as (palm roll (rad), the arm's joint angles (6,)): starts for a later search."""

    q_rad: Array
    grasps: dict[str, PalmGrasp]
    T_world_object: pin.SE3
    candidates: dict[str, int]
    solutions: dict[str, list[tuple[float, Array]]] | None = None


class PoseError(NamedTuple):
    """How far a palm is from its target: position (m) and rotation angle (rad)."""

    position_m: float
    angle_rad: float


def pose_error(reached: pin.SE3, target: pin.SE3) -> PoseError:
    """The palm's position and orientation errors with respect to its target."""
    rel = reached.inverse() * target
    return PoseError(float(np.linalg.norm(target.translation - reached.translation)),
                     float(np.linalg.norm(pin.log3(rel.rotation))))


class _Solution(NamedTuple):
    q_arm: Array  # (6,)
    roll_rad: float
    distance_rad: float


def object_placement_at(s: Scenario, t_s: float) -> pin.SE3:
    """T_W_O: where the object will be at t_s if it rides the platform."""
    p, R = (a[0] for a in object_pose_riding(s, t_s))
    return pin.SE3(R, p)


def closest_turn(q_rad: Array, q_ref_rad: Array, lower: Array, upper: Array) -> Array:
    """q moved by whole turns, joint by joint, to the equivalent angle nearest q_ref inside [lower, upper]."""
    k = np.round((q_ref_rad - q_rad) / TWO_PI)
    out = q_rad + k * TWO_PI
    for _ in range(2):  # step back inside the limits if the nearest turn is outside
        out = np.where(out > upper, out - TWO_PI, out)
        out = np.where(out < lower, out + TWO_PI, out)
    return np.where((out >= lower) & (out <= upper), out, q_rad)


def _unreachable(s: Scenario, arm: str, target: pin.SE3, dist: float, reach: float, best: PoseError | None
                 ) -> StageFailed:
    T = s.phases.precontact_end_s
    where = np.round(target.translation, 3).tolist()
    if dist > reach:
        why = (f"its palm target {where} m is {dist:.2f} m from the shoulder, beyond the arm's reach of "
               f"{reach:.2f} m")
    else:
        closest = ("" if best is None else f"; the closest IK solution leaves the palm {best.position_m:.3g} m and "
                   f"{best.angle_rad:.3g} rad from it")
        why = (f"its palm target {where} m is {dist:.2f} m from the shoulder (reach {reach:.2f} m) but no "
               f"IK solution within the joint limits reaches it{closest}")
    return StageFailed(
        f"the {arm} arm cannot reach its pre-contact posture at T = {T:g} s: {why}. The object will then be at "
        f"{np.round(object_placement_at(s, T).translation, 3).tolist()} m; move "
        f"{'the arm bases' if s.robot.is_dual_ur5 else 'the robot (its robot file)'}, the object's start or the "
        "phase timing so that the palms can reach it."
    )


def _arm_solutions(s: Scenario, arms: DualArm, arm: str, T_w_o: pin.SE3, q0: Array, rng: np.random.Generator,
                   deadline: Deadline | None, starts: list[tuple[float, Array]] | None = None) -> list[_Solution]:
    cfg, lim = s.precontact, arms.arm_limits(arm)
    lo, hi = lim.position_min_rad, lim.position_max_rad
    sl = arms.q_slice[arm]

    def target(roll: float) -> pin.SE3:
        return T_w_o * palm_in_object(s, arm, s.contact.standoff_m, float(roll))

    rolls = np.linspace(-np.pi, np.pi, cfg.palm_rolls, endpoint=False)
    reach = reach_bound_m(arms, arm)
    dist = shoulder_distance_m(arms, arm, target(rolls[0]).translation)  # the roll turns the palm in place
    if dist > reach:
        raise _unreachable(s, arm, target(rolls[0]), dist, reach, None)
    if starts is None:
        seeds = [q0] + [rng.uniform(-np.pi, np.pi, arms.nq) for _ in range(cfg.ik_seeds - 1)]
        tries = [(float(roll), seed) for roll in rolls for seed in seeds]
    else:  # each known solution, moved onto the new target (its branch), and the reference posture
        tries = [(float(roll), q0) for roll in rolls]
        for roll, q_arm in starts:
            seed = q0.copy()
            seed[sl] = q_arm
            tries.append((roll, seed))
    found: list[_Solution] = []
    best_error, best = np.inf, None
    # A search from known starts is a re-target's, within a decision's time budget: it gives up on a solve that
    # is stuck against the joint limits (robot/ik.py); the planner's search from random seeds runs every solve out.
    stall = None if starts is None else STALL_ITERATIONS
    for i, (roll, seed) in enumerate(tries):
        if deadline is not None:
            deadline.check("the pre-contact posture search", f"IK of the {arm} arm: {i} of {len(tries)} solves done")
        goal = target(roll)
        r = solve_palm_ik(arms, arm, goal, seed, lim, tol=IK_TOL, stall_iterations=stall)
        if r.error < best_error:
            best_error = r.error
            best = pose_error(palm_placement(arms, arms.scratch, r.q_rad, arm), goal)
        if not r.converged:
            continue
        q_arm = closest_turn(relax_posture(arms, arm, r.q_rad, goal, IK_TOL)[sl], q0[sl], lo, hi)
        if not any(np.abs(q_arm - f.q_arm).max() < 1e-6 for f in found):
            found.append(_Solution(q_arm, roll, float(np.linalg.norm(q_arm - q0[sl]))))
    if not found:
        raise _unreachable(s, arm, target(rolls[0]), dist, reach, best)
    return sorted(found, key=lambda f: f.distance_rad)


def _refine_roll(s: Scenario, arms: DualArm, arm: str, T_w_o: pin.SE3, q: Array, sol: _Solution, q0: Array
                 ) -> _Solution:
    """The roll that leaves wrist 3 where it starts. The palm's normal is wrist 3's axis (tool0's z), so
    turning the palm about its normal by d is turning wrist 3 by d with every other joint unchanged: the
    exact best roll for this IK branch is sol.roll + (q0_w3 - q_w3). Checked by forward kinematics."""
    lim, sl = arms.arm_limits(arm), arms.q_slice[arm]
    q_arm = sol.q_arm.copy()
    last = q_arm.size - 1  # the UR5's wrist 3; an arm whose last joint does not turn the palm fails the check below
    turn = float(q0[sl][last] - q_arm[last])
    if abs(turn) < ROLL_GAIN_RAD or not lim.position_min_rad[last] <= q0[sl][last] <= lim.position_max_rad[last]:
        return sol
    q_arm[last] = q0[sl][last]
    roll = float(np.arctan2(np.sin(sol.roll_rad + turn), np.cos(sol.roll_rad + turn)))
    q_full = q.copy()
    q_full[sl] = q_arm
    target = T_w_o * palm_in_object(s, arm, s.contact.standoff_m, roll)
    reached = palm_placement(arms, arms.scratch, q_full, arm)
    if np.linalg.norm(pin.log6(reached.inverse() * target).vector) > 1e-8:  # the last joint does not turn the palm
        return sol
    return _Solution(q_arm, roll, float(np.linalg.norm(q_arm - q0[sl])))


def _grasp(s: Scenario, arms: DualArm, arm: str, q: Array, roll: float, T_w_o: pin.SE3) -> PalmGrasp:
    T_o_p = palm_in_object(s, arm, s.contact.standoff_m, roll)
    reached = palm_placement(arms, arms.scratch, q, arm)
    return PalmGrasp(roll, T_o_p, reached)


def _smallest_singular_value(arms: DualArm, arm: str, q_arm: Array) -> float:
    q = pin.neutral(arms.model)
    q[arms.q_slice[arm]] = q_arm
    return float(np.linalg.svd(palm_jacobian(arms, arms.scratch, q, arm), compute_uv=False)[-1])


def precontact_posture(s: Scenario, arms: DualArm, checker: SceneChecker, deadline: Deadline | None = None, *,
                       T_world_object: pin.SE3 | None = None, q_ref_rad: Array | None = None,
                       min_singular_value: float = 0.0,
                       accept: Callable[[Array, dict[str, PalmGrasp]], bool] | None = None,
                       max_refused: int | None = None,
                       starts: dict[str, list[tuple[float, Array]]] | None = None) -> PrecontactPosture:
    """q_T for scenario `s`. Raises StageFailed naming the arm and distance if a palm target is out of reach,
    or the closest colliding pair if every posture is in collision at T; TimedOut if `deadline` passes.

    T_world_object: where the object is at T (default: where it rides the platform to); q_ref_rad: the
    posture to stay close to (default: the start); min_singular_value: leave out IK solutions whose palm
    Jacobian's smallest singular value is below it; accept: leave out postures (q, grasps) for which it is
    False, and stop after max_refused such refusals (nearest first: the search's time bound when accept is
    costly); starts: IK starts per arm (roll, joint angles), e.g. an earlier search's `solutions`, instead of the
    random seeds (far fewer IK solves, each from a nearby solution). A closed-loop run re-targets with these
    (closedloop/retarget.py)."""
    T = s.phases.precontact_end_s
    T_w_o = object_placement_at(s, T) if T_world_object is None else T_world_object
    q0 = s.robot.q_init_rad if q_ref_rad is None else np.asarray(q_ref_rad)
    rng = np.random.default_rng(s.seed)
    sols = {arm: _arm_solutions(s, arms, arm, T_w_o, q0, rng, deadline, None if starts is None else starts[arm])
            for arm in ARMS}
    solutions = {arm: [(f.roll_rad, f.q_arm) for f in found] for arm, found in sols.items()}
    if min_singular_value > 0.0:
        sols = {arm: [f for f in found if _smallest_singular_value(arms, arm, f.q_arm) >= min_singular_value]
                for arm, found in sols.items()}
        for arm, found in sols.items():
            if not found:
                raise StageFailed(f"every IK solution of the {arm} arm's pre-contact posture is near a singularity "
                                  f"(smallest singular value of the palm Jacobian below {min_singular_value:g})")
    combos = sorted(((a, b) for a in sols["left"] for b in sols["right"]),
                    key=lambda ab: ab[0].distance_rad ** 2 + ab[1].distance_rad ** 2)
    rejected = 0
    for k, (left, right) in enumerate(combos):
        if deadline is not None and k % 64 == 0:
            deadline.check("the pre-contact posture search", f"{k} of {len(combos)} posture pairs checked at T")
        q = np.r_[left.q_arm, right.q_arm]
        if not checker.is_clear(q, T):
            continue
        chosen = {"left": left, "right": right}
        for arm in ARMS:
            refined = _refine_roll(s, arms, arm, T_w_o, q, chosen[arm], q0)
            q_try = q.copy()
            q_try[arms.q_slice[arm]] = refined.q_arm
            if checker.is_clear(q_try, T):
                chosen[arm], q = refined, q_try
        grasps = {arm: _grasp(s, arms, arm, q, chosen[arm].roll_rad, T_w_o) for arm in ARMS}
        if accept is not None and not accept(q, grasps):
            rejected += 1
            if max_refused is not None and rejected >= max_refused:
                raise StageFailed(f"none of the {rejected} collision-free pre-contact postures nearest the current "
                                  f"one is acceptable (refused by the caller's check; {k + 1} of {len(combos)} "
                                  "pairs of IK solutions looked at)")
            continue
        return PrecontactPosture(q, grasps, T_w_o, {arm: len(sols[arm]) for arm in ARMS}, solutions)
    if rejected:
        raise StageFailed(f"none of the {len(combos)} pre-contact postures is acceptable ({rejected} collision-free "
                          "ones refused by the caller's check)")
    left, right = combos[0]
    worst = checker.contacts(np.r_[left.q_arm, right.q_arm], T)
    raise StageFailed(
        f"every pre-contact posture is in collision at T = {T:g} s ({len(combos)} pairs of IK solutions "
        f"tried); the closest to the start has " + "; ".join(c.describe() for c in worst[:3])
        + ". Move the obstacle or change the contact faces or the standoff."
    )
