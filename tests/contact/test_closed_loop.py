"""The closed loop in MuJoCo: contact is made and held, the squeeze settles, the box is carried along its
trajectory; the compensation term matters; runs are deterministic."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.contact.metrics import capture_metrics
from capturecli.contact.references import Phase, frame_P_origin
from capturecli.contact.simulate import simulate_capture
from tests.contact.inputs import joint_plan, lift_trajectory, naive_trajectory, precontact_posture


@pytest.fixture(scope="module")
def inputs(default_scenario):
    s = default_scenario
    q_pre = precontact_posture(s)
    return joint_plan(s, q_pre), joint_plan(s, q_pre, hold_from_s=9.0), lift_trajectory(s)


@pytest.fixture(scope="module")
def short_run(default_scenario, inputs):
    """5 s of contact phase (approach, squeeze, hold) starting on the plan at t = 9.5 s: the CI test."""
    _, late_plan, post = inputs
    return simulate_capture(default_scenario, late_plan, post, start_s=9.5, end_s=14.5)


def test_contact_is_made_and_the_squeeze_settles(default_scenario, short_run) -> None:
    s, log = default_scenario, short_run
    made = {e.arm: e.t_s for e in log.events if e.kind == "contact_made"}
    assert set(made) == {"left", "right"}
    assert all(12.3 < t < 12.9 for t in made.values())  # at the end of the approach, not before
    assert not any(e.is_failure for e in log.events)
    hold = (log.t_s > 14.0) & (log.phase == Phase.SQUEEZE)
    np.testing.assert_allclose(log.F_r[hold, 2], log.F_rd[hold, 2], atol=0.05 * 65.0)
    # both sensors see the squeeze the physics applies
    for arm in ("left", "right"):
        np.testing.assert_allclose(log.wrench_measured[arm][hold, 2], log.wrench_contact[arm][hold, 2], atol=1.0)
        assert np.all(log.wrench_measured[arm][hold, 2] > 60.0)
    # squeezing while tracking does not push the riding box around
    err = np.linalg.norm(log.box_position_m - log.box_position_desired_m, axis=1)
    assert np.nanmax(err[log.t_s >= 10.0]) < 1e-3
    assert s.simulation.timestep_s == 0.001 and np.allclose(np.diff(log.t_s), s.controller.period_s)


def test_the_same_inputs_give_the_same_log(default_scenario, inputs, short_run) -> None:
    _, late_plan, post = inputs
    again = simulate_capture(default_scenario, late_plan, post, start_s=9.5, end_s=14.5)
    np.testing.assert_array_equal(again.q_rad, short_run.q_rad)
    np.testing.assert_array_equal(again.F_r, short_run.F_r)


def test_without_compensation_the_relative_task_is_disturbed(default_scenario, inputs, short_run) -> None:
    """The paper's direct sum of eq 3 and eq 6: the master's tracking leaks into the relative motion."""
    _, late_plan, post = inputs
    c = default_scenario.controller
    s = default_scenario.model_copy(update={"controller": c.model_copy(update={"null_space_compensation": False})})
    direct = simulate_capture(s, late_plan, post, start_s=9.5, end_s=14.5)
    approach = short_run.phase == Phase.APPROACH
    err_comp = np.abs(short_run.relative_error[approach, :3]).max()
    err_direct = np.abs(direct.relative_error[approach, :3]).max()
    assert err_comp < 2e-4 and err_direct > 10 * err_comp and err_direct > 2e-3


def test_a_whole_capture_carries_the_box_to_its_goal(default_scenario, inputs) -> None:
    s = default_scenario
    plan, _, post = inputs
    log = simulate_capture(s, plan, post)
    goal = frame_P_origin(s, post) + np.asarray(s.postcontact.goal.position_m)
    m = capture_metrics(s, log, goal)
    assert m.success, m.failure
    assert m.max_box_tracking_error_post_mm <= 2.5  # the paper: 2.48 mm
    assert m.final_box_position_error_mm < 2.5 and m.box_slip_mm < 1.0
    assert m.relative_force_rms_error_n < 1.0 and m.relative_force_rms_error_post_n < 1.0
    assert 60.0 < m.peak_palm_force_n < 80.0  # squeeze 65 N and half the weight, no spike

    naive = naive_trajectory(s)
    m_naive = capture_metrics(s, simulate_capture(s, plan, naive), goal)
    assert m_naive.peak_palm_force_switch_n > 1.1 * m.peak_palm_force_switch_n  # the box's momentum ignored



def test_replaying_the_logged_commands_reproduces_the_run(default_scenario, inputs, short_run) -> None:
    """The log holds what drove the physics: bare MuJoCo stepping with those commands gives the same run
    (the baseline the benchmark times)."""
    from capturecli.contact.simulate import replay_physics

    _, late_plan, _ = inputs
    replay = replay_physics(default_scenario, late_plan, short_run)
    np.testing.assert_allclose(replay.qpos[:, :12], short_run.q_rad, atol=1e-9)


def test_the_right_arm_can_be_the_master(default_scenario, inputs) -> None:
    _, late_plan, post = inputs
    s = default_scenario.model_copy(update={"robot": default_scenario.robot.model_copy(update={"master": "right"})})
    log = simulate_capture(s, late_plan, post, start_s=9.5, end_s=14.5)
    assert not any(e.is_failure for e in log.events)
    hold = (log.t_s > 14.0) & (log.phase == Phase.SQUEEZE)
    np.testing.assert_allclose(log.F_r[hold, 2], log.F_rd[hold, 2], atol=0.05 * 65.0)
    assert log.grasp is not None and log.grasp.master == "right"


def test_touch_speed_and_impulse_agree_with_the_logged_motion_and_forces(default_scenario, short_run) -> None:
    """impact.py against independent figures of the same log: the closing speed (from J(q) qd and the box's
    twist) against finite differences of the logged palm and box positions along the palm normal; the impulse
    (touch sensor, every physics step) against the contact wrench's normal force sampled every control period
    (trapezoid); both palms touch slowly (the approach is planned to touch at low speed)."""
    from capturecli.contact.impact import contact_impulse_n_s, first_touch_row, touch_normal_speed_m_s
    from capturecli.robot.model import load_dual_arm
    from capturecli.spatial import rotation_from_quat_wxyz

    s, log = default_scenario, short_run
    arms = load_dual_arm(s.robot)
    dt, window = s.controller.period_s, 0.2
    for arm in ("left", "right"):
        k = first_touch_row(log, arm)
        made = min(e.t_s for e in log.events if e.kind == "contact_made" and e.arm == arm)
        assert log.peak_normal_force_n[arm][k - 1] == 0.0 and log.t_s[k] < made  # the touch, before the event
        speed = touch_normal_speed_m_s(arms, log, arm)
        n = rotation_from_quat_wxyz(log.palm_quat_wxyz[arm][k])[:, 2]
        # the gap along n between the palm origin and the box point under it, closing rate over +-1 period
        gap = [(log.box_position_m[j] - log.palm_position_m[arm][j]) @ n for j in (k - 1, k + 1)]
        fd_speed = -(gap[1] - gap[0]) / (2 * dt)
        assert 0.0 < speed < 0.05
        assert speed == pytest.approx(fd_speed, abs=2e-3)
        impulse = contact_impulse_n_s(log, arm, window)
        rows = slice(k, k + round(window / dt) + 1)
        sampled = float(np.trapezoid(np.clip(log.wrench_contact[arm][rows, 2], 0.0, None), dx=dt))
        assert impulse > 0.0
        assert impulse == pytest.approx(sampled, rel=0.15)


def test_a_touch_faster_than_allowed_is_not_a_success(default_scenario, short_run) -> None:
    """The touch-speed criterion judges the slave's measured closing speed (about 0.5 mm/s here): allowed
    50 mm/s it passes, allowed 0.1 mm/s it is the failure named."""
    from capturecli.contact.metrics import _first_failure, capture_metrics

    m = capture_metrics(default_scenario, short_run)
    fast = max(m.touch_speed_left_m_s, m.touch_speed_right_m_s)
    assert 1e-4 < fast < default_scenario.success.max_touch_speed_m_s
    strict = default_scenario.model_copy(update={"success": default_scenario.success.model_copy(
        update={"max_touch_speed_m_s": 1e-4})})
    kind, why = _first_failure(strict, [], True, short_run.t_s, True, 0.0, 0.0, 0.0, 0.0, 1.0,
                               {"left": m.touch_speed_left_m_s, "right": m.touch_speed_right_m_s})
    assert kind == "touch_speed" and "mm/s when it touches" in why
