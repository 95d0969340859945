"""Scenario files: the shipped ones validate; broken ones give clear errors (file, line, field) and exit 2."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from capturecli.errors import BadInput
from capturecli.scenario import load_scenario, scenario_hash
from capturecli.schemas import stale_schemas
from tests.helpers import DEFAULT_SCENARIO, ROOT, SCENARIOS, run_cli

SHIPPED = sorted(SCENARIOS.glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_scenarios_validate(path: Path) -> None:
    r = run_cli("validate", str(path))
    assert r.returncode == 0, r.stderr
    assert "ok" in r.stdout and load_scenario(path).name in r.stdout


def _edit(tmp_path: Path, old: str, new: str, name: str = "bad.yaml") -> Path:
    text = DEFAULT_SCENARIO.read_text()
    assert old in text, f"test setup: {old!r} not in the default scenario"
    p = tmp_path / name
    p.write_text(text.replace(old, new, 1))
    return p


def _line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def _bad(path: Path) -> str:
    r = run_cli("validate", str(path))
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    assert str(path) in r.stderr
    return r.stderr


def test_negative_mass_names_field_line_and_value(tmp_path: Path) -> None:
    p = _edit(tmp_path, "mass_kg: 5.0", "mass_kg: -5.0")
    err = _bad(p)
    assert "object.mass_kg" in err and f"line {_line_of(p, 'mass_kg')}" in err
    assert "greater than 0" in err and "-5.0" in err


def test_yaml_syntax_error_gives_line(tmp_path: Path) -> None:
    p = _edit(tmp_path, "size_m: [0.25, 0.2, 0.2]", "size_m: [0.25, 0.2, 0.2")
    err = _bad(p)
    assert "not valid YAML" in err and "line " in err


def test_unknown_key_is_an_error(tmp_path: Path) -> None:
    p = _edit(tmp_path, "standoff_m: 0.05", "standof_m: 0.05")
    err = _bad(p)
    assert "contact.standof_m" in err and "unknown key" in err


def test_duplicate_key_is_an_error(tmp_path: Path) -> None:
    p = _edit(tmp_path, "  mass_kg: 5.0", "  mass_kg: 5.0\n  mass_kg: 6.0")
    err = _bad(p)
    assert "duplicate key 'mass_kg'" in err


def test_string_for_number_is_an_error(tmp_path: Path) -> None:
    p = _edit(tmp_path, "mass_kg: 5.0", 'mass_kg: "5"')
    assert "object.mass_kg" in _bad(p)


def test_wrong_vector_length(tmp_path: Path) -> None:
    p = _edit(tmp_path, "size_m: [0.25, 0.2, 0.2]", "size_m: [0.25, 0.2]")
    err = _bad(p)
    assert "object.size_m" in err and "at least 3" in err


def test_phase_times_must_increase(tmp_path: Path) -> None:
    p = _edit(tmp_path, "precontact_end_s: 10.0", "precontact_end_s: 16.0")
    assert "phase times must increase" in _bad(p)


def test_object_must_start_on_platform(tmp_path: Path) -> None:
    p = _edit(tmp_path, "pose: {position_m: [-0.5, 0.45, 0.6]}", "pose: {position_m: [-0.5, 0.45, 0.7]}")
    err = _bad(p)
    assert "object.pose.position_m" in err and "rest on the platform" in err
    assert f"line {_line_of(p, '[-0.5, 0.45, 0.7]')}" in err


def test_a_platform_that_is_no_body_needs_zero_gravity(tmp_path: Path) -> None:
    """platform.solid: false (a free-floating object) with gravity on would drop the object: refused, exit 2."""
    p = _edit(tmp_path, "    velocity_m_s: [0.04, 0.0, 0.0]\n", "    velocity_m_s: [0.04, 0.0, 0.0]\n  solid: false\n")
    err = _bad(p)
    assert "platform.solid" in err and "postcontact.gravity: false" in err
    ok = p.read_text().replace("  gravity: true", "  gravity: false")
    assert ok != p.read_text()
    p.write_text(ok)
    assert not load_scenario(p).platform.solid
    # Nothing steers a free-floating object: a waypoint platform motion would predict a path it never takes.
    steered = ok.replace("    type: constant_velocity\n", "    type: waypoints\n    waypoints:\n"
                         "      - {t_s: 0.0, position_m: [-0.5, 0.45, 0.3]}\n"
                         "      - {t_s: 20.0, position_m: [0.3, 0.45, 0.3]}\n", 1)
    steered = steered.replace("    pose: {position_m: [-0.5, 0.45, 0.3]}\n    velocity_m_s: [0.04, 0.0, 0.0]\n", "")
    assert "waypoints" in steered and "velocity_m_s: [0.04" not in steered
    p.write_text(steered)
    err = _bad(p)
    assert "platform.motion.type" in err and "static or constant_velocity" in err


def test_joint_limits_must_be_ordered_and_hold_the_start(tmp_path: Path) -> None:
    p = _edit(tmp_path, "  master: left\n", "  master: left\n  limits:\n    position_min_rad: [1, 1, 1, 1, 1, 1]\n"
              "    position_max_rad: [0, 2, 2, 2, 2, 2]\n")
    assert "position_min_rad" in _bad(p)


def test_goal_outside_state_limits(tmp_path: Path) -> None:
    p = _edit(tmp_path, "position_m: [0.0, 0.0, 0.2]", "position_m: [0.0, 0.0, 0.9]")
    err = _bad(p)
    assert "postcontact.goal" in err and "outside the state limits" in err


def test_empty_and_missing_files(tmp_path: Path) -> None:
    (tmp_path / "empty.yaml").write_text("")
    assert "empty file" in _bad(tmp_path / "empty.yaml")
    r = run_cli("validate", str(tmp_path / "nope.yaml"))
    assert r.returncode == 2 and "no such file" in r.stderr


def test_library_raises_bad_input_with_details(tmp_path: Path) -> None:
    p = _edit(tmp_path, "mass_kg: 5.0", "mass_kg: 0")
    with pytest.raises(BadInput) as e:
        load_scenario(p)
    assert e.value.exit_code == 2 and any("object.mass_kg" in d for d in e.value.details)


def test_hash_ignores_layout_but_not_content(tmp_path: Path) -> None:
    s = load_scenario(DEFAULT_SCENARIO)
    data = yaml.safe_load(DEFAULT_SCENARIO.read_text())
    data = dict(reversed(list(data.items())))  # other key order, no comments, other style
    p = tmp_path / "reordered.yaml"
    p.write_text(yaml.safe_dump(data, default_flow_style=True))
    assert scenario_hash(load_scenario(p)) == scenario_hash(s)
    data["object"]["mass_kg"] = 5.5
    p.write_text(yaml.safe_dump(data))
    assert scenario_hash(load_scenario(p)) != scenario_hash(s)


def test_solid_box_inertia_default(default_scenario) -> None:
    a, b, c = default_scenario.object.size_m
    m = default_scenario.object.mass_kg
    np.testing.assert_allclose(default_scenario.object.inertia_diag_kg_m2,
                               [m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12])


def test_committed_schema_is_up_to_date() -> None:
    assert stale_schemas(ROOT / "schemas") == [], "run `capture schema` and commit schemas/"


@pytest.mark.parametrize("old,new", [("mass_kg: 5.0", "mass_kg: .inf"), ("mass_kg: 5.0", "mass_kg: .nan"),
                                     ("velocity_m_s: [0.04, 0.0, 0.0]", "velocity_m_s: [.nan, 0.0, 0.0]")])
def test_non_finite_numbers_are_errors(tmp_path: Path, old: str, new: str) -> None:
    assert "finite number" in _bad(_edit(tmp_path, old, new))


def test_yaml_1_2_floats_are_numbers(tmp_path: Path) -> None:
    p = _edit(tmp_path, "mass_kg: 5.0", "mass_kg: 5e0", name="ok.yaml")
    assert load_scenario(p).object.mass_kg == 5.0


def test_phase_boundaries_must_fall_on_control_steps(tmp_path: Path) -> None:
    p = _edit(tmp_path, "precontact_end_s: 10.0", "precontact_end_s: 10.005")
    err = _bad(p)
    assert "phases.precontact_end_s" in err and "control step" in err


COSIM = SCENARIOS / "paper_va_5kg_cosim.yaml"


@pytest.mark.parametrize(("period", "why"), [
    ("2.0", "less than or equal to 1"),
    ("0.00005", "greater than or equal to 0.0001"),
    ("0.0025", "whole multiple of the physics timestep"),  # 2.5 physics steps of 1 ms
])
def test_the_control_period_is_bounded_and_a_whole_number_of_physics_steps(tmp_path: Path, period: str,
                                                                          why: str) -> None:
    """The co-simulation scenario's control period is a scenario value: out of its bounds, or not a whole
    number of physics steps, the file is refused naming the field and its line; another valid period loads."""
    text = COSIM.read_text()
    assert "  period_s: 0.01\n" in text, "test setup: the co-simulation scenario states its period"
    p = tmp_path / "cosim.yaml"
    p.write_text(text.replace("  period_s: 0.01\n", f"  period_s: {period}\n"))
    err = _bad(p)
    assert "controller.period_s" in err and why in err and f"line {_line_of(p, 'period_s')}" in err, err
    ok = tmp_path / "cosim_2ms.yaml"
    ok.write_text(text.replace("  period_s: 0.01\n", "  period_s: 0.002\n"))
    assert load_scenario(ok).controller.period_s == 0.002
