"""The dual-UR5 description (MJCF), written by the project; pinocchio and MuJoCo both load it.

Both arms hang under one root body `robot` (pinocchio reads only the first body tree under
<worldbody>). Per arm `{arm}` in (left, right):
- bodies `{arm}_base_link`, `{arm}_shoulder_link` ... `{arm}_wrist_3_link` (UR5 data, see ur5.py),
  joints `{arm}_shoulder_pan` ... `{arm}_wrist_3`;
- body `{arm}_palm_link` at the tool flange (tool0): a 6-axis force/torque sensor site `{arm}_ft` at the
  flange (MuJoCo sensors `{arm}_ft_force`, `{arm}_ft_torque`: the wrench of the wrist on the palm body,
  in the site frame) and a flat round palm; site `{arm}_palm` at the centre of the palm's face, its z axis
  the palm's outward normal. This site is the end-effector frame of the paper (e_a, e_b).
- capsules for collision (group 3), and joint servos `{arm}_{joint}_servo` limited to the joint
  efforts (how a UR5 is driven: it tracks joint set-points). Each is an integrated-velocity servo: its
  activation is the joint's position set-point, ctrl the commanded joint velocity that moves it, and the
  torque kp (set-point - q) - kv qdot (kv from SERVO_DAMPRATIO). To hold a posture q, set the activation
  (`data.act`) to q and ctrl to 0; the contact stage also feeds velocity and torque forward through it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from capturecli.robot import ur5
from capturecli.spatial import quat_wxyz_from_rotation, rotation_from_rpy

if TYPE_CHECKING:
    from capturecli.scenario.models import JointLimits, RobotConfig

ArmName = Literal["left", "right"]
ARMS: tuple[ArmName, ...] = ("left", "right")

# Collision bitmasks shared by the robot description and the scene (contype / conaffinity).
ROBOT_BIT = 1
ENV_BIT = 2  # platform, obstacles, floor
OBJECT_BIT = 4

# Collision capsules per link, in the link's frame: (radius m, from xyz, to xyz). Dimensions follow the
# UR5 housings (shoulder and elbow drives ~0.06 m radius, wrists ~0.045 m).
_CAPSULES: dict[str, tuple[tuple[float, tuple[float, ...], tuple[float, ...]], ...]] = {
    "shoulder_link": ((0.06, (0.0, 0.0, -0.03), (0.0, 0.0, 0.03)),),
    "upper_arm_link": ((0.06, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), (0.05, (0.0, 0.0, 0.07), (0.0, 0.0, 0.36)),
                       (0.05, (0.0, 0.0, 0.425), (0.0, -0.03, 0.425))),
    "forearm_link": ((0.04, (0.0, 0.0, 0.06), (0.0, 0.0, 0.35)),),
    "wrist_1_link": ((0.0425, (0.0, 0.01, 0.0), (0.0, 0.05, 0.0)),),
    "wrist_2_link": ((0.0425, (0.0, 0.0, 0.05), (0.0, 0.0, 0.06)),),
    "wrist_3_link": ((0.0375, (0.0, 0.03, 0.0), (0.0, 0.06, 0.0)),),
}
BASE_RADIUS_M = 0.075
BASE_HEIGHT_M = 0.086
SERVO_KP = (6000.0, 6000.0, 4000.0, 800.0, 800.0, 400.0)  # N m / rad
SERVO_DAMPRATIO = 1.0
FT_SENSOR_MASS_KG = 0.3
PALM_DENSITY_KG_M3 = 2700.0  # aluminium plate


@dataclass(frozen=True)
class PalmGeometry:
    """The flat palm: a disc on a force/torque sensor on the tool flange (lengths in m)."""

    radius_m: float = 0.06
    thickness_m: float = 0.01
    ft_length_m: float = 0.0375

    @property
    def face_offset_m(self) -> float:
        """Distance from the flange (tool0) to the palm's face along the flange normal."""
        return self.ft_length_m + self.thickness_m


def _f(v: object) -> str:
    """Format numbers for XML with full precision."""
    arr = np.atleast_1d(np.asarray(v, dtype=float))
    return " ".join(f"{x:.17g}" for x in arr)


def _quat(rpy: tuple[float, float, float] | list[float]) -> str:
    return _f(quat_wxyz_from_rotation(rotation_from_rpy(rpy)))


def _link_xml(arm: str, idx: int, palm: PalmGeometry, limits: JointLimits, indent: str) -> str:
    """The XML of link `idx` of one arm and everything below it."""
    if idx == len(ur5.LINKS):
        return _palm_xml(arm, palm, indent)
    lo, hi, effort = limits.position_min_rad[idx], limits.position_max_rad[idx], limits.effort_max_nm[idx]
    link = ur5.LINKS[idx]
    name = f"{arm}_{link.name}"
    lines = [
        f'{indent}<body name="{name}" pos="{_f(link.joint_xyz_m)}" quat="{_quat(link.joint_rpy_rad)}">',
        f'{indent}  <inertial pos="{_f(link.com_m)}" mass="{link.mass_kg:.17g}" '
        f'diaginertia="{_f(link.diag_inertia_kg_m2)}"/>',
        f'{indent}  <joint name="{arm}_{link.joint}" axis="{_f(link.axis)}" '
        f'range="{_f([lo, hi])}" armature="{ur5.ARMATURE_KG_M2[idx]:.17g}" '
        f'actuatorfrcrange="{_f([-effort, effort])}"/>',
    ]
    for k, (r, a, b) in enumerate(_CAPSULES[link.name]):
        shape = f'type="sphere" pos="{_f(a)}"' if a == b else f'type="capsule" fromto="{_f(a)} {_f(b)}"'
        lines.append(f'{indent}  <geom name="{name}_c{k}" class="robot_collision" {shape} size="{r}"/>')
    lines.append(_link_xml(arm, idx + 1, palm, limits, indent + "  "))
    lines.append(f"{indent}</body>")
    return "\n".join(lines)


def _palm_xml(arm: str, palm: PalmGeometry, indent: str) -> str:
    plate_mass = PALM_DENSITY_KG_M3 * np.pi * palm.radius_m**2 * palm.thickness_m
    mass = FT_SENSOR_MASS_KG + plate_mass
    # Centre of mass of sensor + plate along the flange normal, and its inertia (cylinders).
    z_ft, z_plate = palm.ft_length_m / 2.0, palm.ft_length_m + palm.thickness_m / 2.0
    z_com = (FT_SENSOR_MASS_KG * z_ft + plate_mass * z_plate) / mass
    r_ft = 0.0375
    izz = FT_SENSOR_MASS_KG * r_ft**2 / 2 + plate_mass * palm.radius_m**2 / 2
    ixx = (
        FT_SENSOR_MASS_KG * (3 * r_ft**2 + palm.ft_length_m**2) / 12
        + FT_SENSOR_MASS_KG * (z_ft - z_com) ** 2
        + plate_mass * (3 * palm.radius_m**2 + palm.thickness_m**2) / 12
        + plate_mass * (z_plate - z_com) ** 2
    )
    name = f"{arm}_palm"
    return "\n".join([
        f'{indent}<body name="{name}_link" pos="{_f(ur5.TOOL0_XYZ_M)}" quat="{_quat(ur5.TOOL0_RPY_RAD)}">',
        f'{indent}  <inertial pos="0 0 {z_com:.17g}" mass="{mass:.17g}" diaginertia="{_f([ixx, ixx, izz])}"/>',
        f'{indent}  <site name="{arm}_ft" pos="0 0 0" size="0.01"/>',
        f'{indent}  <geom name="{arm}_ft_body" class="robot_collision" type="cylinder" size="{r_ft} '
        f'{palm.ft_length_m / 2:.17g}" pos="0 0 {z_ft:.17g}"/>',
        f'{indent}  <geom name="{name}_plate" class="robot_palm" type="cylinder" '
        f'size="{palm.radius_m:.17g} {palm.thickness_m / 2:.17g}" pos="0 0 {z_plate:.17g}"/>',
        f'{indent}  <site name="{name}" pos="0 0 {palm.face_offset_m:.17g}" size="0.005"/>',
        f"{indent}</body>",
    ])


def palm_geometry(robot: RobotConfig) -> PalmGeometry:
    """The palm dimensions a scenario asks for."""
    return PalmGeometry(robot.palm_radius_m, robot.palm_thickness_m, robot.ft_sensor_length_m)


def dual_arm_mjcf(robot: RobotConfig) -> str:
    """MJCF text of the dual-UR5 robot with each arm's base placed in the world as the scenario says,
    with the scenario's joint limits and palm.

    The root body `robot` also holds a pedestal under each base (a cylinder down to z = 0), the robot's
    fixed parts for collision checking.
    """
    palm = palm_geometry(robot)
    lim = robot.limits
    body_lines = []
    for arm in ARMS:
        base = robot.arm(arm).base
        p = base.p
        body_lines.append(
            f'    <body name="{arm}_base_link" pos="{_f(p)}" quat="{_quat(base.rpy_rad)}">\n'
            f'      <inertial pos="0 0 0" mass="{ur5.BASE_MASS_KG}" diaginertia="0.0044 0.0044 0.0072"/>\n'
            f'      <geom name="{arm}_base_c0" class="robot_collision" type="cylinder" '
            f'size="{BASE_RADIUS_M} {BASE_HEIGHT_M / 2}" pos="0 0 {BASE_HEIGHT_M / 2}"/>\n'
            + _link_xml(arm, 0, palm, lim, "      ")
            + "\n    </body>"
        )
        if p[2] > 0.02:
            body_lines.append(
                f'    <geom name="{arm}_pedestal" class="robot_collision" type="cylinder" '
                f'size="{BASE_RADIUS_M} {(p[2] - 0.005) / 2:.17g}" pos="{p[0]:.17g} {p[1]:.17g} '
                f'{(p[2] - 0.005) / 2:.17g}"/>'
            )
    actuators, sensors = [], []
    for arm in ARMS:
        for i, j in enumerate(ur5.JOINT_NAMES):
            actuators.append(
                f'    <intvelocity name="{arm}_{j}_servo" joint="{arm}_{j}" kp="{SERVO_KP[i]}" '
                f'dampratio="{SERVO_DAMPRATIO}" forcerange="{_f([-lim.effort_max_nm[i], lim.effort_max_nm[i]])}" '
                f'ctrlrange="{_f([-lim.velocity_max_rad_s[i], lim.velocity_max_rad_s[i]])}" '
                f'actrange="{_f([lim.position_min_rad[i], lim.position_max_rad[i]])}"/>'
            )
        sensors.append(f'    <force name="{arm}_ft_force" site="{arm}_ft"/>')
        sensors.append(f'    <torque name="{arm}_ft_torque" site="{arm}_ft"/>')
    excludes = "\n".join(
        f'    <exclude body1="{arm}_base_link" body2="{arm}_shoulder_link"/>' for arm in ARMS
    )
    mask_all = ROBOT_BIT | ENV_BIT | OBJECT_BIT
    return f"""<mujoco model="dual_ur5">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="robot_collision">
      <geom contype="{ROBOT_BIT}" conaffinity="{mask_all}" group="3" rgba="0.6 0.65 0.7 1"/>
    </default>
    <default class="robot_palm">
      <geom contype="{ROBOT_BIT}" conaffinity="{mask_all}" group="3" condim="4" rgba="0.2 0.2 0.25 1"/>
    </default>
  </default>
  <worldbody>
    <body name="robot">
{chr(10).join(body_lines)}
    </body>
  </worldbody>
  <contact>
{excludes}
  </contact>
  <actuator>
{chr(10).join(actuators)}
  </actuator>
  <sensor>
{chr(10).join(sensors)}
  </sensor>
</mujoco>
"""
