"""Each shipped robot's two models, built from one file by independent parsers (pinocchio; MuJoCo, for a URDF
through its own importer), agree: palm poses, palm Jacobians and the arms' mass matrix to 1e-9; the
Jacobian is the derivative of the palm pose; locked joints are gone from both and hold their values."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
import yaml

from capturecli.robot.loader import Robot, load_robot, robot_path
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import load_dual_arm, palm_placement
from capturecli.robot.source import prepare

SHIPPED = ("ur5_pair", "valkyrie")
N_CONFIGS = 50


@pytest.fixture(scope="module", params=SHIPPED)
def robot(request: pytest.FixtureRequest) -> Robot:
    return load_robot(request.param)


def _random_q(robot: Robot, n: int, seed: int = 7) -> np.ndarray:
    """Configurations (n, nq) uniform within the joint limits (pinocchio's q order)."""
    rng = np.random.default_rng(seed)
    lo, hi = np.zeros(robot.model.nq), np.zeros(robot.model.nq)
    for arm in ARMS:
        a = robot.arms[arm]
        lo[a.q_index], hi[a.q_index] = a.limits.position_min, a.limits.position_max
    return rng.uniform(lo, hi, (n, robot.model.nq))


def _mj_order(robot: Robot) -> np.ndarray:
    """MuJoCo dof (= qpos, all hinges) address of each pinocchio coordinate."""
    perm = np.zeros(robot.model.nq, dtype=int)
    for arm in ARMS:
        perm[robot.arms[arm].q_index] = robot.arms[arm].mj_dof
    return perm


def _mj_at(robot: Robot, d: mujoco.MjData, q: np.ndarray) -> None:
    d.qpos[_mj_order(robot)] = q
    mujoco.mj_forward(robot.mj_model, d)


def test_only_the_arms_move_in_both_models(robot: Robot) -> None:
    names = robot.arms["left"].joints + robot.arms["right"].joints
    m = robot.mj_model
    assert robot.model.nq == robot.model.nv == m.nq == m.nv == m.njnt == m.nu == len(names)
    assert sorted(robot.model.names[1:]) == sorted(names)
    assert sorted(m.joint(i).name for i in range(m.njnt)) == sorted(names)
    for name in robot.locked:
        assert not robot.model.existJointName(name)
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name) == -1
    assert robot.joints_in_file == len(names) + len(robot.locked)


def test_palm_poses_jacobians_and_mass_matrix_agree(robot: Robot) -> None:
    m, d = robot.mj_model, mujoco.MjData(robot.mj_model)
    data = robot.model.createData()
    perm = _mj_order(robot)
    worst = {"pose": 0.0, "jacobian": 0.0, "mass": 0.0}
    for q in _random_q(robot, N_CONFIGS):
        _mj_at(robot, d, q)
        pin.computeJointJacobians(robot.model, data, q)
        pin.updateFramePlacements(robot.model, data)
        for arm in ARMS:
            a = robot.arms[arm]
            T = data.oMf[a.palm_frame]
            worst["pose"] = max(worst["pose"], np.abs(T.translation - d.site_xpos[a.palm_site]).max(),
                                np.abs(T.rotation - d.site_xmat[a.palm_site].reshape(3, 3)).max())
            J = pin.getFrameJacobian(robot.model, data, a.palm_frame, pin.LOCAL_WORLD_ALIGNED)
            jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
            mujoco.mj_jacSite(m, d, jp, jr, a.palm_site)
            worst["jacobian"] = max(worst["jacobian"], np.abs(J[:3] - jp[:, perm]).max(),
                                    np.abs(J[3:] - jr[:, perm]).max())
        M_mj = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M_mj)
        M_mj = M_mj[np.ix_(perm, perm)] - np.diag(m.dof_armature[perm])
        M_pin = pin.crba(robot.model, data, q)
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T - np.diag(robot.model.armature)
        worst["mass"] = max(worst["mass"], np.abs(M_pin - M_mj).max())
    assert max(worst.values()) < 1e-9, worst


def test_palm_jacobian_is_the_derivative_of_the_palm_pose(robot: Robot) -> None:
    """J^LOCAL qdot = the palm face's body twist [R^T pdot; vee(R^T Rdot)], by central differences."""
    data, h = robot.model.createData(), 1e-6

    def palm(q: np.ndarray, frame: int) -> pin.SE3:
        pin.framesForwardKinematics(robot.model, data, q)
        return data.oMf[frame].copy()

    for q in _random_q(robot, 5, seed=11):
        for arm in ARMS:
            a = robot.arms[arm]
            pin.computeJointJacobians(robot.model, data, q)
            pin.updateFramePlacements(robot.model, data)
            J = pin.getFrameJacobian(robot.model, data, a.palm_frame, pin.LOCAL)
            T0 = palm(q, a.palm_frame)
            for i in range(robot.model.nv):
                dq = np.zeros(robot.model.nv)
                dq[i] = h
                Tp, Tm = palm(q + dq, a.palm_frame), palm(q - dq, a.palm_frame)
                v = T0.rotation.T @ (Tp.translation - Tm.translation) / (2 * h)
                w = pin.log3(Tm.rotation.T @ Tp.rotation) / (2 * h)
                np.testing.assert_allclose(J[:, i], np.r_[v, w], atol=1e-7)
            assert not J[:, robot.arms["right" if arm == "left" else "left"].q_index].any()


def test_ur5_pair_palms_are_todays_dual_arm_palms(default_scenario) -> None:
    """The robot file rebuilds the dual-UR5 model the stages use today, palm for palm."""
    robot, today = load_robot("ur5_pair"), load_dual_arm(default_scenario.robot)
    assert [robot.model.names[i] for i in range(1, robot.model.njoints)] == \
        [today.model.names[i] for i in range(1, today.model.njoints)]
    data, today_data = robot.model.createData(), today.new_data()
    worst = 0.0
    for q in _random_q(robot, N_CONFIGS):
        pin.framesForwardKinematics(robot.model, data, q)
        for arm in ARMS:
            T, T_today = data.oMf[robot.arms[arm].palm_frame], palm_placement(today, today_data, q, arm)
            worst = max(worst, np.abs(T.homogeneous - T_today.homogeneous).max())
    assert worst < 1e-12
    M, M_today = pin.crba(robot.model, data, q), pin.crba(today.model, today_data, q)
    np.testing.assert_allclose(M, M_today, atol=1e-12)


def test_locked_joints_hold_their_values(tmp_path: Path) -> None:
    """Valkyrie with its torso turned and a knee bent: both models' palms and arm mass matrix are the full URDF
    model's (pinocchio, every joint free) at those joint values."""
    file = robot_path("valkyrie")
    data = yaml.safe_load(file.read_text())
    locked = {"torsoYaw": 0.3, "torsoPitch": 0.2, "torsoRoll": -0.1, "leftKneePitch": 0.5}
    data["locked"] = locked
    data["source"]["file"] = str(file.parent / data["source"]["file"])
    tmp = tmp_path / "valkyrie_turned.yaml"
    tmp.write_text(yaml.safe_dump(data))
    robot = load_robot(tmp)
    d0 = robot.description
    full = pin.buildModelFromXML(prepare(robot.source, d0.base, {"left": None, "right": None}).text)
    fdata, data_r = full.createData(), robot.model.createData()
    md = mujoco.MjData(robot.mj_model)
    for q in _random_q(robot, 5):
        qf = pin.neutral(full)
        for name, value in locked.items():
            qf[full.joints[full.getJointId(name)].idx_q] = value
        for arm in ARMS:
            for i, name in enumerate(robot.arms[arm].joints):
                qf[full.joints[full.getJointId(name)].idx_q] = q[robot.arms[arm].q_index[i]]
        pin.framesForwardKinematics(full, fdata, qf)
        pin.framesForwardKinematics(robot.model, data_r, q)
        _mj_at(robot, md, q)
        # The arms' mass matrix is the full model's arm block (the locked parts move with their parents).
        arm_v = np.zeros(robot.model.nv, dtype=int)
        for arm in ARMS:
            arm_v[robot.arms[arm].q_index] = [full.joints[full.getJointId(n)].idx_v for n in robot.arms[arm].joints]
        M_full = pin.crba(full, fdata, qf)
        M_full = np.triu(M_full) + np.triu(M_full, 1).T
        M_r = pin.crba(robot.model, data_r, q)
        M_r = np.triu(M_r) + np.triu(M_r, 1).T
        np.testing.assert_allclose(M_r, M_full[np.ix_(arm_v, arm_v)], atol=1e-12)
        M_mj = np.zeros((robot.mj_model.nv, robot.mj_model.nv))
        mujoco.mj_fullM(robot.mj_model, md, M_mj)
        perm = _mj_order(robot)
        np.testing.assert_allclose(M_mj[np.ix_(perm, perm)], M_r, atol=1e-9)
        for arm in ARMS:
            palm_link = fdata.oMf[full.getFrameId(d0.arm(arm).palm.frame)]
            face = d0.arm(arm).palm.plate.face
            T_ref = palm_link * pin.SE3(face.R, face.p)
            T = data_r.oMf[robot.arms[arm].palm_frame]
            np.testing.assert_allclose(T.homogeneous, T_ref.homogeneous, atol=1e-12)
            np.testing.assert_allclose(md.site_xpos[robot.arms[arm].palm_site], T_ref.translation, atol=1e-12)
            np.testing.assert_allclose(md.site_xmat[robot.arms[arm].palm_site].reshape(3, 3), T_ref.rotation,
                                       atol=1e-12)


def test_the_mjcf_text_is_the_mujoco_model(robot: Robot) -> None:
    """Robot.mjcf (for the scene builder and MuJoCo's tools) compiles to the same palms and servos."""
    again = mujoco.MjModel.from_xml_string(robot.mjcf)
    assert (again.nq, again.nu, again.nbody) == (robot.mj_model.nq, robot.mj_model.nu, robot.mj_model.nbody)
    q = _random_q(robot, 1)[0]
    d1, d2 = mujoco.MjData(robot.mj_model), mujoco.MjData(again)
    _mj_at(robot, d1, q)
    _mj_at(robot, d2, q)
    for arm in ARMS:
        sid = robot.arms[arm].palm_site
        np.testing.assert_allclose(d2.site_xpos[sid], d1.site_xpos[sid], atol=1e-12)
    np.testing.assert_allclose(again.actuator_gainprm, robot.mj_model.actuator_gainprm)
