"""Cubic Hermite interpolation between two boundary states (the held orientation path and the
boundary-consistent cubic), by scipy's CubicHermiteSpline."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from capturecli.spatial import Array


def boundary_hermite(tau_s: Array, horizon_s: float, start: Array, start_rate: Array, end: Array,
                     end_rate: Array) -> tuple[Array, Array, Array]:
    """Value, first and second time derivatives (n, k) at times tau_s (n,) (clipped to [0, horizon_s]) of
    the cubic with values start, end (k,) and time derivatives start_rate, end_rate at 0 and horizon_s."""
    spline = CubicHermiteSpline([0.0, horizon_s], np.stack([start, end]), np.stack([start_rate, end_rate]))
    t = np.clip(np.asarray(tau_s, float), 0.0, horizon_s)
    return spline(t), spline(t, 1), spline(t, 2)
