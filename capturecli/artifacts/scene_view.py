"""The 3D scene for Foxglove in every artifact: the arms, the box, the platform and the obstacles, as the
Rerun recording shows them (capturecli.replay.geometry: the same MuJoCo bodies and collision geoms).

- `/scene` (foxglove.SceneUpdate), once: one entity per MuJoCo body of the scenario's scene (the robot's
  links with their collision capsules drawn as a cylinder and two spheres, the palm plates, the pedestals,
  `object` (the box), `platform`, `obstacle_{name}`), each fixed to the frame of its body's name.
- `/tf` (foxglove.FrameTransforms) at every sample: each body's frame in `world`, from the joint angles
  the artifact holds (else q_init) and the box and platform poses it holds (else env(t)); obstacles follow
  env(t); and the palm sites `left_palm`, `right_palm` (face centre, z the outward palm normal).
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np
from foxglove_schemas_protobuf.CubePrimitive_pb2 import CubePrimitive
from foxglove_schemas_protobuf.CylinderPrimitive_pb2 import CylinderPrimitive
from foxglove_schemas_protobuf.Pose_pb2 import Pose
from foxglove_schemas_protobuf.Quaternion_pb2 import Quaternion
from foxglove_schemas_protobuf.SceneEntity_pb2 import SceneEntity
from foxglove_schemas_protobuf.SpherePrimitive_pb2 import SpherePrimitive
from foxglove_schemas_protobuf.Vector3_pb2 import Vector3

from capturecli.artifacts.foxglove import frame_transforms_wxyz, scene_update, timestamp
from capturecli.artifacts.writer import ArtifactWriter
from capturecli.robot.mjcf import ARMS
from capturecli.robot.scene import MjScene, build_scene
from capturecli.scenario import Scenario
from capturecli.scenario.env import object_pose_riding
from capturecli.spatial import Array, quat_wxyz_from_rotation, rotation_from_quat_wxyz

SCENE_TOPIC = "/scene"
TF_TOPIC = "/tf"
_RGBA = {"robot": (0.6, 0.65, 0.7, 1.0), "palm": (0.2, 0.2, 0.25, 1.0), "object": (0.75, 0.55, 0.3, 1.0),
         "platform": (0.3, 0.45, 0.7, 1.0), "obstacle": (0.85, 0.3, 0.2, 0.6)}


class BodyTrack(NamedTuple):
    """World poses of a free body at the artifact's samples: p (n, 3) m, quaternions [w, x, y, z] (n, 4)."""

    p_world_m: Array
    quat_wxyz: Array


def _rgba(body: str, palm: bool = False) -> tuple[float, float, float, float]:
    """A body's colour by its name; `palm`: a palm plate's body (a robot file's may be named otherwise)."""
    if body.startswith("obstacle_"):
        return _RGBA["obstacle"]
    if body in ("object", "platform"):
        return _RGBA[body]
    return _RGBA["palm"] if palm or "palm" in body else _RGBA["robot"]


def _pose(p: Array, q_wxyz: Array) -> Pose:
    return Pose(position=Vector3(x=p[0], y=p[1], z=p[2]),
                orientation=Quaternion(w=q_wxyz[0], x=q_wxyz[1], y=q_wxyz[2], z=q_wxyz[3]))


def body_entities(scene: MjScene) -> list[SceneEntity]:
    """One frame-locked entity per body with geometry (the world's floor left out), in the body's frame."""
    m = scene.model
    out: dict[int, SceneEntity] = {}
    palms = set(scene.palm_bodies.values())
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b == 0:
            continue
        name = m.body(b).name
        e = out.setdefault(b, SceneEntity(frame_id=name, id=name, frame_locked=True))
        kind, size = m.geom_type[g], m.geom_size[g]
        pos, quat = m.geom_pos[g], m.geom_quat[g]
        r, h = float(size[0]), float(size[1])
        c = dict(zip("rgba", _rgba(name, b in palms), strict=True))
        if name == "platform":  # a platform that is no body (platform.solid: false) is translucent in the model
            c["a"] = min(c["a"], float(m.geom_rgba[g, 3]))
        if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:  # no capsule primitive: a cylinder and two end spheres
            e.cylinders.add(pose=_pose(pos, quat), size=Vector3(x=2 * r, y=2 * r, z=2 * h), bottom_scale=1.0,
                            top_scale=1.0, color=c)
            axis = rotation_from_quat_wxyz(quat)[:, 2]
            for end in (pos - h * axis, pos + h * axis):
                e.spheres.add(pose=_pose(end, quat), size=Vector3(x=2 * r, y=2 * r, z=2 * r), color=c)
        elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            e.cylinders.append(CylinderPrimitive(pose=_pose(pos, quat), size=Vector3(x=2 * r, y=2 * r, z=2 * h),
                                                 bottom_scale=1.0, top_scale=1.0, color=c))
        elif kind == mujoco.mjtGeom.mjGEOM_BOX:
            e.cubes.append(CubePrimitive(pose=_pose(pos, quat), size=Vector3(x=2 * size[0], y=2 * size[1],
                                                                             z=2 * size[2]), color=c))
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            e.spheres.append(SpherePrimitive(pose=_pose(pos, quat), size=Vector3(x=2 * r, y=2 * r, z=2 * r),
                                             color=c))
    return list(out.values())


def _env_track(poses: tuple[Array, Array]) -> BodyTrack:
    p, R = poses
    return BodyTrack(np.asarray(p, dtype=float), quat_wxyz_from_rotation(R))


def body_frames(scene: MjScene, s: Scenario, t_s: Array, q_rad: Array | None = None,
                object_track: BodyTrack | None = None, platform_track: BodyTrack | None = None
                ) -> tuple[list[str], Array, Array]:
    """Names of the frames (the bodies but the world, then the palm sites) and their world positions
    (n, k, 3) and quaternions [w, x, y, z] (n, k, 4) at t_s: the robot at q_rad (n, nq) (None: q_init
    throughout), the box and platform on their tracks (None: env(t), the box riding the platform), the
    obstacles at env(t). Raises ValueError if q_rad is not (n, nq) of the scene's robot."""
    m = scene.model
    d = mujoco.MjData(m)
    t = np.asarray(t_s, dtype=float)
    n, nq = len(t), len(scene.robot_qpos)
    q = np.broadcast_to(np.asarray(s.robot.q_init_rad, dtype=float), (n, nq)) if q_rad is None \
        else np.asarray(q_rad, dtype=float)
    if q.shape != (n, nq):
        raise ValueError(f"q_rad must be ({n}, {nq}) (the robot's joints at each sample), got {q.shape}")
    free = {scene.platform_qpos: platform_track or _env_track(s.platform.motion.pose_at(t)),
            scene.object_qpos: object_track or _env_track(object_pose_riding(s, t))}
    mocap = {scene.obstacle_mocap[o.name]: _env_track(o.motion.pose_at(t)) for o in s.obstacles}
    sites = [scene.palm_site[a] for a in ARMS]
    pos, quat = np.empty((n, m.nbody - 1 + len(sites), 3)), np.empty((n, m.nbody - 1, 4))
    site_R = np.empty((n, len(sites), 3, 3))
    for i in range(n):
        d.qpos[scene.robot_qpos] = q[i]
        for adr, track in free.items():
            d.qpos[adr:adr + 3], d.qpos[adr + 3:adr + 7] = track.p_world_m[i], track.quat_wxyz[i]
        for k, track in mocap.items():
            d.mocap_pos[k], d.mocap_quat[k] = track.p_world_m[i], track.quat_wxyz[i]
        mujoco.mj_kinematics(m, d)
        pos[i, :m.nbody - 1], quat[i] = d.xpos[1:], d.xquat[1:]
        pos[i, m.nbody - 1:] = d.site_xpos[sites]
        site_R[i] = d.site_xmat[sites].reshape(-1, 3, 3)
    names = [m.body(b).name for b in range(1, m.nbody)] + [f"{a}_palm" for a in ARMS]
    return names, pos, np.concatenate([quat, quat_wxyz_from_rotation(site_R)], axis=1)


def write_scene_view(
    w: ArtifactWriter,
    t_s: Array,
    *,
    q_rad: Array | None = None,
    object_track: BodyTrack | None = None,
    platform_track: BodyTrack | None = None,
) -> None:
    """Write `/scene` once and `/tf` at every t_s into an open artifact of w.scenario (see the module
    docstring and body_frames)."""
    s = w.scenario
    scene = build_scene(s)
    t = np.asarray(t_s, dtype=float)
    w.write(SCENE_TOPIC, float(t[0]), scene_update(float(t[0]), body_entities(scene)))
    names, pos, quat = body_frames(scene, s, t, q_rad, object_track, platform_track)
    # One message, refilled at each sample (building 20+ transforms anew per sample costs 7x the time).
    msg = frame_transforms_wxyz(float(t[0]), {name: (pos[0, k], quat[0, k]) for k, name in enumerate(names)})
    ps, qs = pos.tolist(), quat.tolist()
    for i, ti in enumerate(t):
        stamp = timestamp(float(ti))
        for k, tf in enumerate(msg.transforms):
            tf.timestamp.seconds, tf.timestamp.nanos = stamp.seconds, stamp.nanos
            v, r = tf.translation, tf.rotation
            v.x, v.y, v.z = ps[i][k]
            r.w, r.x, r.y, r.z = qs[i][k]
        w.write(TF_TOPIC, float(ti), msg)
