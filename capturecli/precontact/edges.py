"""Checking one motion (q_a, t_a) -> (q_b, t_b) of the planner: forward in time, within the joint limits, and
keeping every pair's clearance at every instant under the time law (timing.py). Distance-based: how densely
a stretch of the motion is checked follows from how far its checked ends are from what is near them.

Every checked state s gives, for each pair p, a slack s_p: a lower bound on the pair's distance minus its
clearance (collision.py). Over a stretch [tau_0, tau_1] of the motion, pair p's distance changes by at most
need_p = L_p . travel(tau_0, tau_1) + v_p (t_1 - t_0): the robot's part from the pair's lever arms and each
joint's travel under the time law (resolution.py), the scene's from the speed bound of the pair's body in the
motion's time window (scene_speeds.py). If need_p <= s_p(tau_0) + s_p(tau_1) for every pair, the stretch is
safe: at any instant between, the distance travelled from one end or the other is within that end's slack
(the two parts add up to need_p), so the pair keeps its clearance. Otherwise the stretch is cut into as many
equal parts as the slacks of its ends ask for, and the new states are checked. Stretches are refined level
by level (all the open stretches of one level at once, coarse to fine), so a blocked motion is usually
rejected after a few coarse checks; a pair safe on every open stretch is safe throughout and is dropped.

A state is valid only if every slack is at least `keep_m` (half the edge resolution), so a stretch whose need
is within the resolution is always safe: the refinement stops there at the latest, and a motion is never
checked more densely than at the resolution. Far from everything, one check vouches for a long stretch.
Both ends of every motion are checked (the planner's states are checked lazily, by the first motion that
reaches them: most motions end at a new state, so it is checked first, alone) and their slacks cached (tree
states start and end many motions).
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from capturecli.precontact.arrival_law import ArrivalSegment
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.timing import REST_TO_REST, TimeLaw
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

MAX_LEVELS = 40  # refinement depth guard (2^-40 of a motion); reached only if keep_m were 0
MAX_PIECES = 64  # most parts one stretch is split into at once
SPLIT_FACTOR = 1.5  # parts per stretch: this times what its ends' slacks ask for (fewer levels, a few more checks)


def _bisection_ranks(n: int) -> Array:
    """rank[k] for k = 0 .. n: the order in which bisecting 0 .. n visits the interior index k (coarse to
    fine; the ends get n)."""
    rank = np.full(n + 1, n)
    queue, r = [(0, n)], 0
    while queue:
        a, b = queue.pop(0)
        if b - a < 2:
            continue
        m = (a + b) // 2
        rank[m], r = r, r + 1
        queue += [(a, m), (m, b)]
    return rank


_RANK = np.full((MAX_PIECES + 1, MAX_PIECES + 1), MAX_PIECES)  # _RANK[n, k]: for a stretch cut into n parts
for _n in range(1, MAX_PIECES + 1):
    _RANK[_n, : _n + 1] = _bisection_ranks(_n)
_FRACTIONS = [np.arange(1, n) / n if n else np.zeros(0) for n in range(MAX_PIECES + 1)]  # interior points
_ORDER = [np.argsort(_RANK[n, 1:n], kind="stable") if n else np.zeros(0, dtype=int) for n in range(MAX_PIECES + 1)]
CACHE_STATES = 50_000  # endpoint slacks kept (oldest dropped first)
_ZERO, _ONE = np.zeros(1), np.ones(1)  # a whole motion's ends (u and b); never written to
_largest, _any_row = np.maximum.reduce, np.logical_or.reduce  # the ufuncs' own reductions (no wrapper calls)


class EdgeCounters(NamedTuple):
    """How many motions were checked, and how many were refused for each reason."""

    motions: int
    backward_in_time: int
    beyond_limits: int
    in_collision: int


class EdgeChecker:
    """Directed motion checks for the planner and the shortcutter. After `deadline` (time.perf_counter()
    seconds) every check fails at once and `expired` is set, so that no caller runs past its time."""

    def __init__(self, checker: SceneChecker, v_max_rad_s: Array, a_max_rad_s2: Array, *,
                 law: TimeLaw = REST_TO_REST) -> None:
        if checker.keep_m <= 0.0:
            raise ValueError("motion checks need states that keep a positive slack (keep_m > 0)")
        self.checker = checker
        self.v_max = np.asarray(v_max_rad_s, dtype=float)
        self.a_max = np.asarray(a_max_rad_s2, dtype=float)
        self.lever_arms_T = np.ascontiguousarray(checker.lever_arms_m.T)  # (nq, n_pairs) m/rad
        self.speeds = checker.speeds
        self.pair_body = checker.pair_body
        self._pair_speeds = checker.speeds.for_pairs(checker.pair_body)
        self.law = law
        self.keep_m = checker.keep_m
        self.deadline = np.inf
        self.expired = False
        self.tally = [0, 0, 0, 0]  # the counters (EdgeCounters' order), updated in place
        self._cache: dict[tuple[bytes, float], Array] = {}

    @property
    def counters(self) -> EdgeCounters:
        return EdgeCounters(*self.tally)

    def _remember(self, q: Array, t: float, s: Array) -> None:
        if len(self._cache) >= CACHE_STATES:
            del self._cache[next(iter(self._cache))]
        self._cache[(q.tobytes(), float(t))] = s

    def state_slack(self, q: Array, t: float) -> Array | None:
        """The slack (n_pairs,) m of a state, or None if the state is not valid (cached when valid)."""
        q = np.asarray(q, dtype=float)
        hit = self._cache.get((q.tobytes(), float(t)))
        if hit is not None:
            return hit
        s = self.checker.state_slack(q, float(t), self.keep_m)
        if s is not None:
            self._remember(q, t, s)
        return s

    def state_valid(self, q: Array, t: float) -> bool:
        """Whether (q, t) keeps every pair's clearance plus keep_m."""
        return not self.out_of_time() and self.state_slack(q, t) is not None

    def out_of_time(self) -> bool:
        """Whether the deadline has passed (and from then on every check fails)."""
        if not self.expired and time.perf_counter() > self.deadline:
            self.expired = True
        return self.expired

    def motion_valid(self, q_a: Array, t_a: float, q_b: Array, t_b: float, *, raw: bool = False) -> bool:
        """Whether the robot may move from q_a at t_a to q_b at t_b under the time law (both ends included).

        raw=True (the planner's raw edges) holds the motion only to the joints' average speed limit, as a
        linear law would be: each raw edge stops at its ends, which shortcutting and retiming remove, and
        every segment of the final trajectory is held to the time law's speed and acceleration limits.
        The collision check is the same either way: under the time law, between exactly these times."""
        c = self.tally
        c[0] += 1
        if self.out_of_time():
            return False
        dt = t_b - t_a
        if dt <= 0.0:
            c[1] += 1
            return False
        q_a, q_b = np.asarray(q_a, dtype=float), np.asarray(q_b, dtype=float)
        if not (np.all(np.abs(q_b - q_a) <= self.v_max * dt) if raw
                else self.law.within_limits(q_a, t_a, q_b, t_b, self.v_max, self.a_max)):
            c[2] += 1
            return False
        if not self._clear(q_a, t_a, q_b, t_b):
            c[3] += 1
            return False
        return True

    def arrival_valid(self, segment: ArrivalSegment) -> bool:
        """Whether the moving arrival's segment (arrival_law.py) stays within the joint speed and acceleration
        limits (exactly) and keeps every clearance at every instant (the refinement below, with the segment's
        travel bound)."""
        self.tally[0] += 1
        if self.out_of_time():
            return False
        if segment.dt_s <= 0.0:
            self.tally[1] += 1
            return False
        if segment.usage(self.v_max, self.a_max) > 1.0:
            self.tally[2] += 1
            return False
        if not self._clear(segment.q_a_rad, segment.t_a_s, segment.q_b_rad, segment.t_b_s, segment):
            self.tally[3] += 1
            return False
        return True

    def _clear(self, q_a: Array, t_a: float, q_b: Array, t_b: float, segment: ArrivalSegment | None = None
               ) -> bool:
        """The distance-based refinement of the module docstring. Under a straight-line law with progress b
        (timing.py), pair p's distance changes over a stretch [u_0, u_1] by at most
        need_p = (b(u_1) - b(u_0)) reach_p + (u_1 - u_0) scene_p, reach_p = |q_b - q_a| . L_p the robot's part
        over the whole motion and scene_p = v_p (t_b - t_a) the scene's. Written for few numpy calls per level:
        the planner makes thousands of these checks per plan, each with one to a few states. With a `segment`
        (the moving arrival, which leaves the straight line) its bound_progress and travel_rad take the places of
        b and |q_b - q_a|, and its states are its own positions."""
        keep, dt = self.keep_m, t_b - t_a
        s_b = self.state_slack(q_b, t_b)  # the new state of a tree's extension first: most motions end there
        s_a = self.state_slack(q_a, t_a) if s_b is not None else None
        if s_a is None:
            return False
        dq = q_b - q_a
        reach = (np.abs(dq) if segment is None else segment.travel_rad) @ self.lever_arms_T  # (n_pairs,) m
        scene = dt * self._pair_speeds.window_m_s(t_a, t_b)  # (n_pairs,) m
        progress = self.law.progress if segment is None else segment.bound_progress
        b_end = _ONE if segment is None else progress(_ONE)
        # The whole motion first, on vectors: (b(1) - b(0)) reach + (1 - 0) scene against the ends' slacks. Most
        # motions end here or after one split, and written for few numpy calls (the planner makes thousands).
        ratio = (b_end[0] * reach + scene) / (s_a + s_b)
        worst = float(_largest(ratio))
        if worst <= 1.0:
            return True
        pairs = np.flatnonzero(ratio > 1.0)  # the pairs not yet known to be safe (the others are, throughout)
        reach, scene = reach.take(pairs), scene.take(pairs)
        # Cut the motion into as many equal parts as its ends' slacks ask for (at least two: worst > 1).
        k = min(math.ceil(SPLIT_FACTOR * worst), MAX_PIECES)
        order = _ORDER[k]
        um = _FRACTIONS[k]
        bm = progress(um)
        sm = self._new_slacks(q_a, t_a, dq, dt, um, bm, order, segment, pairs, keep)
        if sm is None:
            return False
        # The open stretches (their ends as fractions u of the motion's time, the progress b and the slacks
        # there), pairwise between the nodes 0, um..., 1.
        u0, u1 = np.concatenate((_ZERO, um)), np.concatenate((um, _ONE))
        b0, b1 = np.concatenate((_ZERO, bm)), np.concatenate((bm, b_end))
        s0, s1 = np.concatenate((s_a.take(pairs)[None, :], sm)), np.concatenate((sm, s_b.take(pairs)[None, :]))
        for _ in range(MAX_LEVELS):
            ratio = (np.multiply.outer(b1 - b0, reach) + np.multiply.outer(u1 - u0, scene)) / (s0 + s1)
            unsafe = _any_row(ratio > 1.0)  # > 1: not yet known to be safe on that stretch
            if not unsafe.any():
                return True
            if not unsafe.all():
                pairs, reach, scene = pairs[unsafe], reach[unsafe], scene[unsafe]
                ratio, s0, s1 = ratio[:, unsafe], s0[:, unsafe], s1[:, unsafe]
            worst_of = _largest(ratio, axis=1)
            # Cut each open stretch into as many equal parts as its ends' slacks ask for, and check the new
            # points coarse to fine.
            open_ = worst_of > 1.0
            n = np.minimum(np.maximum(np.ceil(SPLIT_FACTOR * worst_of[open_]), 1.0), MAX_PIECES).astype(int)
            u0, u1, b0, b1, s0, s1 = u0[open_], u1[open_], b0[open_], b1[open_], s0[open_], s1[open_]
            owner = np.repeat(np.arange(len(n)), n - 1)
            j = np.arange(len(owner)) - np.repeat(np.cumsum(n - 1) - (n - 1), n - 1) + 1
            um = u0[owner] + (u1 - u0)[owner] * j / n[owner]
            order = np.lexsort((owner, _RANK[n[owner], j]))
            bm = progress(um)
            sm = self._new_slacks(q_a, t_a, dq, dt, um, bm, order, segment, pairs, keep)
            if sm is None:
                return False
            # The new stretches: the nodes of each open one (its ends and new points) in order, pairwise.
            base = np.cumsum(n + 1) - (n + 1)
            last = base + n
            inner = base[owner] + j
            size = last[-1] + 1
            nodes = []
            for end0, end1, mid, shape in ((u0, u1, um, size), (b0, b1, bm, size), (s0, s1, sm, (size, len(pairs)))):
                x = np.empty(shape)
                x[base], x[last], x[inner] = end0, end1, mid
                nodes.append(x)
            left = np.ones(size, dtype=bool)
            left[last] = False
            left = np.flatnonzero(left)
            (nu, nb, ns) = nodes
            u0, u1, b0, b1, s0, s1 = nu[left], nu[left + 1], nb[left], nb[left + 1], ns[left], ns[left + 1]
        return False  # pragma: no cover - the depth guard (see MAX_LEVELS)

    def _new_slacks(self, q_a: Array, t_a: float, dq: Array, dt: float, um: Array, bm: Array, order: Array,
                    segment: ArrivalSegment | None, pairs: Array, keep: float) -> Array | None:
        """Check the new points (fractions um of the motion's time, progress bm there) in `order`: their slacks
        (len(um), len(pairs)) in um's order, or None at the first one that is not valid."""
        b_check = bm[order]
        states = q_a + np.multiply.outer(b_check, dq) if segment is None else segment.positions(um[order])
        got = self.checker.slacks(states, t_a + um[order] * dt, stop_below=keep, pairs=pairs)
        if len(got) < len(order):
            return None  # a state that is not valid (slacks stops there)
        sm = np.empty((len(um), len(pairs)))
        sm[order] = got
        return sm


def scenario_edge_checker(s: Scenario, checker: SceneChecker) -> EdgeChecker:
    """The motion checks of scenario `s`: both arms' joint limits times `precontact.speed_scale`, and the
    checker's pair lever arms and scene speed bounds."""
    lim, scale = checker.arms.limits, s.precontact.speed_scale
    return EdgeChecker(checker, lim.velocity_max_rad_s * scale, lim.acceleration_max_rad_s2 * scale)
