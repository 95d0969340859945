"""The shipped dual UR10 (ur10_pair): each arm is the UR10 of ur_description as example-robot-data ships it
(kinematics, link inertias and joint limits), placed where its robot file says; the model file is what the
tool writes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from capturecli.robot.loader import load_robot
from capturecli.robot.mjcf import ARMS
from capturecli.robot.stage_model import dual_arm_of_robot_file
from capturecli.robot.ur10 import UR10

LINKS = ("shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link")
RNG = np.random.default_rng(10)


def _ur10_urdf() -> Path:
    import cmeel

    urdf = (Path(cmeel.__file__).parents[1] / "cmeel.prefix/share/example-robot-data"
            / "robots/ur_description/urdf/ur10_robot.urdf")
    if not urdf.is_file():  # pragma: no cover - depends on the test-only dependency
        pytest.fail(f"example-robot-data's UR10 URDF not found at {urdf}")
    return urdf


@pytest.fixture(scope="module")
def reference() -> pin.Model:
    return pin.buildModelFromUrdf(str(_ur10_urdf()))


def test_each_arm_is_the_ur10_of_ur_description(reference: pin.Model) -> None:
    arms, robot = dual_arm_of_robot_file("ur10_pair"), load_robot("ur10_pair")
    data, ref_data = arms.new_data(), reference.createData()
    worst = 0.0
    for q in RNG.uniform(-np.pi, np.pi, (50, arms.model.nq)):
        pin.framesForwardKinematics(arms.model, data, q)
        for arm in ARMS:
            base = robot.description.arm(arm).base.pose
            T_w_base = pin.SE3(pin.rpy.rpyToMatrix(*base.rpy_rad), np.asarray(base.position_m))
            pin.framesForwardKinematics(reference, ref_data, q[arms.q_slice[arm]])
            for ref_frame, ours in [(f, f"{arm}_{f}") for f in LINKS] + [("tool0", f"{arm}_palm_link")]:
                T_ref = T_w_base * ref_data.oMf[reference.getFrameId(ref_frame)]
                T = data.oMf[arms.model.getFrameId(ours, pin.FrameType.BODY)]
                worst = max(worst, float(np.abs(T.translation - T_ref.translation).max()))
                np.testing.assert_allclose(T.rotation, T_ref.rotation, atol=1e-9)
    assert worst < 1e-9


def test_link_inertias_and_limits_are_the_urdfs(reference: pin.Model) -> None:
    """Masses, centres of mass and rotational inertias of the six links (the URDF's cylinders of radius
    0.075 m, rounded there to 12 digits), and position, speed and effort limits."""
    for i, name in enumerate(LINKS):
        ref = reference.inertias[reference.getJointId(UR10.links[i].joint + "_joint")]
        link = UR10.links[i]
        assert link.name == name and link.mass_kg == pytest.approx(ref.mass, rel=1e-12)
        np.testing.assert_allclose(link.com_m, ref.lever, atol=1e-12)
        np.testing.assert_allclose(np.diag(link.diag_inertia_kg_m2), ref.inertia, rtol=1e-6, atol=1e-12)
    idx = [reference.joints[reference.getJointId(j + "_joint")].idx_q for j in (lk.joint for lk in UR10.links)]
    np.testing.assert_allclose(UR10.position_min_rad, reference.lowerPositionLimit[idx], atol=1e-10)
    np.testing.assert_allclose(UR10.position_max_rad, reference.upperPositionLimit[idx], atol=1e-10)
    np.testing.assert_allclose(UR10.velocity_max_rad_s, reference.velocityLimit[idx])
    np.testing.assert_allclose(UR10.effort_max_nm, reference.effortLimit[idx])


def test_the_robot_file_states_the_models_limits() -> None:
    robot = load_robot("ur10_pair")
    for arm in ARMS:
        lim = robot.description.arm(arm).limits
        assert list(lim.speed_rad_s) == list(UR10.velocity_max_rad_s)
        assert list(lim.acceleration_rad_s2) == list(UR10.acceleration_max_rad_s2)
