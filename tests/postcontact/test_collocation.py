"""Direct collocation against closed-form optima (IPOPT against Clarabel: test_answers.py)."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.postcontact.optimal import optimal_knots
from tests.postcontact.conftest import lift_problem

G, M, T, H = 9.81, 5.0, 5.0, 0.2
MU = 0.375


def lift_closed_form(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Lifting a box held by friction between two palms, from rest to rest by H in T: each palm carries half
    of m (g + a) by friction at the cone's edge, so eq 18 is (1 + 1/mu^2) m^2 / 2 * integral (g + a)^2, whose
    minimiser is the minimum-acceleration cubic z = H (3 s^2 - 2 s^3) (the 2 g a term integrates to zero)."""
    s = tau / T
    z = H * (3 * s**2 - 2 * s**3)
    a = 6 * H / T**2 * (1 - 2 * s)
    cost = (1 + 1 / MU**2) * M**2 / 2 * (G**2 * T + 12 * H**2 / T**3)
    return z, M * (G + a) / (2 * MU), cost


def test_hermite_simpson_reproduces_the_closed_form_lift_exactly() -> None:
    sol = optimal_knots(lift_problem())
    z, fn, cost = lift_closed_form(sol.knots.tau_s)
    np.testing.assert_allclose(sol.knots.x[:, 2], z, atol=1e-6)
    np.testing.assert_allclose(sol.knots.x[:, [0, 3, 4, 5]], 0.0, atol=1e-6)
    # y sits on its lower limit (0) with a zero multiplier: a degenerate bound, which an interior point
    # leaves within a fraction of a millimetre (moving the box sideways costs ~ (mN)^2)
    assert np.abs(sol.knots.x[:, 1]).max() < 1e-3
    np.testing.assert_allclose(sol.knots.u[:, :, 0], np.c_[fn, fn], rtol=1e-5)
    assert sol.objective_n2s == pytest.approx(cost, rel=1e-6)


def test_trapezoidal_error_shrinks_with_the_square_of_the_step() -> None:
    errs = []
    for knots in (11, 21, 41):
        sol = optimal_knots(lift_problem(scheme="trapezoidal", knots=knots))
        errs.append(np.abs(sol.knots.x[:, 2] - lift_closed_form(sol.knots.tau_s)[0]).max())
    assert errs[0] > 1e-5  # second order: not exact
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all((ratios > 3.0) & (ratios < 5.5)), ratios
