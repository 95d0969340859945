"""The part of a scenario a stage reads, and its hash: what decides whether a stage's result still holds."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from capturecli.yamlio import canonical_hash

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

PRESENTATION = ("name", "description")  # read by no computation


def projection(s: Scenario, reads: Sequence[str]) -> dict[str, Any]:
    """The fields `reads` names (`section` or `section.field`; `*`: all but PRESENTATION) as plain data."""
    data = s.model_dump(mode="json")
    if "*" in reads:
        return {k: v for k, v in data.items() if k not in PRESENTATION}
    out: dict[str, Any] = {}
    for path in reads:
        section, _, name = path.partition(".")
        if name:
            out.setdefault(section, {})[name] = data[section][name]
        else:
            out[section] = data[section]
    return out


def projection_hash(s: Scenario, reads: Sequence[str]) -> str:
    """sha256 (hex) of projection(s, reads): equal when the fields a stage reads are equal."""
    return canonical_hash(projection(s, reads))
