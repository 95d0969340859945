"""The bounds that space the motion checks hold: every point of a robot geom stays within its lever arm of
each joint's axis; a pair's distance changes by at most its lever arms times the joint steps (measured with
coal, including the joints whose turning leaves a symmetric fixed geom alone); the scene's speed bounds hold
for every body and are local in time."""

from __future__ import annotations

import mujoco
import numpy as np

from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.recheck import CoalScene
from capturecli.precontact.resolution import check_margin_m, geom_lever_arms_m, pair_lever_arms_m
from capturecli.precontact.scene_speeds import SceneSpeeds
from capturecli.robot.scene import build_scene, set_robot
from capturecli.scenario import load_scenario
from capturecli.scenario.env import object_pose_riding
from tests.helpers import SCENARIOS

RNG = np.random.default_rng(7)


def test_lever_arms_bound_every_point_of_every_geom(default_scenario) -> None:
    scene = build_scene(default_scenario)
    m, d = scene.model, scene.new_data()
    r = geom_lever_arms_m(scene)
    joints = [int(np.flatnonzero(m.jnt_qposadr == a)[0]) for a in scene.robot_qpos]
    moving = [g for g in scene.robot_geoms if m.body_weldid[m.geom_bodyid[g]] != 0]
    dirs = RNG.normal(size=(64, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    worst = np.zeros_like(r)
    for _ in range(40):
        set_robot(scene, d, RNG.uniform(-np.pi, np.pi, 12))
        mujoco.mj_kinematics(m, d)
        for i, j in enumerate(joints):
            anchor, axis = d.xanchor[j], d.xaxis[j]
            for g in moving:
                # Points on the geom's bounding sphere enclose every point of the geom.
                pts = d.geom_xpos[g] + m.geom_rbound[g] * dirs - anchor
                worst[g, i] = np.linalg.norm(pts - np.outer(pts @ axis, axis), axis=1).max()
    moved = r > 0.0
    assert np.all(worst[moved] <= r[moved] + 1e-12)
    assert np.all(worst.max(axis=0) > 0.25 * r.max(axis=0))  # and not far off (wrist 3: palm radius vs offset)
    palm = m.geom("left_palm_plate").id
    assert moved[palm].tolist() == [True] * 6 + [False] * 6  # the left arm's joints move it, the right's do not


def test_a_pairs_distance_changes_by_at_most_its_lever_arms(obstacle_scenario) -> None:
    """|d(q + dq) - d(q)| <= L @ |dq| for small random steps, and for steps of the shoulder pans alone against
    the floor and the arms' own bases and pedestals, whose lever arm is 0 there: their distance is unchanged."""
    s = obstacle_scenario
    checker = SceneChecker(s)
    coal_scene = CoalScene(s, checker.policy)
    L = pair_lever_arms_m(checker.scene, checker.policy)
    q0 = np.r_[s.robot.left.q_init_rad, s.robot.right.q_init_rad]
    names = [(p.geom_a, p.geom_b) for p in checker.policy.checked]
    symmetric = [k for k, (a, b) in enumerate(names) if b in ("floor", f"{a.split('_')[0]}_base_c0",
                                                                f"{a.split('_')[0]}_pedestal")]
    assert len(symmetric) >= 40 and np.all(L[symmetric][:, [0, 6]] == 0.0)
    ratio = []
    for _ in range(30):
        q = q0 + RNG.normal(scale=1.0, size=12)
        t = RNG.uniform(0.0, 10.0)
        d0 = coal_scene.pair_distances(q, t)
        dq = RNG.normal(scale=0.02, size=12)
        d1 = coal_scene.pair_distances(q + dq, t)
        apart = (d0 > 0) & (d1 > 0)
        change, bound = np.abs(d1 - d0)[apart], (L @ np.abs(dq))[apart]
        assert np.all(change <= bound + 1e-9)
        ratio.append(np.max(change / np.maximum(bound, 1e-12)))
        pan = np.zeros(12)
        pan[[0, 6]] = RNG.normal(scale=0.5, size=2)
        d2 = coal_scene.pair_distances(q + pan, t)
        np.testing.assert_allclose(d2[symmetric], d0[symmetric], atol=5e-6)  # coal's GJK tolerance
    assert max(ratio) > 0.3  # some pair comes close to its bound


def test_scene_speeds_bound_every_body_and_are_local_in_time(obstacle_scenario) -> None:
    s = obstacle_scenario
    speeds = SceneSpeeds(s, build_scene(s))
    assert speeds.names == ["platform", "object", "obstacle_overhead_load", "obstacle_hover_sphere"]
    # hover_sphere's waypoint segments: 0.3/4, 0.8/4 and 0.68/2 m/s, then still; overhead_load 0.3; platform 0.04
    np.testing.assert_allclose(speeds.window_m_s(0.0, 10.0), [0.04, 0.04, 0.3, 0.34], atol=1e-12)
    np.testing.assert_allclose(speeds.window_m_s(0.5, 3.0), [0.04, 0.04, 0.3, 0.075], atol=1e-12)
    np.testing.assert_allclose(speeds.window_m_s(4.0, 8.0), [0.04, 0.04, 0.3, 0.2], atol=1e-12)  # ends on breaks
    np.testing.assert_allclose(speeds.window_m_s(10.5, 12.0), [0.04, 0.04, 0.3, 0.0], atol=1e-12)


def test_scene_speeds_bound_points_of_a_turning_platform() -> None:
    """Finite differences of the box's corners as it rides a turning platform stay within the bound."""
    s = load_scenario(SCENARIOS / "turning_platform.yaml")
    bound = SceneSpeeds(s, build_scene(s)).window_m_s(0.0, 10.0)[1]
    t = np.linspace(0.0, 10.0, 2001)
    p, R = object_pose_riding(s, t)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * np.asarray(s.object.size_m) / 2
    pts = p[:, None, :] + np.einsum("nij,kj->nki", R, corners)
    fastest = np.max(np.linalg.norm(np.diff(pts, axis=0), axis=2)) / (t[1] - t[0])
    assert fastest <= bound and fastest > 0.3 * bound


def test_check_margin() -> None:
    assert abs(check_margin_m(0.01, 0.01) - 0.01501) < 1e-12
