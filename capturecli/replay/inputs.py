"""What a replay is made from: artifact files opened through capturecli.artifacts and sorted by kind.

Any subset works (a scene timeline, a plan, one or two post-contact trajectories (optimal and naive), an
infeasibility report, a simulation log); they must all come from one scenario (same content hash), since
one MuJoCo scene is built from it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from capturecli.artifacts import (
    KINDS,
    POSTCONTACT_REPORT,
    POSTCONTACT_TRAJECTORY,
    PRECONTACT_PLAN,
    SCENE_TIMELINE,
    SIMULATION_LOG,
    Artifact,
    open_artifact,
)
from capturecli.artifacts.postcontact_trajectory import PostcontactTrajectory, read_postcontact_trajectory
from capturecli.artifacts.precontact_plan import PALMS_TOPIC, PrecontactPlan, read_precontact_plan
from capturecli.artifacts.simulation_log import SimulationRecord, read_simulation_log
from capturecli.errors import BadInput
from capturecli.scenario import Scenario
from capturecli.spatial import Array


@dataclass(frozen=True)
class PlanInput:
    """A precontact-plan artifact: the joint plan and the palm sites' world poses at its instants."""

    artifact: Artifact
    plan: PrecontactPlan
    palm_position_m: dict[str, Array]  # (n, 3) W, by arm
    palm_quat_wxyz: dict[str, Array]  # (n, 4)


@dataclass(frozen=True)
class PostInput:
    """A postcontact-trajectory artifact (method 'optimal' or 'naive')."""

    artifact: Artifact
    trajectory: PostcontactTrajectory

    @property
    def method(self) -> str:
        return str(self.trajectory.summary.get("method", "optimal"))


@dataclass(frozen=True)
class SimInput:
    """A simulation-log artifact."""

    artifact: Artifact
    record: SimulationRecord
    summary: dict[str, Any]


@dataclass(frozen=True)
class ReplayInputs:
    """The artifacts of one scenario, by kind (None / empty where not given)."""

    scenario: Scenario
    scenario_hash: str
    scene: Artifact | None = None
    plan: PlanInput | None = None
    posts: dict[str, PostInput] = field(default_factory=dict)  # by method
    reports: list[Artifact] = field(default_factory=list)  # postcontact-report (infeasible)
    sim: SimInput | None = None

    @property
    def artifacts(self) -> list[Artifact]:
        out = [a for a in (self.scene, self.plan and self.plan.artifact) if a is not None]
        out += [p.artifact for p in self.posts.values()] + list(self.reports)
        return out + ([self.sim.artifact] if self.sim else [])


def _plan_input(a: Artifact, scenario: Scenario | None = None) -> PlanInput:
    plan = read_precontact_plan(a.path, scenario)
    palms = a.table(PALMS_TOPIC)
    arms = ("left", "right")
    return PlanInput(a, plan, {x: palms[f"{x}_position_m"] for x in arms}, {x: palms[f"{x}_quat_wxyz"] for x in arms})


def load_inputs(paths: Sequence[str | Path]) -> ReplayInputs:
    """Open and check every artifact (BadInput, exit 2, on a damaged or foreign file, an unknown kind, two of a
    kind, artifacts of different scenarios, or joint vectors of other joints than the scenario's robot has)."""
    if not paths:
        raise BadInput("no artifacts given; pass one or more .mcap files written by capture.")
    opened = [open_artifact(p) for p in paths]
    # The scenario of the artifact whose stage reads all of it (the simulation log), else of the first; every
    # artifact must hold the result for it (`capture run` reuses an artifact after an edit its stage does not
    # read, so the embedded copies may differ in fields that do not matter to them).
    first = next((a for a in opened if KINDS.get(a.kind, SIMULATION_LOG).reads == ("*",)), opened[0])
    base = first.scenario()
    if any(not a.fits(base) for a in opened):
        made = "; ".join(f"{a.path} from {a.scenario_name!r} ({a.scenario_hash[:12]})" for a in opened)
        raise BadInput(f"the artifacts come from different scenarios ({made}); a recording shows one scenario: "
                       "replay each scenario's artifacts separately.")
    scene: Artifact | None = None
    plan: PlanInput | None = None
    sim: SimInput | None = None
    posts: dict[str, PostInput] = {}
    reports: list[Artifact] = []

    def twice(a: Artifact, what: str) -> BadInput:
        return BadInput(f"{a.path}: a second {what} artifact; give at most one of each kind (two post-contact "
                        "trajectories only if one is optimal and one naive).")

    for a in opened:
        if a.kind == SCENE_TIMELINE.name:
            if scene is not None:
                raise twice(a, a.kind)
            scene = a
        elif a.kind == PRECONTACT_PLAN.name:
            if plan is not None:
                raise twice(a, a.kind)
            plan = _plan_input(a, base)
        elif a.kind == POSTCONTACT_TRAJECTORY.name:
            post = PostInput(a, read_postcontact_trajectory(a.path))
            if post.method in posts:
                raise twice(a, f"{post.method} {a.kind}")
            posts[post.method] = post
        elif a.kind == POSTCONTACT_REPORT.name:
            reports.append(a)
        elif a.kind == SIMULATION_LOG.name:
            if sim is not None:
                raise twice(a, a.kind)
            record, summary = read_simulation_log(a.path, base)
            sim = SimInput(a, record, summary)
        else:
            raise BadInput(f"{a.path}: a {a.kind!r} artifact, which replay does not show; it shows "
                           f"{SCENE_TIMELINE.name}, {PRECONTACT_PLAN.name}, {POSTCONTACT_TRAJECTORY.name}, "
                           f"{POSTCONTACT_REPORT.name} and {SIMULATION_LOG.name} artifacts.")
    return ReplayInputs(base, first.scenario_hash, scene, plan, posts, reports, sim)
