"""Motion checks: forward in time, within limits, dense enough that nothing is skipped (a thin obstacle
between coarse checks is found; motions that pass keep every pair's clearance at every instant, measured
densely with coal, with fast obstacles too), sparse where nothing is near (local in space and in time), both
ends checked, and nothing after the deadline."""

from __future__ import annotations

import time

import mujoco
import numpy as np
import pytest

from capturecli.interpolation import quintic_blend
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.recheck import CoalScene
from capturecli.precontact.timing import PEAK_ACCELERATION_FACTOR, PEAK_SPEED_FACTOR
from capturecli.robot.scene import set_robot
from tests.precontact.helpers import edge_checker, q_init, with_obstacles

RNG = np.random.default_rng(13)
# A 0.1 m sphere crossing in front of the arms at 1.3 m/s between t = 2 s and 4.5 s.
FAST = {"name": "fast", "shape": {"kind": "sphere", "radius_m": 0.1}, "motion": {"type": "waypoints", "waypoints": [
    {"t_s": 0.0, "position_m": [-1.6, 0.3, 1.05]}, {"t_s": 2.0, "position_m": [-1.6, 0.3, 1.05]},
    {"t_s": 4.5, "position_m": [1.6, 0.3, 1.05]}]}}


def test_time_must_go_forward_and_joints_stay_within_limits(default_scenario) -> None:
    edges = edge_checker(default_scenario)
    q0 = q_init(default_scenario)
    dq = np.zeros(12)
    dq[0] = 0.5
    assert edges.motion_valid(q0, 1.0, q0 + dq, 3.0)
    assert not edges.motion_valid(q0, 3.0, q0 + dq, 1.0)  # backwards in time
    assert not edges.motion_valid(q0, 1.0, q0, 1.0)  # no time to move
    v, a = edges.v_max[0], edges.a_max[0]
    dt_avg = 0.5 / v  # raw edges: the average speed limit
    dt_v = PEAK_SPEED_FACTOR * 0.5 / v  # the quintic's peak speed at the limit
    dt_a = np.sqrt(PEAK_ACCELERATION_FACTOR * 0.5 / a)  # its peak acceleration at the limit (> dt_v)
    assert dt_a > dt_v > dt_avg
    assert not edges.motion_valid(q0, 0.0, q0 + dq, 0.99 * dt_avg, raw=True)
    assert edges.motion_valid(q0, 0.0, q0 + dq, 1.01 * dt_avg, raw=True)
    assert not edges.motion_valid(q0, 0.0, q0 + dq, 0.99 * dt_a)
    assert edges.motion_valid(q0, 0.0, q0 + dq, 1.01 * dt_a)
    c = edges.counters
    assert (c.backward_in_time, c.beyond_limits, c.in_collision) == (2, 2, 0)


def test_a_thin_obstacle_between_coarse_checks_is_found(default_scenario) -> None:
    s = default_scenario
    q0 = q_init(s)
    qa, qb = q0.copy(), q0.copy()
    qa[1] -= 0.4  # the left arm swings over its shoulder-lift joint, 0.8 rad in 2 s: the wrist travels 0.7 m
    qb[1] += 0.4
    # A 1 cm sphere where the left wrist passes 30 % of the way: the ends and the checks at tau = 1/2, 1/4
    # all miss it, so a coarse check would accept the motion.
    probe = SceneChecker(s)
    d = probe.scene.new_data()
    set_robot(probe.scene, d, qa + 0.3 * (qb - qa))
    mujoco.mj_kinematics(probe.model, d)
    p = d.geom_xpos[probe.model.geom("left_wrist_1_link_c0").id].tolist()
    s2 = with_obstacles(s, {"name": "pin", "shape": {"kind": "sphere", "radius_m": 0.01},
                            "motion": {"type": "static", "pose": {"position_m": p}}})
    edges = edge_checker(s2)
    tau = np.array([0.0, 1.0, 0.5, 0.25])
    coarse = qa + quintic_blend(tau)[:, None] * (qb - qa)
    assert edges.checker.first_collision(coarse, 2.0 * tau) < 0
    assert not edges.motion_valid(qa, 0.0, qb, 2.0)
    assert edges.counters.in_collision == 1


@pytest.mark.parametrize(("case", "seed"), [("obstacles", 0), ("obstacles", 1), ("fast", 2)])
def test_accepted_motions_keep_the_clearance_at_every_instant(obstacle_scenario, default_scenario, case,
                                                              seed) -> None:
    s = obstacle_scenario if case == "obstacles" else with_obstacles(default_scenario, FAST)
    edges = edge_checker(s)
    coal_scene = CoalScene(s, edges.checker.policy)
    need = np.array([p.clearance_m for p in edges.checker.policy.checked])
    rng = np.random.default_rng(seed)
    q0 = q_init(s)
    accepted = close = 0
    while accepted < 15:
        qa = q0 + rng.normal(scale=1.0, size=12)
        qb = qa + rng.normal(scale=0.25, size=12)
        ta = rng.uniform(0.0, 8.0) if case == "obstacles" else rng.uniform(1.5, 4.0)
        tb = ta + rng.uniform(1.0, 2.0)
        if not edges.motion_valid(qa, ta, qb, tb):
            continue
        accepted += 1
        tau = np.linspace(0.0, 1.0, 101)
        slack = min(np.min(coal_scene.pair_distances(qa + quintic_blend(x) * (qb - qa), ta + x * (tb - ta)) - need)
                    for x in tau)
        assert slack >= -1e-6, "a checked motion came closer than the required clearance"
        close += slack < 0.02
    assert close >= 3  # some of them pass close to something


def test_checks_are_sparse_where_nothing_is_near_in_space_or_time(default_scenario) -> None:
    """The same motion, checked against a scene with a fast obstacle: while the obstacle is far away in time
    (it waits until t = 2 s at x = -1.6 m) it costs nothing extra; while it crosses, the motion is checked more
    densely, but still far less densely than the edge resolution would ask for."""
    s = with_obstacles(default_scenario, FAST)
    q0 = q_init(default_scenario)
    dq = np.zeros(12)
    dq[[1, 7]] = 0.3  # both shoulders lift a little: the arms stay far from everything
    plain, fast = edge_checker(default_scenario), edge_checker(s)
    counts = {}
    for name, edges, t0 in (("plain", plain, 0.2), ("before", fast, 0.2), ("crossing", fast, 2.5)):
        c0 = edges.checker.checks
        assert edges.motion_valid(q0, t0, q0 + dq, t0 + 1.5)
        counts[name] = edges.checker.checks - c0
    assert counts["before"] == counts["plain"] <= 6
    assert counts["crossing"] > counts["before"]
    travel = 1.3 * 1.5 + float(np.abs(dq) @ plain.lever_arms_T.max(axis=1))  # the sphere's and a palm's (m)
    assert counts["crossing"] < 0.25 * travel / s.precontact.edge_resolution_m


def test_both_ends_are_checked(default_scenario) -> None:
    s = with_obstacles(default_scenario, {"name": "box", "shape": {"kind": "box", "size_m": [0.3, 0.3, 0.3]},
                                          "motion": {"type": "static", "pose": {"position_m": [0.45, 0.1, 1.5]}}})
    edges = edge_checker(s)
    q0, q1 = q_init(s), q_init(s)
    q0[7] -= 0.6  # the right arm leans back, clear of the box over its head; upright, it is inside it
    assert edges.state_valid(q0, 0.0) and not edges.state_valid(q1, 1.0)
    assert not edges.motion_valid(q0, 0.0, q1, 1.0) and not edges.motion_valid(q1, 0.0, q0, 1.0)


def test_nothing_is_checked_after_the_deadline(default_scenario) -> None:
    edges = edge_checker(default_scenario)
    q0 = q_init(default_scenario)
    edges.deadline = time.perf_counter() - 1.0
    c0 = edges.checker.checks
    assert not edges.motion_valid(q0, 0.0, q0 + 0.1, 2.0) and not edges.state_valid(q0, 0.0)
    assert edges.expired and edges.checker.checks == c0
