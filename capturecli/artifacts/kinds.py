"""The artifact kinds and their schema versions: bump a version when a kind's channels change.

Each kind also says what its result depends on, so that digests and caches follow content only:
- `reads`: the scenario fields the producing stage reads (top-level sections or `section.field`); the
  artifact records their hash (`inputs_hash`), the reader accepts the artifact for any scenario that agrees
  on them, and `capture run` reruns the stage only when they change (a `description` edit reruns nothing);
- `run_params`: parameters recorded in the artifact that do not determine its content (input paths, time
  limits): they stay out of the content digest.
"""

from __future__ import annotations

from typing import NamedTuple


class ArtifactKind(NamedTuple):
    """What an artifact holds (`name`) and the version of its channel layout."""

    name: str
    version: int
    produced_by: str  # the `capture` command that writes it
    reads: tuple[str, ...] = ("*",)  # "*": the whole scenario but its name and description
    run_params: tuple[str, ...] = ()


_POSTCONTACT_READS = ("object", "platform", "phases", "contact", "postcontact", "controller.period_s",
                      "controller.approach_duration_s", "controller.force_ramp_duration_s")
SCENE_TIMELINE = ArtifactKind("scene-timeline", 1, "capture scene",
                              reads=("object", "platform", "obstacles", "phases", "controller.period_s"))
PRECONTACT_PLAN = ArtifactKind("precontact-plan", 1, "capture plan-precontact",
                               reads=("seed", "robot", "object", "platform", "obstacles", "phases", "contact",
                                      "precontact", "controller.period_s"),
                               run_params=("timeout_s",))
POSTCONTACT_TRAJECTORY = ArtifactKind("postcontact-trajectory", 1, "capture optimise-postcontact",
                                      reads=_POSTCONTACT_READS)
# written instead of a trajectory when the post-contact problem is infeasible: summary only, no channels
POSTCONTACT_REPORT = ArtifactKind("postcontact-report", 1, "capture optimise-postcontact", reads=_POSTCONTACT_READS)
SIMULATION_LOG = ArtifactKind("simulation-log", 1, "capture simulate-contact", run_params=("pre", "post"))

KINDS: dict[str, ArtifactKind] = {
    k.name: k for k in (SCENE_TIMELINE, PRECONTACT_PLAN, POSTCONTACT_TRAJECTORY, POSTCONTACT_REPORT, SIMULATION_LOG)
}
