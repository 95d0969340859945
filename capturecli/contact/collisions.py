"""Unwanted contacts of the robot in the physics: anything a robot geom touches, except a palm plate on
the box."""

from __future__ import annotations

import mujoco
import numpy as np

from capturecli.robot.scene import MjScene
from capturecli.spatial import Array


def unwanted_contact_table(scene: MjScene) -> Array:
    """(ngeom, ngeom) bool: contacts that are a collision (any robot geom, except a palm plate on the box)."""
    m = scene.model
    robot = np.zeros(m.ngeom, dtype=bool)
    robot[list(scene.robot_geoms)] = True
    table = robot[:, None] | robot[None, :]
    obj = int(m.body_geomadr[scene.object_body])
    for plate in scene.palm_geoms.values():
        table[plate, obj] = table[obj, plate] = False
    return table


def robot_collisions(scene: MjScene, data: mujoco.MjData, unwanted: Array) -> list[str]:
    """The robot's unwanted contacts now (see unwanted_contact_table), as "geom / geom" names."""
    g = data.contact.geom[: data.ncon]
    bad = np.flatnonzero(unwanted[g[:, 0], g[:, 1]]) if g.size else ()
    return [f"{scene.model.geom(int(g[i, 0])).name} / {scene.model.geom(int(g[i, 1])).name}" for i in bad]
