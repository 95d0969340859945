"""The moving arrival (issue 11): its time law against finite differences, dense sampling and closed forms, and a
plan that ends at the pre-contact pose *and* the object's velocity, within the limits, re-checked at 1 kHz."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.errors import BadInput
from capturecli.precontact.arrival_law import (
    ArrivalSegment,
    cumulative_abs_h_rate,
    hermite_end_velocity,
)
from capturecli.precontact.moving_arrival import LEADING_FRACTION, TRAILING_FRACTION
from capturecli.precontact.plan import plan_precontact
from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import load_dual_arm, palm_placement
from capturecli.scenario import load_scenario, scenario_from_text
from capturecli.scenario.env import object_twist_riding
from capturecli.yamlio import to_yaml
from tests.helpers import SCENARIOS

FAST = SCENARIOS / "fast_fig7_12kg_040.yaml"


def _segments(n: int, seed: int = 0) -> list[ArrivalSegment]:
    rng = np.random.default_rng(seed)
    return [ArrivalSegment(float(t), rng.uniform(-2, 2, 12), float(t) + float(rng.uniform(0.2, 2.0)),
                           rng.uniform(-2, 2, 12), rng.uniform(-1.5, 1.5, 12))
            for t in rng.uniform(0, 5, n)]


def test_the_segment_leaves_at_rest_and_arrives_at_the_target_pose_and_velocity() -> None:
    for seg in _segments(20):
        q, qd, qdd = seg.sample(np.array([seg.t_a_s, seg.t_b_s]))[1:]
        np.testing.assert_allclose(q[0], seg.q_a_rad, atol=1e-12)
        np.testing.assert_allclose(q[1], seg.q_b_rad, atol=1e-12)
        np.testing.assert_allclose(qd[0], 0.0, atol=1e-12)
        np.testing.assert_allclose(qd[1], seg.qd_b_rad_s, atol=1e-12)
        np.testing.assert_allclose(qdd, 0.0, atol=1e-9)


def test_rates_are_the_derivatives_of_the_positions() -> None:
    seg = _segments(1, seed=3)[0]
    t = np.linspace(seg.t_a_s + 0.01, seg.t_b_s - 0.01, 50)
    h = 1e-6
    plus, minus, mid = seg.sample(t + h), seg.sample(t - h), seg.sample(t)
    np.testing.assert_allclose((plus.q_rad - minus.q_rad) / (2 * h), mid.qd_rad_s, atol=1e-6)
    np.testing.assert_allclose((plus.qd_rad_s - minus.qd_rad_s) / (2 * h), mid.qdd_rad_s2, atol=1e-5)


def test_the_end_velocity_basis_and_its_cumulative_absolute_rate() -> None:
    u = np.linspace(0.0, 1.0, 200_001)
    h = hermite_end_velocity(u)
    dh = np.gradient(h, u)
    assert abs(h[0]) < 1e-15 and abs(h[-1]) < 1e-15 and abs(dh[-1] - 1.0) < 1e-4 and abs(dh[0]) < 1e-4
    H = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(h)))])  # the total variation, numerically
    np.testing.assert_allclose(cumulative_abs_h_rate(u), H, atol=1e-9)
    assert cumulative_abs_h_rate(1.0) == pytest.approx(96.0 / 243.0, abs=1e-15)


def test_neither_palm_closes_on_its_face_during_the_ride() -> None:
    """The gaps of the module docstring (per unit of v_n ride_s, beyond the standoff): a palm the object moves towards,
    travelling half the object's way, k = 1/2 - u + b/2 + h; a trailing palm, travelling all of it, -g = u - b - h."""
    u = np.linspace(0.0, 1.0, 100_001)
    b, h = 10 * u**3 - 15 * u**4 + 6 * u**5, hermite_end_velocity(u)
    k, g = (1 - LEADING_FRACTION) - u + LEADING_FRACTION * b + h, b + h - u
    np.testing.assert_allclose(k, (1 - u) ** 3 * (1 + u) / 2, atol=1e-14)  # the factored forms
    np.testing.assert_allclose(g, -u * (1 - u) ** 3 * (3 * u + 1), atol=1e-14)
    assert k.min() >= 0.0 and g.max() <= 0.0 and TRAILING_FRACTION == 1.0


def test_half_the_travel_is_the_gentlest_ride() -> None:
    """A joint moving w / 2 while reaching w / dt peaks at 1.5 |w| / dt^2; moving w, at 3.94 |w| / dt^2."""
    w = np.linspace(-1.0, 1.0, 12)
    for alpha, peak in ((0.5, 1.5), (1.0, 3.9405)):
        seg = ArrivalSegment(0.0, np.zeros(12), 1.0, alpha * w, w)
        np.testing.assert_allclose(seg.peak_rates()[1], peak * np.abs(w), rtol=1e-4)
    worse = [ArrivalSegment(0.0, np.zeros(12), 1.0, a * w, w).peak_rates()[1].max() for a in (0.4, 0.45, 0.55, 0.6)]
    assert min(worse) > 1.5 * np.abs(w).max()


def test_exact_peak_rates_match_dense_sampling() -> None:
    for seg in _segments(30, seed=1):
        t = np.linspace(seg.t_a_s, seg.t_b_s, 100_001)
        dense = seg.sample(t)
        qd, qdd = seg.peak_rates()
        dense_qd, dense_qdd = np.abs(dense.qd_rad_s).max(axis=0), np.abs(dense.qdd_rad_s2).max(axis=0)
        np.testing.assert_allclose(qd, dense_qd, rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(qdd, dense_qdd, rtol=1e-6, atol=1e-9)


def test_the_travel_bound_holds_on_every_stretch() -> None:
    rng = np.random.default_rng(7)
    for seg in _segments(20, seed=2):
        for _ in range(10):
            u0, u1 = np.sort(rng.uniform(0, 1, 2))
            q = seg.positions(np.linspace(u0, u1, 5_001))
            travel = np.abs(np.diff(q, axis=0)).sum(axis=0)
            bound = seg.travel_rad * (seg.bound_progress(u1) - seg.bound_progress(u0))
            assert np.all(travel <= bound + 1e-12)


@pytest.fixture(scope="module")
def fast_plan():
    s = load_scenario(FAST)
    return s, plan_precontact(s, timeout_s=60.0)


def test_the_plan_ends_at_the_standoff_pose_moving_with_the_object(fast_plan) -> None:
    s, r = fast_plan
    T = s.phases.precontact_end_s
    arms = load_dual_arm(s.robot)
    data = arms.new_data()
    h = 1e-5
    q = r.trajectory.sample(np.array([T - h, T])).q_rad
    v_box = object_twist_riding(s, T).v_world_m_s[0]
    for arm in ARMS:
        p0, p1 = (palm_placement(arms, data, qk, arm).translation for qk in q)
        np.testing.assert_allclose((p1 - p0) / h, v_box, atol=1e-3)  # finite differences of the palm's position
        np.testing.assert_allclose(p1, r.posture.grasps[arm].T_world_palm.translation, atol=1e-9)
    assert np.linalg.norm(v_box) == pytest.approx(0.4)
    arrival = r.plan.summary["arrival"]
    assert arrival["palm_speed_error_m_s"] < 1e-9 and arrival["palm_position_error_m"] < 1e-9
    assert arrival["travel_fraction"] == {"left": 1.0, "right": 0.5}  # the box moves away from left, towards right
    assert arrival["ride_start_s"] < T and r.plan.summary["t_end_s"] == T


def test_the_moving_plan_keeps_the_limits_and_the_clearances(fast_plan) -> None:
    s, r = fast_plan
    lim = s.robot.limits
    v, a = np.tile(lim.velocity_max_rad_s, 2), np.tile(lim.acceleration_max_rad_s2, 2)
    t = np.linspace(0.0, s.phases.precontact_end_s, 20_001)
    dense = r.trajectory.sample(t)
    assert np.all(np.abs(dense.qd_rad_s) <= v * (1 + 1e-9)) and np.all(np.abs(dense.qdd_rad_s2) <= a * (1 + 1e-9))
    # at rest at the ride start, as the rest-to-rest plan before it ends, and continuous through it
    t_r = r.plan.summary["arrival"]["ride_start_s"]
    around = r.trajectory.sample(np.array([t_r - 1e-7, t_r, t_r + 1e-7]))
    np.testing.assert_allclose(around.qd_rad_s, 0.0, atol=1e-5)
    assert r.recheck.ok and r.recheck.collisions == 0 and r.recheck.below_clearance == 0
    assert r.plan.summary["peak_acceleration_bound_fraction"] <= 1.0
    np.testing.assert_allclose(r.plan.qd_rad_s[-1], r.plan.summary["arrival"]["qd_precontact_rad_s"], atol=1e-12)


def _refusal(edit) -> str:
    with pytest.raises(BadInput) as e:
        scenario_from_text(edit(to_yaml(load_scenario(FAST))), "fast.yaml")
    return str(e.value)


def test_bad_arrivals_are_refused_with_the_field_named() -> None:
    msg = _refusal(lambda y: y.replace("ride_s: null", "ride_s: 12.0"))
    assert "precontact.arrival.ride_s" in msg and "fast.yaml" in msg and "less than or equal to 5" in msg
    msg = _refusal(lambda y: y.replace("ride_s: null", "ride_s: 4.5").replace("precontact_end_s: 10.0",
                                                                                 "precontact_end_s: 4.0"))
    assert "precontact.arrival.ride_s" in msg and "must end at T" in msg
    msg = _refusal(lambda y: y.replace("mode: moving", "mode: flying"))
    assert "precontact.arrival.mode" in msg and "moving" in msg
    msg = _refusal(lambda y: y.replace("ride_s: null", "ride_s: 0.01"))
    assert "precontact.arrival.ride_s" in msg and "greater than or equal to 0.1" in msg
    msg = _refusal(lambda y: y.replace("mode: moving", "mode: rest").replace("lead_m: null", "lead_m: 0.1"))
    assert "precontact.arrival" in msg and "moving arrival only" in msg
    msg = _refusal(lambda y: y.replace("precontact_end_s: 10.0", "precontact_end_s: 0.5"))
    assert "precontact.arrival" in msg and "every ride a moving arrival tries" in msg
    assert "phases.precontact_end_s" in msg


def test_the_ride_ladder_keeps_only_rides_that_start_after_t_0() -> None:
    """A short pre-contact phase keeps the ladder's rides that fit (and the scenario is valid with them)."""
    arrival = load_scenario(FAST).precontact.arrival
    assert {r for r, _, _ in arrival.candidates(1.0)} == {0.5, 0.8}
    assert {r for r, _, _ in arrival.candidates()} == {0.5, 0.8, 1.2, 1.6, 2.0}
    assert not arrival.candidates(0.5)
    text = to_yaml(load_scenario(FAST)).replace("precontact_end_s: 10.0", "precontact_end_s: 1.0")
    assert scenario_from_text(text, "short.yaml").phases.precontact_end_s == 1.0
