"""The references the controller tracks: grasp placements, rates consistent with poses, the force ramp."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from capturecli.contact.box_motion import master_reference
from capturecli.contact.references import Phase, build_references, grasp_from_posture, palm_in_box
from capturecli.errors import BadInput
from capturecli.robot.grasp import contact_frame
from capturecli.robot.model import load_dual_arm
from tests.contact.inputs import lift_trajectory, precontact_posture


@pytest.fixture(scope="module")
def setup(default_scenario):
    s = default_scenario
    arms = load_dual_arm(s.robot)
    q = precontact_posture(s)
    grasp = grasp_from_posture(s, arms, q)
    post = lift_trajectory(s)
    return s, arms, q, grasp, post, build_references(s, grasp, post)


def _master(r):  # noqa: ANN001, ANN202 - the master's world reference on every row (pose, local twist)
    refs = [master_reference(r, k, r.box(k)) for k in range(r.t_s.size)]
    return (np.array([m.p_world_m for m in refs]), np.array([m.R_world for m in refs]),
            np.array([m.twist_local for m in refs]))


def test_grasp_puts_the_palms_on_the_faces(setup) -> None:
    s, _, _, grasp, _, _ = setup
    for arm in ("left", "right"):
        c = contact_frame(s, arm)
        T = grasp.T_O_contact[arm]
        np.testing.assert_allclose(T.translation, c.point_m, atol=1e-12)
        np.testing.assert_allclose(T.rotation[:, 2], c.normal_in, atol=1e-9)
        np.testing.assert_allclose(grasp.T_O_pre[arm].translation, c.point_m - s.contact.standoff_m * c.normal_in,
                                   atol=1e-8)
    R_ab, p_ab = grasp.relative_contact()
    np.testing.assert_allclose(p_ab, [0.0, 0.0, s.object.size_m[0]], atol=1e-9)  # the box between the palms
    np.testing.assert_allclose(R_ab[:, 2], [0.0, 0.0, -1.0], atol=1e-9)  # palms face each other


def test_rates_are_the_derivatives_of_the_poses(setup) -> None:
    _, _, _, _, _, r = setup
    dt = r.t_s[1] - r.t_s[0]
    k = np.arange(1, r.t_s.size - 1)
    k = k[r.phase[k - 1] == r.phase[k + 1]]  # not across a phase switch (post-contact starts with a jump)
    # master (composed from the box it rides on): local twist vs central differences of the world pose,
    # expressed in the palm frame (tolerance: the differences' own error dt^2 / 6 times the jerk: ~5e-5 m/s
    # where the velocity match starts)
    p, R, tw = _master(r)
    v = (p[k + 1] - p[k - 1]) / (2 * dt)
    np.testing.assert_allclose(tw[k, :3], np.einsum("nji,nj->ni", R[k], v), atol=1e-4)
    w = np.array([pin.log3(R[i + 1] @ R[i - 1].T) for i in k]) / (2 * dt)
    np.testing.assert_allclose(tw[k, 3:], np.einsum("nji,nj->ni", R[k], w), atol=1e-4)
    # the palm-in-box rates alone, where they are largest (the approach), against fine differences
    s, grasp = setup[0], setup[3]
    D, T0 = s.controller.approach_duration_s, s.phases.precontact_end_s
    approach = k[r.phase[k] == Phase.APPROACH]
    x = (r.t_s[approach] - T0) / D
    h = 1e-6
    for arm in ("left", "right"):
        exact = palm_in_box(grasp, arm, x, np.full(x.size, 1.0 / D))
        hi, lo = palm_in_box(grasp, arm, x + h / D, 0 * x), palm_in_box(grasp, arm, x - h / D, 0 * x)
        np.testing.assert_allclose(exact.v_m_s, (hi.p_m - lo.p_m) / (2 * h), atol=1e-8)
        w = np.array([pin.log3(a @ b.T) for a, b in zip(hi.R, lo.R, strict=True)]) / (2 * h)
        np.testing.assert_allclose(exact.w_rad_s, w, atol=1e-8)
        assert np.abs(exact.v_m_s).max() > 0.02  # the palms do move in the box during the approach
    # relative: d/dt p_ab
    np.testing.assert_allclose(r.xdot_rd[k, :3], (r.p_ab_m[k + 1] - r.p_ab_m[k - 1]) / (2 * dt), atol=1e-4)
    approach = r.phase == Phase.APPROACH
    assert np.abs(r.xdot_rd[approach, 2]).max() > 0.03  # the palms do close in during the approach


def test_desired_relative_force_ramps_to_the_first_wrench_and_follows_the_pairs(setup) -> None:
    s, _, _, _, _, r = setup
    t0, t1 = r.t_ramp_s
    assert np.isclose(t0, s.phases.precontact_end_s + s.controller.approach_duration_s)
    np.testing.assert_array_equal(r.F_rd[r.t_s < t0 - 1e-9], 0.0)
    # the lift trajectory squeezes 65 N: F_r's normal component is -65 N (the slave pushes along -z_a)
    hold = (r.t_s >= t1) & (r.phase == Phase.SQUEEZE)
    np.testing.assert_allclose(r.F_rd[hold, 2], -65.0, atol=1e-9)
    mid = np.argmin(np.abs(r.t_s - 0.5 * (t0 + t1)))
    assert np.isclose(r.F_rd[mid, 2], -32.5, atol=1e-6)  # the fifth-order blend is symmetric
    post = r.phase == Phase.POSTCONTACT
    np.testing.assert_allclose(r.F_rd[post, 2], -65.0, atol=1e-9)
    np.testing.assert_allclose(r.F_rd[post, :2], 0.0, atol=1e-9)  # equal shares of the weight: no shear
    # the desired pair carries the weight in post-contact (each palm half of m (a - g))
    up = _master(r)[1][post][:, 2, :]  # world z in the palm frame, per row
    lift_share = np.einsum("ni,ni->n", up, r.W_master_d[post, :3])
    assert np.all(lift_share > 0.5 * s.object.mass_kg * 9.81 * 0.9)


def test_bad_inputs_are_refused(setup) -> None:
    s, arms, q, grasp, post, _ = setup
    short = dataclasses.replace(post, trajectory=dataclasses.replace(
        post.trajectory, **{f: getattr(post.trajectory, f)[:100] for f in ("t_s", "x", "xdot", "xddot")}))
    with pytest.raises(BadInput, match="covers t ="):
        build_references(s, grasp, short)
    q_far = q.copy()
    q_far[0] += 0.5
    with pytest.raises(BadInput, match="does not end facing the box"):
        grasp_from_posture(s, arms, q_far)
