"""The postcontact-trajectory artifact: the contract between optimise-postcontact and its readers."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from capturecli.artifacts.kinds import POSTCONTACT_TRAJECTORY
from capturecli.artifacts.messages import message_type
from capturecli.artifacts.reader import open_artifact
from capturecli.artifacts.scene_view import BodyTrack, write_scene_view
from capturecli.artifacts.writer import ArtifactWriter
from capturecli.scenario import Scenario
from capturecli.scenario.env import frame_P_origin_world_m
from capturecli.spatial import Array, quat_wxyz_from_rotation, rotation_from_rpy

KNOTS_TOPIC = "/post/knots"
TRAJECTORY_TOPIC = "/post/trajectory"
SQUEEZE_TOPIC = "/post/squeeze_ramp"

_WRENCHES = ("wrench_left_object", "wrench_right_object", "wrench_left_world", "wrench_right_world")
ObjectKnot = message_type(
    "capture.ObjectKnot",
    [("t_s", "double"), ("x", "double[]"), ("xdot", "double[]"), ("xddot", "double[]")]
    + [(w, "double[]") for w in _WRENCHES],
)
SqueezeRamp = message_type("capture.SqueezeRamp", [("t_s", "double"), ("squeeze_force_n", "double")])


@dataclass(frozen=True)
class ObjectTrajectory:
    """The object's motion and the palm wrenches during post-contact, at n instants.

    t_s (n,): scenario time (s), from phases.contact_end_s. x (n, 6): [p (m, frame P), roll, pitch, yaw
    (rad)]; xdot, xddot their rates. wrench_{arm}_object (n, 6): [f (N); tau (N m)], the palm's contact
    wrench on the object at its contact point, expressed in O (soft finger: tau only about the normal);
    wrench_{arm}_world (n, 6): the same wrench expressed in W."""

    t_s: Array
    x: Array
    xdot: Array
    xddot: Array
    wrench_left_object: Array
    wrench_right_object: Array
    wrench_left_world: Array
    wrench_right_world: Array


@dataclass(frozen=True)
class PostcontactTrajectory:
    """What optimise-postcontact hands on: knots, the resampled trajectory and the contact-phase squeeze.

    squeeze_t_s, squeeze_force_n: the desired normal (squeeze) force of each palm over the contact phase,
    a fifth-order ramp up to the mean of both palms' normal forces in the first wrench. summary: method
    ("optimal"/"naive"), status, cost, peak force, frame_P_origin_world_m, first wrenches, ..."""

    knots: ObjectTrajectory
    trajectory: ObjectTrajectory
    squeeze_t_s: Array
    squeeze_force_n: Array
    summary: dict[str, Any] = field(default_factory=dict)


def _write_traj(w: ArtifactWriter, topic: str, tr: ObjectTrajectory) -> None:
    w.write_rows(topic, ObjectKnot, tr.t_s, x=tr.x, xdot=tr.xdot, xddot=tr.xddot,
                 **{k: getattr(tr, k) for k in _WRENCHES})


def object_poses_world(tr: ObjectTrajectory, frame_P_origin_world_m: Array) -> tuple[Array, Array]:
    """The planned object pose in W at tr.t_s: p_W (n, 3) = origin of P + x[:3] (P has W's axes) and
    R_W (n, 3, 3) = R(roll, pitch, yaw)."""
    return np.asarray(frame_P_origin_world_m, dtype=float) + tr.x[:, :3], rotation_from_rpy(tr.x[:, 3:6])


def write_trajectory_channels(w: ArtifactWriter, result: PostcontactTrajectory) -> None:
    """Write knots, resampled trajectory and squeeze ramp into an open postcontact-trajectory writer, and the
    3D view (`/scene`, `/tf`: the box carried along the trajectory, the platform and the obstacles at env(t),
    the arms at q_init: the trajectory holds no joint angles; artifacts.scene_view)."""
    _write_traj(w, KNOTS_TOPIC, result.knots)
    _write_traj(w, TRAJECTORY_TOPIC, result.trajectory)
    w.write_rows(SQUEEZE_TOPIC, SqueezeRamp, result.squeeze_t_s, squeeze_force_n=result.squeeze_force_n)
    tr = result.trajectory
    p, R = object_poses_world(tr, frame_P_origin_world_m(w.scenario))
    write_scene_view(w, tr.t_s, object_track=BodyTrack(p, quat_wxyz_from_rotation(R)))


def _read_traj(table: dict[str, Array]) -> ObjectTrajectory:
    return ObjectTrajectory(table["t_s"], table["x"], table["xdot"], table["xddot"],
                            *(table[k] for k in _WRENCHES))


def read_postcontact_trajectory(path: str | Path, scenario: Scenario | None = None) -> PostcontactTrajectory:
    """Read and check a postcontact-trajectory artifact (made from `scenario`, if given). Raises BadInput."""
    a = open_artifact(path, kind=POSTCONTACT_TRAJECTORY.name, scenario=scenario)
    sq = a.table(SQUEEZE_TOPIC)
    return PostcontactTrajectory(_read_traj(a.table(KNOTS_TOPIC)), _read_traj(a.table(TRAJECTORY_TOPIC)),
                                 sq["t_s"], sq["squeeze_force_n"], a.summary)
