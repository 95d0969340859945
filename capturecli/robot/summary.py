"""A loaded robot's figures as plain data (what `capture robot show` prints, and its --json)."""

from __future__ import annotations

from typing import Any

from capturecli.robot.loader import Robot
from capturecli.robot.mjcf import ARMS


def robot_summary(robot: Robot) -> dict[str, Any]:
    """Name, model file, degrees of freedom, locked joints and, per arm, joints, limits and palm."""
    d = robot.description
    arms: dict[str, Any] = {}
    for arm in ARMS:
        a, loaded = d.arm(arm), robot.arms[arm]
        lim = loaded.limits
        plate = a.palm.plate
        arms[arm] = {
            "joints": loaded.joints,
            "joint_count": len(loaded.joints),
            "base": None if a.base is None else {"body": a.base.body, **a.base.pose.model_dump()},
            "palm_frame": a.palm.frame,
            "plate": {"radius_m": plate.radius_m, "thickness_m": plate.thickness_m, **plate.face.model_dump()},
            "limits": [{"joint": n, "position_min": lim.position_min[i], "position_max": lim.position_max[i],
                        "speed_max": lim.speed_max[i], "acceleration_max": lim.acceleration_max[i],
                        "effort_max": lim.effort_max[i], "servo_kp": a.servo.kp[i]}
                       for i, n in enumerate(loaded.joints)],
            "servo_damping_ratio": a.servo.damping_ratio,
        }
    return {"name": d.name, "description": d.description, "file": robot.file, "model_file": robot.source,
            "model_kind": robot.kind, "joints_in_model_file": robot.joints_in_file, "dof": robot.model.nv,
            "mujoco_dof": robot.mj_model.nv, "locked": robot.locked, "base": d.base.model_dump(),
            "collision": d.collision, "mass_kg": float(sum(robot.model.inertias[i].mass
                                                           for i in range(robot.model.njoints))),
            "arms": arms}
