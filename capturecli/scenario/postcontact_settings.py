"""Scenario section `postcontact`: the post-contact trajectory optimisation (paper section IV).

Positions are in the post-contact frame P (see scenario.models).
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from capturecli.scenario.base import (
    Model,
    OptVec6,
    Pose,
    PositiveFloat,
    Vec6,
)


class WrenchLimits(Model):
    """Per-component limits of each palm's wrench on the object [fx, fy, fz, tx, ty, tz], expressed in the
    object frame O (N, N m); the same limits apply to both palms (paper eq 22)."""

    min: Vec6 = Field(default_factory=lambda: [-80.0] * 6)
    max: Vec6 = Field(default_factory=lambda: [80.0] * 6)

    @model_validator(mode="after")
    def _ordered(self) -> WrenchLimits:
        for i, (lo, hi) in enumerate(zip(self.min, self.max, strict=True)):
            if not lo <= hi:
                raise ValueError(f"component {i}: min {lo} must not exceed max {hi}")
        return self


class StateLimits(Model):
    """Bounds on the object's pose x = [p (m, frame P), roll, pitch, yaw (rad)] and its rate x-dot
    (paper eq 23); null means unbounded."""

    x_min: OptVec6 = Field(default_factory=lambda: [0.0, 0.0, 0.0, -np.pi, -np.pi, -np.pi])
    x_max: OptVec6 = Field(default_factory=lambda: [0.6, 0.6, 0.6, np.pi, np.pi, np.pi])
    xdot_min: OptVec6 = Field(default_factory=lambda: [None] * 6)
    xdot_max: OptVec6 = Field(default_factory=lambda: [None] * 6)

    @model_validator(mode="after")
    def _ordered(self) -> StateLimits:
        for lo_name, hi_name in (("x_min", "x_max"), ("xdot_min", "xdot_max")):
            for i, (lo, hi) in enumerate(zip(getattr(self, lo_name), getattr(self, hi_name), strict=True)):
                if lo is not None and hi is not None and not lo <= hi:
                    raise ValueError(f"{lo_name}[{i}] = {lo} must not exceed {hi_name}[{i}] = {hi}")
        return self

    def bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(x_min, x_max, xdot_min, xdot_max) as arrays with +-inf for unbounded components."""

        def arr(v: list[float | None], inf: float) -> np.ndarray:
            return np.array([inf if a is None else a for a in v], dtype=float)

        return arr(self.x_min, -np.inf), arr(self.x_max, np.inf), arr(self.xdot_min, -np.inf), arr(
            self.xdot_max, np.inf
        )


class PostcontactConfig(Model):
    """The post-contact trajectory optimisation (paper section IV, Table I). Positions are in frame P."""

    goal: Pose = Field(default_factory=lambda: Pose(position_m=[0.0, 0.0, 0.2]))
    goal_xdot: Vec6 = Field(
        default_factory=lambda: [0.0] * 6, description="goal rate [v (m/s), Euler-angle rates (rad/s)]"
    )
    wrench_limits: WrenchLimits = Field(default_factory=WrenchLimits)
    state_limits: StateLimits = Field(default_factory=StateLimits)
    gravity: bool = True
    gravity_m_s2: PositiveFloat = 9.81
    external_wrench: Vec6 = Field(
        default_factory=lambda: [0.0] * 6,
        description="constant external wrench on the object at its centroid, world frame (N, N m)",
    )
    friction_margin: Annotated[float, Field(ge=1.0)] = Field(
        default=1.0,
        description="design safety factor: the optimiser uses mu / margin and mu' / margin",
    )
    min_normal_force_n: Annotated[float, Field(gt=0.0)] = Field(
        default=1.0,
        description="each palm keeps pressing its face with at least this normal force (N) (eq 20 strengthened)",
    )
    knots: Annotated[int, Field(ge=3, le=2001)] = 51
    collocation: Literal["hermite_simpson", "trapezoidal"] = "hermite_simpson"
    naive_impulse: Literal["control_period", "none"] = Field(
        default="control_period",
        description=(
            "the naive baseline's wrenches at the start: 'control_period' adds the impulse that stops the "
            "object's initial rate, spread over the first control period; 'none' gives the interpolated path's "
            "own wrenches alone (the paper's naive method: the physics then takes the momentum)"
        ),
    )
    orientation: Literal["hold", "free"] = Field(
        default="hold",
        description=(
            "hold: the object's orientation follows the cubic path from its start to the goal orientation "
            "(constant when both rates are zero) and only the position is optimised (a convex problem); "
            "free: the Euler angles are optimised too, within state_limits (paper eq 16-23 as written; the "
            "optimum may roll the box onto one palm)"
        ),
    )


