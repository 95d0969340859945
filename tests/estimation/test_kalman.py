"""The object estimator against a known constant-velocity truth: it converges, and its errors stay within
what its own covariance says (a filter that is wrong about its uncertainty fails these)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from capturecli.estimation.kalman import PoseFilter
from capturecli.estimation.sensors import ObjectPoseSensor
from capturecli.scenario.sensing_settings import FilterConfig, ObjectPoseSensing

H = 0.001
P0, V = np.array([-0.5, 0.45, 0.6]), np.array([0.048, 0.002, 0.0])
W = np.array([0.0, 0.0, 0.05])  # a turning object


def _truth(t: float) -> tuple[np.ndarray, np.ndarray]:
    return P0 + V * t, pin.exp3(W * t)


def _run(sensing: ObjectPoseSensing, seed: int, t_end: float = 6.0) -> list[tuple[float, object]]:
    rng = np.random.default_rng(seed)
    sensor = ObjectPoseSensor(sensing, H, rng)
    f = PoseFilter(FilterConfig(), sensing.position_noise_m, sensing.orientation_noise_rad, np.array([0.04, 0, 0]),
                   np.zeros(3))
    out = []
    for i in range(1, int(round(t_end / H)) + 1):
        t = i * H
        if sensor.due(i):
            sensor.measure(t, *_truth(t))
        if i % 10 == 0:
            for z in sensor.arrived(t):
                f.update(z)
            if f.initialised:
                out.append((t, f.predict_at(t)))
    return out


def test_noiseless_measurements_give_the_exact_motion() -> None:
    est = _run(ObjectPoseSensing(rate_hz=30.0, latency_s=0.05), seed=0)
    t, e = est[-1]
    p, R = _truth(t)
    np.testing.assert_allclose(e.p_world_m, p, atol=2e-5)  # latency bridged by the model: no lag left
    np.testing.assert_allclose(e.v_world_m_s, V, atol=5e-5)
    np.testing.assert_allclose(e.w_world_rad_s, W, atol=5e-4)
    assert np.linalg.norm(pin.log3(e.R_world.T @ R)) < 2e-4


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_noisy_estimates_stay_within_their_covariance(seed: int) -> None:
    sensing = ObjectPoseSensing(rate_hz=30.0, latency_s=0.05, position_noise_m=0.002,
                                orientation_noise_rad=np.radians(1.0), dropout_probability=0.1)
    est = _run(sensing, seed)
    # normalised estimation error squared of the position over the last 3 s: mean ~ 3 for a consistent filter
    nees = []
    for t, e in est:
        if t < 3.0:
            continue
        err = e.p_world_m - _truth(t)[0]
        nees.append(err @ np.linalg.solve(e.P_position[:3, :3], err))
    assert 1.0 < np.mean(nees) < 6.0
    t, e = est[-1]
    assert np.linalg.norm(e.p_world_m - _truth(t)[0]) < 4 * e.position_std_m.max()
    assert np.abs(e.v_world_m_s - V).max() < 4 * e.velocity_std_m_s.max()
    assert e.velocity_std_m_s.max() < 1e-3  # 6 s of 30 Hz at 2 mm: the velocity is known to < 1 mm/s
    # the prediction far ahead is as good as the filter says
    dt = 4.0
    pred = e.p_world_m + dt * e.v_world_m_s
    assert np.linalg.norm(pred - _truth(t + dt)[0]) < 4 * e.position_std_ahead_m(dt)


def test_the_sensor_keeps_its_rate_latency_and_dropouts() -> None:
    cfg = ObjectPoseSensing(rate_hz=50.0, latency_s=0.03, dropout_probability=0.5)
    s = ObjectPoseSensor(cfg, H, np.random.default_rng(0))
    for i in range(1, 10001):
        if s.due(i):
            s.measure(i * H, np.zeros(3), np.eye(3))
    assert s.taken == 500
    assert 200 < s.dropped < 300
    early = s.arrived(5.0)
    assert all(z.arrival_s <= 5.0 and z.arrival_s - z.t_s == pytest.approx(0.03) for z in early)
    assert s.arrived(5.0) == []  # each measurement is delivered once
