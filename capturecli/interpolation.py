"""Smooth blends shared by the stages."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from capturecli.spatial import Array


def quintic_blend(s: ArrayLike) -> Array:
    """The fifth-order polynomial 10 s^3 - 15 s^4 + 6 s^5 on s in [0, 1] (clipped outside): goes from 0 to 1
    with zero first and second derivatives at both ends.

    scipy's BPoly.from_derivatives([0, 1], [[0, 0, 0], [1, 0, 0]]) is this polynomial (to 1.4e-15), but it
    measured 1.5-11x slower on 20-2,001 samples (bench/bench_spatial.py) and its last-bit differences,
    through the contact references, moved the simulated capture's figures by up to 3 % (see
    contact/impedance.py's _expm): the closed form stays."""
    s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s * s)


def quintic_blend_rates(s: ArrayLike) -> tuple[Array, Array]:
    """First and second derivatives b'(s), b''(s) of `quintic_blend` (zero outside [0, 1])."""
    s = np.asarray(s, dtype=float)
    inside = (s > 0.0) & (s < 1.0)
    db = 30.0 * s**2 * (1.0 - s) ** 2
    ddb = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
    return np.where(inside, db, 0.0), np.where(inside, ddb, 0.0)


def quintic_ramp(t_s: ArrayLike, t0_s: float, t1_s: float, y0: ArrayLike, y1: ArrayLike) -> Array:
    """Fifth-order ramp from y0 at t0_s to y1 at t1_s (held before and after), for scalar or vector y.

    This is the paper's "fifth order polynomial interpolation of the initial and final operational forces"
    (section IV) for the desired squeeze during the contact phase."""
    t = np.asarray(t_s, dtype=float)
    y0, y1 = np.asarray(y0, dtype=float), np.asarray(y1, dtype=float)
    b = quintic_blend((t - t0_s) / (t1_s - t0_s))
    return y0 + np.multiply.outer(b, y1 - y0)
