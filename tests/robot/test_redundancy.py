"""Redundant arms (robot/redundancy.py) and the palm IK on them: the self-motion keeps the palms where they are,
the relaxed posture is farther from the joint limits (Chan and Dubey's cost falls) with the palm unmoved, the
least-norm rates are the pseudo-inverse's, and the IK reaches poses of 7-joint arms from random seeds."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from capturecli.contact.nullspace import joint_limit_cost
from capturecli.robot.ik import solve_palm_ik
from capturecli.robot.model import DualArm, load_dual_arm, palm_jacobian, palm_placement
from capturecli.robot.redundancy import least_norm_joint_rates, limit_avoiding_self_motion, relax_posture
from capturecli.robot.stage_model import dual_arm_of_robot_file

RNG = np.random.default_rng(21)


@pytest.fixture(scope="module")
def valkyrie() -> DualArm:
    return dual_arm_of_robot_file("valkyrie")


def _random_q(arms: DualArm) -> np.ndarray:
    lo, hi = arms.limits.position_min_rad, arms.limits.position_max_rad
    return lo + (hi - lo) * RNG.uniform(0.1, 0.9, arms.nq)


def test_self_motion_keeps_the_palms_in_place(valkyrie: DualArm) -> None:
    for _ in range(10):
        q = _random_q(valkyrie)
        dt = 1e-3
        q2 = limit_avoiding_self_motion(valkyrie, q, dt)
        assert np.abs(q2 - q).max() > 0.0
        for arm in ("left", "right"):
            T, T2 = (palm_placement(valkyrie, valkyrie.new_data(), x, arm) for x in (q, q2))
            assert np.abs(T2.translation - T.translation).max() < 1e-6  # second order in dt
            assert np.abs(T2.rotation - T.rotation).max() < 1e-6
            # the motion is self-motion: the palm Jacobian maps it to (almost) nothing on all six rows
            dq = (q2 - q)[valkyrie.q_slice[arm]]
            J = palm_jacobian(valkyrie, valkyrie.new_data(), q, arm)
            assert np.linalg.norm(J @ dq) < 1e-3 * np.linalg.norm(dq)


def test_relaxing_a_posture_moves_it_from_its_limits_not_its_palm(valkyrie: DualArm) -> None:
    lim = valkyrie.arm_limits("left")
    sl = valkyrie.q_slice["left"]
    q = _random_q(valkyrie)
    q[sl.start + 6] = lim.position_max_rad[6] - 0.01  # the wrist pitch at its limit
    target = palm_placement(valkyrie, valkyrie.new_data(), q, "left")
    q2 = relax_posture(valkyrie, "left", q, target, 1e-9)
    reached = palm_placement(valkyrie, valkyrie.new_data(), q2, "left")
    assert np.linalg.norm(pin.log6(reached.inverse() * target).vector) < 1e-8  # position and orientation
    before, after = (joint_limit_cost(x[sl], lim.position_min_rad, lim.position_max_rad) for x in (q, q2))
    assert after < 0.5 * before


def test_a_six_joint_arm_is_not_relaxed(default_scenario) -> None:
    arms = load_dual_arm(default_scenario.robot)
    q = default_scenario.robot.q_init_rad
    assert relax_posture(arms, "left", q, palm_placement(arms, arms.new_data(), q, "left"), 1e-9) is q
    np.testing.assert_array_equal(limit_avoiding_self_motion(arms, q, 0.5), q)


def test_least_norm_rates_are_the_pseudo_inverse(valkyrie: DualArm) -> None:
    q = _random_q(valkyrie)
    J = palm_jacobian(valkyrie, valkyrie.new_data(), q, "right")
    b = RNG.normal(size=6)
    np.testing.assert_allclose(least_norm_joint_rates(J, b), np.linalg.pinv(J) @ b, atol=1e-9)
    J6 = J[:, :6]
    np.testing.assert_allclose(J6 @ least_norm_joint_rates(J6, b), b, atol=1e-9)


def test_the_ik_reaches_seven_joint_arms_poses(valkyrie: DualArm) -> None:
    """Poses of random configurations: from seeds within 0.2 rad every solve converges to 1e-9 within the limits;
    from random seeds about half do (measured 11 of 20: Valkyrie's wrists span 0.85-1.25 rad), which is why the
    posture search tries many seeds and palm rolls."""
    near = far = 0
    for _ in range(20):
        arm = "left" if RNG.uniform() < 0.5 else "right"
        q_goal = _random_q(valkyrie)
        goal = palm_placement(valkyrie, valkyrie.new_data(), q_goal, arm)
        lim = valkyrie.arm_limits(arm)
        for seed, count in ((q_goal + RNG.uniform(-0.2, 0.2, valkyrie.nq), "near"), (_random_q(valkyrie), "far")):
            r = solve_palm_ik(valkyrie, arm, goal, seed, lim, tol=1e-9, max_iterations=400)
            qa = r.q_rad[valkyrie.q_slice[arm]]
            assert np.all(qa >= lim.position_min_rad) and np.all(qa <= lim.position_max_rad)
            if count == "near":
                near += r.converged
            else:
                far += r.converged
    assert near == 20 and far >= 8, (near, far)
