"""Post-contact on the sensed object: the carried trajectory starts where the box really is.

The post-contact trajectory is planned in frame P, whose origin is the box's centroid at the end of contact;
the plan put it where the scenario predicts the box. With an object sensor, at the first post-contact
instant the desired trajectory is moved to start at the estimated box (frame P's origin is then the estimate,
and the goal with it), so the master's reference does not jump by the prediction's error.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from capturecli.artifacts.postcontact_trajectory import PostcontactTrajectory
from capturecli.contact.references import Grasp, Phase, ReferenceTrack
from capturecli.estimation.kalman import ObjectEstimate
from capturecli.scenario import Scenario
from capturecli.spatial import Array


class ReplanEvent(NamedTuple):
    """What the re-planner did at a control instant: kind ('reanchor') and a sentence."""

    kind: str
    detail: str


def shift_postcontact_rows(r: ReferenceTrack, k: int, p_world_box_m: Array) -> Array:
    """Move the desired box positions of rows k.. so that row k is at p_world_box_m; returns the shift (m)."""
    shift = np.asarray(p_world_box_m, dtype=float) - r.p_world_box_m[k]
    r.p_world_box_m[k:] += shift
    return shift


class PostcontactReplanner:
    """Re-anchors the desired trajectory on the estimated box when post-contact starts (module docstring)."""

    def __init__(self, s: Scenario, grasp: Grasp, post: PostcontactTrajectory, refs: ReferenceTrack) -> None:
        self.s = s
        self.grasp = grasp
        self.post = post
        self.refs = refs
        self.k_post = int(np.flatnonzero(refs.phase == Phase.POSTCONTACT)[0])
        self.p_world_P_m: Array | None = None

    def step(self, k: int, t_s: float, est: ObjectEstimate) -> ReplanEvent | None:
        """At reference row k (time t_s) with the current estimate."""
        if k != self.k_post:
            return None
        shift = shift_postcontact_rows(self.refs, k, est.p_world_m)
        self.p_world_P_m = self.refs.p_world_box_m[k].copy()
        return ReplanEvent("reanchor", f"post-contact trajectory moved {np.linalg.norm(shift) * 1e3:.1f} mm onto "
                           f"the estimated box ({np.round(shift * 1e3, 1).tolist()} mm)")
