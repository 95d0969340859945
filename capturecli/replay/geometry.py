"""The MuJoCo scene in Rerun: every body's collision geometry (logged once, static, in the body frame)
and body poses over time (one Transform3D column per body, sent column-wise)."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
import rerun as rr

from capturecli.replay.columns import ColumnSender
from capturecli.robot.scene import MjScene
from capturecli.spatial import Array

WORLD = "world"
_COLOURS = {"robot": (150, 160, 175), "palm": (40, 40, 55), "object": (190, 140, 75),
            "platform": (75, 115, 180), "obstacle": (215, 75, 50)}


def _colour(name: str, palm: bool = False) -> tuple[int, int, int]:
    """A body's colour by its name; `palm`: a palm plate's body (a robot file's may be named otherwise)."""
    if name.startswith("obstacle_"):
        return _COLOURS["obstacle"]
    if name in ("object", "platform"):
        return _COLOURS[name]
    return _COLOURS["palm"] if palm or "palm" in name or "_ft" in name else _COLOURS["robot"]


def body_entity(model: mujoco.MjModel, body: int) -> str:
    """Entity path of a body: world/<body name> (all bodies flat under the world)."""
    return f"{WORLD}/{model.body(body).name}"


def xyzw(q_wxyz: Array) -> Array:
    """MuJoCo [w, x, y, z] to Rerun [x, y, z, w] quaternions, shape (..., 4)."""
    q = np.asarray(q_wxyz, dtype=float)
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def log_geometry(sender: ColumnSender, scene: MjScene, bodies: list[int]) -> None:
    """Log the collision geoms of `bodies`, static, each under <body entity>/<geom name>."""
    m = scene.model
    palms = set(scene.palm_bodies.values())
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b not in bodies:
            continue
        name = m.geom(g).name or f"geom{g}"
        path = f"{body_entity(m, b)}/{name}"
        sender.static(path, rr.Transform3D(translation=m.geom_pos[g], quaternion=xyzw(m.geom_quat[g])))
        size, kind = m.geom_size[g], m.geom_type[g]
        colour: tuple[int, ...] = _colour(m.body(b).name, b in palms)
        if m.body(b).name == "platform" and m.geom_rgba[g, 3] < 1.0:  # no body (platform.solid: false): a ghost
            colour = (*colour, int(round(255 * float(m.geom_rgba[g, 3]))))
        if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            prim = rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]], translations=[[0, 0, -size[1]]],
                                 colors=[colour])
        elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            prim = rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=[colour])
        elif kind == mujoco.mjtGeom.mjGEOM_BOX:
            prim = rr.Boxes3D(half_sizes=[size], colors=[colour])
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            prim = rr.Ellipsoids3D(radii=[size[0]], colors=[colour])
        else:
            continue
        sender.static(path, prim)


def body_poses(scene: MjScene, t_s: Array, set_state: Callable[[mujoco.MjData, float, int], None],
               bodies: list[int]) -> tuple[Array, Array]:
    """World positions (n, len(bodies), 3) and quaternions wxyz (n, len(bodies), 4) of `bodies` at each time,
    after `set_state(data, t, i)` has put the scene in its state at sample i."""
    m = scene.model
    d = mujoco.MjData(m)
    pos = np.empty((len(t_s), len(bodies), 3))
    quat = np.empty((len(t_s), len(bodies), 4))
    for i, t in enumerate(t_s):
        set_state(d, float(t), i)
        mujoco.mj_kinematics(m, d)
        pos[i] = d.xpos[bodies]
        quat[i] = d.xquat[bodies]
    return pos, quat


def send_body_poses(sender: ColumnSender, scene: MjScene, t_s: Array, bodies: list[int], pos: Array,
                    quat: Array) -> None:
    """One Transform3D column per body (world poses; the bodies sit flat under `world`)."""
    for k, b in enumerate(bodies):
        sender.send(body_entity(scene.model, b), t_s,
                    rr.Transform3D.columns(translation=pos[:, k], quaternion=xyzw(quat[:, k])))


def log_static_poses(sender: ColumnSender, scene: MjScene, bodies: list[int], pos: Array, quat: Array) -> None:
    """Fixed world poses (len(bodies), 3) and (len(bodies), 4) of bodies that do not move in the recording."""
    for k, b in enumerate(bodies):
        sender.static(body_entity(scene.model, b), rr.Transform3D(translation=pos[k], quaternion=xyzw(quat[k])))


def robot_bodies(scene: MjScene) -> list[int]:
    """Bodies of the robot, including the fixed ones (arm bases, a humanoid's locked torso)."""
    return list(scene.robot_bodies)


def scene_bodies(scene: MjScene) -> list[int]:
    """Platform, object and obstacles."""
    m = scene.model
    out = [scene.platform_body, scene.object_body]
    out += [m.body(f"obstacle_{n}").id for n in scene.obstacle_mocap]
    return out
