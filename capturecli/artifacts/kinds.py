"""The artifact kinds and their schema versions: bump a version when a kind's channels change."""

from __future__ import annotations

from typing import NamedTuple


class ArtifactKind(NamedTuple):
    """What an artifact holds (`name`) and the version of its channel layout."""

    name: str
    version: int
    produced_by: str  # the `capture` command that writes it


SCENE_TIMELINE = ArtifactKind("scene-timeline", 1, "capture scene")
PRECONTACT_PLAN = ArtifactKind("precontact-plan", 1, "capture plan-precontact")
POSTCONTACT_TRAJECTORY = ArtifactKind("postcontact-trajectory", 1, "capture optimise-postcontact")
# written instead of a trajectory when the post-contact problem is infeasible: summary only, no channels
POSTCONTACT_REPORT = ArtifactKind("postcontact-report", 1, "capture optimise-postcontact")
SIMULATION_LOG = ArtifactKind("simulation-log", 1, "capture simulate-contact")

KINDS: dict[str, ArtifactKind] = {
    k.name: k for k in (SCENE_TIMELINE, PRECONTACT_PLAN, POSTCONTACT_TRAJECTORY, POSTCONTACT_REPORT, SIMULATION_LOG)
}

# Kinds made by the planning stages: they record (and are checked against) the scenario's planning hash,
# which leaves out what only the simulation reads (scenario.SIMULATION_SECTIONS).
PLANNING_KINDS = frozenset({SCENE_TIMELINE.name, PRECONTACT_PLAN.name, POSTCONTACT_TRAJECTORY.name,
                            POSTCONTACT_REPORT.name})
