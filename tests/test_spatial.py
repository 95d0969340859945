"""Rotation helpers against independent truth (scipy, finite differences, identities)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from capturecli.spatial import (
    euler_rate_matrix,
    euler_rate_matrix_dot,
    point_velocity,
    quat_wxyz_from_rotation,
    rotation_exp,
    rotation_from_quat_wxyz,
    rotation_from_rpy,
    rotation_log,
    rpy_from_rotation,
    skew,
)

RNG = np.random.default_rng(7)


def test_rpy_matches_scipy_zyx() -> None:
    rpy = RNG.uniform(-np.pi, np.pi, (50, 3))
    rpy[:, 1] /= 2.0
    expected = Rotation.from_euler("ZYX", rpy[:, ::-1]).as_matrix()  # intrinsic yaw, pitch, roll
    np.testing.assert_allclose(rotation_from_rpy(rpy), expected, atol=1e-14)
    np.testing.assert_allclose(rpy_from_rotation(expected), rpy, atol=1e-12)


def test_quaternion_round_trip_and_scipy() -> None:
    R = Rotation.random(200, random_state=3).as_matrix()
    q = quat_wxyz_from_rotation(R)
    np.testing.assert_allclose(rotation_from_quat_wxyz(q), R, atol=1e-14)
    xyzw = Rotation.from_matrix(R).as_quat()
    ref = np.c_[xyzw[:, 3], xyzw[:, :3]] * np.sign(xyzw[:, 3:4])
    np.testing.assert_allclose(q, ref, atol=1e-12)


def test_log_exp_inverse_including_near_pi() -> None:
    w = RNG.normal(size=(100, 3))
    w *= (RNG.uniform(0.0, np.pi - 1e-6, 100) / np.linalg.norm(w, axis=1))[:, None]
    w[0] = [0.0, 0.0, 0.0]
    w[1] = [np.pi - 1e-9, 0.0, 0.0]
    np.testing.assert_allclose(rotation_log(rotation_exp(w)), w, atol=1e-7)
    np.testing.assert_allclose(rotation_exp(w), Rotation.from_rotvec(w).as_matrix(), atol=1e-13)


def test_log_is_accurate_close_to_pi_about_any_axis() -> None:
    """Within 1e-3 of pi the axis must come from the symmetric part; exp(log R) must give R back."""
    axes = RNG.normal(size=(200, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    for delta in (1e-3, 9e-5, 5e-5, 1e-6, 1e-9):
        R = Rotation.from_rotvec(axes * (np.pi - delta)).as_matrix()
        np.testing.assert_allclose(rotation_exp(rotation_log(R)), R, atol=1e-10)


def test_skew_is_cross_product() -> None:
    a, b = RNG.normal(size=(2, 10, 3))
    np.testing.assert_allclose(np.einsum("nij,nj->ni", skew(a), b), np.cross(a, b), atol=1e-14)


def test_point_velocity_is_rigid_body_motion() -> None:
    v, w, r = RNG.normal(size=(3, 3))
    h = 1e-6
    p = lambda t: v * t + rotation_exp(w * t) @ r  # noqa: E731 - a point of a body moving with (v, w)
    np.testing.assert_allclose(point_velocity(v, w, r), (p(h) - p(-h)) / (2 * h), atol=1e-8)


def test_euler_rate_matrix_matches_finite_differences() -> None:
    """omega_world = E(rpy) rpy_dot, checked on skew(omega) = Rdot R^T by central differences."""
    h = 1e-6
    for _ in range(20):
        rpy = RNG.uniform(-1.2, 1.2, 3)
        rate = RNG.normal(size=3)
        Rdot = (rotation_from_rpy(rpy + h * rate) - rotation_from_rpy(rpy - h * rate)) / (2 * h)
        W = Rdot @ rotation_from_rpy(rpy).T
        omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
        np.testing.assert_allclose(euler_rate_matrix(rpy) @ rate, omega, atol=1e-8)


def test_euler_rate_maps_equal_pinocchios() -> None:
    import pinocchio as pin

    rng = np.random.default_rng(11)
    rpy, rates = rng.uniform(-1.5, 1.5, (20, 3)), rng.normal(size=(20, 3))
    E, Ed = euler_rate_matrix(rpy), euler_rate_matrix_dot(rpy, rates)
    for i in range(20):
        np.testing.assert_allclose(E[i], pin.rpy.computeRpyJacobian(rpy[i], pin.ReferenceFrame.WORLD), atol=1e-15)
        np.testing.assert_allclose(Ed[i], pin.rpy.computeRpyJacobianTimeDerivative(rpy[i], rates[i],
                                                                                    pin.ReferenceFrame.WORLD),
                                   atol=1e-15)
