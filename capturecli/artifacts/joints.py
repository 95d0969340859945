"""The joints an artifact's joint vectors hold: the robot's, left arm then right (DualArm's q order).

Joint channels (`/plan/joints`, `/sim/joints`) carry each row's joint vector as one repeated field of the
robot's nq values, [q_left, q_right], each arm base to palm; how many and which joints they are comes from the
robot. An artifact of a robot file records them in a metadata record `robot` (`name`: the robot's name,
`model`: the scenario's robot.model, `left_joints`, `right_joints`: JSON lists of the joint names), so a reader
checks the vectors' width without loading the robot and notices a robot file that changed since. Artifacts of
the built-in dual UR5 have no such record (their bytes are as before robot files existed): their joints are the
dual UR5's, 6 per arm, shoulder_pan ... wrist_3.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from capturecli.errors import BadInput, DamagedArtifact

if TYPE_CHECKING:
    from capturecli.artifacts.reader import Artifact
    from capturecli.robot.model import DualArm
    from capturecli.scenario import Scenario
    from capturecli.scenario.models import RobotConfig

ROBOT_METADATA = "robot"
ARMS = ("left", "right")


@dataclass(frozen=True)
class JointLayout:
    """The joints of a joint vector [left, right]: each arm's names, base to palm, and the robot's name."""

    names: dict[str, tuple[str, ...]]  # by arm
    robot: str = "dual_ur5"

    @classmethod
    def of(cls, arms: DualArm) -> JointLayout:
        """The layout of a robot's q (DualArm: q_slice is contiguous, left first)."""
        return cls({a: tuple(arms.joint_names[a]) for a in ARMS}, arms.name)

    @property
    def nq(self) -> int:
        return sum(len(self.names[a]) for a in ARMS)

    def n_joints(self, arm: str) -> int:
        return len(self.names[arm])

    def q_slice(self, arm: str) -> slice:
        """Where one arm's joints sit in the joint vector."""
        start = 0 if arm == ARMS[0] else len(self.names[ARMS[0]])
        return slice(start, start + len(self.names[arm]))

    @property
    def all_names(self) -> tuple[str, ...]:
        return self.names[ARMS[0]] + self.names[ARMS[1]]


def robot_layout(robot: RobotConfig) -> JointLayout:
    """The joints of a scenario's robot (loads the robot: BadInput if its file does not load)."""
    from capturecli.robot.model import load_dual_arm

    return JointLayout.of(load_dual_arm(robot))


def robot_metadata(robot: RobotConfig, layout: JointLayout) -> dict[str, str] | None:
    """The `robot` metadata record of an artifact of this robot (None for the dual UR5: see the module
    docstring)."""
    if robot.is_dual_ur5:
        return None
    return {"name": layout.robot, "model": robot.model,
            **{f"{a}_joints": json.dumps(list(layout.names[a])) for a in ARMS}}


def layout_from_metadata(record: Mapping[str, str] | None, where: str) -> JointLayout | None:
    """The layout a `robot` metadata record holds (None without one). Raises DamagedArtifact if it does not
    read."""
    if record is None:
        return None
    try:
        names = {a: json.loads(record[f"{a}_joints"]) for a in ARMS}
        if not all(isinstance(v, list) and v and all(isinstance(n, str) for n in v) for v in names.values()):
            raise ValueError("the joint lists are not lists of names")
        return JointLayout({a: tuple(v) for a, v in names.items()}, str(record.get("name", "?")))
    except (KeyError, ValueError, TypeError, RecursionError) as e:
        raise DamagedArtifact(f"{where}: its `{ROBOT_METADATA}` metadata cannot be read ({type(e).__name__}: {e}); "
                              "the file is damaged. Re-run the stage that makes it.") from None


def artifact_layout(a: Artifact, scenario: Scenario | None = None) -> JointLayout:
    """The joints of an artifact's joint vectors: its `robot` record, else its robot's (the given scenario's,
    else its embedded scenario's). With a scenario given, BadInput if the artifact was made for joints other
    than that scenario's robot has (a robot file edited since)."""
    recorded = a.joints
    if scenario is not None and (recorded is not None or not scenario.robot.is_dual_ur5):
        now = robot_layout(scenario.robot)
        if recorded is not None and recorded.names != now.names:
            raise BadInput(f"{a.path}: made for the robot {recorded.robot!r} with joints {_text(recorded)}, but the "
                           f"scenario's robot {now.robot!r} has {_text(now)} (its robot file changed?); re-run the "
                           "stage that makes it.")
        return now
    if recorded is not None:
        return recorded
    return robot_layout((scenario or a.scenario()).robot)


def _text(layout: JointLayout) -> str:
    return "; ".join(f"{a} {', '.join(layout.names[a])}" for a in ARMS)


def check_joint_columns(a: Artifact, topic: str, table: Mapping[str, object], fields: tuple[str, ...],
                        layout: JointLayout) -> None:
    """Raise DamagedArtifact unless each field of a joint channel's table is (n, layout.nq)."""
    for name in fields:
        shape = getattr(table[name], "shape", ())
        n = getattr(table["t_s"], "shape", (0,))[0]
        if shape != (n, layout.nq):
            width = shape[1] if len(shape) == 2 else "no"
            raise DamagedArtifact(f"{a.path}: {topic} field {name} has {width} values per row, but the robot "
                                  f"{layout.robot!r} has {layout.nq} joints ({layout.n_joints('left')} + "
                                  f"{layout.n_joints('right')}); the file is damaged. Re-run the stage that "
                                  "makes it.")


def check_joint_arrays(layout: JointLayout, **arrays: object) -> None:
    """Raise ValueError unless every array is (n, layout.nq) with one n (what a writer is given)."""
    rows = None
    for name, v in arrays.items():
        shape = getattr(v, "shape", None)
        if shape is None or len(shape) != 2 or shape[1] != layout.nq or (rows is not None and shape[0] != rows):
            want = f"({rows if rows is not None else 'n'}, {layout.nq})"
            raise ValueError(f"{name} must be {want}: a row of the {layout.nq} joints of the robot {layout.robot!r}, "
                             f"got {shape}")
        rows = shape[0]
