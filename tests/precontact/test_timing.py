"""The rest-to-rest quintic time law: derivatives against finite differences, its peak factors, the limit
test at its boundary, and rest at every waypoint."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.interpolation import quintic_blend
from capturecli.interpolation import quintic_blend_rates as blend_rates
from capturecli.precontact.timing import (
    PEAK_ACCELERATION_FACTOR,
    PEAK_SPEED_FACTOR,
    REST_TO_REST,
    RestToRestTrajectory,
    segment_within_limits,
)

RNG = np.random.default_rng(3)


def _trajectory() -> RestToRestTrajectory:
    return RestToRestTrajectory(np.array([0.0, 2.5, 4.0, 10.0]), RNG.uniform(-2.0, 2.0, (4, 12)))


def test_derivatives_match_finite_differences() -> None:
    tr = _trajectory()
    t = np.linspace(0.01, 9.99, 997)
    h = 1e-5
    s = tr.sample(t)
    qd_fd = (tr.sample(t + h).q_rad - tr.sample(t - h).q_rad) / (2 * h)
    qdd_fd = (tr.sample(t + h).qd_rad_s - tr.sample(t - h).qd_rad_s) / (2 * h)
    np.testing.assert_allclose(s.qd_rad_s, qd_fd, atol=1e-6)
    np.testing.assert_allclose(s.qdd_rad_s2, qdd_fd, atol=1e-4)


def test_blend_rates_are_the_blend_derivatives_and_peak_factors_are_exact() -> None:
    tau = np.linspace(0.0, 1.0, 200_001)
    db, ddb = blend_rates(tau)
    np.testing.assert_allclose(db[1:-1], np.gradient(quintic_blend(tau), tau)[1:-1], atol=1e-8)
    assert abs(db.max() - PEAK_SPEED_FACTOR) < 1e-9 and PEAK_SPEED_FACTOR == 1.875
    assert abs(np.abs(ddb).max() - PEAK_ACCELERATION_FACTOR) < 1e-8
    assert abs(PEAK_ACCELERATION_FACTOR - 5.773502691896258) < 1e-12


def test_rest_at_every_waypoint_and_positions_hit_them() -> None:
    tr = _trajectory()
    s = tr.sample(tr.t_s)
    np.testing.assert_allclose(s.q_rad, tr.q_rad, atol=1e-12)
    np.testing.assert_allclose(s.qd_rad_s, 0.0, atol=1e-12)
    np.testing.assert_allclose(s.qdd_rad_s2, 0.0, atol=1e-12)
    for tw in tr.t_s[1:-1]:  # continuous across the waypoints
        a, b = tr.sample(np.array([tw - 1e-7])), tr.sample(np.array([tw + 1e-7]))
        np.testing.assert_allclose(a.q_rad, b.q_rad, atol=1e-9)
        np.testing.assert_allclose(a.qd_rad_s, b.qd_rad_s, atol=1e-5)


def test_sampled_peaks_match_the_limit_test_at_its_boundary() -> None:
    v_max, a_max = np.full(12, 3.0), np.full(12, 4.0)
    dq = RNG.uniform(-1.0, 1.0, 12)
    # The shortest duration each limit allows; the slower of the two decides.
    dt_v = PEAK_SPEED_FACTOR * np.max(np.abs(dq) / v_max)
    dt_a = np.sqrt(PEAK_ACCELERATION_FACTOR * np.max(np.abs(dq) / a_max))
    dt = max(dt_v, dt_a)
    assert segment_within_limits(dq, dt * (1 + 1e-9), v_max, a_max)
    assert not segment_within_limits(dq, dt * (1 - 1e-6), v_max, a_max)
    assert not segment_within_limits(dq, 0.0, v_max, a_max)
    tr = RestToRestTrajectory(np.array([0.0, dt]), np.stack([np.zeros(12), dq]))
    s = tr.sample(np.linspace(0.0, dt, 100_001))
    peak = max(np.max(np.abs(s.qd_rad_s) / v_max), np.max(np.abs(s.qdd_rad_s2) / a_max))
    assert abs(peak - 1.0) < 1e-6  # the binding limit is reached, not exceeded
    assert tr.within_limits(v_max, a_max * (1 + 1e-6))


def test_the_time_law_interface_samples_what_it_promises() -> None:
    """usage is the sampled peak share of the limits; the progress b(tau) places the trajectory's samples on the
    straight segment, and each joint's travel between two fractions (the summed absolute joint steps between
    fine samples) is |dq| (b(tau_1) - b(tau_0)), what the motion checks use (edges.py)."""
    v_max, a_max = np.full(12, 3.0), np.full(12, 4.0)
    q_a, q_b = RNG.uniform(-1.0, 1.0, 12), RNG.uniform(-1.0, 1.0, 12)
    for dt in (0.8, 2.0, 5.0):
        tr = REST_TO_REST.trajectory(np.array([1.0, 1.0 + dt]), np.stack([q_a, q_b]))
        s = tr.sample(np.linspace(1.0, 1.0 + dt, 20_001))
        sampled = max(np.max(np.abs(s.qd_rad_s) / v_max), np.max(np.abs(s.qdd_rad_s2) / a_max))
        assert REST_TO_REST.usage(q_a, 1.0, q_b, 1.0 + dt, v_max, a_max) == pytest.approx(sampled, rel=1e-6)
        tau = np.array([0.0, 0.3, 0.7, 1.0])
        b = REST_TO_REST.progress(tau)
        np.testing.assert_allclose(q_a + np.outer(b, q_b - q_a), tr.sample(1.0 + tau * dt).q_rad, atol=1e-12)
        assert b[0] == 0.0 and b[-1] == 1.0 and np.all(np.diff(REST_TO_REST.progress(np.linspace(0, 1, 1001))) >= 0)
        fine = tr.sample(1.0 + np.linspace(0.3, 0.7, 4001) * dt).q_rad
        np.testing.assert_allclose(np.abs(q_b - q_a) * (b[2] - b[1]), np.abs(np.diff(fine, axis=0)).sum(axis=0),
                                   rtol=1e-9)
