"""Scenario section `world`: how the simulated truth differs from the scenario the stages plan for.

The stages (pre-contact plan, post-contact trajectory) are made for the scenario as written; simulate-contact
runs the physics on the truth this section describes, and the controller only knows what it senses
(section `sensing`). Each field is a fixed value or a seeded distribution (scenario.uncertainty). Absent,
or every field at its identity value: the truth is the scenario.

Frames: world W. The platform deviation acts on its whole motion about its start position p0:
    p_true(t) = p0 + offset + Rz(direction) (p(speed_scale t) - p0)
(a time scaling and a rotation of the path about the vertical through p0; orientations are unchanged).
The object starts offset on the platform (horizontally, in W) and yawed about its centroid; it rides the
true platform until the palms take it.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from capturecli.scenario.base import Model
from capturecli.scenario.uncertainty import Quantity, is_fixed, support

Quantity2 = Annotated[list[Quantity], Field(min_length=2, max_length=2)]
Quantity3 = Annotated[list[Quantity], Field(min_length=3, max_length=3)]
SCALE_RANGE = (0.1, 10.0)  # a scale outside this is not a deviation but another scenario


def _scales_bounded(model: Model, names: tuple[str, ...]) -> None:
    for name in names:
        lo, hi = support(getattr(model, name))
        if not (SCALE_RANGE[0] <= lo and hi <= SCALE_RANGE[1]):
            raise ValueError(
                f"{name}: every draw must lie in [{SCALE_RANGE[0]}, {SCALE_RANGE[1]}] (it multiplies a positive "
                f"quantity), but this one can be in [{lo:g}, {hi:g}]; use a number or a uniform distribution"
            )


class PlatformDeviation(Model):
    """The true platform motion against `platform.motion` (see the module docstring)."""

    speed_scale: Quantity = Field(default=1.0, description="the true motion runs this many times as fast")
    direction_rad: Quantity = Field(default=0.0, description="the path rotated about the world vertical (rad)")
    start_offset_m: Quantity3 = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                      description="the whole motion shifted by this (m, world)")

    @model_validator(mode="after")
    def _bounded(self) -> PlatformDeviation:
        _scales_bounded(self, ("speed_scale",))
        return self

    def is_identity(self) -> bool:
        return (is_fixed(self.speed_scale, 1.0) and is_fixed(self.direction_rad, 0.0)
                and all(is_fixed(q, 0.0) for q in self.start_offset_m))


class ObjectDeviation(Model):
    """The true object against `object` (mass, inertia and friction scale the scenario's values)."""

    mass_scale: Quantity = 1.0
    inertia_scale: Quantity = Field(default=1.0, description="on top of the mass scale (a solid box scales "
                                    "with its mass)")
    com_offset_m: Quantity3 = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                    description="the centre of mass away from the centroid (m, frame O)")
    friction_scale: Quantity = Field(default=1.0, description="multiplies mu and mu_torsion_m")
    start_offset_m: Quantity2 = Field(default_factory=lambda: [0.0, 0.0],
                                      description="start position offset on the platform (m, world x and y)")
    start_yaw_rad: Quantity = Field(default=0.0, description="start orientation turned about the vertical (rad)")

    @model_validator(mode="after")
    def _bounded(self) -> ObjectDeviation:
        _scales_bounded(self, ("mass_scale", "inertia_scale", "friction_scale"))
        return self

    def is_identity(self) -> bool:
        return (all(is_fixed(getattr(self, n), 1.0) for n in ("mass_scale", "inertia_scale", "friction_scale"))
                and all(is_fixed(q, 0.0) for q in [*self.com_offset_m, *self.start_offset_m, self.start_yaw_rad]))


class WorldConfig(Model):
    """How the simulated truth differs from the scenario (section docstring)."""

    platform: PlatformDeviation = Field(default_factory=PlatformDeviation)
    object: ObjectDeviation = Field(default_factory=ObjectDeviation)

    def is_identity(self) -> bool:
        """True when every field is its identity value: the truth is the scenario."""
        return self.platform.is_identity() and self.object.is_identity()
