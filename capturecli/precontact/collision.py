"""The planner's collision checker: is the robot at configuration q clear of everything at time t?

MuJoCo's collision pipeline on the scenario's scene (capturecli.robot.scene) with the scene placed where
env(t) puts it. Only the pairs of `pairs.collision_pairs` are checked, each as an explicit MuJoCo pair whose
margin is its required clearance plus half the edge resolution and the pipeline's tolerance
(resolution.check_margin_m), so MuJoCo reports a contact exactly when a pair is closer than that: a state
is valid when there is no contact. The scene's state at many instants is built with numpy in one go, so
the per-state loop only copies arrays and calls MuJoCo.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple

import mujoco
import numpy as np

from capturecli.precontact.pairs import PairPolicy, collision_pairs
from capturecli.precontact.resolution import check_margin_m
from capturecli.robot.scene import MjScene, build_scene
from capturecli.scenario.env import object_pose_riding
from capturecli.scenario.motion import Motion, Poses, WaypointMotion
from capturecli.spatial import Array, quat_wxyz_from_rotation

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario


class Contact(NamedTuple):
    """A checked pair closer than its margin: geom names, their distance (m, < 0: penetration) and margin."""

    geom_a: str
    geom_b: str
    distance_m: float
    margin_m: float

    def describe(self) -> str:
        gap = f"{self.distance_m:.4f} m apart" if self.distance_m >= 0 else f"{-self.distance_m:.4f} m deep"
        return f"{self.geom_a} and {self.geom_b} ({gap}; the check keeps {self.margin_m:.4f} m)"


def _constant_rotation(motion: Motion) -> bool:
    """Whether a motion only translates (static, constant velocity, or waypoints of one orientation)."""
    if isinstance(motion, WaypointMotion):
        return all(w.rpy_rad == motion.waypoints[0].rpy_rad for w in motion.waypoints)
    return True


class _EnvBody(NamedTuple):
    """A moving scene body: its pose at times t, and its quaternion if it never turns (else None)."""

    poses: Callable[[Array], Poses]
    quat_wxyz: Array | None


def _env_body(poses: Callable[[Array], Poses], constant: bool) -> _EnvBody:
    return _EnvBody(poses, quat_wxyz_from_rotation(poses(np.zeros(1))[1][0]) if constant else None)


def _place(body: _EnvBody, t: Array) -> tuple[Array, Array]:
    p, R = body.poses(t)
    return p, (quat_wxyz_from_rotation(R) if body.quat_wxyz is None else body.quat_wxyz)


class SceneChecker:
    """Collision checks of the robot at (q, t) against itself and the scene at env(t); counts its checks."""

    def __init__(self, s: Scenario) -> None:
        cfg = s.precontact
        probe = build_scene(s)
        self.policy: PairPolicy = collision_pairs(probe, s)
        self.resolution_m = cfg.edge_resolution_m

        def own_pairs(spec: mujoco.MjSpec) -> None:
            for g in spec.geoms:
                g.contype, g.conaffinity = 0, 0
            for p in self.policy.checked:
                spec.add_pair(geomname1=p.geom_a, geomname2=p.geom_b, condim=1,
                              margin=check_margin_m(p.clearance_m, self.resolution_m))

        self._policy_order = {(p.geom_a, p.geom_b) for p in self.policy.checked}
        self.scenario = s
        self.scene: MjScene = build_scene(s, edit_spec=own_pairs)
        self.model = self.scene.model
        self.data = self.scene.new_data()
        self.checks = 0
        sc = self.scene
        self._robot = sc.robot_qpos
        self._plat = np.arange(sc.platform_qpos, sc.platform_qpos + 7)
        self._obj = np.arange(sc.object_qpos, sc.object_qpos + 7)
        self._mocap = [sc.obstacle_mocap[o.name] for o in s.obstacles]
        self._qpos0 = self.model.qpos0.copy()
        platform_turns = not _constant_rotation(s.platform.motion)
        self._platform = _env_body(s.platform.motion.pose_at, not platform_turns)
        self._object = _env_body(lambda t: object_pose_riding(s, t), not platform_turns)
        self._obstacles = [_env_body(o.motion.pose_at, _constant_rotation(o.motion)) for o in s.obstacles]
        covered = np.concatenate([self._robot, self._plat, self._obj])
        self._qpos_covered = len(set(covered.tolist())) == self.model.nq  # every qpos entry is set per state
        if sorted(self._mocap) != list(range(self.model.nmocap)):
            raise RuntimeError("the scene's mocap bodies are not exactly the obstacles")  # pragma: no cover

    def predict_bodies(self, object_poses: Callable[[Array], Poses], platform_poses: Callable[[Array], Poses]
                       ) -> None:
        """Check against another prediction of the object and the platform from now on (a closed-loop run's
        estimate, closedloop/retarget.py) instead of the scenario's env(t)."""
        self._object = _EnvBody(object_poses, None)
        self._platform = _EnvBody(platform_poses, None)

    # ------------------------------------------------------------------ scene at many instants
    def _stack(self, q: Array, t: Array) -> tuple[Array, Array, Array]:
        """qpos (n, nq), mocap positions (n, k, 3) and quaternions (n, k, 4) of states (q (n, 12), t (n,))."""
        n = t.shape[0]
        qpos = np.empty((n, self.model.nq)) if self._qpos_covered else np.tile(self._qpos0, (n, 1))
        qpos[:, self._robot] = q
        qpos[:, self._plat[:3]], qpos[:, self._plat[3:]] = _place(self._platform, t)
        qpos[:, self._obj[:3]], qpos[:, self._obj[3:]] = _place(self._object, t)
        k = len(self._mocap)
        mpos, mquat = np.empty((n, k, 3)), np.empty((n, k, 4))
        for body, idx in zip(self._obstacles, self._mocap, strict=True):
            mpos[:, idx], mquat[:, idx] = _place(body, t)
        return qpos, mpos, mquat

    def _collide(self, qpos: Array, mpos: Array, mquat: Array) -> int:
        m, d = self.model, self.data
        d.qpos[:] = qpos
        if mpos.shape[0]:
            d.mocap_pos[:] = mpos
            d.mocap_quat[:] = mquat
        mujoco.mj_kinematics(m, d)
        mujoco.mj_collision(m, d)
        self.checks += 1
        return int(d.ncon)

    # ------------------------------------------------------------------ queries
    def first_collision(self, q: Array, t: Array) -> int:
        """Index of the first state (in the given order) that is in collision, or -1 if all are clear.

        q (n, 12) rad, t (n,) s. The hot loop of the planner: one MuJoCo collision pass per state."""
        qpos, mpos, mquat = self._stack(np.atleast_2d(q), np.atleast_1d(t))
        m, d = self.model, self.data
        kinematics, collision = mujoco.mj_kinematics, mujoco.mj_collision
        d_qpos, d_mpos, d_mquat = d.qpos, d.mocap_pos, d.mocap_quat
        has_obstacles = mpos.shape[1] > 0
        for k in range(qpos.shape[0]):
            d_qpos[:] = qpos[k]
            if has_obstacles:
                d_mpos[:] = mpos[k]
                d_mquat[:] = mquat[k]
            kinematics(m, d)
            collision(m, d)
            if d.ncon:
                self.checks += k + 1
                return k
        self.checks += qpos.shape[0]
        return -1

    def is_clear(self, q: Array, t: float) -> bool:
        """Whether configuration q (12,) is clear of everything at time t (s)."""
        return self.first_collision(q, np.array([t])) < 0

    def contacts(self, q: Array, t: float) -> list[Contact]:
        """The checked pairs closer than their margin at (q, t), closest first (for messages)."""
        qpos, mpos, mquat = self._stack(np.atleast_2d(q), np.array([t]))
        self._collide(qpos[0], mpos[0], mquat[0])
        m, d = self.model, self.data
        seen: dict[tuple[str, str], Contact] = {}
        for c in d.contact[: d.ncon]:
            a, b = m.geom(c.geom1).name, m.geom(c.geom2).name
            if (a, b) not in self._policy_order:
                a, b = b, a  # name the moving robot geom first, as the policy does
            key = (a, b)
            if key not in seen or c.dist < seen[key].distance_m:
                seen[key] = Contact(a, b, float(c.dist), float(c.includemargin))
        return sorted(seen.values(), key=lambda c: c.distance_m - c.margin_m)
