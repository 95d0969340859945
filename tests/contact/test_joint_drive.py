"""How the joints are driven (contact/joint_drive.py) and the naive baseline without impulse: imposed motion
puts the joints exactly on the commanded motion, the co-simulation scenario's servos are ten times as stiff,
and the naive plan without impulse changes the box's momentum by nothing at its start."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from capturecli.contact.joint_drive import IMPOSED_ARMATURE_KG_M2, drive_spec_edit, joint_drive
from capturecli.contact.servo import servo_gains
from capturecli.contact.simulate import replay_physics, simulate_capture
from capturecli.postcontact.stage import optimise_postcontact
from capturecli.robot.scene import build_scene, set_env, set_robot
from capturecli.scenario import Scenario, load_scenario
from tests.contact.inputs import joint_plan, lift_trajectory, precontact_posture
from tests.helpers import SCENARIOS, with_sections

IMPOSED_TOLERANCE_RAD = 1e-9  # measured joint angle vs the commanded one at every control instant


def _with(s: Scenario, section: str, **fields: object) -> Scenario:
    return with_sections(s, **{section: {**getattr(s, section).model_dump(mode="json"), **fields}})


@pytest.fixture(scope="module")
def inputs(default_scenario):
    s = default_scenario
    return joint_plan(s, precontact_posture(s), hold_from_s=9.0), lift_trajectory(s)


@pytest.fixture(scope="module")
def cosim() -> Scenario:
    return load_scenario(SCENARIOS / "paper_va_5kg_cosim.yaml")


def _tracking_error_rad(log, rows) -> float:  # type: ignore[no-untyped-def]
    return float(np.abs(log.q_rad[rows] - log.q_cmd_rad[rows]).max())


def test_imposed_motion_puts_the_joints_on_the_commanded_motion(default_scenario, inputs) -> None:
    """From the end of the plan through first contact and the start of the squeeze the measured angles equal
    the commanded ones and the measured speeds the commanded speeds, though the palms push the box; the
    servos (the default) let the joints lag by far more. The logged inputs replay the run."""
    plan, post = inputs
    s = _with(default_scenario, "simulation", joint_drive="imposed")
    log = simulate_capture(s, plan, post, start_s=9.5, end_s=12.9)
    touching = log.wrench_contact["left"][:, 2] > 5.0
    assert touching.any(), "the palms must touch the box in this window for the test to mean anything"
    assert _tracking_error_rad(log, slice(None)) < IMPOSED_TOLERANCE_RAD
    # the speed at a control instant is the one commanded over the period that ended there
    np.testing.assert_allclose(log.qd_rad_s[1:], log.qd_cmd_rad_s[:-1], atol=1e-6)
    servo = simulate_capture(default_scenario, plan, post, start_s=9.5, end_s=12.9)
    assert _tracking_error_rad(servo, slice(None)) > 1e3 * IMPOSED_TOLERANCE_RAD
    replay = replay_physics(s, plan, log)
    np.testing.assert_allclose(replay.qpos[:, :12], log.q_rad, atol=1e-12)


def test_imposed_motion_is_the_command_at_every_physics_step(default_scenario) -> None:
    """Over three periods of random commands, before each physics step the 12 joints sit at q_c + s qd_c
    with the speed qd_c (s: time into the period), each mj_step moves them by h qd_c alone (the arms' weight
    and the servos do not move heavy joints), and a period starts where the last one ended; the compiled
    joints carry the imposed armature, the servo-driven ones do not."""
    s = _with(default_scenario, "simulation", joint_drive="imposed")
    scene = build_scene(s, edit_spec=drive_spec_edit(s, None))
    m, d = scene.model, scene.new_data()
    np.testing.assert_array_equal(m.dof_armature[scene.robot_dof], IMPOSED_ARMATURE_KG_M2)
    assert build_scene(default_scenario).model.dof_armature[scene.robot_dof].max() < 1.0
    h, period = s.simulation.timestep_s, s.controller.period_s
    n_sub = round(period / h)
    q_c = np.array(s.robot.left.q_init_rad + s.robot.right.q_init_rad)
    set_env(scene, d, s, 0.0)
    set_robot(scene, d, q_c, np.zeros(12))
    drive = joint_drive(s, scene, d, n_sub)
    drive.reset(q_c, np.zeros(12))
    mujoco.mj_forward(m, d)
    rng = np.random.default_rng(17)
    for _ in range(3):
        qd_c = rng.uniform(-0.5, 0.5, 12)
        drive.command(q_c, qd_c, tau_ff=rng.normal(0.0, 20.0, 12), held=False)  # the torque does not apply
        for j in range(n_sub):
            q_step = q_c + j * h * qd_c
            np.testing.assert_allclose(d.qpos[scene.robot_qpos], q_step, rtol=0.0, atol=1e-9)  # left there
            drive.before_step()
            np.testing.assert_allclose(d.qpos[scene.robot_qpos], q_step, rtol=0.0, atol=1e-15)
            np.testing.assert_array_equal(d.qvel[scene.robot_dof], qd_c)
            mujoco.mj_step(m, d)
            np.testing.assert_allclose(d.qpos[scene.robot_qpos], q_step + h * qd_c, rtol=0.0, atol=1e-9)
        q_c = q_c + period * qd_c  # the controller's integrated command


def test_the_cosim_scenario_drives_the_joints_ten_times_as_stiffly(default_scenario, cosim) -> None:
    """paper_va_5kg_cosim: held commands, no naive impulse, a 10 ms period, the load-transfer loop scaled, and
    in the compiled MuJoCo model servos ten times as stiff, kv by sqrt(10) (the damping ratio kept); the
    default scenario's scene is untouched."""
    assert (cosim.controller.servo_command, cosim.postcontact.naive_impulse) == ("hold", "none")
    assert (cosim.controller.period_s, cosim.simulation.joint_drive) == (0.01, "servo")
    assert drive_spec_edit(default_scenario, None) is None
    # the load-transfer admittance scaled with the arms' stiffness (its gain per period kept)
    for name in ("load_transfer_mass_kg", "load_transfer_damping_n_s_m"):
        assert getattr(cosim.controller, name) == 10.0 * getattr(default_scenario.controller, name)
    kp1, kv1 = servo_gains(build_scene(default_scenario))
    kp10, kv10 = servo_gains(build_scene(cosim, edit_spec=drive_spec_edit(cosim, None)))
    np.testing.assert_allclose(kp10, 10.0 * kp1)
    np.testing.assert_allclose(kv10, np.sqrt(10.0) * kv1, rtol=1e-9)


def _net_push_n(post) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The palms' net force on the box at each trajectory sample (n, 3), world axes (the box is not turned)."""
    tr = post.trajectory
    return tr.wrench_left_world[:, :3] + tr.wrench_right_world[:, :3]


def test_the_naive_plan_without_impulse_has_none(default_scenario) -> None:
    """The naive path starts at rest with zero acceleration, so without the impulse its first wrenches just
    hold the box (m g up) and, over the whole horizon, the palms beyond the weight change the box's momentum
    by nothing; with the impulse the first period also removes m v0 (0.2 N s: -m v0 / period along x)."""
    s = default_scenario
    m, g, T = s.object.mass_kg, s.postcontact.gravity_m_s2, s.controller.period_s
    v0 = np.asarray(s.platform.motion.velocity_m_s)
    weight = np.array([0.0, 0.0, m * g])
    none = optimise_postcontact(_with(s, "postcontact", naive_impulse="none"), "naive")
    with_impulse = optimise_postcontact(s, "naive")
    assert none.summary["impulse_duration_s"] is None and with_impulse.summary["impulse_duration_s"] == T
    f0, f1 = _net_push_n(none), _net_push_n(with_impulse)
    np.testing.assert_allclose(f0[0], weight, atol=1e-6)
    np.testing.assert_allclose(f1[0], weight - m * v0 / T, atol=1e-6)
    np.testing.assert_allclose(f1[1:], f0[1:], atol=1e-9)  # the impulse is the first period's alone
    # momentum the palms give the box beyond holding it (each sample held one period): 0, or -m v0
    np.testing.assert_allclose(((f0 - weight) * T).sum(axis=0), 0.0, atol=2e-3)
    np.testing.assert_allclose(((f1 - weight) * T).sum(axis=0), -m * v0, atol=2e-3)
