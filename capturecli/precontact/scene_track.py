"""Where the scene's bodies are at many instants, fast enough for the collision checker's hot loop.

The platform, the object riding it and the obstacles, in that order. Bodies that never turn (static,
constant velocity, waypoints of one orientation) move piecewise linearly, so their positions are one table
on the union of their breakpoints, interpolated linearly: exact (the same segments as env(t)) and one
interpolation for all of them. Bodies that turn go through their motion's own pose_at.
"""

from __future__ import annotations

import bisect
from typing import TYPE_CHECKING

import numpy as np

from capturecli.scenario.motion import Motion, WaypointMotion
from capturecli.spatial import Array, quat_wxyz_from_rotation

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario


def turns(motion: Motion) -> bool:
    """Whether a motion ever changes the body's orientation."""
    if isinstance(motion, WaypointMotion):
        return any(w.rpy_rad != motion.waypoints[0].rpy_rad for w in motion.waypoints)
    return False


def _breaks(motion: Motion) -> list[float]:
    return [w.t_s for w in motion.waypoints] if isinstance(motion, WaypointMotion) else []


class SceneTrack:
    """Poses of the platform, the object (riding the platform) and each obstacle at any instants."""

    def __init__(self, s: Scenario, t_end_s: float) -> None:
        p0, R0 = (a[0] for a in s.platform.motion.pose_at(0.0))
        offset = R0.T @ (s.object.pose.p - p0)  # the object's centroid in the platform frame
        # (motion, point offset in the body frame, rotation of the body in the motion's frame) of each body
        self._bodies = [(s.platform.motion, np.zeros(3), np.eye(3)),
                        (s.platform.motion, offset, R0.T @ s.object.pose.R)]
        self._bodies += [(o.motion, np.zeros(3), np.eye(3)) for o in s.obstacles]
        self.turning = [b for b, (motion, _, _) in enumerate(self._bodies) if turns(motion)]
        fixed = [b for b in range(len(self._bodies)) if b not in self.turning]
        breaks = {0.0, float(t_end_s)}
        for b in fixed:
            breaks.update(t for t in _breaks(self._bodies[b][0]) if 0.0 < t < t_end_s)
        self._grid = np.array(sorted(breaks))
        self._fixed = np.array(fixed, dtype=int)
        table = np.stack([self._pose(b, self._grid)[0] for b in fixed], axis=1) if fixed else np.zeros((2, 0, 3))
        self._table = table
        self._slope = np.diff(table, axis=0) / np.diff(self._grid)[:, None, None]  # per grid interval, m/s
        self._intercept = table[:-1] - self._grid[:-1, None, None] * self._slope  # position = this + t slope
        self._inner = self._grid[1:-1]
        self._inner_list = self._inner.tolist()
        #: orientations (B, 4) wxyz at t = 0; those of the bodies that never turn hold for all time
        self.quat_wxyz = np.array([quat_wxyz_from_rotation(self._pose(b, np.zeros(1))[1][0])
                                   for b in range(len(self._bodies))])

    def _pose(self, b: int, t: Array) -> tuple[Array, Array]:
        """Position (n, 3) of body b's point and its rotation (n, 3, 3), from the motion itself."""
        motion, offset, R_extra = self._bodies[b]
        p, R = motion.pose_at(t)
        return p + R @ offset, R @ R_extra

    def positions(self, t_s: Array) -> Array:
        """(n, B, 3) m: the bodies' positions at instants t_s (n,) within [0, t_end_s] (s)."""
        t = np.asarray(t_s, dtype=float)
        g = self._grid
        if len(g) == 2:  # every fixed body moves linearly all along
            fixed = self._intercept[0] + t[:, None, None] * self._slope[0]
        else:
            k = np.searchsorted(self._inner, t, side="right")  # the grid interval of each instant, clipped to [0, T]
            # (take: the same rows as fancy indexing, 1.4 against 0.4 us for 13 instants; the checker's hot path)
            fixed = self._intercept.take(k, axis=0) + t[:, None, None] * self._slope.take(k, axis=0)
        if not self.turning:  # the planner's hot path: no copy
            return fixed
        p = np.empty((len(t), len(self._bodies), 3))
        p[:, self._fixed] = fixed
        for b in self.turning:
            p[:, b] = self._pose(b, t)[0]
        return p

    def positions_at(self, t_s: float) -> Array:
        """(B, 3) m: the positions of bodies that never turn at one instant t_s (s; every body when none turns)."""
        k = bisect.bisect_right(self._inner_list, t_s)
        return self._intercept[k] + t_s * self._slope[k]

    def turning_quats(self, t_s: Array) -> Array:
        """(n, len(turning), 4) wxyz: the orientations of the bodies that turn, at instants t_s (n,)."""
        t = np.asarray(t_s, dtype=float)
        return np.stack([quat_wxyz_from_rotation(self._pose(b, t)[1]) for b in self.turning], axis=1)
