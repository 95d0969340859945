"""Random quantities of a scenario: a number, or a seeded distribution over numbers.

A field typed `Quantity` takes a plain number (a fixed value) or one of
    {uniform: [low, high]}      uniform on [low, high]
    {normal: [mean, std]}       Gaussian
Every draw goes through `draw(q, rng)` with a numpy Generator, so a study is reproducible from its seed.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field, model_validator

from capturecli.scenario.base import Model

# Bounds of any random quantity's parameters: far beyond what any field means, small enough that no draw
# overflows a float or a simulation.
QUANTITY_BOUND = 1e6


class Uniform(Model):
    """Uniform on [low, high]."""

    uniform: Annotated[list[Annotated[float, Field(ge=-QUANTITY_BOUND, le=QUANTITY_BOUND)]],
                       Field(min_length=2, max_length=2)]

    @model_validator(mode="after")
    def _ordered(self) -> Uniform:
        lo, hi = self.uniform
        if not lo <= hi:
            raise ValueError(f"uniform: [low, high] needs low <= high, got [{lo}, {hi}]")
        return self

    @property
    def mean(self) -> float:
        return 0.5 * (self.uniform[0] + self.uniform[1])

    @property
    def support(self) -> tuple[float, float]:
        return float(self.uniform[0]), float(self.uniform[1])


class Normal(Model):
    """Gaussian with [mean, standard deviation]."""

    normal: Annotated[list[Annotated[float, Field(ge=-QUANTITY_BOUND, le=QUANTITY_BOUND)]],
                      Field(min_length=2, max_length=2)]

    @model_validator(mode="after")
    def _std(self) -> Normal:
        if not self.normal[1] >= 0.0:
            raise ValueError(f"normal: [mean, std] needs std >= 0, got {self.normal[1]}")
        return self

    @property
    def mean(self) -> float:
        return float(self.normal[0])

    @property
    def support(self) -> tuple[float, float]:
        return -np.inf, np.inf


Quantity = Annotated[float, Field(ge=-QUANTITY_BOUND, le=QUANTITY_BOUND)] | Uniform | Normal


def draw(q: Quantity, rng: np.random.Generator) -> float:
    """One value of q: itself if it is a number, else a draw from its distribution."""
    if isinstance(q, Uniform):
        lo, hi = q.uniform
        return float(rng.uniform(lo, hi))
    if isinstance(q, Normal):
        mean, std = q.normal
        return float(rng.normal(mean, std))
    return float(q)


def is_fixed(q: Quantity, value: float) -> bool:
    """True if q is the number `value` (not a distribution)."""
    return not isinstance(q, Uniform | Normal) and float(q) == value


def support(q: Quantity) -> tuple[float, float]:
    """The smallest interval holding every draw of q ([v, v] for a number)."""
    if isinstance(q, Uniform | Normal):
        return q.support
    return float(q), float(q)
