"""Issue 12's acceptance, end to end: the paper's Fig 5 case captured by Valkyrie (tracking within the paper's
2.5 mm, the squeeze following its target), and a user's robot (TIAGo Pro from example-robot-data, an installed
package) made a robot file in a temporary folder and run through the whole pipeline with no code of its own."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from capturecli.artifacts.simulation_log import read_simulation_log
from capturecli.robot.stage_model import dual_arm_of_robot_file
from tests.helpers import SCENARIOS, run_cli

TIAGO_ARM = [f"arm_{{side}}_{i}_joint" for i in range(1, 8)]


def _erd_robots() -> Path:
    import cmeel

    share = Path(cmeel.__file__).parents[1] / "cmeel.prefix/share/example-robot-data/robots"
    if not (share / "tiago_pro_description/robots/tiago_pro.urdf").is_file():  # pragma: no cover - test extra
        pytest.fail(f"example-robot-data's TIAGo Pro not found under {share}")
    return share


def _summary(out: Path) -> dict:
    return json.loads((out / "pipeline.json").read_text())


def _stage(summary: dict, name: str) -> dict:
    return summary[name]


def _ur5_pair_variant(folder: Path) -> Path:
    """paper_va_5kg on the ur5_pair robot file (the built-in dual UR5 as data: its bases are the file's)."""
    text = (SCENARIOS / "paper_va_5kg.yaml").read_text()
    for arm in ("left", "right"):
        base = next(line for line in text.splitlines() if line.startswith("    base:") and
                    text.index(line) > text.index(f"  {arm}:"))
        text = text.replace(base + "\n", "", 1)
    text = text.replace("robot:\n  master: left", "robot:\n  model: ur5_pair\n  master: left", 1)
    path = folder / "paper_va_5kg_ur5_pair.yaml"
    path.write_text(text)
    return path


CASES = {"valkyrie_va_5kg": lambda _: SCENARIOS / "valkyrie_va_5kg.yaml",
         "valkyrie_obstacles": lambda _: SCENARIOS / "valkyrie_obstacles.yaml",
         "ur5_pair": _ur5_pair_variant}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_shipped_robot_runs_every_stage(case: str, tmp_path: Path) -> None:
    """Every stage on each shipped robot file's scenarios (the built-in dual UR5's are the rest of the suite)."""
    scenario = CASES[case](tmp_path)
    r = run_cli("run", str(scenario), "-o", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    summary = _summary(tmp_path / "out")
    sim = _stage(summary, "simulate-contact")["summary"]
    assert sim["success"] and sim["held_at_end"]
    assert sim["max_box_tracking_error_post_mm"] <= 2.5  # the paper's figure
    assert sim["relative_force_rms_error_post_n"] <= 0.05 * sim["relative_force_target_n"]  # the squeeze follows
    assert sim["arm_check"]["feasible"]
    plan = _stage(summary, "plan-precontact")["summary"]
    assert plan["recheck"]["collisions"] == 0 and plan["recheck"]["below_clearance"] == 0
    if case == "valkyrie_va_5kg":  # the paper's Fig 5, drawn for its robot
        r = run_cli("figures", str(tmp_path / "out/sim.mcap"), str(tmp_path / "out/post.mcap"), "-o",
                    str(tmp_path / "fig"))
        assert r.returncode == 0, r.stderr
        assert (tmp_path / "fig/fig5_capture.png").stat().st_size > 10_000


def test_a_users_robot_from_an_installed_package_runs_the_whole_pipeline(tmp_path: Path) -> None:
    urdf = _erd_robots() / "tiago_pro_description/robots/tiago_pro.urdf"
    arm = {side: [j.format(side=side) for j in TIAGO_ARM] for side in ("left", "right")}
    face = "{position_m: [0, 0, 0.2]}"  # 0.2 m out along the flange's axis: beyond the gripper's fingers
    (tmp_path / "tiago_pro.yaml").write_text(f"""\
name: tiago_pro
description: PAL Robotics' TIAGo Pro (example-robot-data, Apache-2.0); base, torso, head and grippers locked.
source: {{file: {urdf}}}
arms:
  left:
    joints: {arm["left"]}
    palm: {{frame: arm_left_tool_link, plate: {{radius_m: 0.05, thickness_m: 0.01, face: {face}}}}}
    limits: {{acceleration_rad_s2: [4, 4, 4, 4, 6, 6, 6]}}
    servo: {{kp: [1720, 1720, 1040, 1040, 1040, 1040, 1040]}}
  right:
    joints: {arm["right"]}
    palm: {{frame: arm_right_tool_link, plate: {{radius_m: 0.05, thickness_m: 0.01, face: {face}}}}}
    limits: {{acceleration_rad_s2: [4, 4, 4, 4, 6, 6, 6]}}
    servo: {{kp: [1720, 1720, 1040, 1040, 1040, 1040, 1040]}}
locked: {{torso_lift_joint: 0.2}}
self_collision_skip_joints: 2
collision: primitives
""")
    (tmp_path / "box.yaml").write_text(f"""\
name: tiago_box
seed: 0
robot:
  model: {tmp_path / "tiago_pro.yaml"}
  left: {{q_init_rad: [0, 0, 0, 0, 0, 0, 0]}}
  right: {{q_init_rad: [0, 0, 0, 0, 0, 0, 0]}}
object:
  size_m: [0.2, 0.2, 0.2]
  mass_kg: 2.0
  pose: {{position_m: [0.6, 0.0, 0.8], rpy_rad: [0.0, 0.0, -1.5707963267948966]}}
  friction: {{mu: 0.75, mu_torsion_m: 0.02}}
platform:
  size_m: [0.2, 0.3, 0.3]
  motion: {{type: constant_velocity, pose: {{position_m: [0.6, 0.0, 0.55]}}, velocity_m_s: [0.02, 0.0, 0.0]}}
phases: {{precontact_end_s: 4.0, contact_end_s: 7.0, postcontact_end_s: 12.0}}
controller: {{approach_duration_s: 1.5}}
postcontact:
  goal: {{position_m: [0.0, 0.0, 0.1], rpy_rad: [0.0, 0.0, -1.5707963267948966]}}
  wrench_limits: {{min: [-40, -40, -40, -40, -40, -40], max: [40, 40, 40, 40, 40, 40]}}
  friction_margin: 2.0
  knots: 31
""")
    r = run_cli("robot", "show", str(tmp_path / "tiago_pro.yaml"), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["arms"]["left"]["joints"] == arm["left"]
    out = tmp_path / "out"
    r = run_cli("run", str(tmp_path / "box.yaml"), "-o", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    summary = _summary(out)
    assert sorted(summary) == ["optimise-postcontact", "plan-precontact", "replay", "simulate-contact"]
    sim = _stage(summary, "simulate-contact")["summary"]
    assert sim["success"] and sim["max_box_tracking_error_post_mm"] <= 2.5
    plan = _stage(summary, "plan-precontact")["summary"]
    assert plan["recheck"]["collisions"] == 0


def test_fig8_at_1_m_s_is_captured_by_two_ur10s(tmp_path: Path) -> None:
    """Issue 11's acceptance for the Fig 8 objects (docs/contact.md, "The Fig 8 objects at 1 m/s on two UR10s"):
    20 kg at 1 m/s (20 kg m/s) in zero gravity, every stage on ur10_pair. The plan arrives moving; the palms touch
    within the 50 mm/s bound; the box is held, tracked within 2.5 mm in post-contact, stopped within the 1 m state
    limit and brought to rest at its goal; no joint speed or torque limit is reached."""
    out = tmp_path / "out"
    r = run_cli("run", str(SCENARIOS / "paper_fig8_f20_s1_e2e.yaml"), "-o", str(out))
    assert r.returncode == 0, r.stderr
    summary = _summary(out)
    plan = _stage(summary, "plan-precontact")["summary"]
    assert plan["arrival"]["mode"] == "moving"
    assert plan["recheck"]["collisions"] == 0 and plan["recheck"]["below_clearance"] == 0
    sim = _stage(summary, "simulate-contact")["summary"]
    assert sim["success"] and sim["held_at_end"] and sim["completed"]
    assert sim["max_box_tracking_error_post_mm"] <= 2.5  # 2.07 mm measured
    assert max(sim["touch_speed_left_m_s"], sim["touch_speed_right_m_s"]) <= 0.05
    assert sim["arm_check"]["feasible"] and not sim["arm_check"]["violations"]
    assert max(v["ratio"] for v in sim["arm_check"]["peak_speed_ratio"].values()) < 1.0
    assert max(v["ratio"] for v in sim["arm_check"]["peak_torque_ratio"].values()) < 1.0
    log, _ = read_simulation_log(out / "sim.mcap")
    arms = dual_arm_of_robot_file("ur10_pair")
    assert (np.abs(log.qd_rad_s) <= arms.limits.velocity_max_rad_s).all()  # in simulation too
    post = log.t_s >= 10.5
    x_rel_m = log.box_position_m[post, 0] - np.asarray(sim["frame_P_origin_world_m"])[0]
    assert x_rel_m.max() <= 1.0  # stopped within the state limit (0.89 m planned)
    assert np.linalg.norm(log.box_twist[-1, :3]) < 0.01 and sim["final_box_position_error_mm"] < 5.0
