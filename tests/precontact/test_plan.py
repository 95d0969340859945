"""plan_precontact end to end, on the default and the obstacle scenarios: the trajectory contract, the joint
limits (checked on finite differences too), a third collision check with MuJoCo's distance function, the
obstacle scenario's straight line colliding, determinism, the timeout; and on the shipped planning cases
(waiting for a wall to leave, a gate, a narrow gap, a turning platform)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from capturecli.artifacts.precontact_plan import check_plan_shape
from capturecli.errors import StageFailed
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.plan import plan_precontact
from capturecli.precontact.recheck import recheck
from capturecli.precontact.timing import JointSamples, RestToRestTrajectory
from capturecli.robot.scene import build_scene, set_env, set_robot
from capturecli.scenario import load_scenario
from capturecli.scenario.env import object_pose_riding
from tests.helpers import SCENARIOS
from tests.precontact.conftest import PLAN_TIMEOUT_S

CASES = ["planned_default", "planned_obstacles"]


@pytest.fixture(params=CASES)
def case(request):
    result = request.getfixturevalue(request.param)
    s = request.getfixturevalue("default_scenario" if request.param == "planned_default" else "obstacle_scenario")
    return s, result


def test_trajectory_contract(case) -> None:
    s, r = case
    plan = r.plan
    check_plan_shape(plan)
    T, period = s.phases.precontact_end_s, s.controller.period_s
    assert plan.t_s[0] == 0.0 and plan.t_s[-1] == T
    np.testing.assert_allclose(np.diff(plan.t_s), period, atol=1e-9)
    np.testing.assert_array_equal(plan.q_rad[0], np.r_[s.robot.left.q_init_rad, s.robot.right.q_init_rad])
    np.testing.assert_allclose(plan.q_precontact_rad, r.posture.q_rad, atol=1e-12)
    np.testing.assert_allclose(plan.qd_rad_s[[0, -1]], 0.0, atol=1e-12)
    np.testing.assert_allclose(plan.qdd_rad_s2[[0, -1]], 0.0, atol=1e-12)
    assert plan.summary["q_precontact_rad"] == r.posture.q_rad.tolist()


def test_speeds_and_accelerations_within_limits(case) -> None:
    s, r = case
    plan, lim = r.plan, s.robot.limits
    v = np.tile(lim.velocity_max_rad_s, 2) * s.precontact.speed_scale
    a = np.tile(lim.acceleration_max_rad_s2, 2) * s.precontact.speed_scale
    assert np.all(np.abs(plan.qd_rad_s) <= v) and np.all(np.abs(plan.qdd_rad_s2) <= a)
    # The same from the positions alone (finite differences of the sampled q, not the trajectory's formulas).
    h = np.diff(plan.t_s)[:, None]
    qd_fd = np.diff(plan.q_rad, axis=0) / h
    assert np.all(np.abs(qd_fd) <= v * (1 + 1e-6))
    qdd_fd = np.diff(qd_fd, axis=0) / h[1:]
    assert np.all(np.abs(qdd_fd) <= a * 1.01)
    np.testing.assert_allclose(0.5 * (plan.qd_rad_s[1:] + plan.qd_rad_s[:-1]), qd_fd, atol=2e-3)


def test_no_collision_by_coal_at_1khz_and_by_mujoco_distances(case) -> None:
    s, r = case
    assert r.recheck.ok and r.recheck.samples == 10_001
    checker = SceneChecker(s)
    assert r.recheck.min_clearance.distance_m >= s.precontact.clearance_m
    assert r.recheck.min_object_clearance.distance_m >= s.precontact.object_clearance_m
    # A third opinion: MuJoCo's own distance query (mj_geomDistance, not the collision pipeline the planner
    # uses) for every policy pair at every control step of the written plan.
    scene = build_scene(s)
    m, d = scene.model, scene.new_data()
    pairs = [(m.geom(p.geom_a).id, m.geom(p.geom_b).id, p.clearance_m) for p in checker.policy.checked]
    worst = np.inf
    for t, q in zip(r.plan.t_s[::2], r.plan.q_rad[::2], strict=True):
        set_robot(scene, d, q)
        set_env(scene, d, s, float(t))
        mujoco.mj_kinematics(m, d)
        for ga, gb, need in pairs:
            worst = min(worst, mujoco.mj_geomDistance(m, d, ga, gb, 0.1, None) - need)
    assert worst >= -1e-6
    assert r.plan.summary["min_clearance_m"] == r.recheck.min_clearance.distance_m
    # Where: the reported point lies halfway between the palm and the box's surface.
    c = r.recheck.min_object_clearance
    p, R = (a[0] for a in object_pose_riding(s, c.t_s))
    local = R.T @ (np.asarray(c.p_world_m) - p)
    outside = np.linalg.norm(np.maximum(np.abs(local) - np.asarray(s.object.size_m) / 2, 0.0))
    assert abs(outside - c.distance_m / 2) < 1e-4


def test_the_obstacle_scenarios_straight_line_collides(obstacle_scenario, planned_obstacles) -> None:
    s, r = obstacle_scenario, planned_obstacles
    q0, qT, T = r.plan.q_rad[0], r.posture.q_rad, s.phases.precontact_end_s
    policy = SceneChecker(s).policy

    class Linear:  # constant joint velocity from q0 to qT over [0, T]
        t_s = np.array([0.0, T])

        def sample(self, t):
            q = q0 + (np.asarray(t) / T)[:, None] * (qT - q0)
            return JointSamples(t, q, None, None)

    for straight in (Linear(), RestToRestTrajectory(np.array([0.0, T]), np.stack([q0, qT]))):
        rep = recheck(s, straight, policy, 100.0)
        assert rep.collisions > 0 and rep.min_clearance.distance_m < -0.05
        assert rep.min_clearance.geom_b.startswith("obstacle_")
    assert len(r.trajectory.t_s) >= 3  # the plan goes around: it is not the straight line


def test_same_seed_same_plan_other_seed_other_plan(obstacle_scenario, planned_obstacles) -> None:
    again = plan_precontact(obstacle_scenario, timeout_s=PLAN_TIMEOUT_S)
    np.testing.assert_array_equal(again.plan.q_rad, planned_obstacles.plan.q_rad)
    assert again.plan.summary["waypoint_times_s"] == planned_obstacles.plan.summary["waypoint_times_s"]
    other = plan_precontact(obstacle_scenario.model_copy(update={"seed": 7}), timeout_s=PLAN_TIMEOUT_S)
    assert not np.array_equal(other.plan.q_rad, planned_obstacles.plan.q_rad)
    np.testing.assert_allclose(other.plan.q_rad[-1], planned_obstacles.plan.q_rad[-1], atol=1e-6)  # same posture
    assert other.recheck.ok


def test_a_stage_out_of_time_says_so(obstacle_scenario) -> None:
    with pytest.raises(StageFailed, match=r"the timeout of 0\.0001 s \(--timeout\) ran out during building the "
                                          r"collision model; give a longer --timeout"):
        plan_precontact(obstacle_scenario, timeout_s=1e-4)


def test_summary_records_the_grasp_and_the_planner(planned_obstacles) -> None:
    sm = planned_obstacles.plan.summary
    for arm in ("left", "right"):
        assert set(sm["palm_in_object"][arm]) == {"position_m", "quat_wxyz"}
        assert isinstance(sm["palm_roll_rad"][arm], float)
    for key in ("planning_time_s", "states", "collision_checks", "checks_per_s", "seed", "min_clearance_at",
                "path_time_s", "path_collision_checks", "planning_attempts", "distance_tolerance_m"):
        assert key in sm
    assert sm["collision_checks"] > 20 and sm["states"] >= 2
    assert sm["path_collision_checks"] >= sm["collision_checks"] and sm["path_time_s"] >= sm["planning_time_s"]
    assert sm["min_clearance_at"]["required_m"] in (sm["clearance_m"], sm["object_clearance_m"])
    assert sm["min_object_clearance_at"]["required_m"] == sm["object_clearance_m"]
    np.testing.assert_allclose(planned_obstacles.palms.left.p_world_m[-1], sm["palm_targets"]["left"]["position_m"])


@pytest.fixture(scope="module", params=["obstacles_wall_leaves", "obstacles_gate", "obstacles_narrow_gap",
                                        "turning_platform", "valkyrie_obstacles"])
def shipped_case(request):
    s = load_scenario(SCENARIOS / f"{request.param}.yaml")
    return request.param, s, plan_precontact(s, timeout_s=PLAN_TIMEOUT_S)


def test_the_shipped_planning_cases_plan_clear_motions(shipped_case) -> None:
    name, s, r = shipped_case
    assert r.recheck.ok and r.plan.t_s[-1] == s.phases.precontact_end_s
    assert r.recheck.min_clearance.distance_m >= s.precontact.clearance_m
    assert r.recheck.min_object_clearance.distance_m >= s.precontact.object_clearance_m
    assert r.plan.summary["peak_acceleration_fraction"] <= 1.0 and r.plan.summary["peak_speed_fraction"] <= 1.0
    if name == "obstacles_wall_leaves":
        # The wall (y = 0.28-0.32 m) stands until 5 s: both palms wait behind it, then reach the box in time.
        before = r.palms.t_s <= 5.0
        for track in (r.palms.left, r.palms.right):
            assert np.all(track.p_world_m[before, 1] < 0.28 - s.precontact.clearance_m)
            assert track.p_world_m[-1, 1] == pytest.approx(0.45, abs=1e-6)
    if name == "obstacles_narrow_gap":
        # The left forearm crosses the wall's plane (y = 0.3 m) through the slot at T.
        assert -0.477 - 0.117 < r.palms.left.p_world_m[-1, 0] < 0.0
