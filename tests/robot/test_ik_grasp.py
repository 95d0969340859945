"""IK reaches poses that forward kinematics produced; grasp placements put the palm on the faces."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from capturecli.robot.grasp import contact_frame, palm_in_object, palm_in_world
from capturecli.robot.ik import solve_palm_ik
from capturecli.robot.model import load_dual_arm, palm_placement

RNG = np.random.default_rng(11)


def test_ik_recovers_forward_kinematics_targets(default_scenario) -> None:
    arms = load_dual_arm(default_scenario.robot)
    data = arms.new_data()
    lim = default_scenario.robot.limits
    solved = 0
    for _ in range(20):
        q_true = RNG.uniform(-2.5, 2.5, 12)
        for arm in ("left", "right"):
            target = palm_placement(arms, data, q_true, arm)
            best = None
            for _restart in range(5):
                seed = q_true + RNG.normal(scale=0.4, size=12)
                r = solve_palm_ik(arms, arm, target, seed, lim)
                if r.converged:
                    best = r
                    break
            assert best is not None, "IK failed from 5 nearby seeds"
            reached = palm_placement(arms, data, best.q_rad, arm)
            assert np.linalg.norm(pin.log6(reached.inverse() * target).vector) < 1e-8
            other = arms.q_slice["right" if arm == "left" else "left"]
            np.testing.assert_array_equal(best.q_rad[other], seed[other])
            solved += 1
    assert solved == 40


def test_ik_respects_joint_limits(default_scenario) -> None:
    arms = load_dual_arm(default_scenario.robot)
    lim = default_scenario.robot.limits
    far = pin.SE3(np.eye(3), np.array([5.0, 0.0, 0.5]))  # out of reach: must not converge
    r = solve_palm_ik(arms, "left", far, np.zeros(12), lim, max_iterations=50)
    assert not r.converged and r.error > 3.0
    assert np.all(r.q_rad[:6] >= np.asarray(lim.position_min_rad)) and np.all(r.q_rad[:6] <= lim.position_max_rad)


def test_palm_faces_the_object(default_scenario) -> None:
    s = default_scenario
    T_w_o = pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.7), np.array([0.3, 0.4, 0.6]))
    for arm in ("left", "right"):
        c = contact_frame(s, arm)
        # The contact point lies on the face and the inward normal points to the centre.
        assert np.isclose(np.abs(c.point_m) @ np.abs(c.normal_in), 0.125)
        assert np.dot(c.point_m, c.normal_in) < 0.0
        for roll in (0.0, 1.0):
            T = palm_in_object(s, arm, 0.05, roll)
            np.testing.assert_allclose(T.rotation[:, 2], c.normal_in, atol=1e-15)
            np.testing.assert_allclose(T.translation, c.point_m - 0.05 * c.normal_in)
            assert np.isclose(np.linalg.det(T.rotation), 1.0)
        Tw = palm_in_world(s, arm, T_w_o, 0.0)
        np.testing.assert_allclose(Tw.translation, T_w_o.act(c.point_m))


def _reference_ik(arms, arm, target, seed, lim, tol, max_iterations, max_step):  # noqa: ANN001, ANN202
    """The Newton iteration written with the public kinematics (palm_placement, palm_jacobian) and np.clip."""
    from capturecli.robot.model import palm_jacobian

    data, sl, q = arms.new_data(), arms.q_slice[arm], np.array(seed, dtype=float)
    lo, hi = np.asarray(lim.position_min_rad), np.asarray(lim.position_max_rad)
    q[sl] = np.clip(q[sl], lo, hi)
    for it in range(max_iterations + 1):
        e = pin.log6(palm_placement(arms, data, q, arm).inverse() * target).vector
        if np.linalg.norm(e) <= tol or it == max_iterations:
            return q, it
        J = palm_jacobian(arms, data, q, arm, "local")
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), e)
        q[sl] = np.clip(q[sl] + np.clip(dq, -max_step, max_step), lo, hi)
    raise AssertionError  # pragma: no cover


def test_ik_iterates_equal_the_two_pass_reference(default_scenario) -> None:
    """solve_palm_ik's one kinematics pass per iteration gives the same iterates, bit for bit, as placement and
    Jacobian computed separately (the speed-up must not change a single solve)."""
    arms, lim = load_dual_arm(default_scenario.robot), default_scenario.robot.limits
    rng = np.random.default_rng(5)
    for k in range(20):
        arm = ("left", "right")[k % 2]
        target = palm_placement(arms, arms.new_data(), rng.uniform(-2.5, 2.5, 12), arm)
        seed = rng.uniform(-np.pi, np.pi, 12)
        r = solve_palm_ik(arms, arm, target, seed, lim, tol=1e-9, max_iterations=60, max_step_rad=0.3)
        q_ref, it_ref = _reference_ik(arms, arm, target, seed, lim, 1e-9, 60, 0.3)
        np.testing.assert_array_equal(r.q_rad, q_ref)
        assert r.iterations == it_ref


def test_ik_stall_gives_up_only_on_solves_that_do_not_converge(default_scenario) -> None:
    """With stall_iterations=STALL_ITERATIONS the same solves converge, to the same postures, as without; the
    others give up early (a stuck solve costs ~40 iterations, not max_iterations)."""
    from capturecli.robot.ik import STALL_ITERATIONS

    arms, lim = load_dual_arm(default_scenario.robot), default_scenario.robot.limits
    rng = np.random.default_rng(1)
    q0 = np.r_[default_scenario.robot.left.q_init_rad, default_scenario.robot.right.q_init_rad]
    converged = gave_up = 0
    for k in range(100):
        arm = ("left", "right")[k % 2]
        target = palm_placement(arms, arms.new_data(), q0 + rng.normal(0, 0.5, 12), arm)
        seed = rng.uniform(-np.pi, np.pi, 12)
        full = solve_palm_ik(arms, arm, target, seed, lim, tol=1e-10)
        quick = solve_palm_ik(arms, arm, target, seed, lim, tol=1e-10, stall_iterations=STALL_ITERATIONS)
        assert quick.converged == full.converged
        if full.converged:
            converged += 1
            np.testing.assert_array_equal(quick.q_rad, full.q_rad)
        elif quick.iterations < full.iterations:
            gave_up += 1
    assert converged > 15 and gave_up > 15  # both kinds are in the sample
    far = pin.SE3(np.eye(3), np.array([5.0, 0.0, 0.5]))
    r = solve_palm_ik(arms, "left", far, np.zeros(12), lim, stall_iterations=STALL_ITERATIONS)
    assert not r.converged and r.iterations < 200
