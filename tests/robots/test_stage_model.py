"""A robot file as the stages use it (robot/stage_model.py): pinocchio (DualArm) and MuJoCo (the scene) built from
the stage text agree on palm poses, palm Jacobians and the arms' mass matrix to 1e-9; q is [left, right] in each
arm's joint order; the stage text keeps the robot file's models to MuJoCo's XML precision."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from capturecli.robot.loader import load_robot
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm, load_dual_arm, palm_jacobian, palm_placement
from capturecli.robot.scene import MjScene, build_scene, set_robot
from capturecli.scenario import Scenario, load_scenario
from capturecli.scenario.models import ArmConfig, RobotConfig
from tests.helpers import SCENARIOS

N_CONFIGS = 30
# MuJoCo writes 6 significant digits into MJCF text (MjSpec.to_xml): the stage text's palms sit within this of
# the robot file's own models (measured: 1.0e-6 m on Valkyrie, whose pelvis height 1.171429 m becomes 1.17143).
XML_ROUNDING_M = 5e-6


def _scenario(robot: str) -> Scenario:
    if robot == "valkyrie":
        return load_scenario(SCENARIOS / "valkyrie_va_5kg.yaml")
    s = load_scenario(SCENARIOS / "paper_va_5kg.yaml")
    q = [0.0, -np.pi / 2, 0.0, -np.pi / 2, 0.0, 0.0]
    return s.model_copy(update={"robot": RobotConfig(model=robot, left=ArmConfig(q_init_rad=q),
                                                     right=ArmConfig(q_init_rad=q))})


@pytest.fixture(scope="module", params=("ur5_pair", "ur10_pair", "valkyrie"))
def staged(request: pytest.FixtureRequest) -> tuple[str, DualArm, MjScene]:
    s = _scenario(request.param)
    return request.param, load_dual_arm(s.robot), build_scene(s)


def _random_q(arms: DualArm, n: int) -> np.ndarray:
    rng = np.random.default_rng(3)
    return rng.uniform(arms.limits.position_min_rad, arms.limits.position_max_rad, (n, arms.nq))


def test_q_is_left_then_right_in_joint_order(staged: tuple[str, DualArm, MjScene]) -> None:
    name, arms, scene = staged
    robot = load_robot(name)
    names = [arms.model.names[i] for i in range(1, arms.model.njoints)]
    assert names == robot.arms["left"].joints + robot.arms["right"].joints
    for arm in ARMS:
        assert list(arms.joint_names[arm]) == robot.arms[arm].joints
        assert arms.n_joints(arm) == len(robot.arms[arm].joints)
        np.testing.assert_array_equal(arms.arm_limits(arm).position_max_rad, robot.arms[arm].limits.position_max)
    m = scene.model
    assert [m.joint(int(np.flatnonzero(m.jnt_qposadr == a)[0])).name for a in scene.robot_qpos] == names


def test_pinocchio_and_the_scene_agree(staged: tuple[str, DualArm, MjScene]) -> None:
    _, arms, scene = staged
    m, d = scene.model, scene.new_data()
    data = arms.new_data()
    worst = {"pose": 0.0, "jacobian": 0.0, "mass": 0.0}
    for q in _random_q(arms, N_CONFIGS):
        set_robot(scene, d, q)
        mujoco.mj_forward(m, d)
        for arm in ARMS:
            T = palm_placement(arms, data, q, arm)
            site = scene.palm_site[arm]
            worst["pose"] = max(worst["pose"], np.abs(T.translation - d.site_xpos[site]).max(),
                                np.abs(T.rotation - d.site_xmat[site].reshape(3, 3)).max())
            J = palm_jacobian(arms, data, q, arm, "local_world_aligned")
            jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
            mujoco.mj_jacSite(m, d, jp, jr, site)
            J_mj = np.vstack([jp, jr])[:, scene.robot_dof[arms.q_slice[arm]]]
            worst["jacobian"] = max(worst["jacobian"], np.abs(J - J_mj).max())
        M = pin.crba(arms.model, data, q)
        M = np.triu(M) + np.triu(M, 1).T - np.diag(arms.model.armature)  # pinocchio reads the MJCF's armature
        M_full = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M_full)
        dof = scene.robot_dof
        M_mj = M_full[np.ix_(dof, dof)] - np.diag(m.dof_armature[dof])
        worst["mass"] = max(worst["mass"], np.abs(M - M_mj).max())
    assert worst["pose"] < 1e-9 and worst["jacobian"] < 1e-9 and worst["mass"] < 1e-9, worst


def test_the_stage_text_keeps_the_robot_files_palms(staged: tuple[str, DualArm, MjScene]) -> None:
    name, arms, _ = staged
    robot = load_robot(name)
    data, ref = arms.new_data(), robot.model.createData()
    worst = 0.0
    for q in _random_q(arms, N_CONFIGS):
        q_ref = np.zeros(robot.model.nq)
        for arm in ARMS:
            q_ref[robot.arms[arm].q_index] = q[arms.q_slice[arm]]
        pin.framesForwardKinematics(robot.model, ref, q_ref)
        for arm in ARMS:
            T, T_ref = palm_placement(arms, data, q, arm), ref.oMf[robot.arms[arm].palm_frame]
            worst = max(worst, np.abs(T.translation - T_ref.translation).max(),
                        np.abs(T.rotation - T_ref.rotation).max())  # a misplaced palm site turns it
    assert worst < XML_ROUNDING_M


def test_wrist_sensors_and_palm_plates_are_in_place(staged: tuple[str, DualArm, MjScene]) -> None:
    _, arms, scene = staged
    m = scene.model
    for arm in ARMS:
        assert m.sensor(f"{arm}_ft_force").dim[0] == 3 and m.sensor(f"{arm}_ft_torque").dim[0] == 3
        plate = scene.palm_geoms[arm]
        assert int(m.geom_bodyid[plate]) == scene.palm_bodies[arm] == int(m.site_bodyid[scene.palm_site[arm]])
        assert plate in scene.robot_geoms
