"""Shortcuts and retiming: fewer waypoints where the way is free, kept ones where it is not, times strictly
increasing with the ends fixed, every resulting segment valid, and the acceleration-balanced split."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.precontact.planner import SpaceTimePath
from capturecli.precontact.shortcut import rebalance_times, shortcut
from capturecli.precontact.timing import RestToRestTrajectory
from tests.precontact.helpers import edge_checker, q_init


def _zigzag(q0: np.ndarray, n: int = 7) -> SpaceTimePath:
    """A detour through small wiggles of the left shoulder lift (free space above the arms)."""
    t = np.linspace(0.0, 6.0, n)
    q = np.tile(q0, (n, 1))
    q[:, 1] += 0.15 * np.sin(np.arange(n))
    return SpaceTimePath(t, q)


def test_shortcut_removes_free_detours_and_keeps_the_ends(default_scenario) -> None:
    s = default_scenario
    edges = edge_checker(s)
    q0 = q_init(s)
    path = _zigzag(q0)
    out = shortcut(path, edges, rounds=50, rng=np.random.default_rng(0))
    assert len(out.t_s) == 2
    np.testing.assert_array_equal(out.q_rad[[0, -1]], path.q_rad[[0, -1]])
    np.testing.assert_array_equal(out.t_s[[0, -1]], path.t_s[[0, -1]])


def test_shortcut_keeps_what_the_obstacles_need(obstacle_scenario, planned_obstacles) -> None:
    edges = edge_checker(obstacle_scenario)
    t, q = planned_obstacles.trajectory.t_s, planned_obstacles.trajectory.q_rad
    assert len(t) >= 3 and np.all(np.diff(t) > 0)
    for i in range(len(t) - 1):
        assert edges.motion_valid(q[i], t[i], q[i + 1], t[i + 1])  # each kept segment, limits included
    assert not edges.motion_valid(q[0], t[0], q[-1], t[-1])  # and the direct one is blocked


def _sampled_usage(q_a: np.ndarray, q_b: np.ndarray, t_a: float, t_b: float, v: np.ndarray, a: np.ndarray) -> float:
    """The largest fraction of a limit the segment uses, from samples of its velocity and acceleration."""
    s = RestToRestTrajectory(np.array([t_a, t_b]), np.stack([q_a, q_b])).sample(np.linspace(t_a, t_b, 20_001))
    return float(max(np.max(np.abs(s.qd_rad_s) / v), np.max(np.abs(s.qdd_rad_s2) / a)))


@pytest.mark.parametrize(("move", "span"), [(0.9, 6.0), (0.9, 2.2)])
def test_rebalance_splits_time_by_the_share_of_the_limits(default_scenario, move, span) -> None:
    """A long move of the left pan, then a short way back, its first segment far too fast: retimed so that
    both segments use the same share of the limits (sampled: speed-bound over 6 s, acceleration-bound over
    2.2 s), within them, the ends fixed."""
    s = default_scenario
    edges = edge_checker(s)
    q0 = q_init(s)
    q = np.stack([q0, q0, q0])
    q[1, 0] += move
    q[2, 0] += move - 0.3
    path = SpaceTimePath(np.array([0.0, 0.1 * span, span]), q)
    assert not edges.motion_valid(q[0], 0.0, q[1], 0.1 * span)
    out = rebalance_times(path, edges)
    assert out.t_s[0] == 0.0 and out.t_s[2] == span
    u1 = _sampled_usage(q[0], q[1], 0.0, out.t_s[1], edges.v_max, edges.a_max)
    u2 = _sampled_usage(q[1], q[2], out.t_s[1], span, edges.v_max, edges.a_max)
    assert u1 == pytest.approx(u2, rel=1e-4) and u1 <= 1.0
    assert edges.motion_valid(q[0], 0.0, q[1], out.t_s[1]) and edges.motion_valid(q[1], out.t_s[1], q[2], span)


def test_rebalance_leaves_a_path_within_the_limits_alone(default_scenario) -> None:
    s = default_scenario
    edges = edge_checker(s)
    q0 = q_init(s)
    q = np.stack([q0, q0 + 0.1, q0])
    path = SpaceTimePath(np.array([0.0, 1.0, 6.0]), q)  # slow enough, though not balanced
    assert np.array_equal(rebalance_times(path, edges).t_s, path.t_s)
