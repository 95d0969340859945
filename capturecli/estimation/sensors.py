"""Sensor models: a pose sensor on the object (camera / motion capture) and wrist force/torque noise.

Both draw from a numpy Generator of their own, so a run is reproducible from its seed and the noise does not
depend on how often anything else draws.
"""

from __future__ import annotations

from collections import deque
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.scenario.sensing_settings import ObjectPoseSensing, WristFtSensing
from capturecli.spatial import Array


class PoseMeasurement(NamedTuple):
    """One pose measurement: taken at t_s (s), available from arrival_s; position (m) and rotation in W."""

    t_s: float
    arrival_s: float
    p_world_m: Array
    R_world: Array


class ObjectPoseSensor:
    """Measures the object's pose at instants k / rate_hz (snapped to the physics step h_s), with Gaussian
    noise (position per world axis; orientation as a world rotation vector: R_m = exp(n) R), each measurement
    lost with the dropout probability and delivered latency_s after it was taken."""

    def __init__(self, cfg: ObjectPoseSensing, h_s: float, rng: np.random.Generator) -> None:
        self.cfg = cfg
        self.h = h_s
        self.rng = rng
        self.every_steps = max(1, int(round(1.0 / (cfg.rate_hz * h_s))))  # physics steps between measurements
        self._pending: deque[PoseMeasurement] = deque()
        self.taken = 0
        self.dropped = 0

    def due(self, step: int) -> bool:
        """True if a measurement is taken at physics step `step` (time step * h_s)."""
        return step % self.every_steps == 0

    def measure(self, t_s: float, p_world_m: Array, R_world: Array) -> None:
        """Take a measurement of the true pose now (call when `due`)."""
        c = self.cfg
        self.taken += 1
        noise_p = self.rng.normal(0.0, c.position_noise_m, 3) if c.position_noise_m > 0 else np.zeros(3)
        noise_r = self.rng.normal(0.0, c.orientation_noise_rad, 3) if c.orientation_noise_rad > 0 else np.zeros(3)
        lost = c.dropout_probability > 0 and self.rng.random() < c.dropout_probability
        if lost:
            self.dropped += 1
            return
        self._pending.append(PoseMeasurement(t_s, t_s + c.latency_s, np.asarray(p_world_m, float) + noise_p,
                                             pin.exp3(noise_r) @ np.asarray(R_world, float)))

    def arrived(self, t_s: float) -> list[PoseMeasurement]:
        """The measurements that have arrived by t_s and were not returned before, oldest first."""
        out = []
        while self._pending and self._pending[0].arrival_s <= t_s + 1e-12:
            out.append(self._pending.popleft())
        return out


class WristFtNoise:
    """Noise (every reading) and a constant bias on a wrist sensor's force and torque (sensor frame)."""

    def __init__(self, cfg: WristFtSensing | None, force_bias_n: Array, torque_bias_nm: Array,
                 rng: np.random.Generator) -> None:
        self.force_std = 0.0 if cfg is None else cfg.force_noise_n
        self.torque_std = 0.0 if cfg is None else cfg.torque_noise_nm
        self.force_bias = np.asarray(force_bias_n, dtype=float)
        self.torque_bias = np.asarray(torque_bias_nm, dtype=float)
        self.rng = rng
        self.active = bool(self.force_std > 0 or self.torque_std > 0 or self.force_bias.any()
                           or self.torque_bias.any())

    def apply(self, force_n: Array, torque_nm: Array) -> tuple[Array, Array]:
        """The reading the controller sees of a true (force, torque)."""
        if not self.active:
            return force_n, torque_nm
        f = force_n + self.force_bias + (self.rng.normal(0.0, self.force_std, 3) if self.force_std else 0.0)
        t = torque_nm + self.torque_bias + (self.rng.normal(0.0, self.torque_std, 3) if self.torque_std else 0.0)
        return f, t
