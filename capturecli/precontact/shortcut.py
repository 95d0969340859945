"""Post-processing of a space-time path: fewer waypoints, and waypoint times that spread the effort.

Every operation keeps the waypoint times strictly increasing and accepts a change only if each new or
changed segment passes `EdgeChecker.motion_valid` with the acceleration limit (the rest-to-rest quintic
law of timing.py, checked densely against env(t)), so the result is exactly what was checked.

- `shortcut`: a greedy pass (from each kept waypoint, jump to the latest waypoint it reaches directly),
  then random attempts to join two waypoints (seeded).
- `rebalance_times`: move the time of each waypoint next to a segment that breaks a joint limit so that its
  two segments use the same share of the speed and acceleration limits (the time law's `usage`), falling
  back to smaller moves when the balanced one collides; only paths that break a limit after shortcutting
  are retimed (plan.py).
"""

from __future__ import annotations

import numpy as np

from capturecli.precontact.edges import EdgeChecker
from capturecli.precontact.planner import SpaceTimePath

BISECTIONS = 40  # of the balanced time: 2^-40 of the span


def shortcut(path: SpaceTimePath, edges: EdgeChecker, rounds: int, rng: np.random.Generator) -> SpaceTimePath:
    """Drop waypoints the arms can skip (see the module docstring)."""
    t, q = path.t_s, path.q_rad
    tried: set[tuple[int, int]] = set()  # waypoint pairs already found not to join (the check is deterministic)

    def joins(i: int, j: int) -> bool:
        if (i, j) in tried:
            return False
        ok = edges.motion_valid(q[i], t[i], q[j], t[j])
        if not ok:
            tried.add((i, j))
        return ok

    keep = [0]
    i, m = 0, len(t)
    while i < m - 1:
        j = m - 1
        while j > i + 1 and not joins(i, j):
            j -= 1
        keep.append(j)
        i = j
    idx = keep
    for _ in range(rounds):
        if len(idx) < 3:
            break
        a, b = sorted(rng.choice(len(idx), size=2, replace=False))
        if b - a < 2:
            continue
        if joins(idx[a], idx[b]):
            idx = idx[: a + 1] + idx[b:]
    return SpaceTimePath(t[idx], q[idx])


def _balanced_time(edges: EdgeChecker, q_prev: np.ndarray, t_prev: float, q: np.ndarray, q_next: np.ndarray,
                   t_next: float) -> float:
    """The time of the middle waypoint that makes its two segments use the same share of the joint limits
    (the usage of the first falls and of the second rises as the waypoint moves later: bisection)."""
    law, v, a = edges.law, edges.v_max, edges.a_max
    lo, hi = t_prev, t_next
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        if law.usage(q_prev, t_prev, q, mid, v, a) > law.usage(q, mid, q_next, t_next, v, a):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def rebalance_times(path: SpaceTimePath, edges: EdgeChecker, sweeps: int = 3) -> SpaceTimePath:
    """Move the times of the waypoints next to a segment that breaks a joint limit towards the limit-balanced
    split, until no segment breaks one (see the module docstring)."""
    t, q = path.t_s.copy(), path.q_rad
    law, v, a = edges.law, edges.v_max, edges.a_max
    for _ in range(sweeps):
        over = [law.usage(q[i], t[i], q[i + 1], t[i + 1], v, a) > 1.0 for i in range(len(t) - 1)]
        if not any(over):
            break
        moved = False
        for i in range(1, len(t) - 1):
            if not (over[i - 1] or over[i]):
                continue
            t_best = _balanced_time(edges, q[i - 1], t[i - 1], q[i], q[i + 1], t[i + 1])
            span = t[i + 1] - t[i - 1]
            for w in (1.0, 0.5, 0.25):
                t_new = t[i] + w * (t_best - t[i])
                if abs(t_new - t[i]) < 1e-6 * span:
                    break
                if (edges.motion_valid(q[i - 1], t[i - 1], q[i], t_new)
                        and edges.motion_valid(q[i], t_new, q[i + 1], t[i + 1])):
                    t[i], moved = t_new, True
                    over[i - 1] = over[i] = False
                    break
        if not moved:
            break
    return SpaceTimePath(t, q)
