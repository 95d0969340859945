"""Public UR5 data: kinematics, inertias and joint limits (Universal Robots, as in ROS ur_description).

Kinematics are the joint origins of ur_description's `ur5_robot.urdf` (the file example-robot-data
ships), so forward kinematics match it exactly. Masses and centres of mass are the same file's.
Inertias are its cylinder approximations (radius r, length l: Ixx = Iyy = m (3 r^2 + l^2) / 12,
Izz = m r^2 / 2) with one correction: for wrist_1, wrist_2 and wrist_3 that xacro used r = 0.6 m
instead of 0.06 m (a known typo that makes a 1.2 kg wrist 100 times too inert); r = 0.06 m here.
Limits: +-2 pi on every joint (the elbow's +-pi as in the URDF), 3.15 rad/s (shoulder and elbow) and
3.2 rad/s (wrists), 150 N m (shoulder and elbow) and 28 N m (wrists).
"""

from __future__ import annotations

import numpy as np

from capturecli.robot.ur_arm import JOINT_NAMES as JOINT_NAMES  # the UR arms' joint names, read as ur5.JOINT_NAMES
from capturecli.robot.ur_arm import LinkData, UrArm

HALF_PI = np.pi / 2


LINKS: tuple[LinkData, ...] = (
    LinkData("shoulder_link", "shoulder_pan", (0.0, 0.0, 0.089159), (0.0, 0.0, 0.0), (0, 0, 1),
             3.7, (0.0, 0.0, 0.0), 0.06, 0.15),
    LinkData("upper_arm_link", "shoulder_lift", (0.0, 0.13585, 0.0), (0.0, HALF_PI, 0.0), (0, 1, 0),
             8.393, (0.0, 0.0, 0.28), 0.06, 0.56),
    LinkData("forearm_link", "elbow", (0.0, -0.1197, 0.425), (0.0, 0.0, 0.0), (0, 1, 0),
             2.275, (0.0, 0.0, 0.25), 0.06, 0.5),
    LinkData("wrist_1_link", "wrist_1", (0.0, 0.0, 0.39225), (0.0, HALF_PI, 0.0), (0, 1, 0),
             1.219, (0.0, 0.0, 0.0), 0.06, 0.12),
    LinkData("wrist_2_link", "wrist_2", (0.0, 0.093, 0.0), (0.0, 0.0, 0.0), (0, 0, 1),
             1.219, (0.0, 0.0, 0.0), 0.06, 0.12),
    LinkData("wrist_3_link", "wrist_3", (0.0, 0.0, 0.09465), (0.0, 0.0, 0.0), (0, 1, 0),
             0.1879, (0.0, 0.0, 0.0), 0.06, 0.12),
)

BASE_MASS_KG = 4.0
# tool0 (the flange frame, z out of the flange) in the wrist_3_link frame.
TOOL0_XYZ_M = (0.0, 0.0823, 0.0)
TOOL0_RPY_RAD = (-HALF_PI, 0.0, 0.0)

POSITION_MIN_RAD = (-2 * np.pi, -2 * np.pi, -np.pi, -2 * np.pi, -2 * np.pi, -2 * np.pi)
POSITION_MAX_RAD = (2 * np.pi, 2 * np.pi, np.pi, 2 * np.pi, 2 * np.pi, 2 * np.pi)
VELOCITY_MAX_RAD_S = (3.15, 3.15, 3.15, 3.2, 3.2, 3.2)
EFFORT_MAX_NM = (150.0, 150.0, 150.0, 28.0, 28.0, 28.0)
# Not in the URDF: a conservative planning limit (the controller allows far more).
ACCELERATION_MAX_RAD_S2 = (4.0, 4.0, 4.0, 6.0, 6.0, 6.0)
# Reflected rotor inertia (kg m^2) of the harmonic drives, used by the physics only.
ARMATURE_KG_M2 = (0.1, 0.1, 0.05, 0.02, 0.02, 0.02)

# Collision capsules per link, in the link's frame: (radius m, from xyz, to xyz). Dimensions follow the
# UR5 housings (shoulder and elbow drives ~0.06 m radius, wrists ~0.045 m).
CAPSULES = {
    "shoulder_link": ((0.06, (0.0, 0.0, -0.03), (0.0, 0.0, 0.03)),),
    "upper_arm_link": ((0.06, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), (0.05, (0.0, 0.0, 0.07), (0.0, 0.0, 0.36)),
                       (0.05, (0.0, 0.0, 0.425), (0.0, -0.03, 0.425))),
    "forearm_link": ((0.04, (0.0, 0.0, 0.06), (0.0, 0.0, 0.35)),),
    "wrist_1_link": ((0.0425, (0.0, 0.01, 0.0), (0.0, 0.05, 0.0)),),
    "wrist_2_link": ((0.0425, (0.0, 0.0, 0.05), (0.0, 0.0, 0.06)),),
    "wrist_3_link": ((0.0375, (0.0, 0.03, 0.0), (0.0, 0.06, 0.0)),),
}
SERVO_KP = (6000.0, 6000.0, 4000.0, 800.0, 800.0, 400.0)  # N m / rad

UR5 = UrArm(
    links=LINKS, base_mass_kg=BASE_MASS_KG, base_diag_inertia_kg_m2=(0.0044, 0.0044, 0.0072),
    base_radius_m=0.075, base_height_m=0.086, tool0_xyz_m=TOOL0_XYZ_M, tool0_rpy_rad=TOOL0_RPY_RAD,
    capsules=CAPSULES, position_min_rad=POSITION_MIN_RAD, position_max_rad=POSITION_MAX_RAD,
    velocity_max_rad_s=VELOCITY_MAX_RAD_S, acceleration_max_rad_s2=ACCELERATION_MAX_RAD_S2,
    effort_max_nm=EFFORT_MAX_NM, armature_kg_m2=ARMATURE_KG_M2, servo_kp_nm_rad=SERVO_KP,
)
