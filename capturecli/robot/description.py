"""The robot file: which model, which joints make each arm, what is locked, the palms, limits and servos.

A robot file (YAML, strict; JSON Schema schemas/robot.schema.json) names a model source (a MJCF or URDF
file, relative to the robot file) and, per arm (left, right), the arm's joints from its base to its palm.
Every other joint of the model is locked: at the value `locked` gives, else (with `lock_unlisted`) at 0.
Angles in rad, lengths in m, per-joint lists in the arm's joint order; `null` in a limit list keeps the
model's own value. Frames: `base` places the model's root in the world; an arm's `base` places one fixed
body (no joint between it and the root) in its parent's frame; a palm's `plate.face` is the contact face's
centre in the palm frame, its z axis the face's outward normal (the paper's end-effector frame e_a, e_b).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from capturecli.robot.mjcf import ArmName
from capturecli.scenario.base import Model, Pose, PositiveFloat, Real
from capturecli.yamlio import FieldProblems

MIN_ARM_JOINTS = 6  # a palm has 6 degrees of freedom to follow
MAX_ARM_JOINTS = 16
MAX_LOCKED_JOINTS = 512
MAX_NAME_CHARS = 128
MAX_PATH_CHARS = 4096
MAX_PLATE_RADIUS_M = 0.5
MAX_PLATE_THICKNESS_M = 0.1
MAX_DAMPING_RATIO = 10.0
MAX_SKIP_JOINTS = 4

Name = Annotated[str, Field(min_length=1, max_length=MAX_NAME_CHARS, pattern=r"^[^\s]+$")]
JointList = Annotated[list[Name], Field(max_length=MAX_ARM_JOINTS)]
OptReals = Annotated[list[Real | None], Field(max_length=MAX_ARM_JOINTS)]
OptPositives = Annotated[list[PositiveFloat | None], Field(max_length=MAX_ARM_JOINTS)]
Positives = Annotated[list[PositiveFloat], Field(max_length=MAX_ARM_JOINTS)]


class ModelSource(Model):
    """The model file: MJCF (.xml, .mjcf) or URDF (.urdf); a relative path is relative to the robot file."""

    file: Annotated[str, Field(min_length=1, max_length=MAX_PATH_CHARS)]


class Plate(Model):
    """The flat round contact plate on a palm (a disc of `thickness_m` behind its face)."""

    radius_m: Annotated[float, Field(gt=0.0, le=MAX_PLATE_RADIUS_M)]
    thickness_m: Annotated[float, Field(gt=0.0, le=MAX_PLATE_THICKNESS_M)]
    face: Pose = Field(default_factory=lambda: Pose(position_m=[0.0, 0.0, 0.0]),
                       description="the face's centre in the palm frame; z is the outward normal")


class Palm(Model):
    """Where an arm touches the object: a frame of the model (a body or link, or a site) and its plate."""

    frame: Name
    plate: Plate


class ArmBase(Model):
    """An arm's base: a body of the model fixed to its root (no joint between), placed in its parent's
    frame (replacing the model's own placement)."""

    body: Name
    pose: Pose


class Limits(Model):
    """Per-joint limits in the arm's joint order. Position, speed and effort default to the model's
    (`null`, or the whole list left out); acceleration is in no model format, so it is required."""

    position_min_rad: OptReals | None = None
    position_max_rad: OptReals | None = None
    speed_rad_s: OptPositives | None = None
    acceleration_rad_s2: Positives
    effort_nm: OptPositives | None = None


class Servo(Model):
    """Each joint's position servo: stiffness kp (N m/rad, or N/m for a prismatic joint) and the damping
    ratio that sets its damping from the joint's inertia (as MuJoCo's `dampratio`)."""

    kp: Positives
    damping_ratio: Annotated[float, Field(gt=0.0, le=MAX_DAMPING_RATIO)] = 1.0


class Arm(Model):
    """One arm: its joints from base to palm (at least 6), base, palm, limits and servos."""

    joints: JointList
    base: ArmBase | None = None
    palm: Palm
    limits: Limits
    servo: Servo

    @field_validator("joints")
    @classmethod
    def _enough_joints(cls, joints: list[str]) -> list[str]:
        if len(joints) < MIN_ARM_JOINTS:
            raise ValueError(f"an arm needs at least {MIN_ARM_JOINTS} joints (its palm moves in 6 degrees of "
                             f"freedom); got {len(joints)}: {joints}")
        return joints

    @model_validator(mode="after")
    def _lists_match_joints(self) -> Arm:
        n = len(self.joints)
        problems: list[tuple[tuple[str | int, ...], str]] = [
            (("joints", i), f"joint {name!r} is listed twice") for i, name in enumerate(self.joints)
            if name in self.joints[:i]]
        lists = {("limits", f): getattr(self.limits, f) for f in Limits.model_fields} | {("servo", "kp"): self.servo.kp}
        problems += [(loc, f"{len(v)} values for {n} joints; give one per joint, in the order of `joints`")
                     for loc, v in lists.items() if v is not None and len(v) != n]
        if problems:
            raise FieldProblems(problems)
        return self


class Arms(Model):
    left: Arm
    right: Arm


class RobotDescription(Model):
    """A dual-arm robot: a model file and what of it the tool drives."""

    name: Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.-]+$")]
    description: Annotated[str, Field(max_length=4000)] = ""
    source: ModelSource
    base: Pose = Field(default_factory=lambda: Pose(position_m=[0.0, 0.0, 0.0]),
                       description="the model's root frame in the world")
    arms: Arms
    locked: Annotated[dict[Name, Real], Field(max_length=MAX_LOCKED_JOINTS)] = Field(
        default_factory=dict, description="joints held fixed, and at which value (rad, or m for a prismatic joint)")
    lock_unlisted: bool = Field(True, description="lock every joint in no arm and not in `locked` at 0")
    collision: Literal["model", "primitives"] = Field(
        "model", description="collision geometry: the model's own, or each mesh replaced by a fitted capsule")
    self_collision_skip_joints: Annotated[int, Field(ge=1, le=MAX_SKIP_JOINTS)] = Field(
        1, description="robot parts at most this many joints apart along the kinematic tree are not kept apart by "
        "the planner (1: a link and its parent; 2 also a link and its grandparent, for collision shapes that "
        "overlap across a joint pair such as a shoulder's)")

    @model_validator(mode="after")
    def _joints_used_once(self) -> RobotDescription:
        left = set(self.arms.left.joints)
        problems: list[tuple[tuple[str | int, ...], str]] = [
            (("arms", "right", "joints", i), f"joint {j!r} is also in the left arm; arms share no joint")
            for i, j in enumerate(self.arms.right.joints) if j in left]
        in_arms = left | set(self.arms.right.joints)
        problems += [(("locked", j), f"joint {j!r} is in an arm; an arm's joint cannot be locked")
                     for j in self.locked if j in in_arms]
        if problems:
            raise FieldProblems(problems)
        return self

    def arm(self, name: ArmName) -> Arm:
        return self.arms.left if name == "left" else self.arms.right
