"""The closed-loop pre-contact motion: corrections and re-planned tails keep the command twice continuously
differentiable, and its rates are the derivatives of its positions (finite differences)."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.artifacts.precontact_plan import PrecontactPlan
from capturecli.closedloop.precontact_motion import (
    FADE_ACCELERATION,
    FADE_VELOCITY,
    Correction,
    PrecontactMotion,
    Tail,
)
from capturecli.precontact.timing import RestToRestTrajectory


def _plan() -> PrecontactPlan:
    traj = RestToRestTrajectory(np.array([0.0, 1.5, 3.0]), np.array([np.zeros(12), np.full(12, 0.4),
                                                                      np.linspace(-0.3, 0.3, 12)]))
    t = np.round(np.arange(0.0, 3.0 + 1e-9, 0.01), 10)
    smp = traj.sample(t)
    return PrecontactPlan(t, smp.q_rad, smp.qd_rad_s, smp.qdd_rad_s2)


def test_fade_polynomials_meet_their_end_conditions() -> None:
    for f, start in ((FADE_VELOCITY, (0.0, 1.0, 0.0)), (FADE_ACCELERATION, (0.0, 0.0, 1.0))):
        assert [f.deriv(k)(0.0) if k else f(0.0) for k in range(3)] == pytest.approx(start, abs=1e-12)
        assert [f.deriv(k)(1.0) if k else f(1.0) for k in range(3)] == pytest.approx((0, 0, 0), abs=1e-12)


def _with_tail(plan: PrecontactPlan) -> tuple[PrecontactMotion, float]:
    m = PrecontactMotion(plan)
    m.corrections.append(Correction(0.5, 3.0, np.full(12, 0.05)))
    row0 = 120
    t0 = float(plan.t_s[row0])
    start = m.at(np.array([row0]))
    goal = start.q_rad[0] + np.linspace(0.2, -0.2, 12)
    m.tails.append(Tail(t0, RestToRestTrajectory(np.array([t0, 3.0]), np.array([start.q_rad[0], goal])),
                        start.qd_rad_s[0], start.qdd_rad_s2[0], 1.0))
    m.corrections.append(Correction(2.0, 3.0, np.full(12, -0.02)))  # after the tail: it acts on it
    return m, t0


def test_a_tail_takes_over_with_continuous_position_rate_and_acceleration() -> None:
    plan = _plan()
    m, t0 = _with_tail(plan)
    before = PrecontactMotion(plan)
    before.corrections.append(Correction(0.5, 3.0, np.full(12, 0.05)))
    eps = 1e-7
    a, b = before.sample(np.array([t0 - eps])), m.sample(np.array([t0 + eps]))
    assert b.q_rad == pytest.approx(a.q_rad, abs=1e-6)
    assert b.qd_rad_s == pytest.approx(a.qd_rad_s, abs=1e-5)
    assert b.qdd_rad_s2 == pytest.approx(a.qdd_rad_s2, abs=1e-4)
    # before the tail nothing changed; at the end the motion is at the tail's goal plus the later correction
    assert m.sample(np.array([t0 - 0.3])).q_rad == pytest.approx(before.sample(np.array([t0 - 0.3])).q_rad)
    assert m.final_posture_rad == pytest.approx(m.tails[0].trajectory.q_rad[-1] - 0.02)
    assert np.abs(m.at(np.array([plan.t_s.size - 1])).qd_rad_s).max() < 1e-12


def test_rates_are_the_derivatives_of_the_positions() -> None:
    m, t0 = _with_tail(_plan())
    t = np.linspace(t0 + 1e-3, 2.95, 300)  # the tail with both corrections (the plan is sampled, not analytic)
    h = 1e-5
    q_p, q_m, c = m.sample(t + h).q_rad, m.sample(t - h).q_rad, m.sample(t)
    assert (q_p - q_m) / (2 * h) == pytest.approx(c.qd_rad_s, abs=1e-5)
    qd_p, qd_m = m.sample(t + h).qd_rad_s, m.sample(t - h).qd_rad_s
    assert (qd_p - qd_m) / (2 * h) == pytest.approx(c.qdd_rad_s2, abs=1e-3)
