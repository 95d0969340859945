"""The mass estimate against Newton's law: exact for exact forces, unbiased for noisy ones, silent without
information."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.estimation.mass import MassEstimator

G = np.array([0.0, 0.0, -9.81])


def test_the_mass_of_a_lifted_box_comes_back_from_its_forces() -> None:
    rng = np.random.default_rng(0)
    est = MassEstimator()
    for _ in range(200):
        a = rng.normal(0.0, 0.05, 3)
        est.update(6.5 * (a - G) + rng.normal(0.0, 0.5, 3), a, G)
    assert est.estimate_kg == pytest.approx(6.5, rel=5e-3)


def test_without_gravity_only_accelerations_tell_the_mass() -> None:
    est = MassEstimator()
    zero = np.zeros(3)
    est.update(zero, zero, zero)
    assert est.estimate_kg is None  # at rest in zero gravity nothing is known
    for _ in range(100):
        a = np.array([-1.0, 0.0, 0.0])  # braking a 20 kg box at 1 m/s^2
        est.update(20.0 * a, a, zero)
    assert est.estimate_kg == pytest.approx(20.0)
