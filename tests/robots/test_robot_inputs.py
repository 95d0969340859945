"""A robot file's robot in the stages' edge cases: its model file is an input no output may overwrite, an edited
robot file makes artifacts stale with a message that says so, redundant arms' arrival rates are exact, and the
joints a message names are the robot's."""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import numpy as np

from capturecli.data import data_dir
from capturecli.precontact.moving_arrival import arrival_joint_velocity
from capturecli.robot.model import load_dual_arm, palm_jacobian
from capturecli.scenario import load_scenario
from capturecli.sweep.cases import Case, case_key
from tests.helpers import SCENARIOS, run_cli


def _copy_valkyrie(folder: Path) -> Path:
    """valkyrie_va_5kg naming a copy of the valkyrie robot file (and its URDF) in `folder`."""
    robots = data_dir("robots")
    shutil.copy(robots / "valkyrie.yaml", folder / "valkyrie.yaml")
    shutil.copytree(robots / "valkyrie", folder / "valkyrie")
    text = (SCENARIOS / "valkyrie_va_5kg.yaml").read_text().replace("model: valkyrie", f"model: {folder}/valkyrie.yaml")
    (folder / "s.yaml").write_text(text)
    return folder / "s.yaml"


def test_no_output_overwrites_the_robots_model_file(tmp_path: Path) -> None:
    scenario = _copy_valkyrie(tmp_path)
    urdf = tmp_path / "valkyrie/valkyrie.urdf"
    before = hashlib.sha256(urdf.read_bytes()).hexdigest()
    for stage in ("plan-precontact", "optimise-postcontact"):
        r = run_cli(stage, str(scenario), "-o", str(urdf))
        assert r.returncode == 2 and "this is an input of the command" in r.stderr, r.stderr
    assert hashlib.sha256(urdf.read_bytes()).hexdigest() == before


def test_an_edited_robot_file_makes_its_artifacts_stale(tmp_path: Path) -> None:
    scenario = _copy_valkyrie(tmp_path)
    pre, post = tmp_path / "pre.mcap", tmp_path / "post.mcap"
    assert run_cli("plan-precontact", str(scenario), "-o", str(pre)).returncode == 0
    assert run_cli("optimise-postcontact", str(scenario), "-o", str(post)).returncode == 0
    robot = tmp_path / "valkyrie.yaml"
    robot.write_text(robot.read_text().replace("acceleration_rad_s2: [4.0,", "acceleration_rad_s2: [3.5,", 1))
    r = run_cli("inspect", str(pre))
    assert r.returncode == 0 and "leftShoulderPitch .. leftWristPitch" in r.stdout  # sound, and says its robot
    r = run_cli("simulate-contact", str(scenario), "--pre", str(pre), "--post", str(post), "-o", str(tmp_path / "s"))
    assert r.returncode == 2 and "another version of its robot file" in r.stderr, r.stderr
    assert not (tmp_path / "s").exists()


def test_a_sweep_row_is_stale_once_its_robot_file_or_model_file_changes(tmp_path: Path) -> None:
    scenario = load_scenario(_copy_valkyrie(tmp_path))
    case = Case(0, "c0", {}, scenario, None)
    keys = [case_key(case, ["plan-precontact"], [])]
    robot, urdf = tmp_path / "valkyrie.yaml", tmp_path / "valkyrie/valkyrie.urdf"
    robot.write_text(robot.read_text() + "# edited\n")
    keys.append(case_key(case, ["plan-precontact"], []))
    urdf.write_text(urdf.read_text() + "<!-- edited -->\n")
    keys.append(case_key(case, ["plan-precontact"], []))
    assert len(set(keys)) == 3
    dual_ur5 = Case(0, "c0", {}, load_scenario(SCENARIOS / "paper_va_5kg.yaml"), None)
    assert case_key(dual_ur5, ["plan-precontact"], []) == case_key(dual_ur5, ["plan-precontact"], [])


def test_a_redundant_arms_arrival_rates_give_each_palm_its_twist() -> None:
    s = load_scenario(SCENARIOS / "valkyrie_va_5kg.yaml")
    arms = load_dual_arm(s.robot)
    rng = np.random.default_rng(5)
    q = rng.uniform(arms.limits.position_min_rad, arms.limits.position_max_rad)
    twists = {arm: rng.normal(size=6) for arm in ("left", "right")}
    qd = arrival_joint_velocity(arms, q, twists)
    for arm in ("left", "right"):
        J = palm_jacobian(arms, arms.new_data(), q, arm, "local_world_aligned")
        np.testing.assert_allclose(J @ qd[arms.q_slice[arm]], twists[arm], atol=1e-9)
        assert np.allclose(np.linalg.pinv(J) @ twists[arm], qd[arms.q_slice[arm]])  # the least-norm rates


def test_messages_name_the_robots_joints() -> None:
    arms = load_dual_arm(load_scenario(SCENARIOS / "valkyrie_va_5kg.yaml").robot)
    assert arms.joint_label(13) == "joint 7 of the right arm (rightWristPitch)"
    assert arms.joint_label(6) == "joint 7 of the left arm (leftWristPitch)"
