"""The arrival proof: the reach box of a motion that arrives at rest (against the bang-bang motion, the
fastest there is), a proof found where the pre-contact posture is blocked until 0.1 s before T (and the stage
says "impossible" at once, with no timeout advice), and none where a configuration in the box is free."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.errors import Infeasible
from capturecli.precontact.arrival import blocked_arrival, box_blocked, reach_box_rad, rest_to_rest_reach_rad
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.edges import scenario_edge_checker
from capturecli.precontact.plan import plan_precontact
from capturecli.precontact.postures import precontact_posture
from capturecli.robot.model import load_dual_arm
from capturecli.scenario import load_scenario
from tests.helpers import SCENARIOS

LATE = SCENARIOS / "obstacles_late_opening.yaml"


def _bang_bang_reach(tau: float, v: float, a: float) -> float:
    """How far a joint gets from where it must arrive at rest tau later: simulated backwards in time at full
    acceleration, then at full speed (the motion that gets farthest), by explicit integration."""
    dt, x, xd = 1e-5, 0.0, 0.0
    for _ in range(int(round(tau / dt))):
        xd = min(v, xd + a * dt)
        x += xd * dt
    return x


@pytest.mark.parametrize("tau", [0.05, 0.3, 0.8, 2.0])
def test_reach_box_is_the_bang_bang_reach(tau) -> None:
    v, a = np.array([3.15, 3.2]), np.array([4.0, 6.0])
    box = reach_box_rad(tau, v, a)
    for j in range(2):
        assert box[j] == pytest.approx(_bang_bang_reach(tau, v[j], a[j]), abs=1e-4)


def _rest_to_rest_reach(tau: float, v: float, a: float) -> float:
    """How far a joint gets from rest to rest in tau: full acceleration (capped at v) for the first half and, by
    symmetry, full deceleration for the second, by explicit integration of the first half."""
    return 2.0 * _bang_bang_reach(tau / 2.0, v, a)


@pytest.mark.parametrize("tau", [0.05, 0.3, 0.8, 1.6, 3.0])
def test_rest_to_rest_reach_is_the_bang_bang_distance(tau) -> None:
    v, a = np.array([3.15, 3.2]), np.array([4.0, 6.0])
    reach = rest_to_rest_reach_rad(tau, v, a)
    for j in range(2):
        assert reach[j] == pytest.approx(_rest_to_rest_reach(tau, v[j], a[j]), abs=2e-4)


def test_a_posture_out_of_time_is_refused_at_once_naming_the_joint() -> None:
    """0.1 s of pre-contact cannot take the arms to the V-A posture: exit 3 before any planning, no timeout advice."""
    s = load_scenario(SCENARIOS / "paper_va_5kg.yaml")
    short = s.model_copy(update={"phases": s.phases.model_copy(update={"precontact_end_s": 0.1})})
    with pytest.raises(Infeasible) as e:
        plan_precontact(short, timeout_s=30.0)
    msg = e.value.message
    assert msg.startswith("impossible within the joint limits: joint ") and " must move " in msg
    assert "of the right arm (right_wrist_2)" in msg  # the joint, by its place and name
    assert "No planner and no --timeout can change this" in msg and "phases.precontact_end_s" in msg


@pytest.fixture(scope="module")
def late():
    s = load_scenario(LATE)
    checker = SceneChecker(s)
    posture = precontact_posture(s, load_dual_arm(s.robot), checker)
    return s, checker, scenario_edge_checker(s, checker), posture.q_rad


def _limits(s):
    return np.tile(s.robot.limits.position_min_rad, 2), np.tile(s.robot.limits.position_max_rad, 2)


def test_a_posture_blocked_until_0_1_s_before_T_cannot_be_reached(late) -> None:
    s, checker, edges, q_T = late
    proof = blocked_arrival(checker, edges.lever_arms_T, q_T, 10.0, edges.v_max, edges.a_max, *_limits(s))
    assert proof is not None
    assert 9.85 <= proof.t_blocked_s <= 9.9 and proof.geom_b == "obstacle_late_block" and proof.distance_m < 0
    np.testing.assert_allclose(proof.box_rad, reach_box_rad(10.0 - proof.t_blocked_s, edges.v_max, edges.a_max))
    # The proof's claim, sampled: configurations in the box all break a clearance at that instant.
    rng = np.random.default_rng(3)
    q = q_T + rng.uniform(-1.0, 1.0, (200, 12)) * proof.box_rad
    slack = checker.slacks(q, np.full(200, proof.t_blocked_s))
    assert np.all(slack.min(axis=1) < 0.0)


def test_no_proof_where_a_configuration_in_the_box_is_free(late) -> None:
    s, checker, edges, q_T = late
    # 1 s before T the box reaches far enough to leave the block: the proof must fail, not claim too much.
    box = reach_box_rad(1.0, edges.v_max, edges.a_max)
    assert box_blocked(checker, edges.lever_arms_T, q_T, box, 9.0) == 0
    # and at T itself nothing blocks the posture
    assert box_blocked(checker, edges.lever_arms_T, q_T, reach_box_rad(0.05, edges.v_max, edges.a_max), 10.0) == 0


def test_the_stage_says_impossible_at_once_without_timeout_advice() -> None:
    with pytest.raises(Infeasible) as err:
        plan_precontact(load_scenario(LATE), timeout_s=60.0)
    message = err.value.message
    assert message.startswith("impossible within the acceleration limits: at t = 9.")
    assert "left_palm_plate" in message or "obstacle_late_block" in message
    assert "rad/s^2" in message and "--timeout" in message and "longer --timeout" not in message
