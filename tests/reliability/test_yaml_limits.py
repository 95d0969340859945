"""YAML input is read as YAML 1.2, forms YAML 1.1 reads as other numbers are refused with a clear message,
and hostile structure (alias bombs, self-referencing aliases, deep nesting) is refused fast with a
message, never a RecursionError, a hang or gigabytes of memory."""

from __future__ import annotations

from pathlib import Path

import pytest

from capturecli.errors import BadInput
from capturecli.yamlio import MAX_DEPTH, parse_yaml
from tests.helpers import DEFAULT_SCENARIO, run_cli


@pytest.mark.parametrize(("text", "value"), [
    ("a: 10", 10), ("a: 0o17", 15), ("a: 0x1f", 31), ("a: 1e-3", 1e-3), ("a: .5", 0.5), ("a: -5", -5),
    ("a: yes", "yes"), ("a: on", "on"), ("a: True", True), ("a: ~", None), ("a: '010'", "010"),
    ("a: 18446744073709551615", 18446744073709551615),
])
def test_yaml_1_2_core_schema(text: str, value: object) -> None:
    assert parse_yaml(text, "f.yaml")[0] == {"a": value}


@pytest.mark.parametrize(("text", "why"), [
    ("a: 010", "leading zero"), ("a: -07", "leading zero"), ("a: 1:30", "base-60"), ("a: 1:30.5", "base-60"),
    ("a: 1_000", "underscores"), ("a: 1_000.5", "underscores"), ("a: 0b101", "binary"),
])
def test_yaml_1_1_number_forms_are_refused(text: str, why: str) -> None:
    with pytest.raises(BadInput, match=why):
        parse_yaml(text, "f.yaml")


def _bomb(levels: int) -> str:
    lines = ["l0: &l0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]" for i in range(1, levels)]
    return "\n".join(lines)


@pytest.mark.parametrize(("text", "why"), [
    (_bomb(9), "alias bomb"),  # 9^9 = 387 million values once expanded, from 500 bytes
    ("x: &a [*a]", "self-referencing alias"),
    ("x: &a {b: [1, *a]}", "self-referencing alias"),
    ("a: " + "[" * 5000 + "]" * 5000, "nested more than"),
    ("a: " + "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1), "nested more than"),
    ("\n".join(" " * i + f"k{i}:" for i in range(MAX_DEPTH + 2)), "nested more than"),
    ("a: 1\na: 2", "duplicate key"),
    ("a: " + "x" * (1024 * 1024 + 1), "at most"),
])
def test_hostile_structure_is_refused(text: str, why: str) -> None:
    with pytest.raises(BadInput, match=why):
        parse_yaml(text, "f.yaml")


def test_a_normal_alias_is_fine() -> None:
    data, _ = parse_yaml("lim: &l [1.0, 2.0]\nmin: *l\nmax: *l", "f.yaml")
    assert data == {"lim": [1.0, 2.0], "min": [1.0, 2.0], "max": [1.0, 2.0]}


def test_octal_mass_in_a_scenario_is_refused_by_the_cli(tmp_path: Path) -> None:
    p = tmp_path / "octal.yaml"
    p.write_text(DEFAULT_SCENARIO.read_text().replace("mass_kg: 5.0", "mass_kg: 010"))
    r = run_cli("validate", str(p))
    assert r.returncode == 2 and "leading zero" in r.stderr and "line" in r.stderr
    p.write_text(DEFAULT_SCENARIO.read_text().replace("mass_kg: 5.0", "mass_kg: 1:30"))
    r = run_cli("validate", str(p))
    assert r.returncode == 2 and "base-60" in r.stderr and "Traceback" not in r.stderr
