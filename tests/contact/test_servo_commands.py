"""How a period's joint command reaches the integrated-velocity servos: ramped (the default) or held. Both
must end the period at the commanded angle plus the servo lead (kv v + tau) / kp; the ramp never jumps."""

from __future__ import annotations

import numpy as np

from capturecli.contact.servo import servo_commands, servo_commands_held

PERIOD, N_SUB = 0.01, 10
H = PERIOD / N_SUB


def _random_command(seed: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    q_c, v_prev, v = rng.normal(size=12), rng.normal(size=12) * 0.2, rng.normal(size=12) * 0.2
    tau_prev, tau = rng.normal(size=12) * 10.0, rng.normal(size=12) * 10.0
    kp = np.tile([6000.0, 6000.0, 4000.0, 800.0, 800.0, 400.0], 2)
    kv = 2.0 * np.sqrt(kp * rng.uniform(0.02, 2.0, size=12))
    return q_c, v_prev, v, tau_prev, tau, kp, kv


def _activation_at_end(act0: np.ndarray, ctrl0: np.ndarray, dctrl: np.ndarray) -> np.ndarray:
    """MuJoCo's integrator actuator: act += h ctrl at each physics step, ctrl0 + j dctrl at step j."""
    return act0 + H * sum(ctrl0 + j * dctrl for j in range(N_SUB))


def test_ramped_and_held_commands_end_at_the_same_set_point() -> None:
    for seed in range(10):
        q_c, v_prev, v, tau_prev, tau, kp, kv = _random_command(seed)
        target = q_c + PERIOD * v + (kv * v + tau) / kp
        ramp = servo_commands(q_c, v_prev, v, tau_prev, tau, kp, kv, PERIOD, N_SUB)
        held = servo_commands_held(q_c, v, tau, kp, kv)
        np.testing.assert_allclose(_activation_at_end(*ramp), target, atol=1e-12)
        np.testing.assert_allclose(_activation_at_end(*held), target, atol=1e-12)
        np.testing.assert_array_equal(held[2], 0.0)  # held: one ctrl over the whole period
        np.testing.assert_array_equal(held[1], v)


def test_the_ramp_continues_where_the_previous_period_ended() -> None:
    """The servo torque kp (act - q) - kv qdot is continuous across control instants with the ramp: the
    activation is continuous and the velocity reference starts where the last one ended (v_prev)."""
    q_c, v_prev, v, tau_prev, tau, kp, kv = _random_command(42)
    act0, ctrl0, dctrl = servo_commands(q_c, v_prev, v, tau_prev, tau, kp, kv, PERIOD, N_SUB)
    np.testing.assert_allclose(act0, q_c + (kv * v_prev + tau_prev) / kp, atol=1e-12)  # the held form's start
    # the next period starts from this one's end: its activation equals this period's final activation
    q_next = q_c + PERIOD * v
    nxt = servo_commands(q_next, v, v, tau, tau, kp, kv, PERIOD, N_SUB)
    np.testing.assert_allclose(nxt[0], _activation_at_end(act0, ctrl0, dctrl), atol=1e-12)
    np.testing.assert_allclose(nxt[2], 0.0, atol=1e-15)  # a steady command stays steady
