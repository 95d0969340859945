"""What bounds the stage: every size-driving field of `precontact` has bounds and the stage's work is
estimated at validation (refused with the estimate beyond the budget); --timeout bounds every step of the
stage (the posture search, RRT-Connect, shortcutting and timing, the re-check), and says which one ran out."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from capturecli.errors import BadInput
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.deadline import Deadline, TimedOut
from capturecli.precontact.edges import scenario_edge_checker
from capturecli.precontact.plan import plan_path
from capturecli.precontact.postures import precontact_posture
from capturecli.precontact.recheck import recheck
from capturecli.precontact.timing import RestToRestTrajectory
from capturecli.robot.model import load_dual_arm
from capturecli.scenario import Scenario, load_scenario, scenario_from_text
from capturecli.scenario.budget import MAX_RECHECK_SAMPLES
from capturecli.scenario.precontact_settings import IK_SOLVES_MAX
from tests.helpers import SCENARIOS, run_cli
from tests.precontact.helpers import q_init

GAP = SCENARIOS / "obstacles_narrow_gap.yaml"


def _with(base: Scenario, **fields) -> str:
    data = base.model_dump(mode="json")
    for path, value in fields.items():
        section, key = path.split("__")
        data[section][key] = value
    return yaml.safe_dump(data)


@pytest.mark.parametrize(("field", "value", "expected"), [
    ("recheck_rate_hz", 1e9, "less than or equal to 10000"),
    ("edge_resolution_m", 1e-9, "greater than or equal to 0.001"),
    ("planner_range", 1e-9, "greater than or equal to 0.05"),
    ("ik_seeds", 256, "less than or equal to 64"),
    ("palm_rolls", 72, "less than or equal to 36"),
    ("shortcut_rounds", 10**9, "less than or equal to 1000"),
])
def test_size_driving_fields_are_bounded(default_scenario, field, value, expected) -> None:
    with pytest.raises(BadInput) as err:
        scenario_from_text(_with(default_scenario, **{f"precontact__{field}": value}), "<test>")
    assert f"precontact.{field}" in str(err.value) and expected in str(err.value)


def test_work_beyond_the_budget_is_refused_with_the_estimate(default_scenario) -> None:
    long = default_scenario.model_dump(mode="json")
    long["precontact"]["recheck_rate_hz"] = 10_000.0
    long["phases"] = {"precontact_end_s": 200.0, "contact_end_s": 205.0, "postcontact_end_s": 210.0}
    with pytest.raises(BadInput) as err:
        scenario_from_text(yaml.safe_dump(long), "<test>")
    text = str(err.value)
    assert "precontact.recheck_rate_hz" in text and "2,000,001 re-check samples" in text
    assert f"{MAX_RECHECK_SAMPLES:,}" in text
    with pytest.raises(BadInput) as err:
        scenario_from_text(_with(default_scenario, precontact__ik_seeds=64, precontact__palm_rolls=36), "<test>")
    assert "4,608 IK solves" in str(err.value) and f"{IK_SOLVES_MAX:,}" in str(err.value)
    # within the budgets: valid
    scenario_from_text(_with(default_scenario, precontact__recheck_rate_hz=10_000.0, precontact__ik_seeds=32), "<t>")


def test_the_timeout_bounds_the_posture_search(default_scenario) -> None:
    s = default_scenario
    with pytest.raises(TimedOut, match=r"timeout of 1e-06 s \(--timeout\) ran out during the pre-contact posture "
                                       r"search \(IK of the left arm: 0 of 96 solves done\)"):
        precontact_posture(s, load_dual_arm(s.robot), SceneChecker(s), Deadline(1e-6))


def test_the_timeout_bounds_rrt_connect_and_the_shortcuts() -> None:
    """The narrow gap with the shortest planner range allowed: RRT-Connect runs until its deadline (OMPL's
    termination condition and the motion checks both stop), and says how far it got."""
    s = load_scenario(GAP)
    s = scenario_from_text(_with(s, precontact__planner_range=0.05), "<gap>")
    checker = SceneChecker(s)
    q_T = precontact_posture(s, load_dual_arm(s.robot), checker).q_rad
    with pytest.raises(TimedOut, match=r"ran out during planning \(RRT-Connect\) \(attempt 1: \d+ states, \d+ "
                                       r"collision checks, no path yet\)"):
        plan_path(s, scenario_edge_checker(s, checker), q_init(s), q_T, Deadline(0.1))


def test_the_timeout_bounds_the_re_check(default_scenario) -> None:
    s = default_scenario
    q0 = q_init(s)
    straight = RestToRestTrajectory(np.array([0.0, 10.0]), np.stack([q0, q0]))
    with pytest.raises(TimedOut, match=r"ran out during the re-check \(0 of 10001 samples at 1000 Hz done\)"):
        recheck(s, straight, SceneChecker(s).policy, 1000.0, Deadline(1e-6))


def test_the_whole_stage_stops_at_its_timeout_and_writes_nothing(tmp_path: Path) -> None:
    text = _with(load_scenario(GAP), precontact__planner_range=0.05)
    path = tmp_path / "gap.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    out.mkdir()
    r = run_cli("plan-precontact", str(path), "-o", str(out / "pre.mcap"), "--timeout", "1")
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert "the timeout of 1 s (--timeout) ran out during" in " ".join(r.stderr.split())
    assert "Traceback" not in r.stderr and list(out.iterdir()) == []
