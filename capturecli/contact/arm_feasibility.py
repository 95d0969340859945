"""Can the arms carry the box along the planned post-contact trajectory? Checked before the simulation.

Both palms follow the nominal box (closedloop/carried_path.py: riding the platform from the end of pre-contact
to the end of contact, then the optimised trajectory re-anchored there) at their contact placements, by small
IK steps from the plan's final posture (the branch the controller stays on), every CHECK_STEP_S of
post-contact (at least MIN_POST_SAMPLES intervals over a shorter phase, at most every trajectory row). At each
post-contact sample:

- joint speeds, accelerations and torques of the arms holding the box as planned (robot/holding.py): the box's
  twist and its rate carried to each palm through its Jacobian, tau = RNEA(q, qd, qdd) + J^T [f; m] with [f; m]
  the wrench the palm applies to the box (the artifact's wrench_{arm}_object, turned from O into world axes;
  the box pushes back with -[f; m]), the scenario's gravity (off for gravity-free cases) and the rotor armature;
- speeds against velocity_max_rad_s, torques against effort_max_nm (the robot's, DualArm.limits); positions: IK
  stays within the limits, and a palm it cannot bring onto the box names the joint at its limit (else the arm's
  reach);
- clearances (precontact/collision.py, the box where it is carried): every checked pair not involving the box
  keeps CARRY_CLEARANCE_M (the other arm, the platform, the obstacles), and so does every robot part other
  than the two palm plates against the box they hold.

While the palms ride the box on the platform only reach and clearance are judged: the contact phase's forces
are the controller's squeeze, carried by the platform. The check follows the nominal plan only (a closed loop
re-checks its re-targeted postures itself, closedloop/retarget.py): its speeds and torques are those of the
desired motion, not the simulated one (the controller adds its corrections and the impedance's transients).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.closedloop.carried_path import (
    CARRY_CLEARANCE_M,
    IK_STEP_RAD,
    IK_TOLERANCE,
    carried_box_path,
    contact_placements,
    palms_on_box,
    post_rows,
)
from capturecli.robot.holding import ArmDynamics, BoxMotion, box_motion
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm
from capturecli.robot.redundancy import limit_avoiding_self_motion
from capturecli.scenario.env import object_pose_riding, platform_pose
from capturecli.scenario.motion import Poses
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory
    from capturecli.precontact.collision import SceneChecker
    from capturecli.scenario import Scenario

CHECK_STEP_S = 0.05  # post-contact samples (V-A: 101 over 5 s; the optimised wrenches change over ~0.5 s)
# at least this many intervals over a short post-contact phase, or every row of the trajectory if it has fewer
# (its rows are the samples: 10 ms apart on the shipped scenarios, so a 0.2 s phase gets 21)
MIN_POST_SAMPLES = 100
AT_LIMIT_RAD = 1e-6  # a joint this close to a position limit is at it
ViolationKind = Literal["reach", "position", "speed", "torque", "clearance"]


class Violation(NamedTuple):
    """One limit the carried trajectory breaks: which arm and joint (by name; '' for reach and clearance), the
    first instant t_first_s it is beyond the limit, and the worst: at t_s, value against limit (rad/s, N m; for
    reach and position: the palm's pose error (m and rad) against the IK tolerance; clearance: the distance (m,
    < 0: penetration) against the clearance kept), ratio value / limit (NaN for a clearance)."""

    kind: ViolationKind
    arm: str
    joint: str
    t_first_s: float
    t_s: float
    value: float
    limit: float
    ratio: float
    detail: str = ""

    def describe(self) -> str:
        """One sentence: what, which joint, when, by how much."""
        if self.kind in ("speed", "torque"):
            unit, what = ("rad/s", "speed") if self.kind == "speed" else ("N m", "effort")
            return (f"from t = {self.t_first_s:.2f} s the {self.arm} arm's joint {self.joint} needs more than its "
                    f"{what} limit of {self.limit:.3g} {unit}: up to {self.value:.3g} {unit} ({self.ratio:.2f}x) at "
                    f"t = {self.t_s:.2f} s")
        if self.kind == "clearance":
            return f"from t = {self.t_first_s:.2f} s {self.detail}"
        return f"at t = {self.t_s:.2f} s {self.detail}"


class JointPeak(NamedTuple):
    """A joint's largest ratio to its limit over the samples: name, ratio, when (s) and the value (rad/s, N m)."""

    joint: str
    ratio: float
    t_s: float
    value: float


@dataclass(frozen=True)
class CarriedCheck:
    """What the check found. Post-contact samples t_s (n,), s: q_rad, qd_rad_s, qdd_rad_s2, tau_nm (n, nq) (fewer
    rows if a palm could not follow the box); their ratios to the limits speed_ratio, torque_ratio (n, nq); the
    smallest distances of the checked pairs without the box and of the robot (less its palms) to the box over
    every sample, riding included (m, inf: none within the checker's margins); the violations (first first);
    the check's wall time (s); where each arm's joints sit in q and their names (DualArm.q_slice, joint_names)."""

    t_s: Array
    q_rad: Array
    qd_rad_s: Array
    qdd_rad_s2: Array
    tau_nm: Array
    speed_ratio: Array
    torque_ratio: Array
    min_clearance_m: float
    min_object_clearance_m: float
    violations: list[Violation] = field(default_factory=list)
    wall_s: float = 0.0
    q_slice: dict[str, slice] = field(default_factory=dict)
    joint_names: dict[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def feasible(self) -> bool:
        return not self.violations

    def peak(self, kind: Literal["speed", "torque"], arm: str) -> JointPeak | None:
        """The arm's joint closest to (or furthest beyond) its speed or effort limit."""
        sl = self.q_slice[arm]
        ratio = (self.speed_ratio if kind == "speed" else self.torque_ratio)[:, sl]
        if not ratio.size:
            return None
        k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        value = (self.qd_rad_s if kind == "speed" else self.tau_nm)[k, sl][j]
        return JointPeak(self.joint_names[arm][j], float(ratio[k, j]), float(self.t_s[k]), float(value))

    def summary(self) -> dict[str, Any]:
        """The margins for the simulation log's summary (JSON: None for a distance beyond the checker's range)."""
        def peaks(kind: Literal["speed", "torque"]) -> dict[str, Any]:
            return {a: (p._asdict() if (p := self.peak(kind, a)) is not None else None) for a in ARMS}

        def dist(d: float) -> float | None:
            return d if np.isfinite(d) else None
        return {"feasible": self.feasible, "samples": int(self.t_s.size),
                "peak_torque_ratio": peaks("torque"), "peak_speed_ratio": peaks("speed"),
                "min_clearance_m": dist(self.min_clearance_m),
                "min_object_clearance_m": dist(self.min_object_clearance_m),
                "violations": [v.describe() for v in self.violations], "wall_s": self.wall_s}


def _limit_violations(arm_model: DualArm, kind: Literal["speed", "torque"], ratio: Array, values: Array,
                      limits: Array, t_s: Array) -> list[Violation]:
    """One Violation per joint whose ratio exceeds 1 at some sample."""
    out = []
    for j in np.flatnonzero((ratio > 1.0).any(axis=0)):
        first, worst = int(np.argmax(ratio[:, j] > 1.0)), int(np.argmax(ratio[:, j]))
        arm, i = arm_model.arm_joint(int(j))
        out.append(Violation(kind, arm, arm_model.joint_names[arm][i], float(t_s[first]), float(t_s[worst]),
                             float(abs(values[worst, j])), float(limits[j]), float(ratio[worst, j])))
    return out


def _reach_violation(arm_model: DualArm, arm: str, q_rad: Array, error: float, t_s: float) -> Violation:
    """Why a palm cannot follow the box: a joint at its position limit (named), else out of reach."""
    q = q_rad[arm_model.q_slice[arm]]
    lim = arm_model.arm_limits(arm)
    lo, hi = lim.position_min_rad, lim.position_max_rad
    at = np.flatnonzero((q <= lo + AT_LIMIT_RAD) | (q >= hi - AT_LIMIT_RAD))
    if at.size:
        j = int(at[0])
        name = arm_model.joint_names[arm][j]
        side = "lower" if q[j] <= lo[j] + AT_LIMIT_RAD else "upper"
        return Violation("position", arm, name, t_s, t_s, error, IK_TOLERANCE, error / IK_TOLERANCE,
                         f"the {arm} palm cannot follow the box: joint {name} stops at its {side} position limit "
                         f"{q[j]:.3f} rad (palm pose error {error:.2g} in m and rad)")
    return Violation("reach", arm, "", t_s, t_s, error, IK_TOLERANCE, error / IK_TOLERANCE,
                     f"the {arm} palm cannot follow the box within its reach (palm pose error {error:.2g} in m "
                     "and rad)")


def _clearance_violation(checker: SceneChecker, q: Array, t_s: Array, dist: Array, held: tuple[str, ...]
                         ) -> Violation | None:
    """The first state of (q (n, nq), t_s (n,)) whose smallest distance dist (n,) m is under CARRY_CLEARANCE_M, and
    the pair at the closest one, named (None if no state is that close)."""
    close = np.flatnonzero(dist < CARRY_CLEARANCE_M)
    if not close.size:
        return None
    i = int(np.argmin(dist))
    t_first, t_worst = float(t_s[close[0]]), float(t_s[i])
    hits = sorted((c for c in checker.contacts(q[i], t_worst) if c.distance_m < CARRY_CLEARANCE_M
                   and not ({c.geom_a, c.geom_b} & set(held) and "object" in (c.geom_a, c.geom_b))),
                  key=lambda c: c.distance_m)
    if not hits:  # pragma: no cover - the same pass as dist's
        return None
    c = hits[0]
    arm = next((a for a in ARMS if c.geom_a.startswith(a)), "")
    d = c.distance_m
    gap = f"{d * 1e3:.1f} mm apart" if d >= 0 else f"{-d * 1e3:.1f} mm deep"
    return Violation("clearance", arm, "", t_first, t_worst, d, CARRY_CLEARANCE_M, float("nan"),
                     f"{c.geom_a} and {c.geom_b} come closer than the carried path keeps "
                     f"({CARRY_CLEARANCE_M * 1e3:g} mm): {gap} at t = {t_worst:.2f} s")


def post_step_s(traj: ObjectTrajectory) -> float:
    """The post-contact samples' spacing (s): CHECK_STEP_S, or less on a phase shorter than MIN_POST_SAMPLES of
    them."""
    return min(CHECK_STEP_S, float(traj.t_s[-1] - traj.t_s[0]) / MIN_POST_SAMPLES)


def check_carried_trajectory(s: Scenario, arm_model: DualArm, q_precontact_rad: Array, T_O_pre: dict[str, pin.SE3],
                             traj: ObjectTrajectory, checker: SceneChecker | None = None) -> CarriedCheck:
    """Follow the nominal carried box from the pre-contact posture q_precontact_rad (nq,) with the grasp T_O_pre
    (each palm's pre-contact placement in O) and judge the arms' limits along it (module docstring). Without a
    checker, one is built for the scenario (about 40 ms)."""
    from capturecli.precontact.collision import SceneChecker

    wall0 = time.perf_counter()
    t_c = s.phases.contact_end_s
    step_s = post_step_s(traj)
    path = carried_box_path(s, traj, lambda t: object_pose_riding(s, t), post_step_s=step_s)
    n_ride = sum(1 for t, _ in path if t <= t_c + 1e-9)
    rows = post_rows(traj, step_s)
    if len(path) - n_ride + 1 != rows.size:  # pragma: no cover - carried_box_path's layout
        raise RuntimeError("the carried path's post-contact samples are not the trajectory's rows")
    contact = contact_placements(s, T_O_pre)
    held = tuple(f"{a}_palm_plate" for a in ARMS)
    times = np.array([t for t, _ in path])
    poses = [T for _, T in path]

    def object_poses(t: Array) -> Poses:
        k = np.clip(np.searchsorted(times, np.asarray(t) - 1e-9), 0, times.size - 1)
        return Poses(np.array([poses[i].translation for i in k]), np.array([poses[i].rotation for i in k]))

    checker = checker or SceneChecker(s)
    checker.predict_bodies(object_poses, lambda t: platform_pose(s, t))
    g = np.array([0.0, 0.0, -s.postcontact.gravity_m_s2]) if s.postcontact.gravity else np.zeros(3)
    dyn = ArmDynamics(arm_model, g)
    box = box_motion(traj, rows)
    n, nq = rows.size, arm_model.nq
    out = {k: np.full((n, nq), np.nan) for k in ("q", "qd", "qdd", "tau")}
    violations: list[Violation] = []
    q = np.asarray(q_precontact_rad, dtype=float).copy()
    q_path = np.full((len(path), nq), np.nan)
    done = 0
    ahead = np.zeros(nq)  # where the last sample's joint motion leads by this one (a closer IK seed)
    for i, (t, T_W_O) in enumerate(path):
        step = palms_on_box(s, arm_model, q + ahead, T_W_O, contact, stall_iterations=None)
        if step.arm:
            violations.append(_reach_violation(arm_model, step.arm, step.q_rad, step.error, t))
            break
        q_here = q_path[i] = step.q_rad
        dt = path[i + 1][0] - t if i + 1 < len(path) else 0.0
        # the next seed: a redundant arm's self-motion over the interval, as the controller's (robot/redundancy.py)
        q = limit_avoiding_self_motion(arm_model, q_here, dt)
        k = i - (n_ride - 1)
        if k < 0:
            continue
        r = int(rows[k])
        wrench = {a: getattr(traj, f"wrench_{a}_object")[r] for a in ARMS}
        jm = dyn.holding(q_here, T_W_O, contact, BoxMotion(*(x[k] for x in box)), wrench)
        out["q"][k], out["qd"][k], out["qdd"][k], out["tau"][k] = q_here, jm.qd, jm.qdd, jm.tau
        done = k + 1
        if dt:
            ahead = jm.qd * dt + 0.5 * jm.qdd * dt * dt
            if np.abs(ahead).max() > IK_STEP_RAD:  # near a singularity: small steps from here (the branch)
                ahead = np.zeros(nq)
    followed = int(np.isfinite(q_path[:, 0]).sum())
    dist = checker.closest_holding_m(q_path[:followed], times[:followed], held) if followed else np.full((1, 2), np.inf)
    hit = _clearance_violation(checker, q_path[:followed], times[:followed], dist.min(axis=1), held) \
        if followed else None
    if hit is not None:
        violations.append(hit)
    d_free_min, d_object_min = (float(x) for x in dist.min(axis=0))
    t_s = traj.t_s[rows[:done]]
    qd_all, tau_all = out["qd"][:done], out["tau"][:done]
    v_max = arm_model.limits.velocity_max_rad_s
    tau_max = arm_model.limits.effort_max_nm
    speed_ratio, torque_ratio = np.abs(qd_all) / v_max, np.abs(tau_all) / tau_max
    violations += _limit_violations(arm_model, "speed", speed_ratio, qd_all, v_max, t_s)
    violations += _limit_violations(arm_model, "torque", torque_ratio, tau_all, tau_max, t_s)
    violations.sort(key=lambda v: (v.t_first_s, -np.nan_to_num(v.ratio)))
    return CarriedCheck(t_s, out["q"][:done], qd_all, out["qdd"][:done], tau_all, speed_ratio, torque_ratio,
                        d_free_min, d_object_min, violations, time.perf_counter() - wall0, dict(arm_model.q_slice),
                        dict(arm_model.joint_names))


_ADVICE = {
    "torque": "lighten the load or slow the post-contact motion (a longer phase or a nearer goal)",
    "speed": "slow the post-contact motion (a later phases.postcontact_end_s or a nearer goal)",
    "position": "move the goal or the capture within the joints' ranges (the robot's limits, postcontact.goal)",
    "reach": "move the goal or the capture within the arms' reach",
    "clearance": "move the goal, the capture or the obstacles",
}


def infeasible_message(check: CarriedCheck, contact_end_s: float, source: str = "") -> str:
    """The refusal's paragraph: the first violation, up to three more, what was checked and what to change
    (a lost reach is the cause of what precedes it: its advice wins). contact_end_s: the end of the ride on the
    platform (s); source: the artifact checked, named in the paragraph."""
    first, more = check.violations[0], check.violations[1:]
    tail = ""
    if more:
        tail = " Also: " + "; ".join(v.describe() for v in more[:3]) + ("; ..." if len(more) > 3 else "") + "."
    where = ("while riding the box on the platform" if first.t_first_s <= contact_end_s + 1e-9
             else "along the post-contact trajectory")
    of = f" of {source}" if source else ""
    advice = _ADVICE["reach" if any(v.kind == "reach" for v in check.violations) else first.kind]
    return (f"the arms cannot hold the box {where}: {first.describe()}.{tail} Checked before the simulation on "
            f"the nominal motion{of} (both palms following the planned box by IK, joint torques by inverse "
            f"dynamics with the planned palm wrenches); {advice}.")
