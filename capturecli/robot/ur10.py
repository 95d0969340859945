"""Public UR10 data: kinematics, inertias and joint limits (Universal Robots, as in ROS ur_description).

Kinematics, masses, centres of mass, inertias (cylinders of radius 0.075 m along each link's z axis) and
the position, speed and effort limits are those of ur_description's `ur10_robot.urdf` (the file
example-robot-data ships; tests/robots/test_ur10_pair.py compares them). Not in the URDF, chosen as the UR5's
(ur5.py): the planning acceleration limits, the drives' armature (twice the UR5's on the size-4 base and
shoulder drives) and the servo stiffness (effort / 0.025 rad on the base, shoulder and elbow, effort /
0.035 rad and effort / 0.07 rad on the wrists, as the UR5's). Collision capsules follow the UR10's
housings (base and shoulder drives 0.075 m radius, elbow 0.06 m, wrists 0.05 m).
"""

from __future__ import annotations

import numpy as np

from capturecli.robot.ur_arm import LinkData, UrArm

HALF_PI = np.pi / 2
R_M = 0.075  # the URDF's inertia cylinders

LINKS: tuple[LinkData, ...] = (
    LinkData("shoulder_link", "shoulder_pan", (0.0, 0.0, 0.1273), (0.0, 0.0, 0.0), (0, 0, 1),
             7.778, (0.0, 0.0, 0.0), R_M, 0.178),
    LinkData("upper_arm_link", "shoulder_lift", (0.0, 0.220941, 0.0), (0.0, HALF_PI, 0.0), (0, 1, 0),
             12.93, (0.0, 0.0, 0.306), R_M, 0.612),
    LinkData("forearm_link", "elbow", (0.0, -0.1719, 0.612), (0.0, 0.0, 0.0), (0, 1, 0),
             3.87, (0.0, 0.0, 0.28615), R_M, 0.5723),
    LinkData("wrist_1_link", "wrist_1", (0.0, 0.0, 0.5723), (0.0, HALF_PI, 0.0), (0, 1, 0),
             1.96, (0.0, 0.0, 0.0), R_M, 0.12),
    LinkData("wrist_2_link", "wrist_2", (0.0, 0.1149, 0.0), (0.0, 0.0, 0.0), (0, 0, 1),
             1.96, (0.0, 0.0, 0.0), R_M, 0.12),
    LinkData("wrist_3_link", "wrist_3", (0.0, 0.0, 0.1157), (0.0, 0.0, 0.0), (0, 1, 0),
             0.202, (0.0, 0.0, 0.0), R_M, 0.12),
)

UR10 = UrArm(
    links=LINKS,
    base_mass_kg=4.0,
    base_diag_inertia_kg_m2=(0.0061063308908, 0.0061063308908, 0.01125),
    base_radius_m=0.09,
    base_height_m=0.1,
    tool0_xyz_m=(0.0, 0.0922, 0.0),
    tool0_rpy_rad=(-HALF_PI, 0.0, 0.0),
    capsules={
        "shoulder_link": ((0.075, (0.0, 0.0, -0.04), (0.0, 0.0, 0.04)),),
        "upper_arm_link": ((0.075, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), (0.06, (0.0, 0.0, 0.09), (0.0, 0.0, 0.52)),
                           (0.06, (0.0, 0.0, 0.612), (0.0, -0.05, 0.612))),
        "forearm_link": ((0.05, (0.0, 0.0, 0.07), (0.0, 0.0, 0.5)),),
        "wrist_1_link": ((0.05, (0.0, 0.01, 0.0), (0.0, 0.07, 0.0)),),
        "wrist_2_link": ((0.05, (0.0, 0.0, 0.05), (0.0, 0.0, 0.07)),),
        "wrist_3_link": ((0.045, (0.0, 0.03, 0.0), (0.0, 0.06, 0.0)),),
    },
    position_min_rad=(-2 * np.pi, -2 * np.pi, -np.pi, -2 * np.pi, -2 * np.pi, -2 * np.pi),
    position_max_rad=(2 * np.pi, 2 * np.pi, np.pi, 2 * np.pi, 2 * np.pi, 2 * np.pi),
    velocity_max_rad_s=(2.16, 2.16, 3.15, 3.2, 3.2, 3.2),
    acceleration_max_rad_s2=(4.0, 4.0, 4.0, 6.0, 6.0, 6.0),
    effort_max_nm=(330.0, 330.0, 150.0, 54.0, 54.0, 54.0),
    armature_kg_m2=(0.2, 0.2, 0.05, 0.02, 0.02, 0.02),
    servo_kp_nm_rad=(13200.0, 13200.0, 6000.0, 1540.0, 1540.0, 770.0),
)
