"""The part of a scenario a stage reads, and its hash: what decides whether a stage's result still holds."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from capturecli.yamlio import canonical_hash

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

PRESENTATION = ("name", "description")  # read by no computation


def projection(s: Scenario, reads: Sequence[str]) -> dict[str, Any]:
    """The fields `reads` names (`section` or `section.field`; `*`: all but PRESENTATION) as plain data. A
    scenario whose robot is a robot file also names the file's content (`robot_file_sha256`) when the robot is
    read: a stage's result no longer holds once the robot file or its model file changes."""
    data = s.model_dump(mode="json")
    out: dict[str, Any] = {}
    if "*" in reads or any(p.partition(".")[0] == "robot" for p in reads):
        out |= robot_identity(s)
    if "*" in reads:
        return out | {k: v for k, v in data.items() if k not in PRESENTATION}
    for path in reads:
        section, _, name = path.partition(".")
        if name:
            out.setdefault(section, {})[name] = data[section][name]
        else:
            out[section] = data[section]
    return out


def robot_identity(s: Scenario) -> dict[str, str]:
    """What of the scenario's robot lies outside the scenario: for a robot file, the digest of its and its model
    file's bytes (`robot_file_sha256`); nothing for the built-in dual UR5 (its hashes are as before robot files)."""
    if s.robot.is_dual_ur5:
        return {}
    from capturecli.robot.stage_model import robot_file_digest

    return {"robot_file_sha256": robot_file_digest(s.robot.model)}


def projection_hash(s: Scenario, reads: Sequence[str]) -> str:
    """sha256 (hex) of projection(s, reads): equal when the fields a stage reads are equal."""
    return canonical_hash(projection(s, reads))
