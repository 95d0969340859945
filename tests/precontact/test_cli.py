"""`capture plan-precontact` as a user runs it: the artifact and its channels, the printed summary, and
failures (out of reach, blocked goal, start in collision, no path in time, bad option) that exit with their
code and write nothing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from capturecli.artifacts import open_artifact
from capturecli.artifacts.precontact_plan import read_precontact_plan
from capturecli.scenario import load_scenario
from tests.helpers import DEFAULT_SCENARIO, SCENARIOS, run_cli
from tests.precontact.helpers import GOAL_BLOCKER, START_BLOCKER, variant_text

OBSTACLES = SCENARIOS / "obstacles_crossing.yaml"


def test_plan_precontact_writes_the_plan(tmp_path: Path) -> None:
    out = tmp_path / "pre.mcap"
    r = run_cli("plan-precontact", str(OBSTACLES), "-o", str(out), "--timeout", "120")
    assert r.returncode == 0, r.stderr
    text = " ".join(r.stdout.split())
    for words in ("min clearance", "re-check 10001 samples at 1000 Hz", "0 collisions", "roll", "RRT-Connect",
                  "with shortcuts and timing"):
        assert words in text
    s = load_scenario(OBSTACLES)
    plan = read_precontact_plan(out, s)
    # each clearance line names the requirement of its own pair
    c = plan.summary["min_clearance_at"]
    need = s.precontact.object_clearance_m if c["between"][1] == "object" else s.precontact.clearance_m
    assert f"{c['between'][1]} at" in text and f"(that pair requires {need:g} m)" in text
    assert f"(required {s.precontact.object_clearance_m:g} m)" in text
    assert plan.t_s[-1] == s.phases.precontact_end_s and len(plan.t_s) == 1001
    a = open_artifact(out, kind="precontact-plan", scenario=s)
    assert {"/plan/joints", "/plan/palms", "/tf", "/scene"} <= set(a.channels)
    palms = a.table("/plan/palms")
    np.testing.assert_allclose(palms["left_position_m"][-1], plan.summary["palm_targets"]["left"]["position_m"])
    assert a.params["timeout_s"] == 120.0 and a.seed == s.seed


@pytest.mark.parametrize(
    ("scenario", "message"),
    [
        ("vb", "the left arm cannot reach its pre-contact posture"),
        ("goal", "every pre-contact posture is in collision at T = 10 s"),
        ("start", "in collision at t = 0: right_upper_arm_link_c1 and obstacle_start_blocker"),
        ("timeout", "the timeout of 0.0001 s (--timeout) ran out during"),
        ("late", "impossible within the acceleration limits"),
    ],
)
def test_failures_exit_1_or_3_and_write_nothing(tmp_path: Path, scenario: str, message: str) -> None:
    default = load_scenario(SCENARIOS / "paper_va_5kg.yaml")
    path, extra = {
        "vb": (SCENARIOS / "paper_fig8_f30_s1.yaml", ["--timeout", "120"]),
        "goal": (tmp_path / "goal.yaml", ["--timeout", "120"]),
        "start": (tmp_path / "start.yaml", ["--timeout", "120"]),
        "timeout": (OBSTACLES, ["--timeout", "0.0001"]),
        "late": (SCENARIOS / "obstacles_late_opening.yaml", ["--timeout", "120"]),
    }[scenario]
    if scenario == "goal":
        path.write_text(variant_text(default, GOAL_BLOCKER))
    if scenario == "start":
        path.write_text(variant_text(default, START_BLOCKER))
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    r = run_cli("plan-precontact", str(path), "-o", str(out_dir / "pre.mcap"), *extra)
    assert r.returncode == (3 if scenario == "late" else 1), (r.stdout, r.stderr)  # 3: infeasible, proven
    err = " ".join(r.stderr.split())
    assert message in err and "Traceback" not in r.stderr
    if scenario == "late":
        assert "longer --timeout" not in err
    assert list(out_dir.iterdir()) == []


def test_bad_timeout_is_bad_input(tmp_path: Path) -> None:
    r = run_cli("plan-precontact", str(OBSTACLES), "-o", str(tmp_path / "pre.mcap"), "--timeout", "0")
    assert r.returncode == 2 and not (tmp_path / "pre.mcap").exists()


def test_two_processes_plan_the_same(tmp_path: Path) -> None:
    """Determinism across processes: the same scenario and seed give the same channels and content digest."""
    for name in ("a.mcap", "b.mcap"):
        r = run_cli("plan-precontact", str(DEFAULT_SCENARIO), "-o", str(tmp_path / name), "--timeout", "120")
        assert r.returncode == 0, r.stderr
    a, b = open_artifact(tmp_path / "a.mcap"), open_artifact(tmp_path / "b.mcap")
    assert a.content_sha256 and a.content_sha256 == b.content_sha256
    assert (a.table("/plan/joints")["q_rad"] == b.table("/plan/joints")["q_rad"]).all()
