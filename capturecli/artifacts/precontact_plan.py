"""The precontact-plan artifact: the contract between plan-precontact and the stages that read it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from capturecli.artifacts.joints import artifact_layout, check_joint_arrays, check_joint_columns
from capturecli.artifacts.kinds import PRECONTACT_PLAN
from capturecli.artifacts.messages import message_type
from capturecli.artifacts.reader import open_artifact
from capturecli.artifacts.scene_view import write_scene_view
from capturecli.artifacts.writer import ArtifactWriter
from capturecli.scenario import Scenario
from capturecli.scenario.motion import Poses
from capturecli.spatial import Array, quat_wxyz_from_rotation

JOINTS_TOPIC = "/plan/joints"
PALMS_TOPIC = "/plan/palms"
_JOINT_FIELDS = ("q_rad", "qd_rad_s", "qdd_rad_s2")  # (n, nq) each: the robot's joints (artifacts.joints)

# q_rad, qd_rad_s, qdd_rad_s2: the robot's nq joints each, [left, right] (artifacts.joints)
JointTrajectoryPoint = message_type(
    "capture.JointTrajectoryPoint",
    [("t_s", "double"), ("q_rad", "double[]"), ("qd_rad_s", "double[]"), ("qdd_rad_s2", "double[]")],
)
PalmPoses = message_type(
    "capture.PalmPoses",
    [
        ("t_s", "double"),
        ("left_position_m", "double[]"),
        ("left_quat_wxyz", "double[]"),
        ("right_position_m", "double[]"),
        ("right_quat_wxyz", "double[]"),
    ],
)


@dataclass(frozen=True)
class PrecontactPlan:
    """Joint trajectory of both arms from t = 0 to the end of pre-contact, at the control period.

    q_rad (n, nq) = [left, right], each arm's joints base to palm (the robot's q order, artifacts.joints; the
    dual UR5: 6 + 6, shoulder_pan ... wrist_3); velocities and accelerations likewise; t_s (n,) strictly
    increasing, ending at phases.precontact_end_s."""

    t_s: Array
    q_rad: Array
    qd_rad_s: Array
    qdd_rad_s2: Array
    summary: dict[str, Any] = field(default_factory=dict)

    @property
    def q_precontact_rad(self) -> Array:
        """The pre-contact posture reached at the end (nq,)."""
        return self.q_rad[-1]


@dataclass(frozen=True)
class PalmTrack:
    """World poses of the two palm sites (`{arm}_palm`: face centre, z the outward palm normal) at t_s (n,)."""

    t_s: Array
    left: Poses
    right: Poses


def read_precontact_plan(path: str | Path, scenario: Scenario | None = None) -> PrecontactPlan:
    """Read and check a precontact-plan artifact (made from `scenario`, if given). Raises BadInput."""
    a = open_artifact(path, kind=PRECONTACT_PLAN.name, scenario=scenario)
    j = a.table(JOINTS_TOPIC)
    check_joint_columns(a, JOINTS_TOPIC, j, _JOINT_FIELDS, artifact_layout(a, scenario))
    return PrecontactPlan(j["t_s"], j["q_rad"], j["qd_rad_s"], j["qdd_rad_s2"], a.summary)


def write_plan_channels(w: ArtifactWriter, plan: PrecontactPlan) -> None:
    """Write the plan's joint channel, and the 3D scene of the planned motion (`/scene`, `/tf`: the arms
    posed by the plan, the riding box, the platform and the obstacles; artifacts.scene_view), into an open
    precontact-plan writer. Raises ValueError unless the joint arrays are (n, nq) of the scenario's robot."""
    check_joint_arrays(w.joint_layout(), **{name: getattr(plan, name) for name in _JOINT_FIELDS})
    w.write_rows(JOINTS_TOPIC, JointTrajectoryPoint, plan.t_s, q_rad=plan.q_rad, qd_rad_s=plan.qd_rad_s,
                 qdd_rad_s2=plan.qdd_rad_s2)
    write_scene_view(w, plan.t_s, q_rad=plan.q_rad)


def write_palm_channels(w: ArtifactWriter, palms: PalmTrack) -> None:
    """Write `/plan/palms` (the palm frames are on `/tf` with the robot's)."""
    w.write_rows(PALMS_TOPIC, PalmPoses, palms.t_s,
                 left_position_m=palms.left.p_world_m, left_quat_wxyz=quat_wxyz_from_rotation(palms.left.R_world),
                 right_position_m=palms.right.p_world_m,
                 right_quat_wxyz=quat_wxyz_from_rotation(palms.right.R_world))


def check_plan_shape(plan: PrecontactPlan, nq: int | None = None) -> None:
    """Raise ValueError if the arrays do not have the documented shapes: (n, nq) joint arrays, nq the robot's
    joint count (None: as many as q_rad has columns, at least one; DualArm.nq)."""
    n = plan.t_s.shape[0]
    q_shape = np.shape(plan.q_rad)
    width = nq if nq is not None else (q_shape[1] if len(q_shape) == 2 and q_shape[1] > 0 else None)
    for name in _JOINT_FIELDS:
        if width is None or getattr(plan, name).shape != (n, width):
            raise ValueError(f"{name} must be ({n}, {width if width is not None else 'nq'}), got "
                             f"{getattr(plan, name).shape}")
    if n < 2 or np.any(np.diff(plan.t_s) <= 0.0):
        raise ValueError("t_s must be strictly increasing with at least two samples")
