"""The computed-torque feedforward (contact/feedforward.py) is the arms' inverse dynamics without gravity: against
MuJoCo's own inverse dynamics (mj_inverse) of the same robot in a gravity-free scene, for both shipped UR pairs;
and the controller adds it only when asked (controller.inertia_feedforward)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from capturecli.contact.feedforward import inertia_torques
from capturecli.robot.model import load_dual_arm
from capturecli.robot.scene import build_scene
from capturecli.scenario import load_scenario
from tests.helpers import SCENARIOS

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("robot", ["dual_ur5", "ur10_pair"])
def test_inertia_torques_are_mujocos_inverse_dynamics(robot: str) -> None:
    s = load_scenario(SCENARIOS / ("paper_fig8_f20_s1.yaml" if robot == "dual_ur5" else "paper_fig8_f20_s1_e2e.yaml"))
    assert not s.postcontact.gravity  # the scene without gravity: MuJoCo's inverse dynamics has none either
    arms, scene = load_dual_arm(s.robot), build_scene(s)
    m, d = scene.model, scene.new_data()
    assert np.allclose(m.opt.gravity, 0.0)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT  # random postures collide: no contact forces
    data = arms.new_data()
    for _ in range(10):
        q = RNG.uniform(-np.pi, np.pi, arms.nq)
        qd, qdd = RNG.uniform(-2.0, 2.0, arms.nq), RNG.uniform(-5.0, 5.0, arms.nq)
        d.qpos[scene.robot_qpos], d.qvel[:], d.qacc[:] = q, 0.0, 0.0
        d.qvel[scene.robot_dof], d.qacc[scene.robot_dof] = qd, qdd
        mujoco.mj_inverse(m, d)
        np.testing.assert_allclose(inertia_torques(arms.model, data, q, qd, qdd), d.qfrc_inverse[scene.robot_dof],
                                   rtol=1e-9, atol=1e-8)


def test_the_feedforward_is_zero_at_rest_and_linear_in_the_acceleration() -> None:
    s = load_scenario(SCENARIOS / "paper_fig8_f20_s1_e2e.yaml")
    arms = load_dual_arm(s.robot)
    data = arms.new_data()
    q = RNG.uniform(-np.pi, np.pi, arms.nq)
    zero = np.zeros(arms.nq)
    np.testing.assert_allclose(inertia_torques(arms.model, data, q, zero, zero), 0.0, atol=1e-12)
    qdd = RNG.uniform(-5.0, 5.0, arms.nq)
    np.testing.assert_allclose(inertia_torques(arms.model, data, q, zero, 2.0 * qdd),
                               2.0 * inertia_torques(arms.model, data, q, zero, qdd), rtol=1e-12, atol=1e-12)


def test_the_controller_adds_the_inertia_torques_only_when_asked(default_scenario) -> None:
    """Two controllers on the same references and measurements, the option off and on: their commanded motion is
    the same, their torque feedforward differs by inertia_torques along that motion (zero acceleration in the
    first period, the rates' difference over a period after)."""
    from capturecli.contact.controller import CoordinatedController
    from capturecli.contact.references import build_references, grasp_from_posture
    from tests.contact.inputs import lift_trajectory, precontact_posture

    s_off = default_scenario
    s_on = s_off.model_copy(update={"controller": s_off.controller.model_copy(update={"inertia_feedforward": True})})
    arms = load_dual_arm(s_off.robot)
    q_T = precontact_posture(s_off)
    grasp = grasp_from_posture(s_off, arms, q_T)
    refs = build_references(s_off, grasp, lift_trajectory(s_off))
    off, on = (CoordinatedController(s, arms, refs, q_T) for s in (s_off, s_on))
    k0 = int(np.searchsorted(refs.t_s, s_off.phases.contact_end_s))  # post-contact: the box is being carried
    data, qd_prev, zero6 = arms.new_data(), None, np.zeros(6)
    for k in range(k0, k0 + 3):
        a, b = off.step(k, q_T, zero6, zero6, refs.box(k)), on.step(k, q_T, zero6, zero6, refs.box(k))
        np.testing.assert_array_equal(a.q_cmd_rad, b.q_cmd_rad)
        np.testing.assert_array_equal(a.qd_cmd_rad_s, b.qd_cmd_rad_s)
        qdd = np.zeros(arms.nq) if qd_prev is None else (a.qd_cmd_rad_s - qd_prev) / s_off.controller.period_s
        np.testing.assert_allclose(b.tau_ff_nm - a.tau_ff_nm,
                                   inertia_torques(arms.model, data, a.q_cmd_rad, a.qd_cmd_rad_s, qdd), atol=1e-9)
        qd_prev = a.qd_cmd_rad_s
    assert np.abs(b.tau_ff_nm - a.tau_ff_nm).max() > 0.0
