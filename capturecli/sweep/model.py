"""The sweep file: a base scenario, the parameters to vary, the stages to run and the metrics to collect."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from capturecli.pipeline import STAGES
from capturecli.scenario.base import Model
from capturecli.yamlio import FieldProblems

StageName = Literal["optimise-postcontact", "plan-precontact", "simulate-contact"]


class Target(Model):
    """A scenario field a parameter sets: value * scale + offset goes to `path` (see sweep.paths)."""

    path: Annotated[str, Field(min_length=1)]
    scale: float = 1.0
    offset: float = 0.0


class Linspace(Model):
    """`num` evenly spaced values from `start` to `stop` (inclusive)."""

    start: float
    stop: float
    num: Annotated[int, Field(ge=1, le=100000)]


class Uniform(Model):
    """Seeded random samples, uniform in [low, high] (mode `random`)."""

    low: float
    high: float

    @model_validator(mode="after")
    def _ordered(self) -> Uniform:
        if not self.low <= self.high:
            raise ValueError(f"low {self.low} must not exceed high {self.high}")
        return self


class Parameter(Model):
    """One varied input. Give `values` (a list), `linspace`, or `uniform` (random mode only), and the
    field(s) it sets: `path` (one field) or `targets` (several, each with its own scale and offset)."""

    name: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
    values: list[float | int | bool | str] | None = None
    linspace: Linspace | None = None
    uniform: Uniform | None = None
    path: str | None = None
    targets: list[Target] | None = None

    @model_validator(mode="after")
    def _one_source_and_target(self) -> Parameter:
        sources = [k for k in ("values", "linspace", "uniform") if getattr(self, k) is not None]
        if len(sources) != 1:
            raise ValueError(f"parameter {self.name!r}: give exactly one of values, linspace, uniform "
                             f"(got {sources or 'none'})")
        if (self.path is None) == (self.targets is None):
            raise ValueError(f"parameter {self.name!r}: give exactly one of path or targets")
        return self

    def all_targets(self) -> list[Target]:
        return self.targets if self.targets is not None else [Target(path=self.path or "")]


class Sweep(Model):
    """A batch study. `mode`: grid (every combination), zip (the i-th value of every parameter together;
    all lists equally long) or random (`samples` seeded draws, `uniform` or `values` to pick from)."""

    name: Annotated[str, Field(min_length=1)]
    description: str = ""
    base: Annotated[str, Field(min_length=1, description="base scenario file, relative to the sweep file")]
    mode: Literal["grid", "zip", "random"] = "grid"
    parameters: Annotated[list[Parameter], Field(min_length=1)]
    samples: Annotated[int, Field(ge=1, le=1_000_000)] | None = None
    seed: Annotated[int, Field(ge=0)] = 0
    stages: Annotated[list[StageName], Field(min_length=1)] = Field(
        default_factory=lambda: ["optimise-postcontact"]
    )
    metrics: list[str] = Field(default_factory=list, description="summary fields to collect; empty: all numbers")
    figure: Annotated[list[str], Field(max_length=4)] = Field(
        default_factory=list, description="collected metrics to plot against the sweep's one parameter, a panel "
        "each (results.png; empty: one metric, or the map of the first two parameters)")

    @model_validator(mode="after")
    def _consistent(self) -> Sweep:
        problems: list[tuple[tuple[str | int, ...], str]] = []
        names = [p.name for p in self.parameters]
        for i, p in enumerate(self.parameters):
            if names.index(p.name) != i:
                problems.append((("parameters", i, "name"), f"parameter name {p.name!r} is used twice"))
            if p.uniform is not None and self.mode != "random":
                problems.append((("parameters", i, "uniform"), "`uniform` needs mode: random"))
        if self.mode == "random" and self.samples is None:
            problems.append((("samples",), "mode random needs `samples`"))
        if self.mode != "random" and self.samples is not None:
            problems.append((("samples",), f"`samples` is only for mode random (mode is {self.mode})"))
        if self.mode == "zip":
            lengths = {p.name: len(p.values) if p.values is not None else p.linspace.num  # type: ignore[union-attr]
                       for p in self.parameters}
            if len(set(lengths.values())) > 1:
                problems.append((("parameters",), f"mode zip needs equally long lists, got {lengths}"))
        order = [st for st in STAGES if st != "replay"]
        if "simulate-contact" in self.stages and len(set(self.stages)) < 3:
            problems.append((("stages",), "simulate-contact needs both optimise-postcontact and plan-precontact"))
        if [s for s in order if s in self.stages] != list(dict.fromkeys(self.stages)):
            problems.append((("stages",), f"list stages in pipeline order: {order}"))
        if problems:
            raise FieldProblems(problems)
        return self
