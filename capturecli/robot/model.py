"""The scenario's dual-arm robot in pinocchio: the built-in dual UR5 (the project's MJCF) or a robot file's.

Configuration q (n_left + n_right,) = [q_left, q_right], each arm base to palm (the dual UR5: 6 + 6 in joint
order shoulder_pan ... wrist_3). The stages reach MuJoCo's joints through MjScene's address arrays, in the
same order (tests check it).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING, Literal

import numpy as np
import pinocchio as pin

from capturecli.robot import ur5
from capturecli.robot.kinematics import parse_mjcf_text
from capturecli.robot.mjcf import ARMS, dual_arm_mjcf
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.scenario.models import RobotConfig

ReferenceFrame = Literal["local", "world", "local_world_aligned"]
_PIN_FRAMES = {
    "local": pin.ReferenceFrame.LOCAL,
    "world": pin.ReferenceFrame.WORLD,
    "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
}


@dataclass(frozen=True)
class JointLimitArrays:
    """Both arms' joint limits over q = [left, right] (rad, rad/s, rad/s^2, N m)."""

    position_min_rad: Array
    position_max_rad: Array
    velocity_max_rad_s: Array
    acceleration_max_rad_s2: Array
    effort_max_nm: Array

    def of(self, sl: slice) -> JointLimitArrays:
        """The limits of the joints in q[sl] (one arm's)."""
        return JointLimitArrays(self.position_min_rad[sl], self.position_max_rad[sl], self.velocity_max_rad_s[sl],
                                self.acceleration_max_rad_s2[sl], self.effort_max_nm[sl])


@dataclass(frozen=True)
class DualArm:
    """The pinocchio model of both arms and the indices that name its parts.

    mjcf: the robot's MuJoCo model as the stages use it (robot/stage_model.py's conventions: per arm a site
    `{arm}_palm` at the palm face, z out of it, a site `{arm}_ft` with sensors `{arm}_ft_force`, `{arm}_ft_torque`
    at the wrist, a geom `{arm}_palm_plate`, a servo `{joint}_servo` per joint)."""

    model: pin.Model
    mjcf: str
    palm_frame: dict[str, int]  # pinocchio frame id of the palm face (site `{arm}_palm`), by arm
    ft_frame: dict[str, int]  # pinocchio frame id of the wrist sensor (site `{arm}_ft`), by arm
    q_slice: dict[str, slice]  # where each arm's joints sit in q
    joint_names: dict[str, tuple[str, ...]]  # each arm's joints, base to palm (MuJoCo's and pinocchio's names)
    limits: JointLimitArrays  # over the whole q
    name: str = "dual_ur5"  # the robot: dual_ur5, or the robot file's `name`
    self_collision_skip_joints: int = 1  # robot geoms at most this many joints apart are not checked (pairs.py)
    source_file: str = ""  # a robot file's model file (MJCF or URDF); "" for the built-in dual UR5
    input_files: tuple[str, ...] = ()  # every file a robot file's robot is built from (itself, model, meshes)

    @property
    def nq(self) -> int:
        return self.model.nq

    def n_joints(self, arm: str) -> int:
        """Joints of one arm."""
        sl = self.q_slice[arm]
        return sl.stop - sl.start

    def arm_limits(self, arm: str) -> JointLimitArrays:
        return self.limits.of(self.q_slice[arm])

    def arm_joint(self, j: int) -> tuple[str, int]:
        """The arm of q's joint j and the joint's index in that arm (0: the one nearest the base)."""
        for arm, sl in self.q_slice.items():
            if sl.start <= j < sl.stop:
                return arm, j - sl.start
        raise IndexError(f"joint {j} is not in the robot's q (nq = {self.nq})")

    def joint_label(self, j: int) -> str:
        """q's joint j in words: 'joint 2 of the right arm (rightShoulderRoll)'."""
        arm, i = self.arm_joint(j)
        return f"joint {i + 1} of the {arm} arm ({self.joint_names[arm][i]})"


    def new_data(self) -> pin.Data:
        return self.model.createData()

    @property
    def scratch(self) -> pin.Data:
        """One pin.Data of this model per thread, to compute in and read at once (shared: never hold it across a
        call). A posture search made ~5,000 Data objects per search (0.4 s of 1.7 s, profiled)."""
        local = self._scratch_local
        data = getattr(local, "data", None)
        if data is None:
            data = local.data = self.model.createData()
        return data

    @cached_property
    def _scratch_local(self) -> threading.local:
        return threading.local()


def limits_field(robot: RobotConfig) -> str:
    """Where a scenario's joint limits are set: its `robot.limits`, or its robot file's `arms.*.limits`."""
    return "robot.limits" if robot.is_dual_ur5 else f"arms.*.limits in robot file {robot.model}"


def arm_joint_names(arm: str) -> list[str]:
    """The dual UR5's joint names of one arm (a robot file's: DualArm.joint_names)."""
    return [f"{arm}_{j}" for j in ur5.JOINT_NAMES]


def ur5_limit_arrays(robot: RobotConfig) -> JointLimitArrays:
    """The dual UR5's limits (the scenario's `robot.limits`, the same for both arms) over q."""
    lim = robot.limits
    return JointLimitArrays(*(np.tile(np.asarray(getattr(lim, f), dtype=float), 2) for f in (
        "position_min_rad", "position_max_rad", "velocity_max_rad_s", "acceleration_max_rad_s2", "effort_max_nm")))


def _load_mjcf(xml: str, with_collision: bool) -> tuple[pin.Model, pin.GeometryModel | None]:
    """pinocchio's model (and collision geometry) of MJCF text."""
    def parse(path: str) -> tuple[pin.Model, pin.GeometryModel | None]:
        model = pin.buildModelFromMJCF(path)
        return model, pin.buildGeomFromMJCF(model, path, pin.COLLISION) if with_collision else None
    return parse_mjcf_text(xml, parse)


@lru_cache(maxsize=16)
def _collision_from_mjcf_text(xml: str) -> tuple[pin.Model, pin.GeometryModel]:
    model, geom = _load_mjcf(xml, with_collision=True)
    assert geom is not None
    return model, geom


def load_collision_model(robot: RobotConfig) -> tuple[pin.Model, pin.GeometryModel]:
    """The pinocchio model and a fresh copy of its collision geometry (the robot's capsules, for coal)."""
    model, geom = _collision_from_mjcf_text(load_dual_arm(robot).mjcf)
    return model, geom.copy()


@lru_cache(maxsize=16)
def _from_mjcf_text(xml: str, limits_key: tuple[tuple[float, ...], ...]) -> DualArm:
    model, _ = _load_mjcf(xml, with_collision=False)
    names = [model.names[i] for i in range(1, model.njoints)]
    expected = arm_joint_names("left") + arm_joint_names("right")
    if names != expected:  # pragma: no cover - guards the MJCF layout
        raise RuntimeError(f"unexpected joint order from the MJCF: {names}")
    return DualArm(
        model=model,
        mjcf=xml,
        palm_frame={a: model.getFrameId(f"{a}_palm") for a in ARMS},
        ft_frame={a: model.getFrameId(f"{a}_ft") for a in ARMS},
        q_slice={"left": slice(0, 6), "right": slice(6, 12)},
        joint_names={a: tuple(arm_joint_names(a)) for a in ARMS},
        limits=JointLimitArrays(*(np.array(v) for v in limits_key)),
    )


def load_dual_arm(robot: RobotConfig) -> DualArm:
    """Build (and cache) the pinocchio model of the scenario's robot: the dual UR5 the section describes, or
    its robot file's (robot/stage_model.py). Raises BadInput for a robot file that does not load."""
    if not robot.is_dual_ur5:
        from capturecli.robot.stage_model import dual_arm_of_robot_file

        return dual_arm_of_robot_file(robot.model)
    lim = ur5_limit_arrays(robot)
    key = tuple(tuple(float(x) for x in getattr(lim, f)) for f in (
        "position_min_rad", "position_max_rad", "velocity_max_rad_s", "acceleration_max_rad_s2", "effort_max_nm"))
    return _from_mjcf_text(dual_arm_mjcf(robot), key)


def palm_placement(arm_model: DualArm, data: pin.Data, q: Array, arm: str) -> pin.SE3:
    """World placement T_W_palm of one palm (site `{arm}_palm`: z out of the palm face) at q (nq,)."""
    pin.framesForwardKinematics(arm_model.model, data, q)
    return data.oMf[arm_model.palm_frame[arm]].copy()


def palm_jacobian(
    arm_model: DualArm, data: pin.Data, q: Array, arm: str, frame: ReferenceFrame = "local"
) -> Array:
    """6 x n Jacobian of one palm with respect to that arm's own n joints, [linear; angular].

    frame="local": the palm's twist in its own frame (paper's J_a, J_b as used in eq 2);
    "world": pinocchio's spatial velocity in the world frame; "local_world_aligned": the palm origin's
    velocity and the angular velocity, both in world axes.
    """
    pin.computeJointJacobians(arm_model.model, data, q)
    pin.updateFramePlacements(arm_model.model, data)
    J = pin.getFrameJacobian(arm_model.model, data, arm_model.palm_frame[arm], _PIN_FRAMES[frame])
    return J[:, arm_model.q_slice[arm]].copy()
