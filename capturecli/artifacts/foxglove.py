"""Foxglove standard messages (frame transforms, 3D scene primitives) so artifacts open in Foxglove."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from foxglove_schemas_protobuf.Color_pb2 import Color
from foxglove_schemas_protobuf.CubePrimitive_pb2 import CubePrimitive
from foxglove_schemas_protobuf.CylinderPrimitive_pb2 import CylinderPrimitive
from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.Pose_pb2 import Pose
from foxglove_schemas_protobuf.Quaternion_pb2 import Quaternion
from foxglove_schemas_protobuf.SceneEntity_pb2 import SceneEntity
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from foxglove_schemas_protobuf.SpherePrimitive_pb2 import SpherePrimitive
from foxglove_schemas_protobuf.Vector3_pb2 import Vector3
from google.protobuf.timestamp_pb2 import Timestamp

from capturecli.spatial import Array, quat_wxyz_from_rotation

WORLD_FRAME = "world"


def timestamp(t_s: float) -> Timestamp:
    ns = int(round(t_s * 1e9))
    return Timestamp(seconds=ns // 1_000_000_000, nanos=ns % 1_000_000_000)


def frame_transforms(t_s: float, frames: Mapping[str, tuple[Array, Array]], parent: str = WORLD_FRAME
                     ) -> FrameTransforms:
    """foxglove.FrameTransforms placing each child frame (name -> (p (3,), R (3, 3))) in `parent`."""
    return frame_transforms_wxyz(t_s, {name: (p, quat_wxyz_from_rotation(R)) for name, (p, R) in frames.items()},
                                 parent)


def frame_transforms_wxyz(t_s: float, frames: Mapping[str, tuple[Array, Array]], parent: str = WORLD_FRAME
                          ) -> FrameTransforms:
    """foxglove.FrameTransforms placing each child frame (name -> (p (3,), quaternion [w, x, y, z])) in
    `parent`."""
    ts = timestamp(t_s)
    return FrameTransforms(transforms=[
        FrameTransform(timestamp=ts, parent_frame_id=parent, child_frame_id=name,
                       translation=Vector3(x=p[0], y=p[1], z=p[2]), rotation=Quaternion(x=q[1], y=q[2], z=q[3],
                                                                                        w=q[0]))
        for name, (p, q) in frames.items()
    ])


def _color(rgba: Sequence[float]) -> Color:
    return Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])


_IDENTITY = Pose(position=Vector3(x=0, y=0, z=0), orientation=Quaternion(x=0, y=0, z=0, w=1))


def box_entity(frame_id: str, size_m: Sequence[float], rgba: Sequence[float]) -> SceneEntity:
    """A box centred on `frame_id`, drawn while the frame moves."""
    return SceneEntity(frame_id=frame_id, id=frame_id, frame_locked=True, cubes=[CubePrimitive(
        pose=_IDENTITY, size=Vector3(x=size_m[0], y=size_m[1], z=size_m[2]), color=_color(rgba))])


def sphere_entity(frame_id: str, radius_m: float, rgba: Sequence[float]) -> SceneEntity:
    d = 2.0 * radius_m
    return SceneEntity(frame_id=frame_id, id=frame_id, frame_locked=True, spheres=[SpherePrimitive(
        pose=_IDENTITY, size=Vector3(x=d, y=d, z=d), color=_color(rgba))])


def cylinder_entity(frame_id: str, radius_m: float, length_m: float, rgba: Sequence[float]) -> SceneEntity:
    d = 2.0 * radius_m
    return SceneEntity(frame_id=frame_id, id=frame_id, frame_locked=True, cylinders=[CylinderPrimitive(
        pose=_IDENTITY, size=Vector3(x=d, y=d, z=length_m), bottom_scale=1.0, top_scale=1.0,
        color=_color(rgba))])


def scene_update(t_s: float, entities: Sequence[SceneEntity]) -> SceneUpdate:
    ts = timestamp(t_s)
    for e in entities:
        e.timestamp.CopyFrom(ts)
    return SceneUpdate(entities=list(entities))


def stack_frames(names: Sequence[str], p: Array, R: Array) -> dict[str, tuple[Array, Array]]:
    """Helper: {name: (p[i], R[i])} from stacked arrays (len(names), 3) and (len(names), 3, 3)."""
    return {n: (np.asarray(p[i]), np.asarray(R[i])) for i, n in enumerate(names)}
