"""Pre-contact re-targeting: bend the rest of the motion onto the posture the estimated object needs.

Every 1 / rate_hz while the arms approach (until settle_s before the end of pre-contact), the estimate
predicts where the object will be at T; the palm targets are that placement composed with the planned
grasp (each palm's placement relative to the object). When a target has moved by more than tolerance_m
from the current one, each arm's IK is solved from the current final posture (robot/ik.py) and the motion
from replan_lead_s after now to T is bent by a correction (precontact_motion.py): a fifth-order blend of the
posture change, so the command stays smooth. The lead is the decision's time budget: a real controller
computes the decision while the arms go on with the motion they have, and the new motion takes over at its
end (the simulation computes it between two steps and logs its wall time). The bent motion is accepted only
if it keeps the joint position, speed and acceleration limits at every control instant from now to T and is
collision-free at every half control period against the obstacles and the estimated object and platform
(precontact/collision.py), within a work budget of max_checks checks. When the bend is refused, the rest of
the motion is re-planned (replan.py) from the state replan_lead_s ahead to the new posture, and the new motion
checked the same way; if that fails too, the current motion is kept and the refusal is an event of the run.
A later re-target starts from whatever was accepted.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.closedloop.carried_path import CARRY_MIN_SINGULAR_VALUE, carried_box_path, carry_problem
from capturecli.closedloop.precontact_motion import Correction, PrecontactMotion
from capturecli.closedloop.replan import replan_tail
from capturecli.robot.ik import STALL_ITERATIONS, solve_palm_ik
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm, palm_jacobian, palm_placement
from capturecli.scenario.motion import Poses
from capturecli.spatial import Array, rotation_exp

if TYPE_CHECKING:
    from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory
    from capturecli.precontact.collision import SceneChecker
    from capturecli.scenario import Scenario

IK_TOLERANCE = 1e-7  # m and rad (log6 norm): far below the re-target tolerance
# Small Newton steps keep the solution on the current posture's IK branch (a correction of centimetres; a
# large step near a wrist singularity can jump to another branch, seen as a 1.6 rad wrist turn).
IK_STEP_RAD = 0.05
IK_ITERATIONS = 400
# A posture search checks whether the arms could carry the box from at most this many collision-free postures
# (nearest first): without a bound one search ran 750 carry checks (41 s).
MAX_CARRY_CANDIDATES = 8


class RetargetEvent(NamedTuple):
    """One re-target decision at t_s: whether the bent motion was accepted, how far the palm targets moved
    (m), why it was refused ('' if accepted), the collision checks spent, the wall time it took and its CPU time
    (s: the thread's, what the computation costs on one core whatever else shares the machine), and where an
    accepted re-plan took over."""

    t_s: float
    accepted: bool
    shift_m: float
    reason: str
    checks: int
    wall_s: float
    replanned_from_s: float = float("nan")  # a re-plan's start (NaN: a bend of the current motion)
    cpu_s: float = float("nan")


ObjectPrediction = Callable[[Array], tuple[Array, Array]]  # t (n,) -> (p (n, 3), R (n, 3, 3)) in W


def constant_velocity_prediction(t0_s: float, p_m: Array, R: Array, v_m_s: Array, w_rad_s: Array
                                 ) -> ObjectPrediction:
    """The object moving on from (p, R) at t0_s with constant twist (v, w) (W)."""

    def poses(t: Array) -> tuple[Array, Array]:
        dt = np.atleast_1d(np.asarray(t, dtype=float)) - t0_s
        return p_m[None, :] + dt[:, None] * v_m_s[None, :], rotation_exp(dt[:, None] * w_rad_s[None, :]) @ R

    return poses


_BRANCHES: dict[str, dict[str, list[tuple[float, Array]]]] = {}


def ik_branches(s: Scenario, arm_model: DualArm, checker: SceneChecker) -> dict[str, list[tuple[float, Array]]]:
    """Every arm's IK solutions (palm roll, joint angles) for the pre-contact posture the scenario predicts: the
    starts of every re-target's posture search (each solution moved onto the new target stays on its branch).
    One full search (random seeds, seconds) per scenario and process, made before the run starts; a function
    of the scenario alone, so every trial searches from the same starts whatever ran before it."""
    from capturecli.precontact.postures import precontact_posture
    from capturecli.scenario import scenario_hash

    key = scenario_hash(s)
    if key not in _BRANCHES:
        found = precontact_posture(s, arm_model, checker).solutions
        assert found is not None
        _BRANCHES.clear()  # one scenario at a time: a study's
        _BRANCHES[key] = found
    return _BRANCHES[key]


class Retargeter:
    """Re-targets the pre-contact motion `motion` (module docstring). T_O_palm: each palm's planned placement
    relative to the object at T (the grasp the plan set up)."""

    def __init__(self, s: Scenario, arm_model: DualArm, motion: PrecontactMotion, checker: SceneChecker,
                 T_O_palm: dict[str, pin.SE3], post: ObjectTrajectory | None = None) -> None:
        self.s = s
        self.post = post  # the carried trajectory: a new posture must be able to carry the box along it
        self.branches = ik_branches(s, arm_model, checker)
        self.cfg = s.estimation.retarget
        self.arm_model = arm_model
        self.motion = motion
        self.checker = checker
        self.T_O_palm = T_O_palm
        self.T = s.phases.precontact_end_s
        self.period = s.controller.period_s
        # A decision's new motion (bend or re-plan) takes over replan_lead_s after the estimate it acts on: the
        # time its computation may take on a real controller (the simulation computes it between two steps).
        self._lead_rows = int(np.ceil(self.cfg.replan_lead_s / self.period - 1e-9))
        lim = arm_model.limits
        self.q_lo, self.q_hi = lim.position_min_rad, lim.position_max_rad
        self.v_max, self.a_max = lim.velocity_max_rad_s, lim.acceleration_max_rad_s2
        self.data = arm_model.new_data()
        self.next_s = 0.0
        self.events: list[RetargetEvent] = []
        self._searched: tuple[pin.SE3, Array | None, dict[str, pin.SE3], str] | None = None
        # The platform relative to the object as the scenario places it (the estimate is of the object only).
        p_pl, R_pl = (a[0] for a in s.platform.motion.pose_at(0.0))
        T_W_O0 = pin.SE3(s.object.pose.R, s.object.pose.p)
        self.T_O_platform = T_W_O0.inverse() * pin.SE3(R_pl, p_pl)

    def due(self, t_s: float) -> bool:
        """Whether to compare the prediction with the target at t_s."""
        return t_s + 1e-9 >= self.next_s and t_s <= self.T - self.cfg.settle_s + 1e-9

    def _targets(self, q: Array) -> dict[str, pin.SE3]:
        return {a: palm_placement(self.arm_model, self.data, q, a) for a in ARMS}

    def _set_prediction(self, predict: ObjectPrediction) -> None:
        T_O_pl = self.T_O_platform

        def platform(t: Array) -> Poses:
            p, R = predict(t)
            return Poses(p + R @ T_O_pl.translation, R @ T_O_pl.rotation)

        self.checker.predict_bodies(lambda t: Poses(*predict(t)), platform)

    def step(self, t_s: float, row: int, predict: ObjectPrediction, prediction_std_m: float = 0.0
             ) -> RetargetEvent | None:
        """Compare at plan row `row` (time t_s) and re-target if needed; the decision, or None if the targets
        are within tolerance or the prediction (its standard deviation at T: prediction_std_m) is not yet
        good enough to act on."""
        self.next_s = t_s + 1.0 / self.cfg.rate_hz
        if prediction_std_m > self.cfg.max_prediction_std_m:
            return None
        wall0 = (time.perf_counter(), time.thread_time())
        p_T, R_T = (a[0] for a in predict(np.array([self.T])))
        T_W_O = pin.SE3(R_T, p_T)
        q_final = self.motion.final_posture_rad
        current = self._targets(q_final)
        wanted = {a: T_W_O * self.T_O_palm[a] for a in ARMS}
        shift = max(float(np.linalg.norm(wanted[a].translation - current[a].translation)) for a in ARMS)
        if shift <= self.cfg.tolerance_m:
            return None
        self._set_prediction(predict)
        row_on = min(row + self._lead_rows, self.motion.plan.t_s.size - 1)  # the decision acts from here on
        t_on = float(self.motion.plan.t_s[row_on])
        if self.T - t_on < self.cfg.min_gap_s:
            return self._record(t_s, False, shift, f"too late: {self.T - t_on:.2f} s left after the decision's "
                                f"lead, a correction needs {self.cfg.min_gap_s:g} s", 0, wall0)
        q_new, why = self._same_branch(wanted, q_final)
        grasps = self.T_O_palm
        if q_new is not None and (why := self._carry(q_new, grasps, predict)):
            q_new = None
        if q_new is None:  # another posture for the new targets (another IK branch or palm roll)
            q_new, grasps, why2 = self._new_posture(T_W_O, q_final, predict)
            if q_new is None:
                return self._record(t_s, False, shift, f"{why}; {why2}", 0, wall0)
        self.motion.corrections.append(Correction(t_on, self.T, q_new - q_final))
        reason, checks = self._check(row)
        if not reason:
            self.T_O_palm = grasps
            self.next_s = max(self.next_s, t_on)  # no re-target before this one has started
            return self._record(t_s, True, shift, "", checks, wall0)
        self.motion.corrections.pop()
        if not self.cfg.replan:
            return self._record(t_s, False, shift, reason, checks, wall0)
        return self._replan(t_s, row, shift, q_new, grasps, f"bending: {reason}", checks, wall0)

    def _replan(self, t_s: float, row: int, shift: float, q_new: Array, grasps: dict[str, pin.SE3], bend: str,
                checks: int, wall0: tuple[float, float]) -> RetargetEvent:
        """Re-plan the motion from `replan_lead_s` after now to q_new (replan.py); the decision."""
        row0 = row + self._lead_rows
        t0 = float(self.motion.plan.t_s[min(row0, self.motion.plan.t_s.size - 1)])
        if row0 >= self.motion.plan.t_s.size - 1 or self.T - t0 < self.cfg.min_gap_s:
            return self._record(t_s, False, shift, f"{bend}; too late to re-plan", checks, wall0)
        r = replan_tail(self.s, self.checker, self.motion, row0, q_new, max_checks=self.cfg.replan_max_checks,
                        max_motions=self.cfg.replan_max_motions,
                        seed=self.s.seed + 7919 * row)
        checks += r.checks
        if r.tail is None:
            return self._record(t_s, False, shift, f"{bend}; re-planning: {r.reason}", checks, wall0)
        self.motion.tails.append(r.tail)
        reason, more = self._check(row)
        checks += more
        if reason:
            self.motion.tails.pop()
            return self._record(t_s, False, shift, f"{bend}; the re-planned motion: {reason}", checks, wall0)
        self.T_O_palm = grasps
        self.next_s = max(self.next_s, t0)  # no re-target before the new motion has started
        return self._record(t_s, True, shift, "", checks, wall0, replanned_from_s=t0)

    def _singular(self, q: Array) -> str:
        """'' if both palms' Jacobians are away from a singularity at q, else why not (the carry check's floor:
        below the controller's damping threshold, 0.05, successful captures pass 0.004 while riding)."""
        for a in ARMS:
            sigma = float(np.linalg.svd(palm_jacobian(self.arm_model, self.data, q, a), compute_uv=False)[-1])
            if sigma < CARRY_MIN_SINGULAR_VALUE:
                return f"the {a} arm's posture is near a singularity (smallest singular value {sigma:.3g})"
        return ""

    def _same_branch(self, wanted: dict[str, pin.SE3], q_final: Array) -> tuple[Array | None, str]:
        """The current posture moved onto the new targets by small IK steps (its IK branch), or None and why."""
        q_new = q_final.copy()
        for a in ARMS:
            r = solve_palm_ik(self.arm_model, a, wanted[a], q_new, self.arm_model.arm_limits(a), tol=IK_TOLERANCE,
                              max_step_rad=IK_STEP_RAD, max_iterations=IK_ITERATIONS,
                              stall_iterations=STALL_ITERATIONS)
            if not r.converged:
                return None, f"no IK solution near the current posture for the {a} palm (pose error {r.error:.2g})"
            q_new = r.q_rad
        why = self._singular(q_new)
        return (None, why) if why else (q_new, "")

    def _carry(self, q: Array, T_O_palm: dict[str, pin.SE3], predict: ObjectPrediction) -> str:
        """Why the arms could not carry the box from posture q with grasp T_O_palm ('' if they could)."""
        if self.post is None:
            return ""
        return carry_problem(self.s, self.arm_model, q, T_O_palm, carried_box_path(self.s, self.post, predict),
                             self.checker)

    def _new_posture(self, T_W_O: pin.SE3, q_final: Array, predict: ObjectPrediction
                     ) -> tuple[Array | None, dict[str, pin.SE3], str]:
        """A new pre-contact posture for the object at T_W_O (the planner's posture search, nearest the current
        one), its grasps, or None and why."""
        last = self._searched
        if last is not None and np.linalg.norm(last[0].translation - T_W_O.translation) <= self.cfg.tolerance_m:
            return last[1], last[2], last[3]  # the search (seconds) answers the same for the same object
        out = self._search(T_W_O, q_final, predict)
        self._searched = (T_W_O, *out)
        return out

    def _search(self, T_W_O: pin.SE3, q_final: Array, predict: ObjectPrediction
                ) -> tuple[Array | None, dict[str, pin.SE3], str]:
        from capturecli.errors import StageFailed
        from capturecli.precontact.postures import precontact_posture

        def carries(q: Array, grasps: dict) -> bool:  # noqa: ANN001
            return not self._carry(q, {a: g.T_object_palm for a, g in grasps.items()}, predict)

        try:  # the nearest few collision-free postures only: each carry check is about 30 IK solves
            posture = precontact_posture(self.s, self.arm_model, self.checker, T_world_object=T_W_O,
                                         q_ref_rad=q_final,
                                         min_singular_value=CARRY_MIN_SINGULAR_VALUE,
                                         accept=carries, max_refused=MAX_CARRY_CANDIDATES, starts=self.branches)
        except StageFailed as e:
            return None, self.T_O_palm, f"no other posture: {e.message}"
        why = self._singular(posture.q_rad)
        if why:
            return None, self.T_O_palm, f"the nearest other posture: {why}"
        return posture.q_rad, {a: g.T_object_palm for a, g in posture.grasps.items()}, ""

    def _check(self, row: int) -> tuple[str, int]:
        """Why the current motion from plan row `row` to the end is not acceptable ('' if it is), and the
        collision checks spent."""
        p = self.motion.plan
        rows = np.arange(row, p.t_s.size)
        cmd = self.motion.at(rows)
        bad = np.flatnonzero(((cmd.q_rad < self.q_lo - 1e-9) | (cmd.q_rad > self.q_hi + 1e-9)).any(axis=1))
        if bad.size:
            return f"the bent motion leaves the joint position limits at t = {p.t_s[rows[bad[0]]]:.2f} s", 0
        for name, val, lim in (("speed", cmd.qd_rad_s, self.v_max), ("acceleration", cmd.qdd_rad_s2, self.a_max)):
            over = np.abs(val) / lim
            if over.max() > 1.0:
                i, j = np.unravel_index(int(np.argmax(over)), over.shape)
                return (f"the bent motion exceeds joint {j}'s {name} limit by {100 * (over[i, j] - 1):.0f} % at "
                        f"t = {p.t_s[rows[i]]:.2f} s"), 0
        # collision: control instants and their midpoints, against the estimated object and platform
        t = np.sort(np.r_[p.t_s[rows], 0.5 * (p.t_s[rows[:-1]] + p.t_s[rows[1:]])])
        if t.size > self.cfg.max_checks:
            return f"the check of the bent motion needs {t.size} collision checks, over the budget of " \
                   f"{self.cfg.max_checks}", 0
        q = self.motion.sample(t).q_rad
        before = self.checker.checks
        hit = self.checker.first_collision(q, t)
        spent = self.checker.checks - before
        if hit >= 0:
            c = self.checker.contacts(q[hit], float(t[hit]))
            what = c[0].describe() if c else "a collision"
            return f"the bent motion collides at t = {t[hit]:.2f} s ({what})", spent
        return "", spent

    def _record(self, t_s: float, accepted: bool, shift: float, reason: str, checks: int,
                wall0: tuple[float, float], replanned_from_s: float = float("nan")) -> RetargetEvent:
        e = RetargetEvent(t_s, accepted, shift, reason, checks, time.perf_counter() - wall0[0], replanned_from_s,
                          time.thread_time() - wall0[1])
        self.events.append(e)
        return e
