"""The scenario: one capture, described in SI units, radians and explicit frames (pydantic v2).

Frames used by the fields below:
- world W: z up, gravity along -z. The platform travels in it.
- object frame O: the box's centroid, axes along its edges (`object.size_m` is along x, y, z of O).
- post-contact frame P: origin at the object's centroid at the end of the contact phase, axes parallel
  to the world's. Every `postcontact` position (goal, state limits) is in P; orientations are the
  object's Z-Y-X Euler angles [roll, pitch, yaw] relative to the world.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from capturecli.robot import ur5
from capturecli.scenario.base import (
    Model,
    Pose,
    PositiveFloat,
    PositiveVec3,
    PositiveVec6,
    Vec3,
)
from capturecli.scenario.controller_settings import ControllerConfig, SimulationConfig
from capturecli.scenario.motion import Motion
from capturecli.scenario.postcontact_settings import PostcontactConfig
from capturecli.scenario.precontact_settings import PrecontactConfig
from capturecli.scenario.sensing_settings import EstimationConfig, SensingConfig
from capturecli.scenario.shapes import Shape
from capturecli.scenario.success_settings import SuccessCriteria
from capturecli.scenario.world_settings import WorldConfig
from capturecli.yamlio import FieldProblems

ArmName = Literal["left", "right"]
MAX_PHASE_TIME_S = 3600.0
PhaseTime = Annotated[float, Field(gt=0.0, le=MAX_PHASE_TIME_S)]
MAX_OBSTACLES = 16
MAX_SEED = 2**32 - 1  # OMPL and numpy take any seed up to here (the planner adds retry strides to it)
Face = Literal["+x", "-x", "+y", "-y", "+z", "-z"]
Joint6 = Annotated[list[float], Field(min_length=6, max_length=6)]
# One arm's joint angles: as many as the robot's arm has (6 to 16: robot/description.py's bounds).
JointAngles = Annotated[list[float], Field(min_length=6, max_length=16)]
DUAL_UR5 = "dual_ur5"


# --------------------------------------------------------------------------------------------- robot
class JointLimits(Model):
    """Per-joint limits of one UR5 arm, in joint order shoulder_pan ... wrist_3 (defaults: UR5 data)."""

    position_min_rad: Joint6 = Field(default_factory=lambda: list(ur5.POSITION_MIN_RAD))
    position_max_rad: Joint6 = Field(default_factory=lambda: list(ur5.POSITION_MAX_RAD))
    velocity_max_rad_s: PositiveVec6 = Field(default_factory=lambda: list(ur5.VELOCITY_MAX_RAD_S))
    acceleration_max_rad_s2: PositiveVec6 = Field(default_factory=lambda: list(ur5.ACCELERATION_MAX_RAD_S2))
    effort_max_nm: PositiveVec6 = Field(default_factory=lambda: list(ur5.EFFORT_MAX_NM))

    @model_validator(mode="after")
    def _ordered(self) -> JointLimits:
        for i, (lo, hi) in enumerate(zip(self.position_min_rad, self.position_max_rad, strict=True)):
            if not lo < hi:
                raise ValueError(
                    f"joint {i} ({ur5.JOINT_NAMES[i]}): position_min_rad {lo} must be below "
                    f"position_max_rad {hi}"
                )
        return self


class ArmConfig(Model):
    """One arm: where its base sits in the world (dual_ur5 only: a robot file places its own arms) and its
    joint angles at t = 0, base to palm (as many as the arm has joints)."""

    base: Pose | None = None
    q_init_rad: JointAngles


# Fields only the built-in dual UR5 reads; a robot file gives its own (robot/description.py).
_DUAL_UR5_ONLY = ("limits", "palm_radius_m", "palm_thickness_m", "ft_sensor_length_m")


class RobotConfig(Model):
    """The dual-arm robot. `left` is arm a, `right` is arm b of the paper when `master` is left.

    model: `dual_ur5` (the default: two UR5s built from this section's bases, limits and palm) or a robot file
    (docs/robots.md): a shipped robot's name (`valkyrie`, `ur5_pair`) or a path to a robot YAML, relative to
    the working folder. A robot file carries its own bases, limits and palms."""

    model: Annotated[str, Field(min_length=1, max_length=4096)] = DUAL_UR5
    master: ArmName = "left"
    left: ArmConfig
    right: ArmConfig
    limits: JointLimits = Field(default_factory=JointLimits)
    palm_radius_m: PositiveFloat = 0.06
    palm_thickness_m: PositiveFloat = 0.01
    ft_sensor_length_m: PositiveFloat = 0.0375

    @property
    def is_dual_ur5(self) -> bool:
        return self.model == DUAL_UR5

    @model_validator(mode="after")
    def _initial_within_limits(self) -> RobotConfig:
        problems: list[tuple[tuple[str | int, ...], str]] = []
        if not self.is_dual_ur5:  # the robot file's joints and limits: scenario/robot_checks.py
            problems += [((arm, "base"), f"the robot file {self.model!r} places its arms; a base is given only with "
                          "model: dual_ur5 (move the robot in its file)")
                         for arm in ("left", "right") if getattr(self, arm).base is not None]
            # a field left at its default is no claim (a dumped and re-read scenario carries every default)
            defaults = RobotConfig.model_fields
            problems += [((f,), f"only model: dual_ur5 reads {f}; the robot file {self.model!r} gives its own limits "
                          "and palms") for f in _DUAL_UR5_ONLY if f in self.model_fields_set
                         and getattr(self, f) != defaults[f].get_default(call_default_factory=True)]
            if problems:
                raise FieldProblems(problems)
            return self
        for arm in ("left", "right"):
            if getattr(self, arm).base is None:
                problems.append(((arm,), "base is required with model: dual_ur5 (where the arm's base sits in the "
                                 "world)"))
            if len(getattr(self, arm).q_init_rad) != 6:
                problems.append(((arm, "q_init_rad"), f"a UR5 arm has 6 joints, got "
                                 f"{len(getattr(self, arm).q_init_rad)} angles"))
        if problems:
            raise FieldProblems(problems)
        lo, hi = self.limits.position_min_rad, self.limits.position_max_rad
        for arm in ("left", "right"):
            q = getattr(self, arm).q_init_rad
            for i, qi in enumerate(q):
                if not lo[i] <= qi <= hi[i]:
                    raise ValueError(
                        f"{arm}.q_init_rad[{i}] = {qi} is outside the joint limits [{lo[i]}, {hi[i]}]"
                    )
        return self

    def arm(self, name: ArmName) -> ArmConfig:
        return self.left if name == "left" else self.right

    @property
    def q_init_rad(self) -> np.ndarray:
        """Both arms' joint angles at t = 0, [left, right] (rad): the robot's q order."""
        return np.r_[self.left.q_init_rad, self.right.q_init_rad]

    @property
    def slave(self) -> ArmName:
        return "right" if self.master == "left" else "left"


# -------------------------------------------------------------------------------- object & platform
class FrictionConfig(Model):
    """Palm-object friction: Coulomb coefficient mu and torsional coefficient mu' (a length, m: the
    largest torsional moment about the contact normal is mu' times the normal force)."""

    mu: PositiveFloat
    mu_torsion_m: PositiveFloat


class Twist(Model):
    """A twist in the world frame: linear velocity of the centroid and angular velocity."""

    linear_m_s: Vec3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    angular_rad_s: Vec3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class ObjectConfig(Model):
    """The box to capture. `pose` is its centroid's pose in the world at t = 0; it rides the platform
    until the palms take it."""

    size_m: PositiveVec3
    mass_kg: PositiveFloat
    inertia_kg_m2: PositiveVec3 | None = Field(
        default=None, description="principal inertia about the centroid in frame O; default: solid box"
    )
    pose: Pose
    twist: Twist | None = Field(
        default=None, description="initial twist; default (and required value): the platform's at t = 0"
    )
    friction: FrictionConfig

    @property
    def inertia_diag_kg_m2(self) -> np.ndarray:
        """Principal inertia about the centroid, in frame O (kg m^2)."""
        if self.inertia_kg_m2 is not None:
            return np.asarray(self.inertia_kg_m2, dtype=float)
        a, b, c = self.size_m
        m = self.mass_kg
        return np.array([b * b + c * c, a * a + c * c, a * a + b * b]) * m / 12.0


class PlatformConfig(Model):
    """The moving platform (a box) that carries the object; `motion` moves its centroid. With solid: false
    it is only the object's drift (a free-floating object in zero gravity: nothing touches it)."""

    size_m: PositiveVec3
    motion: Motion
    solid: bool = Field(
        default=True, description="false: the platform is no body, only the motion the object drifts with until "
        "the robot touches it (a free-floating object; needs postcontact.gravity: false and a static or "
        "constant_velocity motion): the physics, the planner and the carry check see no platform, and the object "
        "need not rest on it")


class Obstacle(Model):
    """A body whose motion is known: the arms must not touch it during pre-contact."""

    name: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_\-]+$")]
    shape: Shape
    motion: Motion


# ------------------------------------------------------------------------------------------ phases
class Phases(Model):
    """Phase boundaries (s from t = 0): pre-contact [0, precontact_end_s], contact up to contact_end_s,
    post-contact up to postcontact_end_s."""

    precontact_end_s: PhaseTime = 10.0
    contact_end_s: PhaseTime = 15.0
    postcontact_end_s: PhaseTime = 20.0

    @model_validator(mode="after")
    def _increasing(self) -> Phases:
        if not self.precontact_end_s < self.contact_end_s < self.postcontact_end_s:
            raise ValueError(
                "phase times must increase: precontact_end_s < contact_end_s < postcontact_end_s, got "
                f"{self.precontact_end_s}, {self.contact_end_s}, {self.postcontact_end_s}"
            )
        return self

    @property
    def postcontact_duration_s(self) -> float:
        return self.postcontact_end_s - self.contact_end_s


# ----------------------------------------------------------------------------------------- contact
_FACE_AXES = {"x": 0, "y": 1, "z": 2}


def face_outward_normal(face: Face) -> np.ndarray:
    """Outward unit normal of a box face in frame O ("+x" -> [1, 0, 0])."""
    n = np.zeros(3)
    n[_FACE_AXES[face[1]]] = 1.0 if face[0] == "+" else -1.0
    return n


class PalmContact(Model):
    """Where one palm takes the object: a face of the box and, optionally, a point on it (frame O)."""

    face: Face
    point_m: Vec3 | None = Field(default=None, description="contact point in frame O; default: face centre")


class ContactConfig(Model):
    """Contact geometry, the pre-contact standoff and the timing of the contact phase."""

    left: PalmContact = Field(default_factory=lambda: PalmContact(face="-x"))
    right: PalmContact = Field(default_factory=lambda: PalmContact(face="+x"))
    standoff_m: PositiveFloat = Field(
        default=0.05, description="pre-contact gap between each palm and its face, along the normal"
    )

    @model_validator(mode="after")
    def _opposite_faces(self) -> ContactConfig:
        if self.left.face[1] != self.right.face[1] or self.left.face[0] == self.right.face[0]:
            raise ValueError(
                f"the palms must take opposite faces to squeeze the box, got left {self.left.face!r} "
                f"and right {self.right.face!r}"
            )
        return self

    def palm(self, arm: str) -> PalmContact:
        return self.left if arm == "left" else self.right


# -------------------------------------------------------------------------------------------- root
class Scenario(Model):
    """One capture: the robot, the object on its platform, obstacles, phases and every stage's settings."""

    name: Annotated[str, Field(min_length=1)]
    description: str = ""
    seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = 0
    robot: RobotConfig
    object: ObjectConfig
    platform: PlatformConfig
    obstacles: Annotated[list[Obstacle], Field(max_length=MAX_OBSTACLES)] = Field(default_factory=list)
    phases: Phases = Field(default_factory=Phases)
    contact: ContactConfig = Field(default_factory=ContactConfig)
    precontact: PrecontactConfig = Field(default_factory=PrecontactConfig)
    postcontact: PostcontactConfig = Field(default_factory=PostcontactConfig)
    controller: ControllerConfig = Field(default_factory=ControllerConfig)
    simulation: SimulationConfig = Field(default_factory=SimulationConfig)
    success: SuccessCriteria = Field(default_factory=SuccessCriteria)
    world: WorldConfig | None = Field(
        default=None, description="how the simulated truth differs from this scenario (absent: it does not)")
    sensing: SensingConfig | None = Field(
        default=None, description="the robot's sensors (absent: ideal force/torque sensors, no object sensor)")
    estimation: EstimationConfig = Field(default_factory=EstimationConfig)

    @field_validator("world", mode="after")
    @classmethod
    def _identity_world_is_none(cls, v: WorldConfig | None) -> WorldConfig | None:
        """A world equal to the scenario is no world: both scenarios are the same (same hash, same results)."""
        return None if v is not None and v.is_identity() else v

    @property
    def senses_object(self) -> bool:
        """True when the controller acts on an estimate of the sensed object (sensing.object_pose present and
        estimation enabled), False when it acts on the scenario's prediction."""
        return self.sensing is not None and self.sensing.object_pose is not None and self.estimation.enabled

    @model_validator(mode="after")
    def _consistent(self) -> Scenario:
        from capturecli.scenario.checks import check_scenario

        check_scenario(self)
        return self
