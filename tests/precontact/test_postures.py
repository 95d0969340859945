"""Pre-contact postures: the palms exactly at their targets facing the contact normals, within the joint
limits, clear at T, the free roll spent so that wrist 3 does not move; unreachable or blocked goals fail
with the arm, the distance or the colliding pair."""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pinocchio as pin
import pytest
import yaml

from capturecli.errors import StageFailed
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.postures import closest_turn, object_placement_at, precontact_posture, reach_bound_m
from capturecli.precontact.recheck import CoalScene
from capturecli.robot.grasp import contact_frame, palm_in_world
from capturecli.robot.model import load_dual_arm, palm_placement
from capturecli.robot.scene import build_scene
from capturecli.scenario import load_scenario, scenario_from_text
from tests.helpers import SCENARIOS
from tests.precontact.helpers import GOAL_BLOCKER, with_obstacles


@pytest.fixture(scope="module")
def posture(default_scenario):
    checker = SceneChecker(default_scenario)
    return precontact_posture(default_scenario, load_dual_arm(default_scenario.robot), checker), checker


def test_palms_reach_their_targets_facing_the_normals(default_scenario, posture) -> None:
    s, (p, _) = default_scenario, posture
    arms = load_dual_arm(s.robot)
    T = s.phases.precontact_end_s
    T_w_o = object_placement_at(s, T)
    np.testing.assert_allclose(T_w_o.translation, [-0.5 + 0.04 * T, 0.45, 0.6], atol=1e-12)
    for arm in ("left", "right"):
        reached = palm_placement(arms, arms.new_data(), p.q_rad, arm)
        target = palm_in_world(s, arm, T_w_o, s.contact.standoff_m, p.grasps[arm].roll_rad)
        assert np.linalg.norm(pin.log6(reached.inverse() * target).vector) < 1e-8
        c = contact_frame(s, arm)
        np.testing.assert_allclose(reached.rotation[:, 2], T_w_o.rotation @ c.normal_in, atol=1e-8)
        gap = np.dot(T_w_o.act(c.point_m) - reached.translation, T_w_o.rotation @ c.normal_in)
        assert abs(gap - s.contact.standoff_m) < 1e-8
        assert np.allclose(p.grasps[arm].T_object_palm.translation, c.point_m - s.contact.standoff_m * c.normal_in)


def test_posture_is_within_limits_clear_and_keeps_wrist_3(default_scenario, posture) -> None:
    s, (p, checker) = default_scenario, posture
    lim = s.robot.limits
    assert np.all(p.q_rad >= np.tile(lim.position_min_rad, 2)) and np.all(p.q_rad <= np.tile(lim.position_max_rad, 2))
    T = s.phases.precontact_end_s
    assert checker.is_clear(p.q_rad, T)
    need = np.array([c.clearance_m for c in checker.policy.checked])
    assert np.all(CoalScene(s, checker.policy).pair_distances(p.q_rad, T) >= need)
    q0 = np.r_[s.robot.left.q_init_rad, s.robot.right.q_init_rad]
    # The roll about the palm normal is a wrist-3 rotation: the closest posture leaves wrist 3 where it was.
    assert abs(p.q_rad[5] - q0[5]) < 1e-3 and abs(p.q_rad[11] - q0[11]) < 1e-3


def test_closest_turn_moves_by_whole_turns_towards_the_reference() -> None:
    lo, hi = np.full(3, -2 * np.pi), np.full(3, 2 * np.pi)
    q = np.array([3.0, -3.0, 6.0])
    out = closest_turn(q, np.array([-3.0, 3.0, 0.0]), lo, hi)
    np.testing.assert_allclose(out, [3.0 - 2 * np.pi, -3.0 + 2 * np.pi, 6.0 - 2 * np.pi])
    # never leaves the limits
    np.testing.assert_allclose(closest_turn(np.array([1.0]), np.array([9.0]), lo[:1], np.array([3.0])), [1.0])


def test_out_of_reach_names_the_arm_and_the_distance() -> None:
    s = load_scenario(SCENARIOS / "paper_fig8_f30_s1.yaml")  # the box is 5 m away at T: an optimisation study
    arms = load_dual_arm(s.robot)
    with pytest.raises(StageFailed) as err:
        precontact_posture(s, arms, SceneChecker(s))
    found = re.search(r"the left arm cannot reach its pre-contact posture at T = 10 s: its palm target .* is "
                      r"(\d+\.\d\d) m from the shoulder, beyond the arm's reach of (\d+\.\d\d) m", err.value.message)
    assert found, err.value.message
    # The distance, measured independently: MuJoCo's shoulder-pan anchor to the palm target.
    scene = build_scene(s)
    d = scene.new_data()
    mujoco.mj_kinematics(scene.model, d)
    shoulder = d.xanchor[scene.model.joint("left_shoulder_pan").id]
    target = palm_in_world(s, "left", object_placement_at(s, 10.0), s.contact.standoff_m).translation
    assert float(found.group(1)) == pytest.approx(np.linalg.norm(target - shoulder), abs=0.006)
    assert float(found.group(2)) == pytest.approx(reach_bound_m(arms, "left"), abs=0.006)
    assert reach_bound_m(arms, "left") > 0.85 + 0.0375 + 0.01  # the UR5's reach plus the palm, at least


def test_an_obstacle_on_the_goal_posture_fails_naming_it(default_scenario) -> None:
    s = with_obstacles(default_scenario, GOAL_BLOCKER)
    with pytest.raises(StageFailed, match=r"every pre-contact posture is in collision at T = 10 s .* "
                                          r"obstacle_goal_blocker"):
        precontact_posture(s, load_dual_arm(s.robot), SceneChecker(s))


def test_a_target_within_the_bound_but_out_of_ik_reach_says_how_far_in_units(default_scenario) -> None:
    """The box 1.06 m further left: the left palm's target is 1.15 m from the shoulder, within the reach
    bound (1.29 m) but beyond what the arm reaches; the message gives the closest IK pose's errors in m and rad."""
    data = default_scenario.model_dump(mode="json")
    for body in (data["object"]["pose"], data["platform"]["motion"]["pose"]):
        body["position_m"][0] -= 1.233
    s = scenario_from_text(yaml.safe_dump(data), "<far box>")
    with pytest.raises(StageFailed) as err:
        precontact_posture(s, load_dual_arm(s.robot), SceneChecker(s))
    found = re.search(r"the left arm cannot reach .* is (\d\.\d\d) m from the shoulder \(reach 1\.29 m\) but no IK "
                      r"solution within the joint limits reaches it; the closest IK solution leaves the palm "
                      r"(\d+\.\d+) m and (\d+\.\d+) rad from it", err.value.message)
    assert found, err.value.message
    assert float(found.group(1)) == pytest.approx(1.15, abs=0.01)
    assert 0.05 < float(found.group(2)) < 0.5 and float(found.group(3)) < np.pi


def test_a_callers_check_refuses_postures_nearest_first_and_bounds_the_search(default_scenario) -> None:
    """The search gives the first collision-free posture the caller's check accepts, and with max_refused stops
    after that many refusals (a closed-loop re-target's time bound)."""
    s = default_scenario
    arms, checker = load_dual_arm(s.robot), SceneChecker(s)
    asked: list[np.ndarray] = []

    def third(q, grasps) -> bool:  # noqa: ANN001
        asked.append(q.copy())
        return len(asked) == 3

    posture = precontact_posture(s, arms, checker, accept=third)
    np.testing.assert_array_equal(posture.q_rad, asked[2])
    assert len({a.tobytes() for a in asked}) == 3  # three different postures were asked about
    asked.clear()

    def never(q, grasps) -> bool:  # noqa: ANN001
        asked.append(q.copy())
        return False

    with pytest.raises(StageFailed, match=r"none of the 2 collision-free pre-contact postures nearest the current one"):
        precontact_posture(s, arms, checker, accept=never, max_refused=2)
    assert len(asked) == 2
