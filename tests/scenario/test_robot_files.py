"""Scenarios that name a robot file: its joints and limits are checked against the file, and a scenario cannot
give what only the built-in dual UR5 reads (bases, limits, palm sizes); every problem is exit 2 at its line."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from capturecli.robot.model import load_dual_arm
from capturecli.scenario import load_scenario
from tests.helpers import SCENARIOS, run_cli

VALKYRIE = SCENARIOS / "valkyrie_va_5kg.yaml"
LEFT_Q = "q_init_rad: [0.0, -0.5, 0.0, -0.8, 0.0, 0.0, 0.0]"


def _edit(tmp_path: Path, old: str, new: str) -> Path:
    text = VALKYRIE.read_text()
    assert old in text, f"test setup: {old!r} not in {VALKYRIE.name}"
    p = tmp_path / "bad.yaml"
    p.write_text(text.replace(old, new, 1))
    return p


def _bad(path: Path) -> str:
    r = run_cli("validate", str(path))
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr and str(path) in r.stderr
    return r.stderr


def _line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def test_a_valkyrie_scenario_has_seven_joints_per_arm() -> None:
    s = load_scenario(VALKYRIE)
    arms = load_dual_arm(s.robot)
    assert arms.name == "valkyrie" and arms.nq == 14 and s.robot.q_init_rad.shape == (14,)
    assert arms.n_joints("left") == arms.n_joints("right") == 7
    # the mirrored arms have mirrored limits, which no one-arm limit list could say
    np.testing.assert_allclose(arms.arm_limits("left").position_min_rad[1],
                               -arms.arm_limits("right").position_max_rad[1])


def test_wrong_joint_count_names_the_joints(tmp_path: Path) -> None:
    p = _edit(tmp_path, LEFT_Q, "q_init_rad: [0.0, -0.5, 0.0, -0.8, 0.0, 0.0]")
    err = _bad(p)
    assert "robot.left.q_init_rad" in err and f"line {_line_of(p, 'q_init_rad')}" in err
    assert "6 angles for the 7 joints" in err and "leftShoulderPitch" in err


def test_start_outside_the_robot_files_limits(tmp_path: Path) -> None:
    p = _edit(tmp_path, LEFT_Q, "q_init_rad: [0.0, -0.5, 0.0, 0.5, 0.0, 0.0, 0.0]")
    err = _bad(p)
    assert "robot.left.q_init_rad[3]" in err and "leftElbowPitch" in err and "0.12" in err


def test_an_unknown_robot_is_refused(tmp_path: Path) -> None:
    err = _bad(_edit(tmp_path, "model: valkyrie", "model: no_such_robot"))
    assert "robot.model" in err and "no_such_robot" in err and "no such file" in err


def test_bases_and_limits_belong_to_the_robot_file(tmp_path: Path) -> None:
    p = _edit(tmp_path, "  left:\n    q_init_rad", "  left:\n    base: {position_m: [0, 0, 0]}\n    q_init_rad")
    err = _bad(p)
    assert "places its arms" in err and f"robot.left.base (line {_line_of(p, 'base:')}" in err
    err = _bad(_edit(tmp_path, "  master: left", "  master: left\n  palm_radius_m: 0.05"))
    assert "robot.palm_radius_m (line" in err and "only model: dual_ur5" in err


def test_the_dual_ur5_needs_its_bases_and_six_angles(tmp_path: Path) -> None:
    text = (SCENARIOS / "paper_va_5kg.yaml").read_text()
    p = tmp_path / "bad.yaml"
    p.write_text(text.replace("    base: {position_m: [-0.45, 0.0, 0.5], rpy_rad: [0.0, 0.0, 0.0]}\n", "", 1))
    err = _bad(p)
    assert "robot.left (line 11" in err and "base is required" in err
    p.write_text(text.replace("q_init_rad: [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0]",
                              "q_init_rad: [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0, 0.0]", 1))
    err = _bad(p)
    assert "robot.left.q_init_rad (line" in err and "a UR5 arm has 6 joints" in err
