"""The scene timeline: env(t) of a scenario at every control step, as an artifact.

Channels: `/env/platform`, `/env/object` (as if it rode the platform throughout: the prediction the
planner uses) and `/env/obstacles/{name}` (capture.BodyState); `/tf` (foxglove.FrameTransforms) and
`/scene` (foxglove.SceneUpdate) for viewers: the platform, the object, the obstacles and the robot at
q_init, in frames `platform`, `object`, `obstacle_{name}` and the robot's links (artifacts.scene_view).
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from capturecli.artifacts import SCENE_TIMELINE, ArtifactWriter
from capturecli.artifacts.messages import BodyState
from capturecli.artifacts.scene_view import write_scene_view
from capturecli.scenario import Scenario
from capturecli.scenario.env import control_times, object_twist_riding, scene_state
from capturecli.scenario.motion import Poses, Twists
from capturecli.spatial import quat_wxyz_from_rotation


class TimelineSummary(NamedTuple):
    steps: int
    duration_s: float
    bodies: int


def _write_body(w: ArtifactWriter, topic: str, t: np.ndarray, poses: Poses, twists: Twists) -> None:
    w.write_rows(
        topic, BodyState, t,
        position_m=poses.p_world_m,
        quat_wxyz=quat_wxyz_from_rotation(poses.R_world),
        linear_velocity_m_s=twists.v_world_m_s,
        angular_velocity_rad_s=twists.w_world_rad_s,
    )


def write_scene_timeline(s: Scenario, path: str | Path) -> TimelineSummary:
    """Write where the platform, the (riding) object and every obstacle are at each control step."""
    t = control_times(s)
    state = scene_state(s, t)
    with ArtifactWriter(path, SCENE_TIMELINE, s, params={"period_s": s.controller.period_s}) as w:
        _write_body(w, "/env/platform", t, state.platform, s.platform.motion.twist_at(t))
        _write_body(w, "/env/object", t, state.object, object_twist_riding(s, t))
        for o in s.obstacles:
            _write_body(w, f"/env/obstacles/{o.name}", t, state.obstacles[o.name], o.motion.twist_at(t))
        write_scene_view(w, t)  # the robot at q_init: a scene timeline holds no joint angles
        summary = TimelineSummary(len(t), float(t[-1]), 2 + len(s.obstacles))
        w.summary.update(summary._asdict())
    return summary
