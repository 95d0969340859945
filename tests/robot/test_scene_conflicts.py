"""An obstacle that runs into the predicted object is refused (exit 2) before anything is planned."""

from __future__ import annotations

from pathlib import Path

from capturecli.robot.scene_conflicts import obstacle_hits_object
from capturecli.scenario import load_scenario
from tests.helpers import SCENARIOS, run_cli

SHIPPED_WITH_OBSTACLES = sorted(p for p in SCENARIOS.glob("*.yaml") if load_scenario(p).obstacles)


def test_no_shipped_obstacle_runs_into_the_object() -> None:
    assert SHIPPED_WITH_OBSTACLES
    for p in SHIPPED_WITH_OBSTACLES:
        assert obstacle_hits_object(load_scenario(p)) is None, p.name


def test_a_gate_through_the_box_is_refused_with_when_and_how_deep(tmp_path: Path) -> None:
    """The gate lowered into the box's path (as it was shipped until 2026-12-22): it first overlaps the box
    at 2.82 s, 8 mm deep (the gate's left face at x = -0.42 m against the box's at -0.625 + 0.04 t, the box 0.2 m
    tall from z = 0.5, the gate from z = 0.45 m), and `capture validate` and `plan-precontact` exit 2 saying so."""
    text = (SCENARIOS / "obstacles_gate.yaml").read_text().replace(", 0.98]}", ", 0.7]}")
    assert text.count(", 0.7]}") == 5
    p = tmp_path / "low_gate.yaml"
    p.write_text(text)
    hit = obstacle_hits_object(load_scenario(p))
    assert hit is not None and hit.obstacle == "gate" and abs(hit.t_s - 2.82) < 1e-9
    assert abs(hit.depth_m - 0.008) < 1e-6
    for args in (("validate", str(p)), ("plan-precontact", str(p), "--output", str(tmp_path / "pre.mcap")),
                 ("run", str(p), "--output", str(tmp_path / "run"))):
        r = run_cli(*args)
        assert r.returncode == 2 and "obstacle 'gate' runs into the object at t = 2.82 s" in r.stderr, r.stderr
        assert str(p) in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "pre.mcap").exists() and not (tmp_path / "run").exists()  # refused before any stage
