"""One Universal Robots arm as data: the links of its ROS ur_description URDF, its limits, and what the
project's MJCF generator (robot/mjcf.py) adds to them (collision capsules, drive armature, servo gains).

The UR arms share one kinematic structure (six revolute joints shoulder_pan ... wrist_3, tool0 on
wrist_3_link), so one generator serves every size: ur5.py and ur10.py hold the numbers.
"""

from __future__ import annotations

from typing import NamedTuple

JOINT_NAMES: tuple[str, ...] = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")

Vec3 = tuple[float, float, float]
# A collision capsule in its link's frame: (radius m, from xyz m, to xyz m); from == to makes a sphere.
Capsule = tuple[float, Vec3, Vec3]


class LinkData(NamedTuple):
    """One link: the joint that moves it, placed in its parent link's frame."""

    name: str
    joint: str
    joint_xyz_m: Vec3  # joint origin in the parent link frame
    joint_rpy_rad: Vec3
    axis: tuple[float, float, float]  # joint axis in this link's frame
    mass_kg: float
    com_m: Vec3  # centre of mass in this link's frame
    cylinder_radius_m: float  # of the inertia approximation
    cylinder_length_m: float

    @property
    def diag_inertia_kg_m2(self) -> tuple[float, float, float]:
        """Principal inertia about the centre of mass (cylinder along the link's z axis)."""
        m, r, length = self.mass_kg, self.cylinder_radius_m, self.cylinder_length_m
        ixx = m * (3.0 * r * r + length * length) / 12.0
        return (ixx, ixx, m * r * r / 2.0)


class UrArm(NamedTuple):
    """Everything the MJCF generator needs of one UR arm (lengths m, masses kg, angles rad)."""

    links: tuple[LinkData, ...]
    base_mass_kg: float
    base_diag_inertia_kg_m2: Vec3
    base_radius_m: float  # collision cylinder of the base housing (and its pedestal)
    base_height_m: float
    tool0_xyz_m: Vec3  # the flange frame (z out of the flange) in the wrist_3_link frame
    tool0_rpy_rad: Vec3
    capsules: dict[str, tuple[Capsule, ...]]  # per link name
    position_min_rad: tuple[float, ...]
    position_max_rad: tuple[float, ...]
    velocity_max_rad_s: tuple[float, ...]
    acceleration_max_rad_s2: tuple[float, ...]
    effort_max_nm: tuple[float, ...]
    armature_kg_m2: tuple[float, ...]  # reflected rotor inertia of the drives (physics only)
    servo_kp_nm_rad: tuple[float, ...]  # joint servo stiffness
