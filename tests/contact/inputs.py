"""Inputs the contact stage reads, built directly for tests (the plan-precontact and optimise-postcontact
stages write the real ones): a plan that ends at the pre-contact posture, and a post-contact trajectory
that lifts the box smoothly with wrenches consistent with its dynamics (eq 16)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory, PostcontactTrajectory
from capturecli.artifacts.precontact_plan import PrecontactPlan
from capturecli.interpolation import quintic_blend, quintic_ramp
from capturecli.robot.grasp import contact_frame, palm_in_world
from capturecli.robot.ik import solve_palm_ik
from capturecli.robot.model import load_dual_arm
from capturecli.scenario import Scenario
from capturecli.scenario.env import object_pose_riding, object_twist_riding
from capturecli.spatial import Array

G = 9.81
# IK seeds with the elbows up, clear of the platform as it passes under the arms (upper arms and forearms
# >= 0.18 m from it from 10 s to 20 s in the default scenario); found by a search over seeds.
ELBOW_UP_SEED = np.array([-1.43, -1.98, -1.97, -2.33, 0.14, 1.57, 1.86, -1.05, 1.79, -0.74, 0.28, 1.57])


def precontact_posture(s: Scenario) -> Array:
    """Both palms `standoff_m` off their faces of the box where it rides at the end of pre-contact."""
    arms = load_dual_arm(s.robot)
    p, R = (a[0] for a in object_pose_riding(s, s.phases.precontact_end_s))
    q = ELBOW_UP_SEED.copy()
    for arm in ("left", "right"):
        r = solve_palm_ik(arms, arm, palm_in_world(s, arm, pin.SE3(R, p), s.contact.standoff_m), q,
                          arms.arm_limits(arm))
        assert r.converged, f"IK to the pre-contact posture failed for the {arm} arm"
        q = r.q_rad
    return q


def joint_plan(s: Scenario, q_end: Array, *, hold_from_s: float | None = None) -> PrecontactPlan:
    """A plan on the control grid from q_init at t = 0 to q_end at the end of pre-contact (a fifth-order
    blend in joint space; hold_from_s: already at q_end from then on, for tests that start late)."""
    T, dt = s.phases.precontact_end_s, s.controller.period_s
    t = np.arange(int(round(T / dt)) + 1) * dt
    q0 = s.robot.q_init_rad
    t_start = 0.0 if hold_from_s is None else 0.0
    t_stop = T if hold_from_s is None else hold_from_s
    b = quintic_blend((t - t_start) / (t_stop - t_start))
    q = q0 + np.outer(b, q_end - q0)
    qd = np.gradient(q, dt, axis=0)
    return PrecontactPlan(t, q, qd, np.gradient(qd, dt, axis=0), {})


def _quintic_coefficients(p0: float, v0: float, p1: float, v1: float, T: float) -> Array:
    """c0..c5 of p(tau) with p, p', p'' = (p0, v0, 0) at 0 and (p1, v1, 0) at T."""
    A = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 2, 0, 0, 0],
                  [1, T, T**2, T**3, T**4, T**5], [0, 1, 2 * T, 3 * T**2, 4 * T**3, 5 * T**4],
                  [0, 0, 2, 6 * T, 12 * T**2, 20 * T**3]], dtype=float)
    return np.linalg.solve(A, [p0, v0, 0.0, p1, v1, 0.0])


def lift_trajectory(s: Scenario, squeeze_n: float = 65.0, n: int | None = None) -> PostcontactTrajectory:
    """The box, taken from the platform at the end of contact with the platform's velocity, brought to rest
    at the goal (frame P) by fifth-order polynomials in each coordinate, no rotation. Each palm pushes
    `squeeze_n` along its normal and carries half of m (a - g); the pair is then consistent with eq 16."""
    ph = s.phases
    D = ph.postcontact_duration_s
    n = n or int(round(D / s.controller.period_s)) + 1
    tau = np.linspace(0.0, D, n)
    v0 = object_twist_riding(s, ph.contact_end_s)[0][0]
    goal = np.asarray(s.postcontact.goal.position_m)
    x, xd, xdd = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6))
    for i in range(3):
        c = _quintic_coefficients(0.0, v0[i], goal[i], 0.0, D)
        x[:, i] = np.polyval(c[::-1], tau)
        xd[:, i] = np.polyval(np.polyder(c[::-1]), tau)
        xdd[:, i] = np.polyval(np.polyder(c[::-1], 2), tau)
    m = s.object.mass_kg
    g = np.array([0.0, 0.0, -G]) if s.postcontact.gravity else np.zeros(3)
    share = 0.5 * m * (xdd[:, :3] - g)  # each palm's share of the net force, world = O axes (no rotation)
    wrenches = {}
    for arm in ("left", "right"):
        normal = contact_frame(s, arm).normal_in
        f = share + squeeze_n * normal
        wrenches[arm] = np.column_stack([f, np.zeros((n, 3))])
    traj = ObjectTrajectory(ph.contact_end_s + tau, x, xd, xdd, wrenches["left"], wrenches["right"],
                            wrenches["left"], wrenches["right"])
    t_sq = np.linspace(ph.precontact_end_s, ph.contact_end_s, 501)
    t0 = ph.precontact_end_s + s.controller.approach_duration_s
    squeeze = quintic_ramp(t_sq, t0, t0 + s.controller.force_ramp_duration_s, 0.0, squeeze_n)
    p_P = object_pose_riding(s, ph.contact_end_s)[0][0]
    summary = {"method": "test-lift", "frame_P_origin_world_m": p_P.tolist(), "squeeze_force_n": squeeze_n}
    return PostcontactTrajectory(traj, traj, t_sq, squeeze, summary)


def naive_trajectory(s: Scenario, squeeze_n: float = 65.0) -> PostcontactTrajectory:
    """The paper's naive baseline, built directly: the pose interpolated linearly from the start to the goal,
    ignoring the box's velocity at the end of contact (so the palms must stop it at once); wrenches: the
    squeeze plus each palm's half of the weight (what the interpolation implies between its ends)."""
    opt = lift_trajectory(s, squeeze_n)
    tr = opt.trajectory
    tau = tr.t_s - tr.t_s[0]
    goal = np.asarray(s.postcontact.goal.position_m)
    x, xd = np.zeros_like(tr.x), np.zeros_like(tr.x)
    x[:, :3] = np.outer(tau / tau[-1], goal)
    xd[:, :3] = goal / tau[-1]
    g = np.array([0.0, 0.0, -G]) if s.postcontact.gravity else np.zeros(3)
    w = {}
    for arm in ("left", "right"):
        f = np.tile(-0.5 * s.object.mass_kg * g, (tau.size, 1)) + squeeze_n * contact_frame(s, arm).normal_in
        w[arm] = np.column_stack([f, np.zeros((tau.size, 3))])
    naive = ObjectTrajectory(tr.t_s, x, xd, np.zeros_like(x), w["left"], w["right"], w["left"], w["right"])
    return PostcontactTrajectory(naive, naive, opt.squeeze_t_s, opt.squeeze_force_n, {**opt.summary,
                                                                                       "method": "test-naive"})
