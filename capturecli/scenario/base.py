"""Base model and small field types shared by every scenario section."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from capturecli.spatial import Array, rotation_from_rpy


class Model(BaseModel):
    """Strict, immutable, closed: unknown keys are errors, numbers must be finite numbers (unbounded
    limits are written as null where a field allows it)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


# Every number of a scenario is within +-MAX_MAGNITUDE (SI units: a million metres, newtons, seconds, ...):
# far beyond any capture, and small enough that squares and products stay finite in float64 (a wrench
# limit of 1e300 overflowed the optimiser).
MAX_MAGNITUDE = 1e6
Real = Annotated[float, Field(ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE)]
Vec3 = Annotated[list[Real], Field(min_length=3, max_length=3)]
Vec6 = Annotated[list[Real], Field(min_length=6, max_length=6)]
OptVec6 = Annotated[list[Real | None], Field(min_length=6, max_length=6)]
PositiveFloat = Annotated[float, Field(gt=0.0, le=MAX_MAGNITUDE)]
NonNegativeFloat = Annotated[float, Field(ge=0.0, le=MAX_MAGNITUDE)]
PositiveVec3 = Annotated[list[PositiveFloat], Field(min_length=3, max_length=3)]
PositiveVec6 = Annotated[list[PositiveFloat], Field(min_length=6, max_length=6)]
NonNegativeVec6 = Annotated[list[NonNegativeFloat], Field(min_length=6, max_length=6)]


class Pose(Model):
    """A rigid placement: position (m) and Z-Y-X Euler angles [roll, pitch, yaw] (rad), in a named parent
    frame given by the field that holds it (the world unless said otherwise)."""

    position_m: Vec3
    rpy_rad: Vec3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])

    @property
    def p(self) -> Array:
        """Position as an array (3,), m."""
        return np.asarray(self.position_m, dtype=float)

    @property
    def R(self) -> Array:
        """Rotation matrix (3, 3) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
        return rotation_from_rpy(self.rpy_rad)
