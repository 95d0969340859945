"""Which pairs of geoms the pre-contact plan must keep apart, and by how much (the allowed-collision policy).

- Every moving robot geom against every scene geom (floor, platform, obstacles: `clearance_m`; the object:
  `object_clearance_m`, the pre-contact safety margin of paper section II); not a platform that is no body
  (`platform.solid: false`).
- Every moving robot geom against every other robot geom (the other arm, the pedestals and bases), except
  geoms of one body or of a parent and its child (they touch at the joint by construction), and except
  *structural* pairs: pairs whose distance no joint motion changes (the shoulder housing turning above its
  own pedestal, 4 mm apart; the shoulder-lift motor over its base, 1 mm). Such a pair can never come
  closer than it is; holding it to the clearance would make every configuration invalid.
- Robot parts that never move (pedestals, bases) are not checked against the scene: the plan cannot change
  whether an obstacle runs into them.

Structural pairs are found by measuring each candidate pair's distance in random configurations
(deterministic): a spread below 1e-9 m means the distance does not depend on the joints.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal, NamedTuple

import mujoco
import numpy as np

from capturecli.robot.scene import set_robot

if TYPE_CHECKING:
    from capturecli.robot.scene import MjScene
    from capturecli.scenario.models import Scenario

PairKind = Literal["self", "scene", "object"]
STRUCTURAL_SPREAD_M = 1e-9
STRUCTURAL_SAMPLES = 48


class CollisionPair(NamedTuple):
    """Two geoms (MuJoCo names) that must stay at least `clearance_m` apart; geom_a is a moving robot geom."""

    geom_a: str
    geom_b: str
    clearance_m: float
    kind: PairKind


class PairPolicy(NamedTuple):
    """The checked pairs, and the structural robot pairs left out (names and their constant distance, m)."""

    checked: tuple[CollisionPair, ...]
    structural: tuple[tuple[str, str, float], ...]


def _moving(m: mujoco.MjModel, g: int) -> bool:
    return int(m.body_weldid[m.geom_bodyid[g]]) != 0


def _adjacent(m: mujoco.MjModel, a: int, b: int) -> bool:
    ba, bb = int(m.geom_bodyid[a]), int(m.geom_bodyid[b])
    return ba == bb or int(m.body_parentid[ba]) == bb or int(m.body_parentid[bb]) == ba


def _joints_apart(m: mujoco.MjModel, a: int, b: int) -> int:
    """How many joints lie on the kinematic tree's path between geoms a and b's bodies."""
    def up(body: int) -> list[int]:
        out = [body]
        while body:
            body = int(m.body_parentid[body])
            out.append(body)
        return out
    pa, pb = up(int(m.geom_bodyid[a])), up(int(m.geom_bodyid[b]))
    in_b = set(pb)
    common = next(x for x in pa if x in in_b)
    return sum(int(m.body_jntnum[x]) for x in pa[:pa.index(common)] + pb[:pb.index(common)])


def _distance_spread(scene: MjScene, s: Scenario, pairs: list[tuple[int, int]]) -> tuple[np.ndarray, np.ndarray]:
    """Smallest and largest distance of each robot pair over random configurations within the joint limits."""
    m, d = scene.model, scene.new_data()
    lim = scene.arms.limits
    lo = np.maximum(lim.position_min_rad, -np.pi)
    hi = np.minimum(lim.position_max_rad, np.pi)
    rng = np.random.default_rng(0)
    dist = np.empty((STRUCTURAL_SAMPLES, len(pairs)))
    for k in range(STRUCTURAL_SAMPLES):
        set_robot(scene, d, rng.uniform(lo, hi))
        mujoco.mj_kinematics(m, d)
        for i, (a, b) in enumerate(pairs):
            dist[k, i] = mujoco.mj_geomDistance(m, d, a, b, 10.0, None)
    return dist.min(axis=0), dist.max(axis=0)


def collision_pairs(scene: MjScene, s: Scenario) -> PairPolicy:
    """The pairs the pre-contact plan checks in scenario `s` (see the module docstring for the rules)."""
    m = scene.model
    cfg = s.precontact
    robot = sorted(g for g in scene.robot_geoms if m.geom_contype[g] or m.geom_conaffinity[g])  # not visual ones
    moving = [g for g in robot if _moving(m, g)]
    # Scene geoms that collide with nothing (a platform that is no body, scenario platform.solid: false) are left out.
    others = [g for g in range(m.ngeom) if g not in scene.robot_geoms and (m.geom_contype[g] or m.geom_conaffinity[g])]
    name = [m.geom(g).name for g in range(m.ngeom)]
    checked: list[CollisionPair] = []
    for a in moving:
        for b in others:
            if name[b] == "object":
                checked.append(CollisionPair(name[a], name[b], cfg.object_clearance_m, "object"))
            else:
                checked.append(CollisionPair(name[a], name[b], cfg.clearance_m, "scene"))
    skip = scene.arms.self_collision_skip_joints
    candidates = [(a, b) for a in moving for b in robot
                  if not (b in moving and b <= a) and not _adjacent(m, a, b)
                  and (skip <= 1 or _joints_apart(m, a, b) > skip)]
    d_min, d_max = _distance_spread(scene, s, candidates)
    structural = []
    for (a, b), lo, hi in zip(candidates, d_min, d_max, strict=True):
        if hi - lo < STRUCTURAL_SPREAD_M:
            structural.append((name[a], name[b], float(lo)))
        else:
            checked.append(CollisionPair(name[a], name[b], cfg.clearance_m, "self"))
    return PairPolicy(tuple(checked), tuple(structural))
