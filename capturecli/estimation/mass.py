"""The carried object's mass from what the wrist sensors feel: least squares on Newton's law.

While both palms hold the object (and nothing else touches it), their net force on it is
    f_net = m (a - g)        (W; a: the object's acceleration, g: gravity)
so m = sum (a - g) . f_net / sum |a - g|^2 over the samples taken. With gravity the weight dominates; in zero
gravity only accelerations make the mass observable, and `estimate` is None until they have (the sum of
|a - g|^2 tells how informative the samples were).
"""

from __future__ import annotations

import numpy as np

from capturecli.spatial import Array

MIN_INFORMATION_M2_S4 = 1.0  # sum |a - g|^2 needed: e.g. 0.01 s of 10 m/s^2, or 100 samples of 0.1 m/s^2


class MassEstimator:
    """Least squares of f_net = m (a - g) (module docstring)."""

    def __init__(self) -> None:
        self._fa = 0.0
        self._aa = 0.0
        self.samples = 0

    def update(self, f_net_world_n: Array, a_world_m_s2: Array, g_world_m_s2: Array) -> None:
        """One sample: the palms' net force on the object (N), its acceleration and gravity (m/s^2), all W."""
        d = np.asarray(a_world_m_s2, float) - np.asarray(g_world_m_s2, float)
        self._fa += float(d @ np.asarray(f_net_world_n, float))
        self._aa += float(d @ d)
        self.samples += 1

    @property
    def estimate_kg(self) -> float | None:
        """The mass (kg), or None while the samples do not determine it."""
        if self._aa < MIN_INFORMATION_M2_S4:
            return None
        m = self._fa / self._aa
        return m if m > 0.0 else None
