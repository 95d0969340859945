"""The secondary task of redundant arms (nullspace.py): joint-limit avoidance in the null space of both tasks.

Valkyrie's 7 + 7 joints leave 2 dimensions of joint motion once the master palm's twist (6) and the relative
twist (6) are met: the secondary task moves there without changing either task's velocity, and it moves a joint
near its limit away from it. Two 6-joint arms leave none: their velocities do not change at all.
"""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.contact.nullspace import (
    JOINT_LIMIT_MAX_RAD_S,
    coordinated_joint_velocities,
    joint_limit_cost,
    joint_limit_velocity,
    joint_null_space_basis,
)
from capturecli.contact.relative import relative_jacobian
from capturecli.robot.model import DualArm, load_dual_arm, palm_jacobian, palm_placement
from capturecli.robot.stage_model import dual_arm_of_robot_file

RNG = np.random.default_rng(11)
EPS = LAMBDA_MAX = 0.05
MASTER, SLAVE = "left", "right"


@pytest.fixture(scope="module")
def valkyrie() -> DualArm:
    return dual_arm_of_robot_file("valkyrie")


def _order(arms: DualArm) -> np.ndarray:
    """Master-slave index -> left-right index (as the controller orders joints)."""
    idx = np.arange(arms.nq)
    return np.r_[idx[arms.q_slice[MASTER]], idx[arms.q_slice[SLAVE]]]


def _tasks(arms: DualArm, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(Jbar_a, J_r) at q (left-right order) over master-slave joint velocities, as the controller builds them."""
    data = arms.new_data()
    J_a, J_b = palm_jacobian(arms, data, q, MASTER), palm_jacobian(arms, data, q, SLAVE)
    T = palm_placement(arms, data, q, MASTER).inverse() * palm_placement(arms, data, q, SLAVE)
    Jbar_a = np.zeros((6, arms.nq))
    Jbar_a[:, :arms.n_joints(MASTER)] = J_a
    return Jbar_a, relative_jacobian(J_a, J_b, T.rotation, T.translation)


def _regular_configuration(arms: DualArm) -> np.ndarray:
    """Random joint angles within the limits where both tasks have full rank."""
    lim = arms.limits
    while True:
        q = RNG.uniform(lim.position_min_rad, lim.position_max_rad)
        Jbar_a, J_r = _tasks(arms, q)
        if np.linalg.svd(np.vstack([Jbar_a, J_r]), compute_uv=False)[-1] > 0.05:
            return q


def _limits_ms(arms: DualArm) -> tuple[np.ndarray, np.ndarray]:
    o = _order(arms)
    return arms.limits.position_min_rad[o], arms.limits.position_max_rad[o]


def test_valkyrie_has_two_dimensions_of_self_motion(valkyrie) -> None:
    assert (valkyrie.n_joints("left"), valkyrie.n_joints("right")) == (7, 7)
    Jbar_a, J_r = _tasks(valkyrie, _regular_configuration(valkyrie))
    J = np.vstack([Jbar_a, J_r])
    V_0 = joint_null_space_basis(J)
    assert V_0.shape == (2, 14)
    np.testing.assert_allclose(J @ V_0.T, 0.0, atol=1e-12)
    np.testing.assert_allclose(V_0 @ V_0.T, np.eye(2), atol=1e-12)


def test_secondary_task_leaves_both_tasks_unchanged(valkyrie) -> None:
    """(a) The master palm twist Jbar_a qdot and the relative velocity J_r qdot are the same with and without
    the joint-limit avoidance, while the joints do move differently."""
    lo, hi = _limits_ms(valkyrie)
    order = _order(valkyrie)
    for _ in range(20):
        q = _regular_configuration(valkyrie)
        Jbar_a, J_r = _tasks(valkyrie, q)
        xa, xr = RNG.normal(size=6), RNG.normal(size=6)
        wish = joint_limit_velocity(q[order], lo, hi, gain_rad2_s=1.0)
        plain = coordinated_joint_velocities(Jbar_a, J_r, xa, xr, eps=EPS, lambda_max=LAMBDA_MAX)
        both = coordinated_joint_velocities(Jbar_a, J_r, xa, xr, eps=EPS, lambda_max=LAMBDA_MAX, qdot_wish=wish)
        np.testing.assert_allclose(Jbar_a @ both.qdot, Jbar_a @ plain.qdot, rtol=0.0, atol=1e-9)
        np.testing.assert_allclose(J_r @ both.qdot, J_r @ plain.qdot, rtol=0.0, atol=1e-9)
        np.testing.assert_allclose(Jbar_a @ both.qdot, xa, atol=1e-9)  # both tasks still met exactly
        np.testing.assert_allclose(J_r @ both.qdot, xr, atol=1e-9)
        np.testing.assert_array_equal(both.qdot_master, plain.qdot_master)
        np.testing.assert_array_equal(both.qdot_relative, plain.qdot_relative)
        assert np.linalg.norm(both.qdot_secondary) > 1e-6  # it does something
        np.testing.assert_allclose(both.qdot, plain.qdot + both.qdot_secondary, atol=1e-15)


def test_secondary_task_moves_a_joint_away_from_its_limit(valkyrie) -> None:
    """(b) A master joint 0.02 rad from its upper limit, the others mid-range: the tasks at rest, the secondary
    task turns that joint back, and following it for a second takes it further from the limit while both palms
    keep their poses (relative pose included) to first order."""
    lo, hi = _limits_ms(valkyrie)
    order = _order(valkyrie)
    mid = 0.5 * (valkyrie.limits.position_min_rad + valkyrie.limits.position_max_rad)
    q = mid.copy()
    Jbar_a, J_r = _tasks(valkyrie, q)
    V_0 = joint_null_space_basis(np.vstack([Jbar_a, J_r]))
    P = V_0.T @ V_0  # master-slave order
    n_a = valkyrie.n_joints(MASTER)
    j_ms = int(np.argmax(np.diag(P)[:n_a]))  # the master joint the self-motion moves most
    j = int(order[j_ms])  # left-right index
    assert P[j_ms, j_ms] > 0.05
    q[j] = valkyrie.limits.position_max_rad[j] - 0.02
    dt, zero = 0.01, np.zeros(6)
    gap0 = valkyrie.limits.position_max_rad[j] - q[j]
    data = valkyrie.new_data()
    T_a0, T_b0 = (palm_placement(valkyrie, data, q, a) for a in (MASTER, SLAVE))
    for step in range(100):
        Jbar_a, J_r = _tasks(valkyrie, q)
        v = coordinated_joint_velocities(Jbar_a, J_r, zero, zero, eps=EPS, lambda_max=LAMBDA_MAX,
                                         qdot_wish=joint_limit_velocity(q[order], lo, hi))
        qd = np.empty(valkyrie.nq)
        qd[order] = v.qdot
        if step == 0:
            assert qd[j] < -1e-3  # away from the upper limit
            np.testing.assert_allclose(v.qdot_master, 0.0, atol=1e-15)
        q = q + dt * qd
    gap = valkyrie.limits.position_max_rad[j] - q[j]
    assert gap > gap0 + 0.01  # the default gain: ~0.03 rad/s for this joint here
    T_a, T_b = (palm_placement(valkyrie, data, q, a) for a in (MASTER, SLAVE))
    assert np.linalg.norm(T_a.translation - T_a0.translation) < 1e-3  # integration drift only (Euler steps)
    assert np.linalg.norm(T_b.translation - T_b0.translation) < 1e-3


def test_no_secondary_motion_for_two_six_joint_arms(default_scenario) -> None:
    """The dual UR5: [Jbar_a; J_r] is 12 x 12, nothing is left, and qdot is bit for bit the two tasks' own."""
    arms = load_dual_arm(default_scenario.robot)
    assert arms.nq == 12
    lo, hi = arms.limits.position_min_rad, arms.limits.position_max_rad
    for _ in range(5):
        q = RNG.uniform(-np.pi, np.pi, arms.nq)
        Jbar_a, J_r = _tasks(arms, q)
        xa, xr = RNG.normal(size=6), RNG.normal(size=6)
        plain = coordinated_joint_velocities(Jbar_a, J_r, xa, xr, eps=EPS, lambda_max=LAMBDA_MAX)
        wish = joint_limit_velocity(q, lo, hi, gain_rad2_s=10.0)
        both = coordinated_joint_velocities(Jbar_a, J_r, xa, xr, eps=EPS, lambda_max=LAMBDA_MAX, qdot_wish=wish)
        np.testing.assert_array_equal(both.qdot, plain.qdot)
        np.testing.assert_array_equal(both.qdot_secondary, 0.0)
    assert joint_null_space_basis(np.vstack([Jbar_a, J_r])).shape == (0, 12)


def test_joint_limit_velocity_is_the_limit_cost_gradient() -> None:
    """-gain dH/dq of Chan and Dubey's cost, against central differences of joint_limit_cost; 0 mid-range."""
    lo, hi = np.array([-1.0, 0.0, -3.0]), np.array([1.0, 0.5, 1.0])
    q = np.array([0.5, 0.25, -2.5])
    h = 1e-6
    grad = np.array([(joint_limit_cost(q + h * e, lo, hi) - joint_limit_cost(q - h * e, lo, hi)) / (2 * h)
                     for e in np.eye(3)])
    np.testing.assert_allclose(joint_limit_velocity(q, lo, hi, gain_rad2_s=0.01), -0.01 * grad, rtol=1e-6, atol=1e-10)
    assert joint_limit_velocity(q, lo, hi)[1] == 0.0  # the middle of its range
    assert joint_limit_cost(0.5 * (lo + hi), lo, hi) == 3.0  # 1 per joint at mid-range
    near = np.array([0.999, 0.25, -1.0])  # the first joint at 0.05 % of its range from its upper limit
    assert joint_limit_velocity(near, lo, hi)[0] == -JOINT_LIMIT_MAX_RAD_S  # capped, away from the limit
