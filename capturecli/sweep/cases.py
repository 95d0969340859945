"""Expand a sweep into cases: the varied inputs of each, and the scenario they make."""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from pydantic import ValidationError

from capturecli.data import resolve_input
from capturecli.errors import BadInput
from capturecli.scenario import Scenario, load_scenario, scenario_hash
from capturecli.scenario.projection import robot_identity
from capturecli.sweep.model import Parameter, Sweep
from capturecli.sweep.paths import PathError, set_path
from capturecli.yamlio import load_model


class Case(NamedTuple):
    """One run of the sweep. `scenario` is None when the inputs make an invalid scenario (`error` says why)."""

    index: int
    case_id: str
    inputs: dict[str, Any]
    scenario: Scenario | None
    error: str | None


def _values(p: Parameter) -> list[Any]:
    if p.values is not None:
        return list(p.values)
    if p.linspace is not None:
        return np.linspace(p.linspace.start, p.linspace.stop, p.linspace.num).tolist()
    raise AssertionError("uniform parameters have no value list")


def case_inputs(sweep: Sweep) -> list[dict[str, Any]]:
    """The inputs of every case, in a deterministic order."""
    names = [p.name for p in sweep.parameters]
    if sweep.mode == "grid":
        return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*map(_values, sweep.parameters))]
    if sweep.mode == "zip":
        return [dict(zip(names, combo, strict=True)) for combo in zip(*map(_values, sweep.parameters), strict=True)]
    rng = np.random.default_rng(sweep.seed)
    out = []
    for _ in range(sweep.samples or 0):
        row = {}
        for p in sweep.parameters:
            if p.uniform is not None:
                row[p.name] = float(rng.uniform(p.uniform.low, p.uniform.high))
            else:
                vals = _values(p)
                row[p.name] = vals[int(rng.integers(len(vals)))]
        out.append(row)
    return out


def case_id(index: int, inputs: dict[str, Any]) -> str:
    """Stable id: index and a hash of the inputs (changing a value makes a new case)."""
    digest = hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()[:8]
    return f"{index:04d}-{digest}"


def case_key(case: Case, stages: list[str], metrics: list[str]) -> str:
    """What a finished row answers to: the tool version, the case's whole scenario (the base scenario's
    content with the inputs applied; its name and description aside) and its robot file's content if it names
    one (projection.robot_identity), the stages and the metrics. A row
    whose key differs is stale (the base scenario, the sweep's stages or metrics, or the tool changed) and
    the case runs again (its stages' artifacts are reused where still up to date)."""
    from capturecli import __version__

    what = scenario_hash(case.scenario.model_copy(update={"name": "", "description": ""})) \
        if case.scenario is not None else f"invalid: {case.error}"
    robot = robot_identity(case.scenario) if case.scenario is not None else {}  # a robot file's content too
    text = json.dumps({"tool_version": __version__, "case_id": case.case_id, "scenario": what,
                       "stages": list(stages), "metrics": list(metrics)} | robot, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _target_value(v: Any, scale: float, offset: float) -> Any:
    """value * scale + offset for numbers (ints stay ints when unscaled, for integer fields)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return v
    if isinstance(v, int) and scale == 1.0 and offset == 0.0:
        return v
    return float(v) * scale + offset


def _apply(base: dict[str, Any], sweep: Sweep, inputs: dict[str, Any]) -> dict[str, Any]:
    data = copy.deepcopy(base)
    for p in sweep.parameters:
        for t in p.all_targets():
            set_path(data, t.path, _target_value(inputs[p.name], t.scale, t.offset))
    return data


def load_sweep(path: str | Path) -> tuple[Sweep, Scenario]:
    """Read a sweep file and its base scenario (a file relative to the sweep file, else a shipped scenario of
    that name); check that every target path exists. Raises BadInput."""
    p = Path(path)
    sweep = load_model(p, Sweep, what="sweep")
    base_path = p.parent / sweep.base
    if not base_path.exists():  # a shipped scenario's name (as `capture examples` writes sweeps)
        base_path = resolve_input(Path(sweep.base), "scenario")
    base = load_scenario(base_path)
    data = base.model_dump(mode="json")
    for i, par in enumerate(sweep.parameters):
        probe = _values(par)[0] if par.uniform is None else par.uniform.low
        for t in par.all_targets():
            try:
                set_path(copy.deepcopy(data), t.path, probe)
            except PathError as e:
                raise BadInput(f"{p}: parameters[{i}] ({par.name}): {e}.") from None
    return sweep, base


def _problem(err: Any) -> str:
    """One validation error as `field: message` (cross-field checks name their fields in the message)."""
    loc, msg = ".".join(map(str, err["loc"])), str(err["msg"]).removeprefix("Value error, ")
    return f"{loc}: {msg}" if loc else msg


def build_cases(sweep: Sweep, base: Scenario) -> list[Case]:
    """Every case with its scenario (validated; an invalid combination keeps its error instead)."""
    data = base.model_dump(mode="json")
    cases = []
    for i, inputs in enumerate(case_inputs(sweep)):
        cid = case_id(i, inputs)
        case_data = _apply(data, sweep, inputs)
        case_data["name"] = f"{sweep.name}-{cid}"
        try:
            cases.append(Case(i, cid, inputs, Scenario.model_validate(case_data), None))
        except ValidationError as e:
            msgs = "; ".join(_problem(err) for err in e.errors())
            cases.append(Case(i, cid, inputs, None, f"invalid scenario: {msgs}"))
    return cases
