"""Scenario files: the pydantic models, YAML loading with line-aware errors, and env(t) queries."""

from __future__ import annotations

from pathlib import Path

from capturecli.scenario.models import Scenario
from capturecli.yamlio import content_hash, load_model, parse_yaml, validate_data

__all__ = ["Scenario", "load_scenario", "scenario_from_text", "scenario_hash"]


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file. Raises BadInput (exit 2) naming file, line and field."""
    return load_model(path, Scenario, what="scenario")


def scenario_from_text(text: str, source: str = "<scenario>") -> Scenario:
    """Validate scenario YAML given as text (e.g. the copy embedded in an artifact)."""
    data, node = parse_yaml(text, source)
    return validate_data(data, Scenario, source, node, what="scenario")


def scenario_hash(s: Scenario) -> str:
    """Content hash of a scenario (sha256 of its canonical JSON, defaults included)."""
    return content_hash(s)

