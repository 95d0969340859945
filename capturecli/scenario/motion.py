"""Known motions env(t) of scenario bodies: where a body's frame is, in the world, at time t (s).

Every motion answers `pose_at(t)` (positions (n, 3) m, rotations (n, 3, 3)) and `twist_at(t)`
(linear velocity (n, 3) m/s and angular velocity (n, 3) rad/s, both expressed in the world frame).
"""

from __future__ import annotations

from functools import cached_property
from typing import Annotated, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field, model_validator
from scipy.spatial.transform import Rotation, Slerp

from capturecli.scenario.base import Model, NonNegativeFloat, Pose, Vec3
from capturecli.spatial import Array, rotation_from_rpy
from capturecli.yamlio import FieldProblems

MAX_WAYPOINTS = 1000
MIN_WAYPOINT_GAP_S = 1e-3  # a finer table is no motion a planner or a controller step can follow
MAX_BODY_SPEED_M_S = 100.0  # linear speed of any scenario body (m/s); angular: MAX_BODY_SPEED_RAD_S
MAX_BODY_SPEED_RAD_S = 100.0


class Poses(NamedTuple):
    """Poses of one body at n instants, in the world frame."""

    p_world_m: Array  # (n, 3)
    R_world: Array  # (n, 3, 3)


class Twists(NamedTuple):
    """Twists of one body at n instants, expressed in the world frame, of the body frame's origin."""

    v_world_m_s: Array  # (n, 3)
    w_world_rad_s: Array  # (n, 3)


class _WaypointTable(NamedTuple):
    times: Array  # (k,)
    P: Array  # (k, 3)
    R: Array  # (k, 3, 3)
    rel: Array  # (k - 1, 3) rotation vector of each segment, in the segment's start frame
    slerp: Slerp  # the orientation at any time within the waypoints' span
    fixed_orientation: bool


def _times(t_s: ArrayLike) -> Array:
    return np.atleast_1d(np.asarray(t_s, dtype=float))


class StaticMotion(Model):
    """The body stays at `pose` for all time."""

    type: Literal["static"] = "static"
    pose: Pose

    def pose_at(self, t_s: ArrayLike) -> Poses:
        n = _times(t_s).size
        return Poses(np.tile(self.pose.p, (n, 1)), np.tile(self.pose.R, (n, 1, 1)))

    def twist_at(self, t_s: ArrayLike) -> Twists:
        n = _times(t_s).size
        return Twists(np.zeros((n, 3)), np.zeros((n, 3)))


class ConstantVelocityMotion(Model):
    """The body translates from `pose` (its pose at t = 0) with constant world-frame velocity; no rotation."""

    type: Literal["constant_velocity"] = "constant_velocity"
    pose: Pose
    velocity_m_s: Vec3

    @model_validator(mode="after")
    def _speed(self) -> ConstantVelocityMotion:
        speed = float(np.linalg.norm(self.velocity_m_s))
        if speed > MAX_BODY_SPEED_M_S:
            raise FieldProblems([(("velocity_m_s",), f"speed {speed:.4g} m/s; at most {MAX_BODY_SPEED_M_S:g} m/s")])
        return self

    def pose_at(self, t_s: ArrayLike) -> Poses:
        t = _times(t_s)
        p = self.pose.p[None, :] + t[:, None] * np.asarray(self.velocity_m_s)[None, :]
        return Poses(p, np.tile(self.pose.R, (t.size, 1, 1)))

    def twist_at(self, t_s: ArrayLike) -> Twists:
        n = _times(t_s).size
        return Twists(np.tile(np.asarray(self.velocity_m_s, dtype=float), (n, 1)), np.zeros((n, 3)))


class Waypoint(Model):
    """A pose the body passes through at time `t_s`."""

    t_s: NonNegativeFloat
    position_m: Vec3
    rpy_rad: Vec3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class WaypointMotion(Model):
    """Piecewise-linear motion through waypoints: positions interpolate linearly, orientations by slerp
    (constant angular velocity per segment). Before the first waypoint the body holds the first pose,
    after the last it holds the last one."""

    type: Literal["waypoints"] = "waypoints"
    waypoints: Annotated[list[Waypoint], Field(min_length=2, max_length=MAX_WAYPOINTS)]

    @model_validator(mode="after")
    def _times_increase(self) -> WaypointMotion:
        times = [w.t_s for w in self.waypoints]
        for i in range(1, len(times)):
            if times[i] <= times[i - 1]:
                raise ValueError(
                    f"waypoint times must increase strictly; waypoint {i} has t_s={times[i]} "
                    f"after t_s={times[i - 1]}"
                )
            if times[i] - times[i - 1] < MIN_WAYPOINT_GAP_S:
                raise FieldProblems([(("waypoints", i, "t_s"), f"waypoints {i - 1} and {i} are "
                                      f"{times[i] - times[i - 1]:.3g} s apart; at least {MIN_WAYPOINT_GAP_S:g} s")])
        tab = self._table
        dt = np.diff(tab.times)
        v = np.linalg.norm(np.diff(tab.P, axis=0), axis=1) / dt
        w = np.linalg.norm(tab.rel, axis=1) / dt
        if v.max() > MAX_BODY_SPEED_M_S or w.max() > MAX_BODY_SPEED_RAD_S:
            k = int(np.argmax(np.maximum(v / MAX_BODY_SPEED_M_S, w / MAX_BODY_SPEED_RAD_S)))
            raise FieldProblems([(("waypoints", k + 1), f"between waypoints {k} and {k + 1} the body moves at "
                                  f"{v[k]:.4g} m/s and {w[k]:.4g} rad/s; at most {MAX_BODY_SPEED_M_S:g} m/s and "
                                  f"{MAX_BODY_SPEED_RAD_S:g} rad/s")])
        return self

    @cached_property
    def _table(self) -> _WaypointTable:
        """Arrays of the waypoints, computed once (pose queries sit on the planner's hot path)."""
        times = np.array([w.t_s for w in self.waypoints])
        P = np.array([w.position_m for w in self.waypoints], dtype=float)
        Rw = rotation_from_rpy(np.array([w.rpy_rad for w in self.waypoints], dtype=float))
        rots = Rotation.from_matrix(Rw)
        rel = (rots[:-1].inv() * rots[1:]).as_rotvec()  # R_k^T R_{k+1} as rotation vectors
        fixed = all(w.rpy_rad == self.waypoints[0].rpy_rad for w in self.waypoints)
        return _WaypointTable(times, P, Rw, np.zeros_like(rel) if fixed else rel, Slerp(times, rots), fixed)

    def _segments(self, t: Array) -> tuple[Array, Array]:
        times = self._table.times
        tc = np.clip(t, times[0], times[-1])
        k = np.clip(np.searchsorted(times, tc, side="right") - 1, 0, len(times) - 2)
        return k, (tc - times[k]) / (times[k + 1] - times[k])

    def pose_at(self, t_s: ArrayLike) -> Poses:
        t = _times(t_s)
        tab = self._table
        k, s = self._segments(t)
        p = tab.P[k] + s[:, None] * (tab.P[k + 1] - tab.P[k])
        if tab.fixed_orientation:
            return Poses(p, np.repeat(tab.R[:1], t.size, axis=0))
        return Poses(p, tab.slerp(np.clip(t, tab.times[0], tab.times[-1])).as_matrix())

    def twist_at(self, t_s: ArrayLike) -> Twists:
        t = _times(t_s)
        tab = self._table
        k, _ = self._segments(t)
        inside = (t >= tab.times[0]) & (t < tab.times[-1])
        dt = tab.times[k + 1] - tab.times[k]
        v = (tab.P[k + 1] - tab.P[k]) / dt[:, None]
        w = np.einsum("nij,nj->ni", tab.R[k], tab.rel[k] / dt[:, None])  # body rate mapped to the world
        return Twists(np.where(inside[:, None], v, 0.0), np.where(inside[:, None], w, 0.0))


Motion = Annotated[StaticMotion | ConstantVelocityMotion | WaypointMotion, Field(discriminator="type")]
