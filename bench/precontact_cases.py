"""The pre-contact planning cases of bench_precontact.py: the shipped scenarios with obstacles and variants of
the V-A layout of the kinds that stress a planner in time-configuration space (fast and slow obstacles, a
wall that leaves so the arms must wait, a gate closed for a while, five obstacles, a 0.234 m slot, obstacles
next to the goal, a turning platform, the right arm as master, and a case that is impossible in time).

Layout (README): arm bases at (+-0.45, 0, 0.5) m, upright at the start (palms at z = 1.5 m, y = 0.23 m); at
T = 10 s the box is at (-0.1, 0.45, 0.6) m and the palms' targets at x = -0.275 (left) and 0.075 m (right).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import yaml

from capturecli.scenario import Scenario, load_scenario, scenario_from_text

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


class Case(NamedTuple):
    name: str
    what: str
    build: Callable[[], Scenario]
    solvable: bool = True


def _box(name: str, size: list[float], motion: dict[str, Any]) -> dict[str, Any]:
    return {"name": name, "shape": {"kind": "box", "size_m": size}, "motion": motion}


def _sphere(name: str, radius: float, motion: dict[str, Any]) -> dict[str, Any]:
    return {"name": name, "shape": {"kind": "sphere", "radius_m": radius}, "motion": motion}


def _static(p: list[float]) -> dict[str, Any]:
    return {"type": "static", "pose": {"position_m": p}}


def _moving(p: list[float], v: list[float]) -> dict[str, Any]:
    return {"type": "constant_velocity", "pose": {"position_m": p}, "velocity_m_s": v}


def _waypoints(*points: tuple[float, list[float]]) -> dict[str, Any]:
    return {"type": "waypoints", "waypoints": [{"t_s": t, "position_m": p} for t, p in points]}


def _variant(base: str, name: str, edit: Callable[[dict[str, Any]], None]) -> Callable[[], Scenario]:
    def build() -> Scenario:
        data = load_scenario(SCENARIOS / base).model_dump(mode="json")
        data["name"] = name
        edit(data)
        return scenario_from_text(yaml.safe_dump(data), f"<{name}>")
    return build


def _obstacles(*extra: dict[str, Any], keep: bool = False) -> Callable[[dict[str, Any]], None]:
    def edit(data: dict[str, Any]) -> None:
        data["obstacles"] = (data["obstacles"] if keep else []) + list(extra)
    return edit


def _right_master(data: dict[str, Any]) -> None:
    data["robot"]["master"] = "right"


FAST = _sphere("fast_sphere", 0.1, _waypoints((0.0, [-1.6, 0.3, 1.05]), (2.0, [-1.6, 0.3, 1.05]),
                                              (4.5, [1.6, 0.3, 1.05])))  # 1.28 m/s through the arms' way
SLOW = _box("slow_box", [0.25, 0.25, 0.25], _moving([-0.15, 0.35, 1.15], [0.03, 0.0, 0.0]))
# Next to the goal: a plate 4.5 cm beside the left palm at its target (on the -y side), a sphere 5 cm beside
# the right palm's (on the +y side); both 5-10 mm clear of the box's path (until 2026-12-22 they were 1 cm closer
# and cut into it, which plan-precontact now refuses: robot/scene_conflicts.py).
NEAR_GOAL = (_box("plate", [0.08, 0.04, 0.1], _static([-0.30, 0.325, 0.6])),
             _sphere("knob", 0.04, _static([0.09, 0.60, 0.6])))
FIVE = (_box("crate", [0.2, 0.2, 0.2], _static([0.75, 0.3, 1.3])),
        _sphere("drifter", 0.07, _moving([-0.9, 0.55, 1.1], [0.08, 0.0, 0.0])),
        _box("shuttle", [0.15, 0.15, 0.15], _waypoints((0.0, [0.0, 0.7, 0.95]), (5.0, [0.0, 0.2, 0.95]),
                                                       (10.0, [0.0, 0.7, 0.95]))))


def _shipped(name: str) -> Callable[[], Scenario]:
    return lambda: load_scenario(SCENARIOS / f"{name}.yaml")


CASES = [
    Case("paper_va_5kg", "the V-A capture, no obstacles", _shipped("paper_va_5kg")),
    Case("obstacles_crossing", "the shipped obstacle scenario", _shipped("obstacles_crossing")),
    Case("fast_obstacle", "a 0.1 m sphere crossing at 1.28 m/s", _variant("paper_va_5kg.yaml", "fast_obstacle",
                                                                          _obstacles(FAST))),
    Case("slow_obstacle", "a 0.25 m box drifting at 0.03 m/s", _variant("paper_va_5kg.yaml", "slow_obstacle",
                                                                        _obstacles(SLOW))),
    Case("wall_leaves", "a wall in the way until 5 s: wait", _shipped("obstacles_wall_leaves")),
    Case("gate_window", "a gate closed from 3 to 7 s", _shipped("obstacles_gate")),
    Case("five_obstacles", "obstacles_crossing plus three", _variant("obstacles_crossing.yaml", "five_obstacles",
                                                                      _obstacles(*FIVE, keep=True))),
    Case("narrow_gap", "a 0.234 m slot in a wall", _shipped("obstacles_narrow_gap")),
    Case("near_goal", "obstacles 4.5-5 cm from the palm targets", _variant("paper_va_5kg.yaml", "near_goal",
                                                                         _obstacles(*NEAR_GOAL))),
    Case("turning_platform", "the platform turns 0.3 rad", _shipped("turning_platform")),
    Case("right_master", "obstacles_crossing, right arm master", _variant("obstacles_crossing.yaml", "right_master",
                                                                          _right_master)),
    Case("valkyrie_va_5kg", "Valkyrie (7 + 7 joints), the Fig 5 case", _shipped("valkyrie_va_5kg")),
    Case("valkyrie_obstacles", "Valkyrie, a drone and a crane hook in the way", _shipped("valkyrie_obstacles")),
    Case("late_opening", "the target is free 0.1 s before T", _shipped("obstacles_late_opening"), solvable=False),
]
