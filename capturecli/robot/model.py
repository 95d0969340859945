"""The dual-UR5 kinematic/dynamic model in pinocchio, loaded from the project's MJCF.

Configuration q (12,) = [q_left (6), q_right (6)] in joint order shoulder_pan ... wrist_3; pinocchio's
q, v and MuJoCo's robot qpos, qvel share this order (tests check it).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING, Literal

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
class DualArm:
    """The pinocchio model of both arms and the indices that name its parts."""

    model: pin.Model
    mjcf: str
    palm_frame: dict[str, int]  # pinocchio frame id of site `{arm}_palm`, by arm
    ft_frame: dict[str, int]  # pinocchio frame id of site `{arm}_ft`, by arm
    q_slice: dict[str, slice]  # where each arm's 6 joints sit in q (12,)

    @property
    def nq(self) -> int:
        return self.model.nq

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


def arm_joint_names(arm: str) -> list[str]:
    return [f"{arm}_{j}" for j in ur5.JOINT_NAMES]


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
    model, geom = _collision_from_mjcf_text(dual_arm_mjcf(robot))
    return model, geom.copy()


@lru_cache(maxsize=16)
def _from_mjcf_text(xml: str) -> DualArm:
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
    )


def load_dual_arm(robot: RobotConfig) -> DualArm:
    """Build (and cache) the pinocchio model of the scenario's robot."""
    return _from_mjcf_text(dual_arm_mjcf(robot))


def palm_placement(arm_model: DualArm, data: pin.Data, q: Array, arm: str) -> pin.SE3:
    """World placement T_W_palm of one palm (site `{arm}_palm`: z out of the palm face) at q (12,)."""
    pin.framesForwardKinematics(arm_model.model, data, q)
    return data.oMf[arm_model.palm_frame[arm]].copy()


def palm_jacobian(
    arm_model: DualArm, data: pin.Data, q: Array, arm: str, frame: ReferenceFrame = "local"
) -> Array:
    """6x6 Jacobian of one palm with respect to that arm's own joints, [linear; angular].

    frame="local": the palm's twist in its own frame (paper's J_a, J_b as used in eq 2);
    "world": pinocchio's spatial velocity in the world frame; "local_world_aligned": the palm origin's
    velocity and the angular velocity, both in world axes.
    """
    pin.computeJointJacobians(arm_model.model, data, q)
    pin.updateFramePlacements(arm_model.model, data)
    J = pin.getFrameJacobian(arm_model.model, data, arm_model.palm_frame[arm], _PIN_FRAMES[frame])
    return J[:, arm_model.q_slice[arm]].copy()
