"""Every size-driving field has a bound and the work estimate has a budget: values that used to exhaust
memory or time, or reach a stage as an internal error, are refused at validation naming the field."""

from __future__ import annotations

import copy
from typing import Any

import pytest
import yaml

from capturecli.errors import BadInput
from capturecli.scenario import scenario_from_text
from capturecli.scenario.budget import MAX_CONTROL_STEPS, work_estimate
from tests.helpers import DEFAULT_SCENARIO

BASE = yaml.safe_load(DEFAULT_SCENARIO.read_text())


def _with(path: str, value: Any) -> str:
    d = copy.deepcopy(BASE)
    node = d
    keys = path.split(".")
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    node[keys[-1]] = value
    return yaml.safe_dump(d)


def _obstacles(n: int, waypoint_gap_s: float | None = None) -> list[dict[str, Any]]:
    motion: dict[str, Any] = {"type": "static", "pose": {"position_m": [3.0, 3.0, 3.0]}}
    if waypoint_gap_s is not None:
        motion = {"type": "waypoints", "waypoints": [{"t_s": 0.0, "position_m": [3.0, 3.0, 3.0]},
                                                     {"t_s": waypoint_gap_s, "position_m": [3.0, 3.0, 4.0]}]}
    return [{"name": f"o{i}", "shape": {"kind": "sphere", "radius_m": 0.01}, "motion": motion} for i in range(n)]


@pytest.mark.parametrize(("path", "value", "field", "why"), [
    ("seed", 18446744073709551615, "seed", "less than or equal to 4294967295"),
    ("postcontact.wrench_limits.max", [1e300] * 6, "postcontact.wrench_limits.max[0]", "1000000"),
    ("postcontact.wrench_limits.min", [-1e300] * 6, "postcontact.wrench_limits.min[0]", "1000000"),
    ("phases.postcontact_end_s", 1e7, "phases.postcontact_end_s", "3600"),
    ("simulation.timestep_s", 1e-7, "simulation.timestep_s", "0.00001"),
    ("controller.period_s", 1e-6, "controller.period_s", "0.0001"),
    ("precontact.recheck_rate_hz", 1e9, "precontact.recheck_rate_hz", "1000000"),
    ("obstacles", _obstacles(1000), "obstacles", "at most 16"),
    ("obstacles", _obstacles(1, waypoint_gap_s=1e-12), "obstacles[0].motion.waypoints[1].t_s", "apart"),
    ("platform.motion.velocity_m_s", [1e5, 0.0, 0.0], "platform.motion.velocity_m_s", "at most 100 m/s"),
    ("obstacles", _obstacles(1, waypoint_gap_s=0.005), "obstacles[0].motion.waypoints[1]", "at most 100 m/s"),
])
def test_out_of_range_values_are_refused_naming_the_field(path: str, value: Any, field: str, why: str) -> None:
    with pytest.raises(BadInput) as e:
        scenario_from_text(_with(path, value), "s.yaml")
    text = str(e.value)
    assert field in text and why in text, text


def test_work_beyond_the_budget_is_refused_with_the_estimate() -> None:
    d = yaml.safe_load(_with("phases.postcontact_end_s", 3000.0))
    with pytest.raises(BadInput) as e:
        scenario_from_text(yaml.safe_dump(d), "s.yaml")
    text = str(e.value)
    assert "300,001 control steps" in text and f"{MAX_CONTROL_STEPS:,}" in text and "MB" in text, text


def test_the_default_scenario_estimate_is_what_the_stages_do(default_scenario) -> None:
    from capturecli.scenario.env import control_times

    w = work_estimate(default_scenario)
    assert w.control_steps == len(control_times(default_scenario)) == 2001
    assert w.physics_steps == 20_000
