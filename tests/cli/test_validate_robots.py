"""`capture validate` shows the scenario's robot: its model, each arm's joints and start posture, and the arm
bases only where the scenario places them (the dual UR5; a robot file places its own arms)."""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import pytest
from rich.console import Console

from capturecli.cli.basic import scenario_table
from capturecli.scenario import load_scenario
from tests.helpers import DEFAULT_SCENARIO, run_cli

_UR5_ROBOT = re.compile(r"^robot:\n(?:  .*\n)+", re.MULTILINE)
VALKYRIE_ROBOT = """robot:
  model: valkyrie
  master: left
  left: {q_init_rad: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
  right: {q_init_rad: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
"""


@pytest.fixture(scope="module")
def valkyrie_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    text, n = _UR5_ROBOT.subn(VALKYRIE_ROBOT, DEFAULT_SCENARIO.read_text(), count=1)
    assert n == 1
    p = tmp_path_factory.mktemp("valkyrie") / "valkyrie_va.yaml"
    p.write_text(text)
    return p


def _table_text(path: Path) -> str:
    console = Console(width=250, record=True, file=io.StringIO())
    console.print(scenario_table(load_scenario(path)))
    return console.export_text()


def test_a_robot_file_scenario_shows_joint_counts_and_no_base(valkyrie_file: Path) -> None:
    out = _table_text(valkyrie_file)
    assert re.search(r"robot\s+valkyrie, master arm: left, 7 \+ 7 joints", out), out
    assert re.search(r"left arm\s+7 joints leftShoulderPitch \.\. leftWristPitch; q0 \[0, 0, 0, 0, 0, 0, 0\] "
                     r"rad", out)
    assert re.search(r"right arm\s+7 joints rightShoulderPitch", out)
    assert not re.search(r"^\s*(left|right) base", out, re.MULTILINE)
    r = run_cli("validate", str(valkyrie_file), "--json")
    assert r.returncode == 0, r.stdout + r.stderr
    data = json.loads(r.stdout)[0]
    assert data["robot"]["name"] == "valkyrie" and data["robot"]["nq"] == 14
    assert data["robot"]["joints"]["right"][0] == "rightShoulderPitch" and len(data["robot"]["joints"]["left"]) == 7


def test_the_dual_ur5_shows_its_bases_and_joints() -> None:
    out = _table_text(DEFAULT_SCENARIO)
    assert re.search(r"robot\s+dual_ur5, master arm: left, 6 \+ 6 joints", out)
    assert re.search(r"left base\s+\[-0\.45, 0, 0\.5\] m, rpy \[0, 0, 0\] rad; 6 joints left_shoulder_pan \.\. "
                     r"left_wrist_3; q0", out)
