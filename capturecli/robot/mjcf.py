"""The dual-UR description (MJCF: two UR5s by default), written by the project; pinocchio and MuJoCo both load it.

Both arms hang under one root body `robot` (pinocchio reads only the first body tree under
<worldbody>). Per arm `{arm}` in (left, right):
- bodies `{arm}_base_link`, `{arm}_shoulder_link` ... `{arm}_wrist_3_link` (a UR arm's data: ur5.py, ur10.py),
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
from capturecli.robot.ur_arm import JOINT_NAMES, UrArm
from capturecli.spatial import quat_wxyz_from_rotation, rotation_from_rpy

if TYPE_CHECKING:
    from capturecli.scenario.models import JointLimits, RobotConfig

ArmName = Literal["left", "right"]
ARMS: tuple[ArmName, ...] = ("left", "right")

# Collision bitmasks shared by the robot description and the scene (contype / conaffinity).
ROBOT_BIT = 1
ENV_BIT = 2  # platform, obstacles, floor
OBJECT_BIT = 4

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


def _link_xml(ur: UrArm, arm: str, idx: int, palm: PalmGeometry, limits: JointLimits, indent: str,
              with_plate: bool) -> str:
    """The XML of link `idx` of one arm and everything below it."""
    if idx == len(ur.links):
        return _palm_xml(ur, arm, palm, indent, with_plate)
    lo, hi, effort = limits.position_min_rad[idx], limits.position_max_rad[idx], limits.effort_max_nm[idx]
    link = ur.links[idx]
    name = f"{arm}_{link.name}"
    lines = [
        f'{indent}<body name="{name}" pos="{_f(link.joint_xyz_m)}" quat="{_quat(link.joint_rpy_rad)}">',
        f'{indent}  <inertial pos="{_f(link.com_m)}" mass="{link.mass_kg:.17g}" '
        f'diaginertia="{_f(link.diag_inertia_kg_m2)}"/>',
        f'{indent}  <joint name="{arm}_{link.joint}" axis="{_f(link.axis)}" '
        f'range="{_f([lo, hi])}" armature="{ur.armature_kg_m2[idx]:.17g}" '
        f'actuatorfrcrange="{_f([-effort, effort])}"/>',
    ]
    for k, (r, a, b) in enumerate(ur.capsules[link.name]):
        shape = f'type="sphere" pos="{_f(a)}"' if a == b else f'type="capsule" fromto="{_f(a)} {_f(b)}"'
        lines.append(f'{indent}  <geom name="{name}_c{k}" class="robot_collision" {shape} size="{r}"/>')
    lines.append(_link_xml(ur, arm, idx + 1, palm, limits, indent + "  ", with_plate))
    lines.append(f"{indent}</body>")
    return "\n".join(lines)


def _palm_xml(ur: UrArm, arm: str, palm: PalmGeometry, indent: str, with_plate: bool) -> str:
    """The palm body on the flange: the F/T sensor (site and housing) and, `with_plate`, the plate and the
    palm site at its face (a robot file adds both from its palm section instead)."""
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
    plate = [
        f'{indent}  <geom name="{name}_plate" class="robot_palm" type="cylinder" '
        f'size="{palm.radius_m:.17g} {palm.thickness_m / 2:.17g}" pos="0 0 {z_plate:.17g}"/>',
        f'{indent}  <site name="{name}" pos="0 0 {palm.face_offset_m:.17g}" size="0.005"/>',
    ]
    return "\n".join([
        f'{indent}<body name="{name}_link" pos="{_f(ur.tool0_xyz_m)}" quat="{_quat(ur.tool0_rpy_rad)}">',
        f'{indent}  <inertial pos="0 0 {z_com:.17g}" mass="{mass:.17g}" diaginertia="{_f([ixx, ixx, izz])}"/>',
        f'{indent}  <site name="{arm}_ft" pos="0 0 0" size="0.01"/>',
        f'{indent}  <geom name="{arm}_ft_body" class="robot_collision" type="cylinder" size="{r_ft} '
        f'{palm.ft_length_m / 2:.17g}" pos="0 0 {z_ft:.17g}"/>',
        *(plate if with_plate else []),
        f"{indent}</body>",
    ])


def palm_geometry(robot: RobotConfig) -> PalmGeometry:
    """The palm dimensions a scenario asks for."""
    return PalmGeometry(robot.palm_radius_m, robot.palm_thickness_m, robot.ft_sensor_length_m)


def dual_arm_mjcf(robot: RobotConfig, ur: UrArm = ur5.UR5, model_name: str = "dual_ur5",
                  with_plates: bool = True) -> str:
    """MJCF text of two `ur` arms (default: the UR5) with each arm's base placed in the world as the scenario
    says, with the scenario's joint limits and palm (without the palm plates and sites when not
    `with_plates`: the model file of a robot file, whose palm section adds them).

    The root body `robot` also holds a pedestal under each base (a cylinder down to z = 0), the robot's
    fixed parts for collision checking.
    """
    palm = palm_geometry(robot)
    lim = robot.limits
    body_lines = []
    base_inertia = " ".join(map(repr, ur.base_diag_inertia_kg_m2))
    for arm in ARMS:
        base = robot.arm(arm).base
        p = base.p
        body_lines.append(
            f'    <body name="{arm}_base_link" pos="{_f(p)}" quat="{_quat(base.rpy_rad)}">\n'
            f'      <inertial pos="0 0 0" mass="{ur.base_mass_kg}" diaginertia="{base_inertia}"/>\n'
            f'      <geom name="{arm}_base_c0" class="robot_collision" type="cylinder" '
            f'size="{ur.base_radius_m} {ur.base_height_m / 2}" pos="0 0 {ur.base_height_m / 2}"/>\n'
            + _link_xml(ur, arm, 0, palm, lim, "      ", with_plates)
            + "\n    </body>"
        )
        if p[2] > 0.02:
            body_lines.append(
                f'    <geom name="{arm}_pedestal" class="robot_collision" type="cylinder" '
                f'size="{ur.base_radius_m} {(p[2] - 0.005) / 2:.17g}" pos="{p[0]:.17g} {p[1]:.17g} '
                f'{(p[2] - 0.005) / 2:.17g}"/>'
            )
    actuators, sensors = [], []
    for arm in ARMS:
        for i, j in enumerate(JOINT_NAMES):
            actuators.append(
                f'    <intvelocity name="{arm}_{j}_servo" joint="{arm}_{j}" kp="{ur.servo_kp_nm_rad[i]}" '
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
    return f"""<mujoco model="{model_name}">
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
