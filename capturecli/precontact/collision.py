"""The planner's collision checker: how far the robot at configuration q is from everything at time t.

MuJoCo's collision pipeline on the scenario's scene (capturecli.robot.scene) with the scene placed where
env(t) puts it. Only the pairs of `pairs.collision_pairs` are checked, each as an explicit MuJoCo pair. A
state is *valid* when every pair keeps its clearance plus `keep_m` (half the edge resolution when planning)
plus the distance tolerance (resolution.check_margin_m). Each pair's MuJoCo margin reaches `look_ahead_m`
beyond that, so the pipeline also reports the distance of every pair that is near (within the look-ahead);
pairs farther away are known to be at least that far. The *slack* of a pair at a state is a lower bound on
its distance minus its clearance; the motion checks (edges.py) space their states by it.

Distances are exact up to the measured tolerance because MuJoCo's multi-contact CCD is switched off in the
checking model: with it on (MuJoCo's default), pairs with a cylinder (the palm plate, the force sensor, the
bases) report distances up to 2.4 mm too large along planned trajectories and up to 46 mm too large on random
states within the look-ahead (74.3 mm for a true 28.2 mm); with it off, at most 1.3e-6 m off coal's, every pair
type, near contact and far (bench/study_distance_errors.py; tests/precontact/test_collision.py re-measures
it). The scene's state at
many instants is built with numpy in one go, so the per-state loop only copies arrays and calls MuJoCo.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple

import mujoco
import numpy as np

from capturecli.precontact.pairs import PairPolicy, collision_pairs
from capturecli.precontact.resolution import DISTANCE_TOLERANCE_M, pair_lever_arms_m
from capturecli.precontact.scene_speeds import SceneSpeeds, pair_bodies
from capturecli.precontact.scene_track import SceneTrack
from capturecli.robot.scene import MjScene, build_scene
from capturecli.scenario.motion import Poses
from capturecli.spatial import Array, quat_wxyz_from_rotation

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

# How far beyond a pair's check margin MuJoCo reports its distance when planning (m). Larger values let one
# check vouch for a longer stretch of a motion; they also make each collision pass slower (more narrow-phase
# pairs). Measured on the bench cases (bench/README.md).
LOOK_AHEAD_M = 0.2
# What a pair's margin keeps beyond a valid state's distance when only validity is asked of it: a pair reported
# closer than that is surely not the one that makes a state invalid, so the margin only needs to reach it.
VALIDITY_MARGIN_M = 1e-4
PREDICTION_CACHE = 4096  # instants whose predicted poses are kept (all dropped when full)
LEVER_REF_M = 4.0  # m/rad: a pair whose lever arms sum to this gets the whole look-ahead
LEVER_CAP = 2.0


class Contact(NamedTuple):
    """A checked pair closer than the check keeps: geom names, their distance (m, < 0: penetration), the
    distance the check keeps and the pair's required clearance (m)."""

    geom_a: str
    geom_b: str
    distance_m: float
    margin_m: float
    clearance_m: float

    def describe(self) -> str:
        gap = f"{self.distance_m:.4f} m apart" if self.distance_m >= 0 else f"{-self.distance_m:.4f} m deep"
        return (f"{self.geom_a} and {self.geom_b} ({gap}; the pair needs {self.clearance_m:g} m, the check "
                f"keeps {self.margin_m:.4f} m)")


class SceneChecker:
    """Distances of the robot at (q, t) to itself and to the scene at env(t); counts its collision passes.

    keep_m: what every valid state keeps beyond each pair's clearance (default: half the scenario's edge
    resolution); look_ahead_m: how much farther distances are reported (default LOOK_AHEAD_M; 0: a verdict
    only); tolerance_m: what every measured distance gives up (the measured error of the pipeline)."""

    def __init__(self, s: Scenario, *, keep_m: float | None = None, look_ahead_m: float | None = None,
                 tolerance_m: float = DISTANCE_TOLERANCE_M) -> None:
        cfg = s.precontact
        probe = build_scene(s)
        self.arms = probe.arms  # the robot's kinematics and joint limits
        self.policy: PairPolicy = collision_pairs(probe, s)
        self.resolution_m = cfg.edge_resolution_m
        self.keep_m = 0.5 * cfg.edge_resolution_m if keep_m is None else float(keep_m)
        self.look_ahead_m = float(LOOK_AHEAD_M if look_ahead_m is None else look_ahead_m)
        self.tolerance_m = float(tolerance_m)
        pairs = self.policy.checked
        self.clearance_m = np.array([p.clearance_m for p in pairs])
        valid_at = self.clearance_m + self.keep_m + self.tolerance_m  # a valid state keeps these distances
        # Each pair's look-ahead: with a body that moves by itself, the whole look-ahead (its distance changes
        # with time as well as with the joints); otherwise in proportion to how fast the joints can change the
        # distance, the sum of the pair's lever arms against LEVER_REF_M (pairs that barely change, an arm's
        # neighbouring links or the shoulder and the floor, need little; a pair across the arms up to LEVER_CAP
        # times the look-ahead).
        self.lever_arms_m = pair_lever_arms_m(probe, self.policy)  # (n_pairs, nq) m/rad
        self.speeds = SceneSpeeds(s, probe)
        self.pair_body = pair_bodies([p.geom_b for p in pairs], self.speeds)
        moving = np.append(self.speeds.body_max_m_s(), 0.0)[self.pair_body] > 0.0
        share = np.minimum(LEVER_CAP, self.lever_arms_m.sum(axis=1) / LEVER_REF_M)
        self.pair_look_ahead_m = self.look_ahead_m * np.where(moving, np.maximum(share, 1.0), share)
        self.far_slack_m = self.keep_m + self.pair_look_ahead_m  # what a pair MuJoCo does not report keeps
        # Pairs with a body fast enough to cross the look-ahead within a second also get their bounding
        # spheres' gap as a slack (a far, fast obstacle would otherwise ask for checks however far away it is).
        body_speed = np.append(self.speeds.body_max_m_s(), 0.0)[self.pair_body]
        sp = np.flatnonzero(body_speed * 1.0 > self.look_ahead_m)
        ga = np.array([probe.model.geom(pairs[k].geom_a).id for k in sp], dtype=int)
        gb = np.array([probe.model.geom(pairs[k].geom_b).id for k in sp], dtype=int)
        self._spheres = (sp, ga, gb, probe.model.geom_rbound[ga] + probe.model.geom_rbound[gb]
                         + self.clearance_m[sp] + self.tolerance_m)  # (pairs, geom a, geom b, radii + offset)
        self._far_spheres_m = self.far_slack_m[sp]

        def own_pairs(spec: mujoco.MjSpec) -> None:
            for g in spec.geoms:
                g.contype, g.conaffinity = 0, 0
            for p, v in zip(pairs, valid_at + self.pair_look_ahead_m, strict=True):
                spec.add_pair(geomname1=p.geom_a, geomname2=p.geom_b, condim=1, margin=float(v))

        self.scenario = s
        self.scene: MjScene = build_scene(s, edit_spec=own_pairs)
        self.model = m = self.scene.model
        m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)  # exact distances (module docstring)
        self.data = self.scene.new_data()
        self.checks = 0
        self._pair_of = np.full((m.ngeom, m.ngeom), -1, dtype=int)  # pair index of (geom, geom), both orders
        for k, p in enumerate(pairs):
            a, b = m.geom(p.geom_a).id, m.geom(p.geom_b).id
            self._pair_of[a, b] = self._pair_of[b, a] = k
        self._pair_key = self._pair_of.ravel()  # the pair of geoms (a, b) at a * ngeom + b
        self._object_geom = m.geom("object").id
        # Margins: each pair's whole look-ahead, or only what tells a valid state (for pairs whose distance is
        # not asked for: MuJoCo then skips their narrow phase when they are far, most of a motion check's cost).
        # (MuJoCo's compiler orders the pairs its own way: `_model_pair[k]` is pair k's index in the model.)
        policy_of = self._pair_of[m.pair_geom1, m.pair_geom2]
        if m.npair != len(pairs) or sorted(policy_of.tolist()) != list(range(len(pairs))):
            raise RuntimeError("the checking model's pairs are not the policy's")  # pragma: no cover
        self._model_pair = np.argsort(policy_of)
        self._margin_full = m.pair_margin.copy()
        self._pair_margin = m.pair_margin  # a view of the model's margins (the model lives as long as this)
        self._margin_valid = np.minimum(valid_at[policy_of] + VALIDITY_MARGIN_M, self._margin_full)
        self._key_weights = np.array([m.ngeom, 1], dtype=np.int32)  # contact geoms (c, 2) @ this: that index
        self._offset = self.clearance_m + self.tolerance_m
        self._valid_range = (float(self._offset.min() + self.keep_m), float(self._offset.max() + self.keep_m))
        sc = self.scene
        self._track = SceneTrack(s, s.phases.postcontact_end_s)
        r = sc.robot_qpos
        self._robot = slice(int(r[0]), int(r[0]) + len(r)) if np.array_equal(r, np.arange(r[0], r[0] + len(r))) else r
        self._plat, self._obj = sc.platform_qpos, sc.object_qpos
        self._mocap = np.array([sc.obstacle_mocap[o.name] for o in s.obstacles], dtype=int)
        if self._mocap.tolist() != list(range(m.nmocap)):
            raise RuntimeError("the scene's mocap bodies are not the obstacles in order")  # pragma: no cover
        # Everything that does not change from state to state: the robot's other qpos entries (none), the
        # orientations of the bodies that never turn.
        self._qpos0 = m.qpos0.copy()
        quat = self._track.quat_wxyz
        self._qpos0[self._plat + 3:self._plat + 7], self._qpos0[self._obj + 3:self._obj + 7] = quat[0], quat[1]
        self._mocap_quat = np.empty((len(self._mocap), 4))
        self._mocap_quat[self._mocap] = quat[2:]
        self._turning = self._track.turning
        self._predicted: tuple[Callable[[Array], Poses], Callable[[Array], Poses]] | None = None
        # What one state's pass leaves as it is when no body turns and nothing is predicted (state_slack's fast
        # path writes only the robot's joints and the bodies' positions).
        self.data.qpos[:] = self._qpos0
        self.data.mocap_quat[:] = self._mocap_quat

    def predict_bodies(self, object_poses: Callable[[Array], Poses], platform_poses: Callable[[Array], Poses]
                       ) -> None:
        """Check against another prediction of the object and the platform from now on (a closed-loop run's
        estimate, closedloop/retarget.py) instead of the scenario's env(t)."""
        self._predicted = (object_poses, platform_poses)
        self._predicted_cache: dict[bytes, tuple[tuple[Array, Array], ...]] = {}

    # ------------------------------------------------------------------ scene at many instants
    def _stack(self, q: Array, t: Array) -> tuple[Array, Array, Array | None]:
        """qpos (n, nq), mocap positions (n, k, 3) and, if an obstacle turns, quaternions (n, k, 4) of the
        states (q (n, nq) rad, t (n,) s)."""
        n = t.shape[0]
        qpos = np.empty((n, self.model.nq))
        qpos[:] = self._qpos0
        qpos[:, self._robot] = q
        p = self._track.positions(t)
        qpos[:, self._plat:self._plat + 3], qpos[:, self._obj:self._obj + 3] = p[:, 0], p[:, 1]
        mpos = p[:, 2:]  # the obstacles in mocap order (checked in __init__)
        mquat = None
        if self._turning:
            turned = self._track.turning_quats(t)
            mquat = np.broadcast_to(self._mocap_quat, (n, len(self._mocap), 4)).copy()
            for j, b in enumerate(self._turning):
                if b == 0:
                    qpos[:, self._plat + 3:self._plat + 7] = turned[:, j]
                elif b == 1:
                    qpos[:, self._obj + 3:self._obj + 7] = turned[:, j]
                else:
                    mquat[:, b - 2] = turned[:, j]
        if self._predicted is not None:
            for (p_b, quat), i in zip(self._predicted_at(t), (self._obj, self._plat), strict=True):
                qpos[:, i:i + 3], qpos[:, i + 3:i + 7] = p_b, quat
        return qpos, mpos, mquat

    def _predicted_at(self, t: Array) -> tuple[tuple[Array, Array], ...]:
        """The predicted object's and platform's positions (n, 3) and quaternions (n, 4) wxyz at t (n,), cached
        by the instants: a posture search checks thousands of postures at the same instant, and converting the
        rotations was most of its time (measured: 7.5 s of 11.6 s over five searches of one closed-loop run)."""
        key = t.tobytes()
        hit = self._predicted_cache.get(key)
        if hit is None:
            assert self._predicted is not None
            hit = tuple((p_b, quat_wxyz_from_rotation(R_b)) for p_b, R_b in (f(t) for f in self._predicted))
            if len(self._predicted_cache) >= PREDICTION_CACHE:
                self._predicted_cache.clear()
            self._predicted_cache[key] = hit
        return hit

    def _passes(self, q: Array, t: Array):  # noqa: ANN202 - a generator of nothing, see below
        """Run the collision pass of each state in turn (q (n, nq) rad, t (n,) s); yields after each one, with
        self.data holding its contacts. Counts one check per state that was run."""
        qpos, mpos, mquat = self._stack(np.atleast_2d(q), np.atleast_1d(t))
        m, d = self.model, self.data
        kinematics, collision = mujoco.mj_kinematics, mujoco.mj_collision
        d_qpos, d_mpos = d.qpos, d.mocap_pos
        has_obstacles = mpos.shape[1] > 0
        if has_obstacles:
            d.mocap_quat[:] = self._mocap_quat
        for i in range(qpos.shape[0]):
            d_qpos[:] = qpos[i]
            if has_obstacles:
                d_mpos[:] = mpos[i]
                if mquat is not None:
                    d.mocap_quat[:] = mquat[i]
            kinematics(m, d)
            collision(m, d)
            self.checks += 1
            yield i

    def _violated(self) -> bool:
        """Whether the state in self.data keeps less than a valid state must."""
        d = self.data
        n = d.ncon
        if not n:
            return False
        dist = d.contact.dist[:n]
        closest = dist.min()
        lo, hi = self._valid_range
        return bool(closest < lo or (closest < hi and self._slack_of(dist, d.contact.geom[:n]).min() < self.keep_m))

    # ------------------------------------------------------------------ queries
    def slacks(self, q: Array, t: Array, *, stop_below: float | None = None, pairs: Array | None = None) -> Array:
        """Slack (n, n_pairs) m of states q (n, nq) rad at t (n,) s: a lower bound on each pair's distance
        minus its clearance (its exact distance, less the tolerance, within the look-ahead; the look-ahead
        itself, or the bounding spheres' gap, beyond). With stop_below (at most keep_m), stops at the first state
        whose smallest slack over all pairs is below it and returns the rows before it (fewer rows than states
        means that one was found). With pairs (indices), only those columns are returned (stop_below still looks
        at every pair).

        The planner calls this for one to a few tens of states at a time, tens of thousands of times per plan, so
        the per-state loop does only what must follow each MuJoCo pass (keep the contacts, the stop test) and the
        rest is done once per call on all states together (measured: 185 us for one state before, bench/README.md)."""
        t = np.atleast_1d(t)
        # A state is surely valid if its closest contact keeps the largest valid distance of any pair, surely
        # not if it keeps less than the smallest; only in between are its contacts' pairs looked up.
        if stop_below is None:  # never stop: no state is below the lowest slack
            lo = hi = stop = -np.inf
        else:
            (lo, hi), stop = self._valid_range, stop_below
        qpos, mpos, mquat = self._stack(np.atleast_2d(q), t)
        # With pairs, the other pairs need only tell whether a state is valid: their margins are cut for the pass,
        # and their columns are not returned (on penetrating states MuJoCo's cylinder distances then come out
        # smaller, never larger, than with the whole margin: safe for the stop test, not to be read as slacks).
        if pairs is None:
            return self._assemble(*self._slacks(qpos, mpos, mquat, stop, lo, hi), pairs)
        margin = self._pair_margin
        j = self._model_pair[pairs]
        margin[:] = self._margin_valid
        margin[j] = self._margin_full[j]
        try:
            return self._assemble(*self._slacks(qpos, mpos, mquat, stop, lo, hi), pairs)
        finally:
            margin[:] = self._margin_full

    def _slacks(self, qpos: Array, mpos: Array, mquat: Array | None, stop: float, lo: float, hi: float
                ) -> tuple[Array | None, list[int], list[float], list[Array]]:
        """The collision passes of `slacks` on the stacked states (qpos, mocap positions and quaternions), with
        the pass's margins set, up to the first state below `stop`: the geom positions (states, ngeom, 3) if a
        pair has a bounding-spheres slack, and per state kept, its number of contacts; all their distances (m)
        and geom pairs.

        The contacts' distances are read as one list per state: its smallest, and the running list of all, are
        then Python's (measured: 0.6 us against 1.3 us for numpy's reduction of 16 distances, and every state
        needs one)."""
        d, m = self.data, self.model
        n = qpos.shape[0]
        counts: list[int] = []
        dists: list[float] = []
        geoms: list[Array] = []
        xpos = np.empty((n, m.ngeom, 3)) if self._spheres[0].size else None
        pair_key, offset, key_weights = self._pair_key, self._offset, self._key_weights
        kinematics, collision, smallest = mujoco.mj_kinematics, mujoco.mj_collision, np.minimum.reduce
        d_qpos, d_mpos, d_mquat = d.qpos, d.mocap_pos, d.mocap_quat
        obstacles = mpos.shape[1] > 0
        if obstacles:
            d_mquat[:] = self._mocap_quat
        ran = n
        for i in range(n):
            d_qpos[:] = qpos[i]
            if obstacles:
                d_mpos[:] = mpos[i]
                if mquat is not None:
                    d_mquat[:] = mquat[i]
            kinematics(m, d)
            collision(m, d)
            if xpos is not None:
                xpos[i] = d.geom_xpos
            con = d.contact  # its arrays hold the pass's contacts (ncon)
            dist = con.dist.tolist()
            if dist:
                closest = min(dist)
                if closest < hi and (closest < lo or smallest(con.dist - offset[pair_key[con.geom @ key_weights]])
                                     < stop):
                    ran = i + 1
                    break
                dists += dist
                geoms.append(con.geom.copy())
            counts.append(len(dist))
        self.checks += ran
        return xpos, counts, dists, geoms

    def _pass_one(self, q: Array, t: float) -> mujoco.MjData:
        """MuJoCo's collision pass of one state (q (nq,) rad, t s), writing only what changes: the robot's joints
        and the scene's bodies (from the prediction, cached per instant, if one is set); the whole stacked
        state when a body turns."""
        d = self.data
        if self._turning:
            qpos, mpos, mquat = self._stack(np.asarray(q, dtype=float)[None], np.array([t]))
            d.qpos[:] = qpos[0]
            if len(self._mocap):
                d.mocap_pos[:] = mpos[0]
                if mquat is not None:
                    d.mocap_quat[:] = mquat[0]
        else:
            p = self._track.positions_at(t)
            d.qpos[self._robot] = q
            d.qpos[self._plat:self._plat + 3], d.qpos[self._obj:self._obj + 3] = p[0], p[1]
            if len(self._mocap):
                d.mocap_pos[:] = p[2:]
            if self._predicted is not None:
                for (p_b, quat), i in zip(self._predicted_at(np.array([t])), (self._obj, self._plat), strict=True):
                    d.qpos[i:i + 3], d.qpos[i + 3:i + 7] = p_b[0], quat[0]
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_collision(self.model, d)
        self.checks += 1
        return d

    def state_slack(self, q: Array, t: float, stop_below: float) -> Array | None:
        """Slack (n_pairs,) m of one state (q (nq,) rad, t s) as `slacks`, or None if its smallest slack is below
        stop_below (at most keep_m, as the planner passes: a state below the smallest valid distance is None).
        The planner's most frequent query (the new end of each motion): it writes only what changes into
        MuJoCo's data and reads the contacts once (2-3x fewer numpy calls than `slacks` on one state)."""
        d = self._pass_one(q, t)
        out = self.far_slack_m.copy()
        sp, a, b, radii = self._spheres
        if sp.size:  # as in `_assemble`
            x = d.geom_xpos
            gap = x.take(a, axis=0) - x.take(b, axis=0)
            sq = gap * gap
            out[sp] = np.maximum(self._far_spheres_m, np.sqrt(sq[:, 0] + sq[:, 1] + sq[:, 2]) - radii)
        con = d.contact  # its arrays hold the pass's contacts (ncon)
        dist = con.dist
        if dist.shape[0]:
            lo, hi = self._valid_range
            closest = min(dist.tolist())  # as in `_slacks`
            if closest < lo:
                return None
            k = self._pair_key[con.geom @ self._key_weights]
            value = dist - self._offset[k]
            if closest < hi and value.min() < stop_below:
                return None
            np.minimum.at(out, k, value)
        return out

    def _assemble(self, xpos: Array | None, counts: list[int], dists: list[float], geoms: list[Array],
                  pairs: Array | None) -> Array:
        """The slacks (states kept, columns) of `slacks` from what `_slacks` kept (the geom positions, per state its
        number of contacts, their distances and geom pairs): every pair's, then only the returned columns (every
        pair, or `pairs`)."""
        n = len(counts)
        n_pairs = self.far_slack_m.shape[0]
        out = np.empty((n, n_pairs))
        out[:] = self.far_slack_m
        if n and xpos is not None:
            # take, and the squares added coordinate by coordinate, are the same arithmetic as fancy indexing and a
            # reduction over the last axis, 2.7x and 1.6x faster on (13 states, 20 pairs) (bench/README.md).
            sp, a, b, radii = self._spheres
            gap = xpos[:n].take(a, axis=1) - xpos[:n].take(b, axis=1)
            sq = gap * gap
            out[:, sp] = np.maximum(self._far_spheres_m, np.sqrt(sq[..., 0] + sq[..., 1] + sq[..., 2]) - radii)
        if dists:
            # A reported contact is closer than its pair's margin, so its slack is below the far slack and the
            # spheres' gap (a lower bound of the same distance): each pair's closest contact is its slack. (On
            # flat indices: minimum.at with a tuple index costs 4x more.)
            k = self._pair_key[np.concatenate(geoms) @ self._key_weights]
            flat = np.repeat(np.arange(0, n * n_pairs, n_pairs), counts) + k
            np.minimum.at(out.ravel(), flat, np.fromiter(dists, float, len(dists)) - self._offset[k])
        return out if pairs is None else out.take(pairs, axis=1)

    def _slack_of(self, dist: Array, geom: Array) -> Array:
        return dist - self._offset[self._pair_of[geom[:, 0], geom[:, 1]]]

    def slack(self, q: Array, t: float) -> Array:
        """Slack (n_pairs,) m of one state (see `slacks`)."""
        return self.slacks(q, np.array([t]))[0]

    def first_collision(self, q: Array, t: Array) -> int:
        """Index of the first state (in the given order) that is not valid, or -1 if all are (q (n, nq) rad,
        t (n,) s): one MuJoCo collision pass per state, up to the first invalid one."""
        for i in self._passes(q, t):
            if self._violated():
                return i
        return -1

    def is_clear(self, q: Array, t: float) -> bool:
        """Whether configuration q (nq,) is valid at time t (s)."""
        self._pass_one(q, float(t))
        return not self._violated()

    def closest_without_object_m(self, q: Array, t: float) -> float:
        """The smallest distance (m) at (q, t) among the checked pairs that do not involve the object (inf if
        none is reported within its margin): the carry check's test, without building `contacts`' messages."""
        d = self._pass_one(q, float(t))
        n = d.ncon
        if not n:
            return float("inf")
        keep = (d.contact.geom[:n] != self._object_geom).all(axis=1)
        return float(d.contact.dist[:n][keep].min()) if keep.any() else float("inf")

    def closest_holding_m(self, q: Array, t: Array, held_geoms: tuple[str, ...]) -> Array:
        """At states q (n, nq) rad, t (n,) s: (n, 2) m, the smallest distance among the checked pairs without the
        object, and the smallest between the object and a robot geom other than held_geoms (the palms that hold
        it); inf where no pair is reported within its margin (the carried-trajectory check,
        contact/arm_feasibility.py). The states are stacked at once (one pass per state)."""
        held = np.array([self.model.geom(g).id for g in held_geoms], dtype=int)
        out = np.full((np.atleast_1d(t).shape[0], 2), np.inf)
        d = self.data
        for i in self._passes(q, t):
            n = d.ncon
            if not n:
                continue
            geom, dist = d.contact.geom[:n], d.contact.dist[:n]
            on_object = (geom == self._object_geom).any(axis=1)
            touching = on_object & ~np.isin(geom, held).any(axis=1)
            if (~on_object).any():
                out[i, 0] = dist[~on_object].min()
            if touching.any():
                out[i, 1] = dist[touching].min()
        return out

    def contacts(self, q: Array, t: float) -> list[Contact]:
        """The checked pairs closer than a valid state keeps at (q, t), closest first (for messages)."""
        for _ in self._passes(q, np.array([t])):
            pass
        d = self.data
        pairs = self.policy.checked
        seen: dict[int, Contact] = {}
        for c in d.contact[: d.ncon]:
            k = int(self._pair_of[c.geom1, c.geom2])
            p = pairs[k]
            keep = p.clearance_m + self.keep_m + self.tolerance_m
            if c.dist < keep and (k not in seen or c.dist < seen[k].distance_m):
                seen[k] = Contact(p.geom_a, p.geom_b, float(c.dist), keep, p.clearance_m)
        return sorted(seen.values(), key=lambda c: c.distance_m - c.margin_m)
