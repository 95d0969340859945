"""The carried-trajectory check (contact/arm_feasibility.py): its joint speeds and accelerations against finite
differences of its own IK path, and the refusal of a carry beyond the arms (exit 3, the joint named) through the
CLI (its torques are checked against MuJoCo in tests/robot/test_holding.py)."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

from capturecli.artifacts import POSTCONTACT_TRAJECTORY, PRECONTACT_PLAN, ArtifactWriter
from capturecli.artifacts.postcontact_trajectory import write_trajectory_channels
from capturecli.artifacts.precontact_plan import write_plan_channels
from capturecli.contact.arm_feasibility import check_carried_trajectory, infeasible_message
from capturecli.contact.references import grasp_from_posture
from capturecli.precontact.collision import SceneChecker
from capturecli.robot import ur5
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import load_dual_arm
from capturecli.robot.scene import build_scene, set_robot
from capturecli.scenario import load_scenario
from capturecli.scenario.env import object_pose_riding, platform_pose
from capturecli.scenario.motion import Poses
from tests.contact.inputs import joint_plan, lift_trajectory, precontact_posture
from tests.helpers import DEFAULT_SCENARIO, run_cli, with_sections


@pytest.fixture(scope="module")
def lifted(default_scenario):  # type: ignore[no-untyped-def]
    s = default_scenario
    arm_model = load_dual_arm(s.robot)
    q_pre = precontact_posture(s)
    grasp = grasp_from_posture(s, arm_model, q_pre)
    return check_carried_trajectory(s, arm_model, q_pre, grasp.T_O_pre, lift_trajectory(s).trajectory)


def test_the_default_lift_is_within_the_arms_and_its_speeds_are_its_path_rates(lifted) -> None:
    """The V-A lift passes with margins; the joint speeds (J^-1 of the palm twists) are the central differences
    of the IK path the check follows (0.05 s apart: the difference's own error is ~1e-4 rad/s there)."""
    c = lifted
    assert c.feasible and c.t_s.size == 101 and np.isfinite(c.tau_nm).all()
    assert 0.1 < c.torque_ratio.max() < 0.6 and c.speed_ratio.max() < 0.2
    fd = (c.q_rad[2:] - c.q_rad[:-2]) / (c.t_s[2:] - c.t_s[:-2])[:, None]
    assert np.abs(fd - c.qd_rad_s[1:-1]).max() < 2e-3
    fd2 = (c.qd_rad_s[2:] - c.qd_rad_s[:-2]) / (c.t_s[2:] - c.t_s[:-2])[:, None]
    assert np.abs(fd2 - c.qdd_rad_s2[1:-1]).max() < 2e-2
    summary = c.summary()
    peak = summary["peak_torque_ratio"]["left"]
    assert peak["ratio"] == pytest.approx(c.torque_ratio[:, :6].max()) and peak["joint"].startswith("left_")
    assert summary["min_object_clearance_m"] is None or summary["min_object_clearance_m"] > 0.005


def test_a_joint_range_the_carry_needs_is_named(default_scenario, lifted) -> None:
    """The joint that turns most while the box is lifted gets a range that ends halfway: the palm cannot follow,
    and the refusal names that joint at its limit, while it is there."""
    s, c = default_scenario, lifted
    dq = c.q_rad[-1] - c.q_rad[0]
    j = int(np.argmax(np.abs(dq)))
    arm, i = ARMS[j // 6], j % 6
    limits = s.robot.limits.model_dump(mode="json")
    side = "position_max_rad" if dq[j] > 0 else "position_min_rad"
    limits[side][i] = float(c.q_rad[0, j] + 0.5 * dq[j])
    narrow = with_sections(s, robot={**s.robot.model_dump(mode="json"), "limits": limits})
    arm_model = load_dual_arm(narrow.robot)
    q_pre = precontact_posture(s)
    check = check_carried_trajectory(narrow, arm_model, q_pre, grasp_from_posture(s, arm_model, q_pre).T_O_pre,
                                     lift_trajectory(narrow).trajectory)
    v = check.violations[0]
    assert (v.kind, v.joint) == ("position", f"{arm}_{ur5.JOINT_NAMES[i]}") and not check.feasible
    assert c.t_s[0] < v.t_s < c.t_s[-1] and check.t_s[-1] < v.t_s  # stopped where the palm could not follow
    assert f"joint {v.joint} stops at its" in infeasible_message(check, s.phases.contact_end_s)


def test_the_palms_may_touch_the_box_they_hold_nothing_else_may(default_scenario, lifted) -> None:
    """At the start of post-contact the palm plates touch the box (distance 0), the force sensors behind them are
    the plate's thickness away; the box moved onto the left forearm is a robot-object collision."""
    s, c = default_scenario, lifted
    checker = SceneChecker(s)
    p, R = (x[0] for x in object_pose_riding(s, s.phases.contact_end_s))
    plates = ("left_palm_plate", "right_palm_plate")

    def box_at(p_m: np.ndarray) -> None:
        checker.predict_bodies(lambda t: Poses(np.tile(p_m, (len(t), 1)), np.tile(R, (len(t), 1, 1))),
                               lambda t: platform_pose(s, t))

    box_at(p)
    q, t = c.q_rad[:1], c.t_s[:1]
    assert abs(checker.closest_holding_m(q, t, ())[0, 1]) < 1e-6  # the plates themselves touch
    assert checker.closest_holding_m(q, t, plates)[0, 1] == pytest.approx(s.robot.palm_thickness_m, abs=1e-6)
    scene = build_scene(s)
    d = scene.new_data()
    set_robot(scene, d, q[0])
    mujoco.mj_kinematics(scene.model, d)
    box_at(d.geom_xpos[scene.model.geom("left_forearm_link_c0").id].copy())
    assert checker.closest_holding_m(q, t, plates)[0, 1] < -0.01


def test_an_obstacle_in_the_arms_way_while_carrying_is_named(default_scenario, lifted) -> None:
    """A 3 cm sphere 12 cm above where the left forearm starts the lift (it rises 12 cm): the forearm comes closer
    than 5 mm during post-contact and runs into it by the end; the refusal names both and the depth."""
    s, c = default_scenario, lifted
    scene = build_scene(s)
    d = scene.new_data()
    set_robot(scene, d, c.q_rad[0])
    mujoco.mj_kinematics(scene.model, d)
    above = d.geom_xpos[scene.model.geom("left_forearm_link_c0").id] + np.array([0.0, 0.0, 0.12])
    lamp = [{"name": "lamp", "shape": {"kind": "sphere", "radius_m": 0.03},
             "motion": {"type": "static", "pose": {"position_m": above.tolist()}}}]
    s2 = with_sections(s, obstacles=lamp)
    arm_model = load_dual_arm(s2.robot)
    q_pre = precontact_posture(s2)
    check = check_carried_trajectory(s2, arm_model, q_pre, grasp_from_posture(s2, arm_model, q_pre).T_O_pre,
                                     lift_trajectory(s2).trajectory)
    v = check.violations[0]
    assert v.kind == "clearance" and v.arm == "left" and s.phases.contact_end_s < v.t_first_s < v.t_s
    assert v.value < 0 and check.min_clearance_m == pytest.approx(v.value)
    assert "left_forearm_link_c0 and obstacle_lamp" in v.describe() and "mm deep" in v.describe()
    assert check.t_s.size == c.t_s.size  # a collision does not stop the check: the torques are all there


def _write_inputs(s_path: Path, out: Path) -> tuple[Path, Path]:
    s = load_scenario(s_path)
    pre, post = out / "pre.mcap", out / "post.mcap"
    with ArtifactWriter(pre, PRECONTACT_PLAN, s) as w:
        write_plan_channels(w, joint_plan(s, precontact_posture(s)))
    result = lift_trajectory(s)
    with ArtifactWriter(post, POSTCONTACT_TRAJECTORY, s) as w:
        write_trajectory_channels(w, result)
        w.summary.update(result.summary)
    return pre, post


@pytest.mark.parametrize(("change", "limit", "joint"), [
    ({"object": {"mass_kg": 60.0}}, "effort limit", "shoulder_lift"),  # the shoulders hold 150 N m
    ({"object": {"mass_kg": 0.5}, "phases": {"postcontact_end_s": 15.25}}, "speed limit", "wrist_1"),  # 0.25 s
], ids=["60 kg", "carried in 0.25 s"])
def test_a_carry_beyond_the_arms_is_refused_with_exit_3_naming_the_joint(tmp_path: Path, change, limit, joint) -> None:
    """The V-A lift with a 60 kg box (torque), or a 0.5 kg box lifted in 0.25 s instead of 5 s (joint speed, within
    the torques): refused before anything is simulated, the joint named."""
    data = yaml.safe_load(DEFAULT_SCENARIO.read_text())
    for section, values in change.items():
        data[section].update(values)
    variant = tmp_path / "variant.yaml"
    variant.write_text(yaml.safe_dump(data, sort_keys=False))
    pre, post = _write_inputs(variant, tmp_path)
    out = tmp_path / "sim.mcap"
    p = run_cli("simulate-contact", str(variant), "--pre", str(pre), "--post", str(post), "-o", str(out))
    assert p.returncode == 3, p.stderr
    first = p.stderr.split("Also:")[0]
    assert "cannot hold the box" in first and limit in first, p.stderr
    assert re.search(rf"joint (left|right)_{joint} needs more than", first), p.stderr
    assert "Traceback" not in p.stderr and not out.exists()
