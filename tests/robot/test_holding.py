"""Two arms holding a moving box (robot/holding.py): the joint torques against MuJoCo's inverse dynamics with the
palm wrenches applied, the palm motion against MuJoCo's, and a force at rest against the lever-arm closed form."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from capturecli.closedloop.carried_path import contact_placements, palms_on_box
from capturecli.contact.references import grasp_from_posture
from capturecli.robot import ur5
from capturecli.robot.holding import ArmDynamics, BoxMotion
from capturecli.robot.mjcf import ARMS, dual_arm_mjcf
from capturecli.robot.model import load_dual_arm
from capturecli.scenario import Scenario
from capturecli.scenario.env import object_pose_riding
from tests.contact.inputs import precontact_posture

# MuJoCo's and pinocchio's models of the arms agree to ~1e-13 (tests/robots); the torques here are tens of N m.
TORQUE_TOLERANCE_NM = 1e-9


@pytest.fixture(scope="module")
def holding(default_scenario: Scenario):  # type: ignore[no-untyped-def]
    """The default scenario's arms with both palms on the box at the end of contact: (q, T_W_O, T_O_palm)."""
    s = default_scenario
    arm_model = load_dual_arm(s.robot)
    q_pre = precontact_posture(s)
    grasp = grasp_from_posture(s, arm_model, q_pre)
    contact = contact_placements(s, grasp.T_O_pre)
    p, R = (a[0] for a in object_pose_riding(s, s.phases.contact_end_s))
    T_W_O = pin.SE3(R, p)
    step = palms_on_box(s, arm_model, q_pre, T_W_O, contact)
    assert not step.arm
    return step.q_rad, T_W_O, contact


def _mujoco(s: Scenario, gravity: bool) -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = mujoco.MjModel.from_xml_string(dual_arm_mjcf(s.robot))
    m.opt.gravity[:] = [0.0, 0.0, -9.81 if gravity else 0.0]
    return m, mujoco.MjData(m)


def _applied(m: mujoco.MjModel, d: mujoco.MjData, arm: str, f_W: np.ndarray, m_W: np.ndarray) -> np.ndarray:
    """J^T [f; m] of a wrench at the palm site (world axes), by MuJoCo's mj_applyFT."""
    out = np.zeros(m.nv)
    site = m.site(f"{arm}_palm")
    mujoco.mj_applyFT(m, d, f_W, m_W, d.site_xpos[site.id], int(site.bodyid[0]), out)
    return out


@pytest.mark.parametrize("gravity", [True, False])
def test_torques_are_mujocos_inverse_dynamics_with_the_palm_wrenches(default_scenario, holding, gravity) -> None:
    """tau = RNEA + J^T w against mj_inverse (qacc given, no contacts) plus MuJoCo's J^T of the same wrenches;
    the joint speeds and accelerations are checked against MuJoCo's palm velocity and acceleration."""
    s, (q, T_W_O, contact) = default_scenario, holding
    arm_model = load_dual_arm(s.robot)
    g = np.array([0.0, 0.0, -9.81 if gravity else 0.0])
    rng = np.random.default_rng(11)
    v, w, a, alpha = (rng.uniform(-0.3, 0.3, 3) for _ in range(4))
    wrench = {arm: np.r_[rng.uniform(-80, 80, 3), rng.uniform(-3, 3, 3)] for arm in ARMS}
    qd, qdd, tau = ArmDynamics(arm_model, g).holding(q, T_W_O, contact, BoxMotion(v, w, a, alpha), wrench)

    m, d = _mujoco(s, gravity)
    d.qpos[:], d.qvel[:], d.qacc[:] = q, qd, qdd
    mujoco.mj_inverse(m, d)
    mujoco.mj_rnePostConstraint(m, d)  # cacc from the given qacc, for the palm accelerations below
    tau_mj = d.qfrc_inverse.copy()
    R = T_W_O.rotation
    for arm in ARMS:
        tau_mj += _applied(m, d, arm, R @ wrench[arm][:3], R @ wrench[arm][3:])
        site = m.site(f"{arm}_palm").id
        r = d.site_xpos[site] - T_W_O.translation
        assert np.allclose(r, R @ contact[arm].translation, atol=1e-6)  # the palm sits on its contact point
        vel, acc = np.zeros(6), np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, vel, 0)
        mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_SITE, site, acc, 0)
        assert np.allclose(vel, np.r_[w, v + np.cross(w, r)], atol=1e-9)
        # MuJoCo's accelerations include the gravity field as an acceleration of the world (cacc = -g at the root)
        assert np.allclose(acc, np.r_[alpha, a + np.cross(alpha, r) + np.cross(w, np.cross(w, r)) - g], atol=1e-9)
    assert np.abs(tau - tau_mj).max() < TORQUE_TOLERANCE_NM
    assert np.abs(tau).max() > 1.0  # a real load, not zeros on both sides


def test_a_force_at_rest_is_the_lever_arm_closed_form(default_scenario, holding) -> None:
    """Gravity off, at rest: each joint's torque for a force f and moment n applied by the palm is
    axis . ((p_palm - p_axis) x f + n), with each joint's axis and anchor from MuJoCo's kinematics."""
    s, (q, T_W_O, contact) = default_scenario, holding
    arm_model = load_dual_arm(s.robot)
    f_O, n_O = np.array([10.0, -40.0, 25.0]), np.array([0.0, 0.0, 1.5])
    zero = np.zeros(3)
    tau = ArmDynamics(arm_model, zero).holding(q, T_W_O, contact, BoxMotion(zero, zero, zero, zero),
                                               {"left": np.r_[f_O, n_O], "right": np.zeros(6)}).tau
    m, d = _mujoco(s, gravity=False)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    p_palm = d.site_xpos[m.site("left_palm").id]
    f, n = T_W_O.rotation @ f_O, T_W_O.rotation @ n_O
    for i, name in enumerate(ur5.JOINT_NAMES):
        j = m.joint(f"left_{name}").id
        axis, anchor = d.xaxis[j], d.xanchor[j]
        assert tau[i] == pytest.approx(axis @ (np.cross(p_palm - anchor, f) + n), abs=1e-9)
    assert np.abs(tau[6:]).max() < 1e-12  # the right arm holds nothing, weighs nothing
