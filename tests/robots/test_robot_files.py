"""Robot files: bad ones get the scenario-style errors (file, field path and line, what is allowed; exit 2),
and the bases a file gives move the palms by exactly that placement."""

from __future__ import annotations

import copy
import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
import yaml

from capturecli.errors import BadInput
from capturecli.robot.loader import Robot, load_robot, robot_path
from tests.helpers import run_cli


def _shipped(name: str) -> dict[str, Any]:
    """A shipped robot file's data, its model file named by absolute path (so a copy works anywhere)."""
    file = robot_path(name)
    data = yaml.safe_load(file.read_text())
    data["source"]["file"] = str(file.parent / data["source"]["file"])
    return data


def _model_text(name: str) -> str:
    """The text of shipped robot `name`'s model file."""
    return Path(_shipped(name)["source"]["file"]).read_text()


def _on_model(tmp_path: Path, name: str, file_name: str, text: str) -> dict[str, Any]:
    """Shipped robot `name`'s data on model text `text`, written to tmp_path / file_name."""
    (tmp_path / file_name).write_text(text)
    data = _shipped(name)
    data["source"]["file"] = file_name
    return data


def _write(tmp_path: Path, data: dict[str, Any], name: str = "robot.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


def _error(path: Path) -> str:
    with pytest.raises(BadInput) as e:
        load_robot(path)
    return str(e.value)


def test_unknown_joint(tmp_path: Path) -> None:
    data = _shipped("ur5_pair")
    data["arms"]["left"]["joints"][2] = "left_elbo"
    text = _error(_write(tmp_path, data))
    assert "arms.left.joints[2] (line" in text and "unknown joint 'left_elbo'" in text
    assert "(did you mean 'left_elbow'" in text and "the model's 12 joints: left_shoulder_pan" in text


def test_palm_frame_missing(tmp_path: Path) -> None:
    data = _shipped("valkyrie")
    data["arms"]["right"]["palm"]["frame"] = "rightHand"
    text = _error(_write(tmp_path, data))
    assert "arms.right.palm.frame (line" in text and "palm frame 'rightHand' is not in the model" in text
    data["arms"]["left"]["joints"][0] = "leftShoulder"  # every problem at once
    text = _error(_write(tmp_path, data))
    assert "(2 problems)" in text and "unknown joint 'leftShoulder'" in text and "'rightHand'" in text


def test_model_file_not_found(tmp_path: Path) -> None:
    data = _shipped("ur5_pair")
    data["source"]["file"] = "models/dual_ur5.xml"
    text = _error(_write(tmp_path, data))
    assert "source.file (line" in text and f"model file {tmp_path / 'models/dual_ur5.xml'} not found" in text


def test_a_model_file_that_is_a_folder_and_one_palm_for_both_arms(tmp_path: Path) -> None:
    data = _shipped("ur5_pair")
    (tmp_path / "models").mkdir()
    data["source"]["file"] = "models"
    text = _error(_write(tmp_path, data))
    assert "source.file (line" in text and "is not a regular file" in text
    data = _shipped("valkyrie")
    data["arms"]["right"]["palm"]["frame"] = "leftPalm"
    text = _error(_write(tmp_path, data))
    assert "(1 problem)" in text and "arms.right.palm.frame (line" in text and "both palms are frame 'leftPalm'" in text


def test_mesh_not_found_and_a_mesh_mujoco_cannot_read(tmp_path: Path) -> None:
    text = _model_text("ur5_pair").replace("<worldbody>", '<asset><mesh name="shell" file="meshes/shell.stl"/>'
                                           "</asset>\n  <worldbody>", 1)
    robot_file = _write(tmp_path, _on_model(tmp_path, "ur5_pair", "dual_ur5.xml", text))
    message = _error(robot_file)
    assert "source.file (line" in message and "mesh 'meshes/shell.stl' not found" in message
    (tmp_path / "dual_ur5.xml").write_text(text.replace("shell.stl", "shell.dae"))
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "shell.dae").write_text("<COLLADA/>")
    assert "MuJoCo reads .stl, .obj, .msh meshes, not .dae" in _error(robot_file)


def test_urdf_mesh_not_found(tmp_path: Path) -> None:
    data = _valkyrie_urdf(tmp_path, ('<box size=', '<mesh filename="package://val_description/model/meshes/x.stl"/>'
                                                  '<box size='))
    assert "mesh 'package://val_description/model/meshes/x.stl' not found" in _error(_write(tmp_path, data))


def test_arm_with_fewer_than_six_joints(tmp_path: Path) -> None:
    data = _shipped("ur5_pair")
    arm = data["arms"]["right"]
    arm["joints"] = arm["joints"][:5]
    text = _error(_write(tmp_path, data))
    assert "arms.right.joints (line" in text and "an arm needs at least 6 joints" in text and "got 5" in text


def test_field_problems_name_their_fields(tmp_path: Path) -> None:
    data = _shipped("valkyrie")
    data["arms"]["left"]["servo"]["kp"] = [1.0] * 6
    text = _error(_write(tmp_path, data))
    assert "arms.left.servo.kp (line" in text and "6 values for 7 joints" in text
    data = _shipped("valkyrie")
    data["arms"]["right"]["joints"][0] = "leftShoulderPitch"
    data["locked"] = {"torsoYaw": 2.0, "leftElbowPitch": 0.0}
    text = _error(_write(tmp_path, data))
    assert "joint 'leftShoulderPitch' is also in the left arm" in text
    assert "locked.leftElbowPitch" in text
    data = _shipped("valkyrie")
    data["locked"] = {"torsoYaw": 2.0, "noSuchJoint": 0.0}
    text = _error(_write(tmp_path, data))
    assert "torsoYaw' locked at 2, outside its range [-1.329, 1.181]" in text and "unknown joint 'noSuchJoint'" in text
    data = _shipped("ur5_pair")
    del data["arms"]["left"]["limits"]["speed_rad_s"]  # an MJCF gives no speed limits
    assert "arms.left.limits.speed_rad_s" in _error(_write(tmp_path, data))


def test_a_bad_robot_file_is_one_paragraph_and_exit_2(tmp_path: Path) -> None:
    data = _shipped("ur5_pair")
    data["arms"]["left"]["joints"][0] = "left_shoulder"
    r = run_cli("robot", "show", str(_write(tmp_path, data)))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert re.search(r"robot\.yaml: this robot file is not valid \(1 problem\)", r.stderr)
    assert "unknown joint 'left_shoulder'" in r.stderr
    ok = run_cli("robot", "show", "valkyrie", "--json")
    assert ok.returncode == 0, ok.stderr
    assert '"joint_count": 7' in ok.stdout


def _palms(robot: Robot, q: np.ndarray) -> dict[str, pin.SE3]:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    return {arm: data.oMf[robot.arms[arm].palm_frame].copy() for arm in ("left", "right")}


@pytest.mark.parametrize("name", ["ur5_pair", "valkyrie"])
def test_the_root_base_moves_the_whole_robot(tmp_path: Path, name: str) -> None:
    data = _shipped(name)
    old = load_robot(robot_path(name))
    moved = copy.deepcopy(data)
    base = pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.7), np.array([1.0, -2.0, 0.25]))
    base_before = pin.SE3(pin.rpy.rpyToMatrix(*data.get("base", {}).get("rpy_rad", [0, 0, 0])),
                          np.array(data.get("base", {}).get("position_m", [0, 0, 0]), dtype=float))
    moved["base"] = {"position_m": base.translation.tolist(), "rpy_rad": pin.rpy.matrixToRpy(base.rotation).tolist()}
    new = load_robot(_write(tmp_path, moved))
    q = np.random.default_rng(3).uniform(-0.3, 0.3, old.model.nq)
    before, after = _palms(old, q), _palms(new, q)
    for arm in ("left", "right"):
        expected = base * base_before.inverse() * before[arm]
        np.testing.assert_allclose(after[arm].homogeneous, expected.homogeneous, atol=1e-12)


def test_an_arm_base_moves_that_arm_only(tmp_path: Path) -> None:
    data = _shipped("ur5_pair")
    old = load_robot(robot_path("ur5_pair"))
    data["arms"]["right"]["base"]["pose"] = {"position_m": [0.6, 0.1, 0.4], "rpy_rad": [0.0, 0.0, np.pi / 2]}
    new = load_robot(_write(tmp_path, data))
    q = np.random.default_rng(4).uniform(-1, 1, 12)
    before, after = _palms(old, q), _palms(new, q)
    np.testing.assert_allclose(after["left"].homogeneous, before["left"].homogeneous, atol=1e-15)
    shift = pin.SE3(pin.rpy.rpyToMatrix(0, 0, np.pi / 2), np.array([0.6, 0.1, 0.4])) * \
        pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.5])).inverse()
    np.testing.assert_allclose(after["right"].homogeneous, (shift * before["right"]).homogeneous, atol=1e-12)
    data["arms"]["right"]["base"]["body"] = "right_forearm_link"
    assert "body 'right_forearm_link' moves with joint 'right_elbow'" in _error(_write(tmp_path, data, "b.yaml"))


def test_a_copied_robot_folder_loads_with_relative_paths(tmp_path: Path) -> None:
    """A user's robot: the file and its model side by side, the model named relative to the file."""
    shutil.copytree(robot_path("valkyrie").parent / "valkyrie", tmp_path / "valkyrie")
    shutil.copy(robot_path("valkyrie"), tmp_path / "my_valkyrie.yaml")
    robot = load_robot(tmp_path / "my_valkyrie.yaml")
    assert robot.source == tmp_path / "valkyrie" / "valkyrie.urdf" and robot.model.nq == 14


def _box_stl(path: Path, half: tuple[float, float, float]) -> None:
    """A closed box mesh as a binary STL (12 triangles)."""
    import struct

    hx, hy, hz = half
    v = np.array([[x, y, z] for x in (-hx, hx) for y in (-hy, hy) for z in (-hz, hz)])
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7), (2, 7, 6), (0, 2, 6),
             (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    out = bytearray(b"\0" * 80 + struct.pack("<I", len(faces)))
    for f in faces:
        a, b, c = v[list(f)]
        n = np.cross(b - a, c - a)
        out += struct.pack("<12fH", *(n / np.linalg.norm(n)), *a, *b, *c, 0)
    path.write_bytes(bytes(out))


@pytest.mark.parametrize("collision", ["model", "primitives"])
def test_collision_geometry_is_the_models_or_fitted_primitives(tmp_path: Path, collision: str) -> None:
    import mujoco

    (tmp_path / "meshes").mkdir()
    _box_stl(tmp_path / "meshes" / "forearm.stl", (0.04, 0.04, 0.15))
    xml = _model_text("ur5_pair")
    xml = xml.replace("<worldbody>", '<asset><mesh name="forearm_shell" file="forearm.stl"/></asset>\n  <worldbody>', 1)
    xml = xml.replace('<compiler angle="radian"', '<compiler meshdir="meshes" angle="radian"', 1)
    xml = re.sub(r'<geom name="left_forearm_link_c0" [^>]*/>', '<geom name="left_forearm_link_c0" class='
                 '"robot_collision" type="mesh" mesh="forearm_shell" pos="0 0 0.2"/>', xml, count=1)
    data = _on_model(tmp_path, "ur5_pair", "dual_ur5.xml", xml)
    data["collision"] = collision
    robot = load_robot(_write(tmp_path, data))
    g = robot.mj_model.geom("left_forearm_link_c0")
    if collision == "model":
        assert g.type[0] == mujoco.mjtGeom.mjGEOM_MESH
    else:  # MuJoCo's fit: a capsule along the box's long axis, about as wide and long as the box
        assert g.type[0] == mujoco.mjtGeom.mjGEOM_CAPSULE
        radius, half_length = g.size[0], g.size[1]
        assert 0.03 < radius < 0.06 and 0.08 < half_length + radius < 0.2


def test_a_urdf_arm_base_must_be_a_fixed_link(tmp_path: Path) -> None:
    data = _shipped("valkyrie")
    data["arms"]["left"]["base"] = {"body": "leftShoulderPitchLink", "pose": {"position_m": [0.0, 0.2, 0.3]}}
    text = _error(_write(tmp_path, data))
    assert "arms.left.base.body (line" in text and "moves with joint 'leftShoulderPitch'" in text
    data["arms"]["left"]["base"]["body"] = "pelvis"
    assert "link 'pelvis' is the model's root; place it with the top-level `base`" in _error(
        _write(tmp_path, data, "b.yaml"))


def _valkyrie_urdf(tmp_path: Path, *edits: tuple[str, str]) -> dict[str, Any]:
    """The shipped Valkyrie's robot data on a copy of its URDF with each (old, new) of `edits` made (once)."""
    text = _model_text("valkyrie")
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    return _on_model(tmp_path, "valkyrie", "v.urdf", text)


def test_an_mjcf_in_degrees_gives_mujoco_the_limits_in_rad(tmp_path: Path) -> None:
    """MJCF's default angle unit is the degree: MuJoCo's joint ranges must still be the limits in rad."""
    xml = _model_text("ur5_pair")
    xml = re.sub(r'range="([^" ]+) ([^" ]+)"', lambda m: f'range="{np.degrees(float(m[1])):.17g} '
                 f'{np.degrees(float(m[2])):.17g}"', xml.replace('angle="radian" ', ""))
    data = _on_model(tmp_path, "ur5_pair", "deg.xml", xml)
    data["arms"]["right"]["limits"]["position_max_rad"] = [None, 1.0, None, None, None, None]
    robot, rad = load_robot(_write(tmp_path, data)), load_robot("ur5_pair")
    for arm, a in robot.arms.items():
        jid = [robot.mj_model.joint(n).id for n in a.joints]
        assert np.allclose(robot.mj_model.jnt_range[jid], np.c_[a.limits.position_min, a.limits.position_max],
                           rtol=0.0, atol=1e-12)
        assert np.allclose(a.limits.position_min, rad.arms[arm].limits.position_min, rtol=0.0, atol=1e-12)
        act = [robot.mj_model.actuator(f"{n}_servo").id for n in a.joints]
        assert np.allclose(robot.mj_model.actuator_actrange[act], robot.mj_model.jnt_range[jid], rtol=0.0, atol=1e-12)
    assert robot.mj_model.joint("right_shoulder_lift").range[1] == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize(("joint_type", "axis", "kind"), [("continuous", "0 0.6 0.8", "unbounded"),
                                                          ("continuous", "0 1 0", "unbounded"),
                                                          ("planar", "0 1 0", "Planar")])
def test_an_arm_joint_has_one_degree_of_freedom_and_limits(tmp_path: Path, joint_type: str, axis: str,
                                                            kind: str) -> None:
    import mujoco

    """An unaligned continuous joint (pinocchio's RevoluteUnboundedUnaligned, nq 2) is not revolute, a planar
    joint (3 dof) not prismatic, whatever their pinocchio type names begin with."""
    child = '<child link="leftShoulderPitchLink" />\n    <axis xyz='
    data = _valkyrie_urdf(tmp_path, ('<joint name="leftShoulderPitch" type="revolute">',
                                     f'<joint name="leftShoulderPitch" type="{joint_type}">'),
                          (child + '"0 1 0" />', child + f'"{axis}" />'))
    text = _error(_write(tmp_path, data))
    assert "arms.left.joints[0] (line" in text and f"joint 'leftShoulderPitch' is {kind}; an arm's joints" in text
    if joint_type == "continuous":  # it can be locked: both models then agree on the palm it turns
        arm = data["arms"]["left"]
        arm["joints"], arm["servo"]["kp"] = arm["joints"][1:], arm["servo"]["kp"][1:]
        arm["limits"]["acceleration_rad_s2"] = arm["limits"]["acceleration_rad_s2"][1:]
        data["locked"] = {"leftShoulderPitch": 0.3}
        robot = load_robot(_write(tmp_path, data))
        a = robot.arms["left"]
        q, x = pin.neutral(robot.model), 0.5 * (a.limits.position_min + a.limits.position_max)
        q[a.q_index] = x
        d = mujoco.MjData(robot.mj_model)
        d.qpos[a.mj_qpos] = x
        mujoco.mj_kinematics(robot.mj_model, d)
        palm = _palms(robot, q)["left"]
        assert np.abs(palm.translation - d.site_xpos[a.palm_site]).max() < 1e-12
        assert np.abs(palm.rotation - d.site_xmat[a.palm_site].reshape(3, 3)).max() < 1e-12


def test_an_arms_joints_are_its_palms_ancestors_base_to_palm(tmp_path: Path) -> None:
    data = _shipped("valkyrie")
    data["arms"]["left"]["joints"] = data["arms"]["left"]["joints"][::-1]
    text = _error(_write(tmp_path, data))
    assert "arms.left.joints[1] (line" in text and "list an arm's joints from base to palm" in text
    data = _shipped("valkyrie")
    data["arms"]["left"]["palm"]["frame"], data["arms"]["right"]["palm"]["frame"] = "rightPalm", "leftPalm"
    text = _error(_write(tmp_path, data))
    assert "joint 'leftShoulderPitch' does not move palm frame 'rightPalm'" in text
    data = _shipped("valkyrie")
    arm = data["arms"]["left"]
    arm["joints"] = ["torsoYaw", *arm["joints"]]
    arm["limits"]["acceleration_rad_s2"] = [1.0, *arm["limits"]["acceleration_rad_s2"]]
    arm["servo"]["kp"] = [1000.0, *arm["servo"]["kp"]]
    text = _error(_write(tmp_path, data))
    assert "arms.left.joints[0] (line" in text and "joint 'torsoYaw' of the left arm also moves the right palm" in text


def test_limit_overrides_reach_both_models_and_cannot_widen_the_models(tmp_path: Path) -> None:
    own = load_robot("valkyrie").arms["left"].limits
    data = _shipped("valkyrie")
    lim = data["arms"]["left"]["limits"]
    given = {"position_min_rad": 0.75 * own.position_min + 0.25 * own.position_max,
             "position_max_rad": 0.25 * own.position_min + 0.75 * own.position_max,
             "speed_rad_s": 0.5 * own.speed_max, "effort_nm": 0.5 * own.effort_max}
    lim |= {f: v.tolist() for f, v in given.items()}
    robot = load_robot(_write(tmp_path, data))
    m, mj, a = robot.model, robot.mj_model, robot.arms["left"]
    for i, n in enumerate(a.joints):
        j = m.joints[m.getJointId(n)]
        pin_limits = (m.lowerPositionLimit[j.idx_q], m.upperPositionLimit[j.idx_q], m.velocityLimit[j.idx_v],
                      m.effortLimit[j.idx_v])
        servo = mj.actuator(f"{n}_servo")
        mj_limits = (*mj.joint(n).range, servo.ctrlrange[1], servo.forcerange[1])
        assert pin_limits == tuple(v[i] for v in given.values())
        assert tuple(mj_limits) == pytest.approx(pin_limits, abs=1e-12) and a.q_index[i] == j.idx_q
    lim["position_max_rad"] = [None, 10.0, None, None, None, None, None]
    lim["effort_nm"] = [1000.0, *([None] * 6)]
    text = _error(_write(tmp_path, data))
    assert "arms.left.limits.position_max_rad[1] (line" in text and "arms.left.limits.effort_nm[0] (line" in text
    assert "10 is beyond the model's own" in text and "cannot widen them" in text


def test_sensors_of_dropped_actuators_and_locked_joints_go_with_them(tmp_path: Path) -> None:
    import mujoco

    xml = _model_text("ur5_pair")
    xml = xml.replace("<worldbody>", '<worldbody><body name="flag" pos="0 0 2"><joint name="flag_hinge" '
                      'axis="0 0 1"/><geom type="sphere" size="0.01" mass="0.1"/></body>', 1)
    extra = ('<actuator><position name="elbow_servo" joint="left_elbow" kp="100"/></actuator><sensor>'
             '<actuatorfrc actuator="elbow_servo"/><jointpos joint="flag_hinge"/><jointpos joint="left_elbow"/>'
             '</sensor>')
    data = _on_model(tmp_path, "ur5_pair", "s.xml", xml.replace("</mujoco>", extra + "</mujoco>"))
    robot = load_robot(_write(tmp_path, data))  # flag_hinge is locked (lock_unlisted)
    mj = robot.mj_model
    assert not (mj.sensor_type == mujoco.mjtSensor.mjSENS_ACTUATORFRC).any()
    jointpos = mj.sensor_objid[mj.sensor_type == mujoco.mjtSensor.mjSENS_JOINTPOS]
    assert jointpos.tolist() == [mj.joint("left_elbow").id] and mj.nsensor == 5  # and the 4 force/torque sensors
    tendon = '<tendon><fixed name="coupled"><joint joint="flag_hinge" coef="1"/></fixed></tendon>'
    (tmp_path / "s.xml").write_text(xml.replace("</mujoco>", tendon + "</mujoco>"))
    assert "joint 'flag_hinge' is locked, but tendon 'coupled' of the model couples it" in _error(
        _write(tmp_path, data))
    (tmp_path / "s.xml").write_text(xml.replace("</mujoco>", '<sensor><jointpos joint="left_elbo"/></sensor></mujoco>'))
    text = _error(_write(tmp_path, data))  # MuJoCo's refusal: at source.file, without lines of rewritten text
    assert "robot.yaml: this robot file is not valid" in text and "source.file (line" in text
    assert f"{tmp_path / 's.xml'}: the model file cannot be loaded: MuJoCo" in text and "'left_elbo'" in text
    assert ", line " not in text.split("source.file (line", 1)[1]


def test_a_path_is_never_a_shipped_robot(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    for missing in ("valkyrie.yaml", "robots/valkyrie", str(tmp_path / "ur5_pair.yaml")):
        assert _error(Path(missing)) == f"{missing}: no such file."
    assert load_robot("valkyrie").file.name == "valkyrie.yaml"  # a bare name is a shipped robot
    (tmp_path / "a.yaml").symlink_to("b.yaml")
    (tmp_path / "b.yaml").symlink_to("a.yaml")
    assert "a loop of symbolic links" in _error(Path("a.yaml"))


def test_a_robot_file_that_is_no_regular_file_or_too_large_is_not_read(tmp_path: Path) -> None:
    import os

    os.mkfifo(tmp_path / "fifo.yaml")  # reading it would wait for a writer forever
    assert "not a regular file" in _error(tmp_path / "fifo.yaml")
    assert "not a regular file" in _error(tmp_path)
    big = tmp_path / "big.yaml"
    big.write_text("name: x\n" + "#" * (2 * 1024 * 1024) + "\n")
    text = _error(big)
    assert "2,097,161 bytes; a robot file is at most 1,048,576" in text


def test_the_urdf_parsers_complaints_are_in_the_one_paragraph(tmp_path: Path,
                                                               capfd: pytest.CaptureFixture[str]) -> None:
    data = _valkyrie_urdf(tmp_path, ('<parent link="pelvis" />', '<parent link="pelvisX" />'))
    capfd.readouterr()
    text = _error(_write(tmp_path, data))
    assert capfd.readouterr().err == ""  # urdfdom writes to fd 2 itself
    assert "source.file (line" in text and f"{tmp_path / 'v.urdf'}: the model file cannot be loaded: pinocchio" in text
    assert "parent link 'pelvisX' of joint 'torsoYaw' not found" in text and "model.cpp" not in text
