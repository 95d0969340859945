"""The workspace check: its reach bound holds for every posture; it flags captures that
leave the workspace (the Fig 8 objects, a far goal) and passes the shipped pipeline scenarios."""

from __future__ import annotations

import json

import numpy as np
import pytest

from capturecli.robot.model import load_dual_arm, palm_placement
from capturecli.robot.workspace import reach_bound_m, reach_shortfalls, shoulder_position_m, workspace_warning
from capturecli.scenario import load_scenario
from tests.helpers import SCENARIOS, run_cli, with_sections

PIPELINE_SCENARIOS = ["paper_va_5kg", "paper_fig7_10kg_004", "paper_fig7_10kg_010", "obstacles_crossing",
                      "obstacles_gate", "turning_platform", "robust_va_5kg", "robust_fig7_10kg_010",
                      "fast_fig7_12kg_040", "zero_g_free_20kg_030", "valkyrie_va_5kg", "valkyrie_obstacles"]


def test_reach_bound_holds(default_scenario) -> None:
    """Over random postures the palm never gets farther from the shoulder than the bound; the farthest of
    3,000 postures is 0.98 m against the bound's 1.29 m (the bound adds offsets that never line up)."""
    arms = load_dual_arm(default_scenario.robot)
    rng = np.random.default_rng(3)
    for arm in ("left", "right"):
        bound, shoulder = reach_bound_m(arms, arm), shoulder_position_m(arms, arm)
        d = [np.linalg.norm(palm_placement(arms, arms.new_data(), q, arm).translation - shoulder)
             for q in rng.uniform(-np.pi, np.pi, (3000, 12))]
        assert max(d) <= bound
        assert max(d) >= 0.75 * bound


@pytest.mark.parametrize("name", PIPELINE_SCENARIOS)
def test_pipeline_scenarios_fit(name: str) -> None:
    s = load_scenario(SCENARIOS / f"{name}.yaml")
    assert workspace_warning(s, load_dual_arm(s.robot)) == ""


def test_far_goal_is_flagged_while_carrying(default_scenario) -> None:
    s = default_scenario
    post = s.postcontact.model_dump(mode="json")
    post["goal"]["position_m"] = [0.0, 3.0, 0.2]
    post["state_limits"]["x_max"][1] = 4.0
    far = with_sections(s, postcontact=post)
    short = reach_shortfalls(far, load_dual_arm(far.robot))
    assert short and {r.phase for r in short} == {"carry"}
    assert all(r.distance_m > r.reach_m for r in short)
    assert short[-1].t_s == pytest.approx(s.phases.postcontact_end_s)  # the goal itself is out of reach


def test_validate_warns_on_a_fig8_scenario() -> None:
    r = run_cli("validate", str(SCENARIOS / "paper_fig8_f20_s1.yaml"))
    assert r.returncode == 0, r.stderr
    assert "does not fit the arms' workspace" in r.stdout and "4.56 m from its shoulder" in r.stdout
    j = json.loads(run_cli("validate", str(SCENARIOS / "paper_fig8_f20_s1.yaml"), "--json").stdout)
    assert "beyond the arm's reach" in j[0]["warnings"][0]
    ok = json.loads(run_cli("validate", str(SCENARIOS / "paper_va_5kg.yaml"), "--json").stdout)
    assert ok[0]["warnings"] == []
