"""The planner's MuJoCo checker against pinocchio + coal: its distances are exact within the tolerance the
resolution argument uses (measured here, every pair type, up to the look-ahead), with MuJoCo's multi-contact
CCD (which it switches off) they are not; the same verdict on random states; the scene where env(t) puts it
(also when the platform turns); a start in collision named by its pair and both distances."""

from __future__ import annotations

import collections

import mujoco
import numpy as np
import pytest

from bench.study_distance_errors import errors as distance_errors
from capturecli.errors import StageFailed
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.plan import plan_precontact
from capturecli.precontact.recheck import CoalScene
from capturecli.precontact.resolution import DISTANCE_TOLERANCE_M, check_margin_m
from capturecli.precontact.scene_track import SceneTrack
from capturecli.robot.scene import build_scene, set_env, set_robot
from capturecli.scenario import load_scenario
from capturecli.scenario.env import object_pose_riding
from capturecli.scenario.motion import Poses
from capturecli.spatial import quat_wxyz_from_rotation
from tests.helpers import SCENARIOS
from tests.precontact.helpers import START_BLOCKER, with_obstacles

RNG = np.random.default_rng(11)


@pytest.fixture(scope="module")
def checker(obstacle_scenario) -> SceneChecker:
    return SceneChecker(obstacle_scenario)


def _states(s, n: int, scale: float = 1.2) -> tuple[np.ndarray, np.ndarray]:
    """Random states around the arms' working region: start posture plus large joint noise, random times."""
    q0 = np.r_[s.robot.left.q_init_rad, s.robot.right.q_init_rad]
    return q0 + RNG.normal(scale=scale, size=(n, 12)), RNG.uniform(0.0, s.phases.precontact_end_s, n)


def _type_of(m: mujoco.MjModel, name: str) -> str:
    return mujoco.mjtGeom(m.geom_type[m.geom(name).id]).name[len("mjGEOM_"):]


def test_distances_are_exact_within_the_tolerance_for_every_pair_type(obstacle_scenario, checker) -> None:
    """The measurement the resolution argument rests on: for every pair MuJoCo reports (within the look-ahead)
    its distance is coal's within a fifth of DISTANCE_TOLERANCE_M, and every slack of a pair apart is a lower
    bound on its true slack (the pairs beyond the look-ahead included). Where a pair overlaps, MuJoCo's depth is
    never deeper than coal's (the arrival proof, arrival.py, takes the slack plus the tolerance as an upper
    bound)."""
    s = obstacle_scenario
    coal_scene = CoalScene(s, checker.policy)
    m = checker.model
    kinds = [(_type_of(m, p.geom_a), _type_of(m, p.geom_b)) for p in checker.policy.checked]
    worst: dict[tuple[str, str], float] = collections.defaultdict(float)
    seen: collections.Counter[tuple[str, str]] = collections.Counter()
    q, t = _states(s, 250)
    slacks = checker.slacks(q, t)
    for k in range(len(t)):
        true_slack = coal_scene.pair_distances(q[k], t[k]) - checker.clearance_m
        apart = true_slack > -checker.clearance_m
        assert np.all(slacks[k][apart] <= true_slack[apart] + 1e-9)  # a lower bound, near pairs and far ones
        assert np.all(slacks[k][~apart] + 2 * checker.tolerance_m >= true_slack[~apart])  # overlaps: not deeper
        reported = (slacks[k] < checker.far_slack_m) & apart
        for p in np.flatnonzero(reported):
            err = abs(slacks[k, p] + checker.tolerance_m - true_slack[p])
            worst[kinds[p]] = max(worst[kinds[p]], err)
            seen[kinds[p]] += 1
    assert {("CAPSULE", "CYLINDER"), ("CYLINDER", "BOX"), ("CYLINDER", "CYLINDER"), ("CAPSULE", "BOX"),
            ("CAPSULE", "CAPSULE"), ("CYLINDER", "PLANE")} <= set(seen)
    assert max(worst.values()) < 0.2 * DISTANCE_TOLERANCE_M, dict(worst)  # measured: up to 1.3e-6 m, cylinders


def test_multi_contact_ccd_would_misplace_cylinder_distances(obstacle_scenario) -> None:
    """Why the checker switches MuJoCo's multi-contact CCD off: with it, cylinder pairs (the palm plate, the
    force sensor, the bases) report distances millimetres off within the look-ahead (up to 46 mm on random
    states, 2.4 mm along plans: bench/study_distance_errors.py), and only those pairs."""
    q, t = _states(obstacle_scenario, 60)
    worst, _ = distance_errors(obstacle_scenario, q, t, ccd=True)
    assert max(w.error_m for w in worst.values()) > 20 * DISTANCE_TOLERANCE_M  # measured: millimetres
    assert all(w.error_m < 0.2 * DISTANCE_TOLERANCE_M for kind, w in worst.items() if "CYLINDER" not in kind)


def test_verdict_matches_coal_distances(obstacle_scenario, checker) -> None:
    s = obstacle_scenario
    coal_scene = CoalScene(s, checker.policy)
    margin = np.array([check_margin_m(p.clearance_m, s.precontact.edge_resolution_m) for p in checker.policy.checked])
    q, t = _states(s, 300)
    clear = blocked = 0
    for qi, ti in zip(q, t, strict=True):
        slack = np.min(coal_scene.pair_distances(qi, ti) - margin)
        if abs(slack) < DISTANCE_TOLERANCE_M:
            continue  # on the boundary, within the tolerance
        assert checker.is_clear(qi, ti) == (slack > 0.0), (qi, ti, slack)
        clear += slack > 0.0
        blocked += slack < 0.0
    assert clear > 30 and blocked > 30  # both verdicts were exercised


def test_many_states_at_once_are_the_states_one_by_one(obstacle_scenario, checker) -> None:
    q, t = _states(obstacle_scenario, 12, scale=0.8)
    batch = checker.slacks(q, t)
    one_by_one = np.stack([checker.slack(qi, ti) for qi, ti in zip(q, t, strict=True)])
    np.testing.assert_array_equal(batch, one_by_one)
    assert np.any(batch < checker.far_slack_m)  # some pairs were near
    # stop_below: stops at the first state below, and returns the rows before it
    first = int(np.argmax(batch.min(axis=1) < 0.005))
    assert batch.min(axis=1)[first] < 0.005
    np.testing.assert_array_equal(checker.slacks(q, t, stop_below=0.005), batch[:first])
    # pairs: the same columns, the others left out (their margins cut to what tells a valid state for the pass:
    # the same states stop, and the full margins are back afterwards)
    cols = np.array([3, 40, 7, 200])
    np.testing.assert_array_equal(checker.slacks(q, t, pairs=cols), batch[:, cols])
    np.testing.assert_array_equal(checker.slacks(q, t, stop_below=0.005, pairs=cols), batch[:first, cols])
    np.testing.assert_array_equal(checker.slacks(q, t), batch)
    # one state's fast path: the same slacks, None where the state is below
    for i in range(len(t)):
        one = checker.state_slack(q[i], float(t[i]), 0.005)
        assert (one is None) == (batch[i].min() < 0.005)
        if one is not None:
            np.testing.assert_array_equal(one, batch[i])


def test_reported_contacts_have_coal_distances(obstacle_scenario, checker) -> None:
    s = obstacle_scenario
    coal_scene = CoalScene(s, checker.policy)
    index = {(p.geom_a, p.geom_b): k for k, p in enumerate(checker.policy.checked)}
    q, t = _states(s, 100)
    seen = 0
    for qi, ti in zip(q, t, strict=True):
        d = coal_scene.pair_distances(qi, ti)
        for c in checker.contacts(qi, ti):
            k = index[(c.geom_a, c.geom_b)]
            assert c.distance_m < c.margin_m and d[k] < c.margin_m + 1e-5
            assert c.clearance_m == checker.policy.checked[k].clearance_m
            if c.distance_m >= 0.0:  # apart: both give the distance
                assert abs(d[k] - c.distance_m) < DISTANCE_TOLERANCE_M, (c, d[k])
                seen += 1
            else:  # overlapping: depths are defined differently (contact points vs EPA); signs agree
                assert d[k] < 1e-5, (c, d[k])
    assert seen > 10


@pytest.mark.parametrize("variant", ["obstacles", "turning"])
def test_the_scene_is_where_env_puts_it(obstacle_scenario, variant) -> None:
    s = obstacle_scenario if variant == "obstacles" else load_scenario(SCENARIOS / "turning_platform.yaml")
    track = SceneTrack(s, s.phases.postcontact_end_s)
    t = np.r_[0.0, RNG.uniform(0.0, s.phases.precontact_end_s, 50), [w.t_s for o in s.obstacles
                                                                         if o.motion.type == "waypoints"
                                                                         for w in o.motion.waypoints]]
    t = t[t <= s.phases.postcontact_end_s]
    p = track.positions(t)
    truth = [s.platform.motion.pose_at(t), object_pose_riding(s, t)] + [o.motion.pose_at(t) for o in s.obstacles]
    for b, (pos, R) in enumerate(truth):
        np.testing.assert_allclose(p[:, b], pos, atol=1e-12)
        if b in track.turning:
            q = track.turning_quats(t)[:, track.turning.index(b)]
            np.testing.assert_allclose(np.abs(np.sum(q * quat_wxyz_from_rotation(R), axis=1)), 1.0, atol=1e-12)
        else:
            np.testing.assert_allclose(np.abs(quat_wxyz_from_rotation(R) @ track.quat_wxyz[b]), 1.0, atol=1e-12)
    assert (variant == "turning") == (track.turning == [0, 1])


def test_start_in_collision_names_the_pair(default_scenario) -> None:
    s = with_obstacles(default_scenario, START_BLOCKER)
    with pytest.raises(StageFailed, match=r"start configuration .* in collision at t = 0: right_upper_arm_link_c1 "
                                          r"and obstacle_start_blocker \(0\.0500 m deep; the pair needs 0\.01 m, "
                                          r"the check keeps 0\.0150 m\)"):
        plan_precontact(s)


def test_checker_model_matches_the_scene(obstacle_scenario, checker) -> None:
    """The checking model's geometry is the scene's: same geoms, poses at a random state."""
    s = obstacle_scenario
    scene = build_scene(s)
    d = scene.new_data()
    q, t = _states(s, 1)
    set_robot(scene, d, q[0])
    set_env(scene, d, s, float(t[0]))
    mujoco.mj_kinematics(scene.model, d)
    checker.slack(q[0], float(t[0]))
    np.testing.assert_allclose(checker.data.geom_xpos, d.geom_xpos, atol=1e-12)


def test_one_state_passes_match_the_stacked_passes_with_a_prediction(obstacle_scenario) -> None:
    """is_clear and state_slack write only what changes into MuJoCo's data: with the object and platform
    predicted elsewhere (a closed-loop run's estimate), they still give what the stacked passes give."""
    s = obstacle_scenario
    checker = SceneChecker(s)
    shift = np.array([0.03, -0.02, 0.01])

    def moved(t):
        p, R = s.platform.motion.pose_at(np.atleast_1d(t))
        return Poses(p + shift, R)

    def box(t):
        p, R = moved(t)
        return Poses(p + np.array([0.0, 0.0, 0.3]), R)

    checker.predict_bodies(box, moved)
    q, t = _states(s, 40, scale=0.8)
    stacked = checker.slacks(q, t)
    assert np.any(stacked.min(axis=1) < checker.keep_m) and np.any(stacked.min(axis=1) >= checker.keep_m)
    for i in range(len(t)):
        clear = checker.is_clear(q[i], float(t[i]))
        assert clear == (checker.first_collision(q[i][None], t[i:i + 1]) < 0)
        one = checker.state_slack(q[i], float(t[i]), checker.keep_m)
        assert (one is None) == (stacked[i].min() < checker.keep_m)
        if one is not None:
            np.testing.assert_array_equal(one, stacked[i])
