"""How fast the scene's bodies move, local in time: a bound on the speed of every point of each body over any
time window, for spacing the checks of a motion by the bodies that actually move then.

Scenario motions have piecewise-constant twists: static, constant velocity, or waypoint segments (linear in
position, constant angular velocity). On a segment, a point at distance r from the body's frame origin moves
at most |v| + |w| r, so each body gets one bound per segment: its linear speed plus its angular speed times
the largest distance of its geometry from its frame origin. The object rides the platform: its points move
with the platform's twist, at most |v| + |w| (its distance from the platform's origin plus its own radius).
A window's bound is the largest bound of the segments it overlaps (0 before the first and after the last
waypoint, where the body holds its pose).
"""

from __future__ import annotations

import bisect
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from capturecli.scenario.motion import ConstantVelocityMotion, Motion, WaypointMotion
from capturecli.spatial import Array

_largest = np.maximum.reduce

if TYPE_CHECKING:
    from capturecli.robot.scene import MjScene
    from capturecli.scenario.models import Scenario


class _Profile(NamedTuple):
    breaks_s: Array  # (k,) segment boundaries
    speeds_m_s: Array  # (k + 1,): before breaks[0], between consecutive breaks, after breaks[-1]


def _profile(motion: Motion, radius_m: float) -> _Profile:
    if isinstance(motion, ConstantVelocityMotion):
        return _Profile(np.zeros(0), np.array([float(np.linalg.norm(motion.velocity_m_s))]))
    if isinstance(motion, WaypointMotion):
        times = np.array([w.t_s for w in motion.waypoints])
        mid = 0.5 * (times[:-1] + times[1:])
        v, w = motion.twist_at(mid)
        seg = np.linalg.norm(v, axis=1) + np.linalg.norm(w, axis=1) * radius_m
        return _Profile(times, np.concatenate([[0.0], seg, [0.0]]))
    return _Profile(np.zeros(0), np.zeros(1))  # static


def _geom_radius_m(scene: MjScene, name: str) -> float:
    """Largest distance of the named geom's points from its body's frame origin (m)."""
    m = scene.model
    g = m.geom(name).id
    return float(np.linalg.norm(m.geom_pos[g]) + m.geom_rbound[g])


class SceneSpeeds:
    """Speed bounds (m/s) of the moving scene bodies: the platform, the object, then the obstacles in order."""

    def __init__(self, s: Scenario, scene: MjScene) -> None:
        p0, R0 = (a[0] for a in s.platform.motion.pose_at(0.0))
        object_from_platform_m = float(np.linalg.norm(s.object.pose.p - p0))
        self.names = ["platform", "object"] + [f"obstacle_{o.name}" for o in s.obstacles]
        profiles = [_profile(s.platform.motion, _geom_radius_m(scene, "platform")),
                    _profile(s.platform.motion, object_from_platform_m + _geom_radius_m(scene, "object"))]
        profiles += [_profile(o.motion, _geom_radius_m(scene, f"obstacle_{o.name}")) for o in s.obstacles]
        # One table on the union of every body's segment boundaries: row i holds each body's bound between
        # breaks[i - 1] and breaks[i] (row 0 before the first, the last row after the last boundary).
        breaks = np.unique(np.concatenate([p.breaks_s for p in profiles] + [np.zeros(0)]))
        probe = np.concatenate([[breaks[0] - 1.0] if len(breaks) else [0.0],
                                0.5 * (breaks[:-1] + breaks[1:]), [breaks[-1] + 1.0] if len(breaks) else []])
        table = np.empty((len(probe), len(profiles)))
        for b, p in enumerate(profiles):
            table[:, b] = p.speeds_m_s[np.searchsorted(p.breaks_s, probe, side="right")]
        self._breaks, self._table = breaks, table
        self._breaks_list = breaks.tolist()  # bisect on a list: a scalar searchsorted costs more than the window
        self.constant = len(breaks) == 0

    def window_m_s(self, t0_s: float, t1_s: float) -> Array:
        """(n_bodies,) m/s: the largest speed of any point of each body during [t0_s, t1_s]."""
        if self.constant:
            return self._table[0]
        i0 = bisect.bisect_right(self._breaks_list, t0_s)
        i1 = bisect.bisect_left(self._breaks_list, t1_s)
        return self._table[i0] if i1 <= i0 else _largest(self._table[i0:i1 + 1], axis=0)

    def for_pairs(self, pair_body: Array) -> SceneSpeeds:
        """The same bounds indexed by pair: column k is the bound of pair k's body (0 for geoms that never move
        by themselves, pair_body == len(names))."""
        out = object.__new__(SceneSpeeds)
        out.names = [f"pair {k}" for k in range(len(pair_body))]
        out._breaks, out._breaks_list, out.constant = self._breaks, self._breaks_list, self.constant
        # C order: the window's reduction over rows of the Fortran-ordered column_stack cost 13 us, 2 us in C order.
        out._table = np.ascontiguousarray(np.column_stack([self._table, np.zeros(len(self._table))])[:, pair_body])
        return out

    def body_max_m_s(self) -> Array:
        """(n_bodies,) m/s: each body's largest bound at any time."""
        return self._table.max(axis=0)


def pair_bodies(policy_geoms_b: list[str], speeds: SceneSpeeds) -> Array:
    """For each pair's second geom: the index of its scene body in `speeds`, or len(speeds.names) for geoms
    that never move by themselves (the floor, the robot's own geoms: their motion is the robot's)."""
    index = {n: i for i, n in enumerate(speeds.names)}
    return np.array([index.get(g, len(speeds.names)) for g in policy_geoms_b], dtype=int)
