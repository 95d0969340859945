"""Re-planning the rest of the pre-contact motion (closedloop/replan.py) with the real planner and checker,
and the carry check of a posture (closedloop/carried_path.py)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from capturecli.closedloop.carried_path import carry_problem
from capturecli.closedloop.precontact_motion import PrecontactMotion
from capturecli.closedloop.replan import replan_tail
from capturecli.precontact.collision import SceneChecker
from capturecli.robot.grasp import palm_in_world
from capturecli.robot.ik import solve_palm_ik
from capturecli.robot.model import load_dual_arm, palm_placement
from capturecli.scenario.env import object_pose_riding
from tests.contact.inputs import joint_plan, precontact_posture


@pytest.fixture(scope="module")
def setting(default_scenario):
    s = default_scenario
    q_T = precontact_posture(s)
    arms = load_dual_arm(s.robot)
    p, R = (a[0] for a in object_pose_riding(s, s.phases.precontact_end_s))
    moved = pin.SE3(R, p + np.array([0.0, 0.05, 0.0]))  # the box 5 cm from where the plan expects it
    q_goal = q_T.copy()
    for arm in ("left", "right"):
        r = solve_palm_ik(arms, arm, palm_in_world(s, arm, moved, s.contact.standoff_m), q_goal, s.robot.limits)
        assert r.converged
        q_goal = r.q_rad
    return s, arms, joint_plan(s, q_T), q_goal


def test_a_replanned_tail_is_smooth_collision_free_and_within_the_limits(setting) -> None:
    s, _, plan, q_goal = setting
    motion = PrecontactMotion(plan)
    checker = SceneChecker(s)
    row0 = 300  # t = 3 s: the plan is moving there, so the fade has a velocity to carry
    before = motion.at(np.array([row0]))
    assert np.abs(before.qd_rad_s).max() > 0.05
    r = replan_tail(s, checker, motion, row0, q_goal, max_checks=50_000, max_motions=50_000, seed=0)
    assert r.tail is not None, r.reason
    assert r.checks > 0
    motion.tails.append(r.tail)
    after = motion.at(np.array([row0]))
    for a, b in zip(before, after, strict=True):
        assert b == pytest.approx(a, abs=1e-9)
    end = motion.at(np.array([plan.t_s.size - 1]))
    assert end.q_rad[0] == pytest.approx(q_goal, abs=1e-9)
    assert np.abs(end.qd_rad_s).max() < 1e-9
    t = np.linspace(plan.t_s[row0], s.phases.precontact_end_s, 2001)
    cmd = motion.sample(t)
    lim = s.robot.limits
    assert (np.abs(cmd.qd_rad_s) <= np.tile(lim.velocity_max_rad_s, 2) + 1e-9).all()
    assert (np.abs(cmd.qdd_rad_s2) <= np.tile(lim.acceleration_max_rad_s2, 2) + 1e-9).all()
    assert checker.first_collision(cmd.q_rad, t) == -1


def test_a_replan_from_a_colliding_start_is_refused(setting) -> None:
    s, _, plan, q_goal = setting
    motion = PrecontactMotion(plan)
    checker = SceneChecker(s)
    box = pin.SE3(*(a[0] for a in reversed(object_pose_riding(s, 0.0))))
    # the arms' start moved into the box: the left palm at the box's centre
    q_in = solve_palm_ik(load_dual_arm(s.robot), "left", box, plan.q_rad[0], s.robot.limits).q_rad
    plan.q_rad[0] = q_in
    r = replan_tail(s, checker, motion, 0, q_goal, max_checks=1000, max_motions=1000, seed=0)
    plan.q_rad[0] = np.r_[s.robot.left.q_init_rad, s.robot.right.q_init_rad]
    assert r.tail is None and "collision" in r.reason


def test_a_replan_to_a_colliding_posture_is_refused_at_once(setting) -> None:
    s, _, plan, q_goal = setting
    checker = SceneChecker(s)
    r = replan_tail(s, checker, PrecontactMotion(plan), 300, _inside(s),
                    max_checks=50_000, max_motions=50_000, seed=0)
    assert r.tail is None and "new posture is in collision" in r.reason and r.wall_s < 5.0


def _inside(s):  # noqa: ANN001, ANN202 - a posture with the left palm at the box's centre at T
    p, R = (a[0] for a in object_pose_riding(s, s.phases.precontact_end_s))
    q = precontact_posture(s)
    return solve_palm_ik(load_dual_arm(s.robot), "left", pin.SE3(R, p), q, s.robot.limits).q_rad


def test_the_carry_check_follows_a_reachable_path_and_refuses_an_unreachable_one(setting) -> None:
    s, arms, _, _ = setting
    q_T = precontact_posture(s)
    T = s.phases.precontact_end_s
    p, R = (a[0] for a in object_pose_riding(s, T))
    T_W_O = pin.SE3(R, p)
    data = arms.new_data()
    grasp = {a: T_W_O.inverse() * palm_placement(arms, data, q_T, a) for a in ("left", "right")}
    t_c = s.phases.contact_end_s
    ride = [(float(t), pin.SE3(*(a[0] for a in reversed(object_pose_riding(s, t)))))
            for t in np.arange(T, t_c + 1e-9, 0.5)]
    p_c, R_c = ride[-1][1].translation, ride[-1][1].rotation
    lift = ride + [(t_c + 0.25 * k, pin.SE3(R_c, p_c + np.array([0.0, 0.0, 0.01 * k]))) for k in range(1, 21)]
    assert carry_problem(s, arms, q_T, grasp, lift) == ""
    assert carry_problem(s, arms, q_T, grasp, lift, SceneChecker(s)) == ""  # clear of the platform and each other
    low = lift + [(t_c + 5.5, pin.SE3(R_c, p_c + np.array([0.0, 0.0, -0.35])))]  # down through the platform
    assert "platform" in carry_problem(s, arms, q_T, grasp, low, SceneChecker(s))
    too_high = lift + [(t_c + 5.5, pin.SE3(R_c, p_c + np.array([0.0, 0.0, 1.5])))]
    why = carry_problem(s, arms, q_T, grasp, too_high)
    assert "cannot follow" in why and "t = 20.50 s" in why
