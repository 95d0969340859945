"""A robot file's robot as the stages use it: its MuJoCo model in the stage conventions, and its DualArm.

The stages address a robot by the names the built-in dual UR5 (robot/mjcf.py) gives its parts. From a loaded
robot file (robot/loader.py: locked joints folded, `{arm}_palm_face` sites, `{arm}_palm_plate` geoms and
`{joint}_servo` servos added) this module writes MJCF text that has them too:
- per arm a site `{arm}_palm` (the palm face: the loader's `{arm}_palm_face`, z out of the face) and a site
  `{arm}_ft` at the palm body's origin, the wrist, with sensors `{arm}_ft_force` and `{arm}_ft_torque` (the
  wrench of the arm on the palm body and everything it carries: the hand, its locked fingers, the plate);
- every robot geom that collides named (`{body}_g{k}` when the model left it unnamed: pair policies, the
  independent re-check and replays name geoms) and given the robot's collision bits: it touches the
  object, the platform, obstacles and the floor, not the robot (a robot file's collision shapes may overlap
  between links that are not parent and child, e.g. boxes fitted to meshes; the planner keeps the arms
  apart itself, precontact/pairs.py);
- the kinematic tree's children reordered so that the left arm's joints come first (a depth-first
  traversal, pinocchio's and MuJoCo's joint order, then gives q = [left, right]; nothing physical changes).

pinocchio parses this text as it parses the dual UR5's (robot/model.py), so kinematics, dynamics and
collision geometry come from one text; tests/robots/ checks it against the robot file's own models.
"""

from __future__ import annotations

import hashlib
import os
import xml.etree.ElementTree as ET
from functools import lru_cache
from pathlib import Path

import mujoco
import numpy as np

from capturecli.fileio import note_input
from capturecli.robot.loader import Robot, load_robot, robot_path
from capturecli.robot.mjcf import ARMS, ENV_BIT, OBJECT_BIT, ROBOT_BIT
from capturecli.robot.model import DualArm, JointLimitArrays, _load_mjcf

ROBOT_CONAFFINITY = ENV_BIT | OBJECT_BIT


def _collision_bits_and_names(spec: mujoco.MjSpec) -> None:
    for body in spec.bodies:
        for k, g in enumerate(body.geoms):
            if not (g.contype or g.conaffinity):
                continue  # a visual geom stays one
            if not g.name:
                g.name = f"{body.name}_g{k}"
            g.contype, g.conaffinity = ROBOT_BIT, ROBOT_CONAFFINITY


def _add_sensors(spec: mujoco.MjSpec) -> None:
    """The palm site and, unless the model has them (ur5_pair's file does), the wrist sensors."""
    sensors = {s.name for s in spec.sensors}
    for arm in ARMS:
        face = spec.site(f"{arm}_palm_face")
        body = face.parent
        body.add_site(name=f"{arm}_palm", pos=face.pos, quat=face.quat, size=[0.005] * 3)
        if spec.site(f"{arm}_ft") is None:
            body.add_site(name=f"{arm}_ft", pos=[0.0, 0.0, 0.0], size=[0.01] * 3)
        if {f"{arm}_ft_force", f"{arm}_ft_torque"} <= sensors:
            continue
        spec.add_sensor(name=f"{arm}_ft_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE,
                        objname=f"{arm}_ft")
        spec.add_sensor(name=f"{arm}_ft_torque", type=mujoco.mjtSensor.mjSENS_TORQUE,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{arm}_ft")


def _left_first(xml: str, left_first_joint: str) -> str:
    """The same model with, at every ancestor of the left arm's first joint, the child on its path first."""
    root = ET.fromstring(xml)
    parent = {c: p for p in root.iter() for c in p}
    joint = next(j for j in root.iter("joint") if j.get("name") == left_first_joint)
    node = parent[joint]
    while node in parent:
        up = parent[node]
        if node.tag == "body":
            children = list(up)
            first_body = next(i for i, c in enumerate(children) if c.tag == "body")
            up.remove(node)
            up.insert(first_body, node)
        node = up
    return ET.tostring(root, encoding="unicode")


def stage_mjcf(robot: Robot) -> str:
    """MJCF text of a loaded robot file in the stage conventions (module docstring)."""
    spec = mujoco.MjSpec.from_string(robot.mjcf)
    _collision_bits_and_names(spec)
    _add_sensors(spec)
    spec.compile()
    return _left_first(spec.to_xml(), robot.arms["left"].joints[0])


@lru_cache(maxsize=8)
def _dual_arm(file: str, mtime_ns: int, size: int) -> DualArm:
    robot = load_robot(file)
    xml = stage_mjcf(robot)
    model, _ = _load_mjcf(xml, with_collision=False)
    names = [model.names[i] for i in range(1, model.njoints)]
    wanted = robot.arms["left"].joints + robot.arms["right"].joints
    if names != wanted:  # pragma: no cover - _left_first orders them
        raise RuntimeError(f"unexpected joint order of {file}'s stage model: {names}")
    n_left = len(robot.arms["left"].joints)
    lim = {arm: robot.arms[arm].limits for arm in ARMS}
    limits = JointLimitArrays(*(np.r_[getattr(lim["left"], f), getattr(lim["right"], f)] for f in (
        "position_min", "position_max", "speed_max", "acceleration_max", "effort_max")))
    return DualArm(
        model=model,
        mjcf=xml,
        palm_frame={a: model.getFrameId(f"{a}_palm") for a in ARMS},
        ft_frame={a: model.getFrameId(f"{a}_ft") for a in ARMS},
        q_slice={"left": slice(0, n_left), "right": slice(n_left, len(names))},
        joint_names={a: tuple(robot.arms[a].joints) for a in ARMS},
        limits=limits,
        name=robot.name,
        self_collision_skip_joints=robot.description.self_collision_skip_joints,
        source_file=os.fspath(robot.source),
        input_files=(os.fspath(robot.file), os.fspath(robot.source), *_files_named(xml)),
    )


def _files_named(xml: str) -> list[str]:
    """The files (meshes, textures, height fields) an MJCF text names, as it names them (absolute here)."""
    return sorted({e.get("file", "") for e in ET.fromstring(xml).iter() if e.get("file")})


def robot_file_digest(name_or_file: str) -> str:
    """sha256 (hex) of what a robot file builds from: the robot file's bytes and its model file's (not their paths,
    so a moved installation keeps its digests; meshes are not read: a mesh edited in place goes unnoticed).
    Cached while both files keep their size and modification time."""
    robot = dual_arm_of_robot_file(name_or_file)  # a robot file that does not load is refused here (BadInput)
    files = (robot_path(name_or_file).resolve(), Path(robot.source_file))
    return _digest(tuple((os.fspath(f), f.stat().st_mtime_ns, f.stat().st_size) for f in files))


@lru_cache(maxsize=32)
def _digest(files: tuple[tuple[str, int, int], ...]) -> str:
    h = hashlib.sha256()
    for path, _, _ in files:
        data = Path(path).read_bytes()
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
    return h.hexdigest()


def dual_arm_of_robot_file(name_or_file: str) -> DualArm:
    """The DualArm of a robot file or shipped robot name (cached while the file is unchanged). Raises BadInput
    (exit 2) for a robot file that does not load."""
    path = robot_path(name_or_file)
    try:
        st = path.stat()
        key = (os.fspath(path.resolve()), st.st_mtime_ns, st.st_size)
    except OSError:
        return _dual_arm.__wrapped__(os.fspath(path), 0, 0)  # load_robot says what is wrong with it
    arms = _dual_arm(*key)
    for f in arms.input_files:  # inputs of the command: no output may overwrite them (fileio.py)
        note_input(f)
    return arms
