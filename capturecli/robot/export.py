"""The scenario's MuJoCo model as one MJCF file, for MuJoCo's own tools (`python -m mujoco.viewer
--mjcf=scene.xml`, `simulate scene.xml`).

It is the model the contact stage simulates (capturecli.robot.scene.build_scene), with the scene at t = 0
built in: the platform, the box and the obstacles at their env(0) poses, and a keyframe `start` holding
the arms at q_init (joint angles and servo set-points) with the same poses. The robot's collision geoms
move from group 3 to group 0 so the viewer shows them by default (groups change no physics).
"""

from __future__ import annotations

import mujoco
import numpy as np

from capturecli.robot.scene import build_scene, set_env, set_robot
from capturecli.scenario import Scenario

START_KEY = "start"


def scene_mjcf(s: Scenario) -> str:
    """MJCF text of the scenario's MuJoCo scene at t = 0 (see the module docstring)."""
    specs: list[mujoco.MjSpec] = []

    def keep(spec: mujoco.MjSpec) -> None:
        for g in spec.geoms:
            if g.group == 3:
                g.group = 0
        # MjSpec.to_xml writes an explicit inertial only with its frame set: the box's is its centroid.
        obj = spec.body("object")
        obj.ipos, obj.iquat = [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
        specs.append(spec)

    scene = build_scene(s, edit_spec=keep)
    m = scene.model
    d = mujoco.MjData(m)
    q0 = np.r_[s.robot.arm("left").q_init_rad, s.robot.arm("right").q_init_rad]
    set_robot(scene, d, q0)
    set_env(scene, d, s, 0.0)
    d.act[scene.robot_actuators] = q0  # the servos' set-points (one activation per actuator)
    spec = specs[0]
    # Free bodies start where env(0) puts them (their qpos0 is the body pose), obstacles likewise.
    for name, adr in (("platform", scene.platform_qpos), ("object", scene.object_qpos)):
        body = spec.body(name)
        body.pos, body.quat = d.qpos[adr:adr + 3].copy(), d.qpos[adr + 3:adr + 7].copy()
    for o in s.obstacles:
        k = scene.obstacle_mocap[o.name]
        body = spec.body(f"obstacle_{o.name}")
        body.pos, body.quat = d.mocap_pos[k].copy(), d.mocap_quat[k].copy()
    spec.add_key(name=START_KEY, time=0.0, qpos=d.qpos.copy(), qvel=d.qvel.copy(), act=d.act.copy(),
                 mpos=d.mocap_pos.ravel().copy(), mquat=d.mocap_quat.ravel().copy())
    spec.compile()
    return spec.to_xml()
