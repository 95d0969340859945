"""Object tracking in a simulated run: the pose sensor looks at the true object at its instants, its
measurements reach the filter when they arrive, and the controller asks for the estimate at its instants."""

from __future__ import annotations

import mujoco
import numpy as np

from capturecli.estimation.kalman import ObjectEstimate, PoseFilter
from capturecli.estimation.sensors import ObjectPoseSensor
from capturecli.scenario import Scenario
from capturecli.spatial import Array


class ObjectTracking:
    """The sensor (sensing.object_pose) and the filter (estimation.filter) of scenario `s`, on physics steps
    of h_s; v_prior, w_prior: the object's twist the scenario predicts (the filter's prior)."""

    def __init__(self, s: Scenario, h_s: float, rng: np.random.Generator, v_prior_m_s: Array,
                 w_prior_rad_s: Array) -> None:
        assert s.sensing is not None and s.sensing.object_pose is not None
        cfg = s.sensing.object_pose
        self.sensor = ObjectPoseSensor(cfg, h_s, rng)
        self.filter = PoseFilter(s.estimation.filter, cfg.position_noise_m, cfg.orientation_noise_rad, v_prior_m_s,
                                 w_prior_rad_s)
        self._R = np.empty(9)

    def on_physics_step(self, step: int, t_s: float, p_world_m: Array, quat_wxyz: Array) -> None:
        """Call at every physics step (index `step` from t = 0) with the object's true pose then."""
        if self.sensor.due(step):
            mujoco.mju_quat2Mat(self._R, quat_wxyz)
            self.sensor.measure(t_s, p_world_m, self._R.reshape(3, 3))

    def estimate(self, t_s: float) -> ObjectEstimate | None:
        """Feed the filter what has arrived by t_s and return its estimate at t_s (None before anything has)."""
        for z in self.sensor.arrived(t_s):
            self.filter.update(z)
        return self.filter.predict_at(t_s) if self.filter.initialised else None
