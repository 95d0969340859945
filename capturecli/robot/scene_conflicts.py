"""Does the scene contradict its own prediction? An obstacle that runs into the object.

The stages plan for the object as env(t) predicts it (riding the platform, or drifting free) until the end of
contact; an obstacle whose known motion passes through the object would push it off that prediction in the
physics (a mocap body moves whatever it meets), so every plan made for the scenario would be for a world that
cannot happen. Checked on MuJoCo's geom distances (mj_geomDistance, exact for the primitives used) at every
`STEP_S` from 0 to the end of contact: an obstacle that crosses the object between two samples faster than its
size is missed (at 1 m/s, 10 mm; the shipped obstacles are at least 40 mm thick).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import mujoco
import numpy as np

from capturecli.errors import BadInput
from capturecli.robot.scene import build_scene
from capturecli.scenario.env import object_pose_riding
from capturecli.spatial import quat_wxyz_from_rotation

if TYPE_CHECKING:
    from capturecli.scenario import Scenario

STEP_S = 0.01
SEARCH_M = 0.05  # distances beyond this are not resolved (only whether a pair overlaps matters)


class ObstacleHit(NamedTuple):
    """The first instant (s) an obstacle overlaps the object, and how deep (m)."""

    obstacle: str
    t_s: float
    depth_m: float


def obstacle_hits_object(s: Scenario) -> ObstacleHit | None:
    """The first overlap of an obstacle with the predicted object from 0 to the end of contact, or None."""
    if not s.obstacles:
        return None
    scene = build_scene(s)
    m, d = scene.model, scene.new_data()
    t = np.arange(0.0, s.phases.contact_end_s + 0.5 * STEP_S, STEP_S)
    p_obj, R_obj = object_pose_riding(s, t)
    q_obj = quat_wxyz_from_rotation(R_obj)
    obj = [g for g in range(m.ngeom) if int(m.geom_bodyid[g]) == scene.object_body]
    tracks = []
    for o in s.obstacles:
        p, R = o.motion.pose_at(t)
        body = m.body(f"obstacle_{o.name}").id
        tracks.append((o.name, scene.obstacle_mocap[o.name], p, quat_wxyz_from_rotation(R),
                       [g for g in range(m.ngeom) if int(m.geom_bodyid[g]) == body]))
    adr = scene.object_qpos
    for i in range(len(t)):
        d.qpos[adr:adr + 3], d.qpos[adr + 3:adr + 7] = p_obj[i], q_obj[i]
        for _, k, p, q, _ in tracks:
            d.mocap_pos[k], d.mocap_quat[k] = p[i], q[i]
        mujoco.mj_kinematics(m, d)
        for name, _, _, _, geoms in tracks:
            depth = max(-mujoco.mj_geomDistance(m, d, a, b, SEARCH_M, None) for a in geoms for b in obj)
            if depth > 0.0:
                return ObstacleHit(name, float(t[i]), depth)
    return None


def refuse_obstacle_hits(s: Scenario, where: str) -> None:
    """BadInput (exit 2) naming the obstacle when one runs into the predicted object (see the module docstring)."""
    hit = obstacle_hits_object(s)
    if hit is None:
        return
    riding = "riding the platform" if s.platform.solid else "drifting free"
    raise BadInput(
        f"{where}: obstacles: obstacle {hit.obstacle!r} runs into the object at t = {hit.t_s:.2f} s "
        f"({hit.depth_m * 1e3:.1f} mm deep), where the object is predicted {riding} until the end of contact: in "
        "the physics it would push the object away, and no plan made for the scenario would hold. Move the obstacle "
        "or change its motion so that it passes clear of the object.")
