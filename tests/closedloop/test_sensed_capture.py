"""A capture of a box that moves 10 % faster than the scenario says: with the object sensor and the estimator
it is caught; without them (the paper's controller, acting on the prediction) it is not. And the success
criteria catch a capture that tracks badly."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from capturecli.contact.metrics import capture_metrics
from capturecli.contact.references import Phase
from capturecli.contact.simulate import simulate_capture
from tests.contact.inputs import joint_plan, lift_trajectory, precontact_posture
from tests.helpers import with_sections

SENSOR = {"object_pose": {"rate_hz": 30.0, "latency_s": 0.05, "position_noise_m": 0.002,
                          "orientation_noise_rad": 0.01745}}
FASTER = {"platform": {"speed_scale": 1.1}}


@pytest.fixture(scope="module")
def inputs(default_scenario):
    s = default_scenario
    return joint_plan(s, precontact_posture(s), hold_from_s=9.0), lift_trajectory(s)


@pytest.fixture(scope="module")
def sensed(default_scenario, inputs):
    s = with_sections(default_scenario, world=FASTER, sensing=SENSOR)
    plan, post = inputs
    return s, simulate_capture(s, plan, post, start_s=9.0)


def test_the_estimate_catches_a_faster_box(sensed) -> None:
    s, log = sensed
    m = capture_metrics(s, log)
    assert m.success, m.failure
    made = {e.arm for e in log.events if e.kind == "contact_made"}
    assert made == {"left", "right"}
    # the box the controller rode on was the estimate, within a few millimetres of the truth
    contact = (log.phase >= Phase.APPROACH) & (log.phase < Phase.POSTCONTACT)
    err = np.linalg.norm(log.estimate.position_m[contact] - log.box_position_m[contact], axis=1)
    assert err.max() < 5e-3
    # the post-contact trajectory was moved onto where the box really was (4 cm ahead of the prediction)
    moved = [e for e in log.events if e.kind == "reanchor"]
    assert len(moved) == 1 and "mm onto the estimated box" in moved[0].detail
    assert m.max_box_tracking_error_post_mm < 2.5


def test_without_the_sensor_the_faster_box_is_missed(default_scenario, inputs) -> None:
    s = with_sections(default_scenario, world=FASTER)
    plan, post = inputs
    log = simulate_capture(s, plan, post, start_s=9.0, end_s=15.0)
    assert log.estimate is None
    assert any(e.is_failure for e in log.events)  # the prediction puts the palms 4 cm off the faces


def test_the_success_criteria_catch_a_capture_that_strays(sensed) -> None:
    s, log = sensed
    strayed = dataclasses.replace(log, box_position_m=log.box_position_m.copy())
    post = strayed.phase == Phase.POSTCONTACT
    strayed.box_position_m[post] += np.array([0.0, 0.01, 0.0])  # 10 mm off its trajectory
    m = capture_metrics(s, strayed)
    assert not m.success and m.failure_kind == "tracking", m.failure
    assert m.max_box_tracking_error_post_mm > 10.0
    loose = dataclasses.replace(log, F_r=log.F_r.copy())
    loose.F_r[post, 2] += 46.0  # the 46 N squeeze error
    m = capture_metrics(s, loose)
    assert not m.success and m.failure_kind == "squeeze", m.failure
