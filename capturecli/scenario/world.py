"""The simulated truth of one run: draw the `world` section's values and build the scenario they describe.

`sample_world` draws every random quantity of `world` (and the wrist sensors' biases of `sensing`) in a fixed
order from one numpy Generator; `true_world` turns the values into the truth: a Scenario whose object and
platform are the true ones (validated like any scenario) plus the object's true centre of mass, which a
scenario cannot state. The stages never see the truth; only the physics does.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from capturecli.errors import BadInput
from capturecli.scenario.models import Scenario
from capturecli.scenario.uncertainty import Quantity, draw, is_fixed
from capturecli.spatial import Array

WORLD_SEED_STREAM = 0x57_4F_52_4C_44  # "WORLD": keeps world draws apart from the planner's seed stream


class WorldSample(NamedTuple):
    """The drawn values by name (e.g. `platform.speed_scale`, `object.start_offset_m[0]`), in draw order."""

    values: dict[str, float]

    def vector(self, prefix: str, n: int) -> Array:
        return np.array([self.values[f"{prefix}[{i}]"] for i in range(n)])


class TrueWorld(NamedTuple):
    """The truth the physics runs: the scenario with the true object and platform, and the object's centre
    of mass in frame O (m), which is the centroid in every scenario."""

    scenario: Scenario
    com_offset_m: Array
    sample: WorldSample


IDENTITY: dict[str, float] = {
    "platform.speed_scale": 1.0, "platform.direction_rad": 0.0,
    **{f"platform.start_offset_m[{i}]": 0.0 for i in range(3)},
    "object.mass_scale": 1.0, "object.inertia_scale": 1.0,
    **{f"object.com_offset_m[{i}]": 0.0 for i in range(3)},
    "object.friction_scale": 1.0,
    **{f"object.start_offset_m[{i}]": 0.0 for i in range(2)},
    "object.start_yaw_rad": 0.0,
    **{f"wrist_ft.force_bias_n[{i}]": 0.0 for i in range(3)},
    **{f"wrist_ft.torque_bias_nm[{i}]": 0.0 for i in range(3)},
}


def world_rng(seed: int, trial: int = 0) -> np.random.Generator:
    """The Generator of trial `trial` of a study seeded `seed` (also the one a single run uses: trial 0)."""
    return np.random.default_rng([WORLD_SEED_STREAM, seed, trial])


def world_quantities(s: Scenario) -> list[tuple[str, Quantity]]:
    """Every random quantity of the scenario's `world` and wrist-sensor biases, by name, in draw order."""
    out: list[tuple[str, Quantity]] = []
    w = s.world
    if w is not None:
        out += [(f"platform.{n}", getattr(w.platform, n)) for n in ("speed_scale", "direction_rad")]
        out += [(f"platform.start_offset_m[{i}]", q) for i, q in enumerate(w.platform.start_offset_m)]
        out += [(f"object.{n}", getattr(w.object, n))
                for n in ("mass_scale", "inertia_scale", "friction_scale", "start_yaw_rad")]
        out += [(f"object.com_offset_m[{i}]", q) for i, q in enumerate(w.object.com_offset_m)]
        out += [(f"object.start_offset_m[{i}]", q) for i, q in enumerate(w.object.start_offset_m)]
    ft = s.sensing.wrist_ft if s.sensing is not None else None
    if ft is not None:
        out += [(f"wrist_ft.force_bias_n[{i}]", q) for i, q in enumerate(ft.force_bias_n)]
        out += [(f"wrist_ft.torque_bias_nm[{i}]", q) for i, q in enumerate(ft.torque_bias_nm)]
    return out


def varied_names(s: Scenario) -> list[str]:
    """The names of the world's values that differ from their identity (random, or fixed offsets)."""
    return [name for name, q in world_quantities(s) if not is_fixed(q, IDENTITY[name])]


def sample_world(s: Scenario, rng: np.random.Generator) -> WorldSample:
    """Draw the world's values (identity values where the scenario has no `world` or `sensing.wrist_ft`)."""
    values = dict(IDENTITY)
    for name, q in world_quantities(s):
        values[name] = draw(q, rng)
    return WorldSample(values)


def _rz(angle: float) -> Array:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _true_motion(motion: dict[str, Any], scale: float, direction: float, offset: Array) -> dict[str, Any]:
    """The platform motion (as scenario data) time-scaled, turned about its start and shifted."""
    R = _rz(direction)
    if motion["type"] == "static":
        p = np.asarray(motion["pose"]["position_m"]) + offset
        return {**motion, "pose": {**motion["pose"], "position_m": p.tolist()}}
    if motion["type"] == "constant_velocity":
        p = np.asarray(motion["pose"]["position_m"]) + offset
        v = scale * (R @ np.asarray(motion["velocity_m_s"]))
        return {**motion, "pose": {**motion["pose"], "position_m": p.tolist()}, "velocity_m_s": v.tolist()}
    wps = motion["waypoints"]
    p0 = np.asarray(wps[0]["position_m"])  # where it is at t = 0 (it holds its first waypoint until then)
    out = []
    for w in wps:
        p = p0 + offset + R @ (np.asarray(w["position_m"]) - p0)
        out.append({**w, "t_s": w["t_s"] / scale, "position_m": p.tolist()})
    return {**motion, "waypoints": out}


def true_world(s: Scenario, sample: WorldSample) -> TrueWorld:
    """The truth of one run (module docstring). Raises BadInput if the drawn world is not a valid scenario
    (e.g. the object drawn off the platform), naming the values."""
    v = sample.values
    data = s.model_dump(mode="python")
    data["world"] = None
    p_off = sample.vector("platform.start_offset_m", 3)
    data["platform"]["motion"] = _true_motion(data["platform"]["motion"], v["platform.speed_scale"],
                                              v["platform.direction_rad"], p_off)
    obj = data["object"]
    obj["mass_kg"] = s.object.mass_kg * v["object.mass_scale"]
    obj["inertia_kg_m2"] = (s.object.inertia_diag_kg_m2 * v["object.mass_scale"] * v["object.inertia_scale"]).tolist()
    obj["friction"] = {"mu": s.object.friction.mu * v["object.friction_scale"],
                       "mu_torsion_m": s.object.friction.mu_torsion_m * v["object.friction_scale"]}
    o_off = np.r_[sample.vector("object.start_offset_m", 2), 0.0]
    obj["pose"] = {"position_m": (s.object.pose.p + p_off + o_off).tolist(),
                   "rpy_rad": [*s.object.pose.rpy_rad[:2], s.object.pose.rpy_rad[2] + v["object.start_yaw_rad"]]}
    obj["twist"] = None
    try:
        truth = Scenario.model_validate(data)
    except ValueError as e:
        drawn = ", ".join(f"{k} = {x:.4g}" for k, x in v.items() if x != IDENTITY[k])
        raise BadInput(f"the drawn world ({drawn}) is not a valid scenario: {e}") from None
    return TrueWorld(truth, sample.vector("object.com_offset_m", 3), sample)
