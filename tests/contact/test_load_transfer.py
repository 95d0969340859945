"""The load transfer under force control: the admittance against its closed form, the palms' net force,
and in the closed loop the platform unloaded at the switch (which the feedforward alone does not do)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from capturecli.contact.load_transfer import E_UP_WORLD, LoadTransferAdmittance, net_palm_force_world
from capturecli.contact.references import Phase
from capturecli.contact.relative import internal_wrench_pair
from capturecli.contact.simulate import simulate_capture
from tests.contact.inputs import joint_plan, lift_trajectory, precontact_posture

DT = 0.01


def test_the_offset_follows_the_mass_damper_response_and_is_held_outside_the_window() -> None:
    """M z'' + B z' = u for a step u from rest: z(t) = (u / B)(t - tau (1 - exp(-t / tau))), tau = M / B,
    at every sample of the window; zero before it, frozen after it; the rate is the mean rate of the period."""
    M, B, u = 10.0, 1000.0, 3.0
    active = np.zeros(60, dtype=bool)
    active[10:40] = True
    adm = LoadTransferAdmittance(M, B, DT, active)
    dz, rate = np.empty(60), np.empty(60)
    for k in range(60):
        off = adm.step(k, u + 1.0, 1.0)  # force error u
        dz[k], rate[k] = off.dz_m, off.rate_m_s
    t = (np.arange(60) - 10) * DT
    tau = M / B
    expected = u / B * (t - tau * (1.0 - np.exp(-t / tau)))
    np.testing.assert_array_equal(dz[:11], 0.0)
    np.testing.assert_allclose(dz[10:41], expected[10:41], rtol=1e-9, atol=1e-15)
    np.testing.assert_array_equal(dz[40:], dz[40])  # held from the end of the window
    np.testing.assert_allclose(rate[:-1], np.diff(dz) / DT, atol=1e-15)
    assert np.all(rate[40:] == 0.0)


def test_the_net_force_of_an_internal_pair_is_zero_and_a_carried_weight_adds_up() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        R_a = pin.exp3(rng.normal(size=3))
        R_ab, p_ab = pin.exp3(rng.normal(size=3)), rng.normal(size=3) * 0.3
        W_a, W_b = internal_wrench_pair(rng.normal(size=6) * 50.0, R_ab, p_ab)
        R_b = R_a @ R_ab
        np.testing.assert_allclose(net_palm_force_world(R_a, W_a, R_b, W_b), 0.0, atol=1e-10)
        weight = 49.05
        W_a[:3] += R_a.T @ (0.5 * weight * E_UP_WORLD)  # each palm carries half the weight
        W_b[:3] += R_b.T @ (0.5 * weight * E_UP_WORLD)
        np.testing.assert_allclose(net_palm_force_world(R_a, W_a, R_b, W_b), weight * E_UP_WORLD, atol=1e-10)


@pytest.fixture(scope="module")
def to_the_switch(default_scenario):
    """Contact phase from t = 9.5 s to the switch (15 s), with and without the load-transfer force loop."""
    s = default_scenario
    plan, post = joint_plan(s, precontact_posture(s), hold_from_s=9.0), lift_trajectory(s)
    off = s.model_copy(update={"controller": s.controller.model_copy(update={"load_transfer_force_feedback": False})})
    return (simulate_capture(s, plan, post, start_s=9.5, end_s=15.0),
            simulate_capture(off, plan, post, start_s=9.5, end_s=15.0))


def test_the_force_loop_unloads_the_platform_before_the_switch(default_scenario, to_the_switch) -> None:
    s = default_scenario
    with_loop, feedforward_only = to_the_switch
    assert with_loop.t_s[-1] == pytest.approx(s.phases.contact_end_s)
    weight = s.object.mass_kg * 9.81
    transfer_start = s.phases.contact_end_s - s.controller.load_transfer_s
    squeeze = (with_loop.phase == Phase.SQUEEZE) & (with_loop.t_s < transfer_start)
    # before the transfer the platform carries the box, afterwards (force loop) nothing
    np.testing.assert_allclose(with_loop.platform_load_n[squeeze], weight, rtol=0.1)
    assert with_loop.platform_load_n[-1] < 0.05 * weight
    # the feedforward alone leaves part of the weight on the platform: the servos hold the palms down
    # (2.0 N measured on the kinematic platform; 20 times what the force loop leaves)
    assert feedforward_only.platform_load_n[-1] > 0.02 * weight
    assert feedforward_only.platform_load_n[-1] > 20 * with_loop.platform_load_n[-1]
    # the offset found is the platform contact's give under the weight (a fraction of a millimetre), held
    # at zero before the transfer; without the loop there is none
    assert 2e-5 < with_loop.lift_offset_m[-1] < 1e-3
    np.testing.assert_array_equal(with_loop.lift_offset_m[squeeze], 0.0)
    np.testing.assert_array_equal(feedforward_only.lift_offset_m[with_loop.phase >= Phase.APPROACH], 0.0)
    assert not any(e.is_failure for e in with_loop.events)
