"""Test helpers: paths of the shipped files and running the CLI as a user does."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
DEFAULT_SCENARIO = SCENARIOS / "paper_va_5kg.yaml"


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run `capture ARGS...` in a subprocess; returns the finished process (stdout, stderr, returncode)."""
    return subprocess.run(
        [sys.executable, "-m", "capturecli", *args], capture_output=True, text=True, cwd=cwd or ROOT
    )


def with_sections(s, **sections):  # type: ignore[no-untyped-def]
    """Scenario `s` with top-level sections replaced (as YAML, so problems come back as the loader's BadInput
    with field paths and lines)."""
    import yaml

    from capturecli.scenario import scenario_from_text

    data = s.model_dump(mode="json")
    data.update(sections)
    return scenario_from_text(yaml.safe_dump(data, sort_keys=False), source="<test scenario>")
