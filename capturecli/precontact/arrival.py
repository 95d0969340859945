"""Whether the arms can still arrive in time: a proof that no motion within the joint limits reaches the
pre-contact posture q_T at rest at T, when something blocks q_T shortly before T.

A motion that arrives at q_T at rest at T with |qd_j| <= v_j and |qdd_j| <= a_j is, at T - tau, within
delta_j(tau) of q_T in every joint: a_j tau^2 / 2 while tau <= v_j / a_j, then v_j tau - v_j^2 / (2 a_j)
(`reach_box_rad`). So if, at some instant t_b, every configuration of that box around q_T breaks some pair's
clearance, no motion arrives in time, whatever the planner and however long it runs.

The box is proven blocked by splitting it: a sub-box with centre c and half-widths h is blocked if some pair p
has d_p(c, t_b) + L_p . h < clearance_p, with the pair lever arms L of resolution.py (a pair's distance
changes by at most L_p . |dq|) and d_p an upper bound on the true distance (the checker's distance plus its
tolerance; where the checker reports an overlap, its depth is at most the true one: measured against coal).
A sub-box whose centre keeps every clearance ends the attempt (that configuration may arrive), as does the
budget of sub-boxes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.precontact.collision import SceneChecker

SCAN_WINDOW_S = 1.0  # how far before T the blocked instants are looked for
SCAN_STEP_S = 0.01
BOX_BUDGET = 2000  # sub-boxes of the first proof attempt (halved for each later one)
MAX_ATTEMPTS = 8  # blocked instants tried


class ArrivalBlocked(NamedTuple):
    """A proof that q_T cannot be reached in time: at t_blocked_s every configuration within box_rad (nq,)
    of q_T (the arrival box of the remaining T - t_blocked_s) breaks a clearance; geom_a, geom_b block q_T
    itself then, `distance_m` apart (< 0: overlapping); `boxes` sub-boxes were proven."""

    t_blocked_s: float
    window_s: float
    box_rad: Array
    geom_a: str
    geom_b: str
    distance_m: float
    boxes: int


def reach_box_rad(tau_s: float, v_max_rad_s: Array, a_max_rad_s2: Array) -> Array:
    """delta (nq,) rad: the farthest each joint can be from where it arrives at rest tau_s later."""
    v, a = np.asarray(v_max_rad_s, dtype=float), np.asarray(a_max_rad_s2, dtype=float)
    return np.where(tau_s <= v / a, 0.5 * a * tau_s**2, v * tau_s - v**2 / (2.0 * a))


def rest_to_rest_reach_rad(tau_s: float, v_max_rad_s: Array, a_max_rad_s2: Array) -> Array:
    """(nq,) rad: the farthest each joint can move from rest to rest in tau_s with |qd| <= v, |qdd| <= a (bang-bang:
    a tau^2 / 4 while tau <= 2 v / a, then v tau - v^2 / a). Any time law does at most this."""
    return 2.0 * reach_box_rad(max(float(tau_s), 0.0) / 2.0, v_max_rad_s, a_max_rad_s2)  # accelerate, then mirror


def _bounds(checker: SceneChecker, q: Array, t: float) -> tuple[Array, Array]:
    """Lower and upper bounds (n_pairs,) m on each pair's true distance minus its clearance at (q, t); the
    upper one is +inf for pairs the checker did not report (they are at least the look-ahead away)."""
    s = checker.slack(q, t)
    far = s >= checker.far_slack_m
    return s, np.where(far, np.inf, s + 2.0 * checker.tolerance_m)


def box_blocked(checker: SceneChecker, lever_T: Array, q_c: Array, half_rad: Array, t_s: float,
                budget: int = BOX_BUDGET) -> int:
    """Whether every configuration in the box q_c +- half_rad breaks a clearance at t_s: the number of
    sub-boxes of the proof, or 0 if none was found within the budget. lever_T: (nq, n_pairs) m/rad."""
    stack = [(np.asarray(q_c, dtype=float), np.asarray(half_rad, dtype=float))]
    proven = 0
    while stack:
        if proven + len(stack) > budget:
            return 0
        c, h = stack.pop()
        s, u = _bounds(checker, c, t_s)
        if np.all(s >= 0.0):
            return 0  # the centre keeps every clearance: it may arrive
        spread = h @ lever_T
        if np.any(u + spread < 0.0):
            proven += 1
            continue
        p = int(np.argmin(u + spread))
        j = int(np.argmax(h * lever_T[:, p]))
        if h[j] * lever_T[j, p] <= 0.0:
            return 0  # the closest pair does not depend on any joint left to split
        h2 = h.copy()
        h2[j] *= 0.5
        for sign in (-1.0, 1.0):
            c2 = c.copy()
            c2[j] += sign * h2[j]
            stack.append((c2, h2))
    return proven


def blocked_arrival(checker: SceneChecker, lever_T: Array, q_T: Array, T_s: float, v_max_rad_s: Array,
                    a_max_rad_s2: Array, lower_rad: Array, upper_rad: Array) -> ArrivalBlocked | None:
    """A proof that no motion within the limits arrives at q_T at rest at T_s, or None if none was found.

    Looks for the instants within SCAN_WINDOW_S before T at which q_T itself breaks a clearance (SCAN_STEP_S
    apart), and tries to prove the arrival box of the time left blocked at the latest few of them."""
    t = T_s - SCAN_STEP_S * np.arange(1, int(round(SCAN_WINDOW_S / SCAN_STEP_S)) + 1)
    t = t[t >= 0.0]
    if not len(t):
        return None
    slack = checker.slacks(np.tile(q_T, (len(t), 1)), t)
    blocked = np.flatnonzero(slack.min(axis=1) + 2.0 * checker.tolerance_m < 0.0)
    budget = BOX_BUDGET
    for i in blocked[:MAX_ATTEMPTS]:  # the latest blocked instants first: the smallest arrival boxes
        t_b = float(t[i])
        delta = reach_box_rad(T_s - t_b, v_max_rad_s, a_max_rad_s2)
        lo, hi = np.maximum(q_T - delta, lower_rad), np.minimum(q_T + delta, upper_rad)
        boxes = box_blocked(checker, lever_T, 0.5 * (lo + hi), 0.5 * (hi - lo), t_b, budget)
        if boxes:
            k = int(np.argmin(slack[i]))
            pair = checker.policy.checked[k]
            distance = float(slack[i, k] + checker.clearance_m[k] + checker.tolerance_m)
            return ArrivalBlocked(t_b, T_s - t_b, delta, pair.geom_a, pair.geom_b, distance, boxes)
        budget //= 2
    return None
