"""Wrist force/torque sensing with the palm's weight removed matches the contact forces of the physics."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from capturecli.contact.sensing import ContactWrenches, palm_payload, palm_wrench_from_sensor
from capturecli.robot.grasp import palm_in_world
from capturecli.robot.ik import solve_palm_ik
from capturecli.robot.model import load_dual_arm
from capturecli.robot.scene import build_scene, set_env, set_robot
from capturecli.scenario.env import object_pose_riding
from tests.contact.inputs import ELBOW_UP_SEED

G = np.array([0.0, 0.0, -9.81])


def _squeezing(s, standoff_m: float, edit_spec=None):
    """Both palms `standoff_m` off the faces (negative: pressed in) of the box where it is at t = 12.5 s,
    held by the servos, the platform stopped there; the physics stepped 1 s so it settles."""
    arms = load_dual_arm(s.robot)
    p, R = (a[0] for a in object_pose_riding(s, 12.5))
    q = ELBOW_UP_SEED.copy()
    for arm in ("left", "right"):
        q = solve_palm_ik(arms, arm, palm_in_world(s, arm, pin.SE3(R, p), standoff_m), q, s.robot.limits).q_rad
    scene = build_scene(s, edit_spec=edit_spec)
    d = scene.new_data()
    set_env(scene, d, s, 12.5)
    d.qvel[:] = 0.0  # the platform and the box stand still: this is about sensing, not the moving platform
    set_robot(scene, d, q)
    d.act[scene.model.actuator_actadr[scene.robot_actuators]] = q
    d.ctrl[:] = 0.0
    for _ in range(1000):
        mujoco.mj_step(scene.model, d)
    return scene, d


def _sensed(scene, d, arm: str) -> np.ndarray:
    fa, ta = scene.ft_force_adr[arm], scene.ft_torque_adr[arm]
    R_ft = d.site_xmat[scene.model.site(f"{arm}_ft").id].reshape(3, 3)
    return palm_wrench_from_sensor(d.sensordata[fa:fa + 3], d.sensordata[ta:ta + 3], R_ft, palm_payload(scene, arm), G)


@pytest.fixture(scope="module")
def squeezed(default_scenario):
    return _squeezing(default_scenario, -0.002)


def test_sensed_squeeze_matches_the_contact_forces(squeezed) -> None:
    scene, d = squeezed
    truth = ContactWrenches(scene)(d)
    for arm in ("left", "right"):
        W = _sensed(scene, d, arm)
        assert W[2] > 20.0  # a real squeeze along the palm normal
        np.testing.assert_allclose(W[:3], truth[arm][:3], atol=0.05 * np.linalg.norm(truth[arm][:3]))
        np.testing.assert_allclose(W[3:], truth[arm][3:], atol=0.05)


def _by_mj_contact_force(scene, d) -> dict[str, np.ndarray]:
    """Each palm's wrench on the box (palm frame, about the palm site) from MuJoCo's own mj_contactForce,
    contact by contact (zero for a contact with no force row)."""
    m = scene.model
    obj = int(m.body_geomadr[scene.object_body])
    c6, out = np.zeros(6), {}
    for arm, plate in scene.palm_geoms.items():
        site = scene.palm_site[arm]
        f, tau = np.zeros(3), np.zeros(3)
        for i in range(d.ncon):
            c = d.contact[i]
            if {int(c.geom1), int(c.geom2)} != {plate, obj}:
                continue
            mujoco.mj_contactForce(m, d, i, c6)
            sign = 1.0 if int(c.geom1) == plate else -1.0
            fw, tw = sign * c.frame.reshape(3, 3).T @ c6[:3], sign * c.frame.reshape(3, 3).T @ c6[3:]
            f += fw
            tau += tw + np.cross(c.pos - d.site_xpos[site], fw)
        R = d.site_xmat[site].reshape(3, 3)
        out[arm] = np.r_[R.T @ f, R.T @ tau]
    return out


def test_contact_wrenches_agree_with_mj_contact_force(squeezed) -> None:
    """The efc_force shortcut (elliptic cones) against MuJoCo's own mj_contactForce, contact by contact."""
    scene, d = squeezed
    ref = _by_mj_contact_force(scene, d)
    for arm in scene.palm_geoms:
        np.testing.assert_allclose(ContactWrenches(scene)(d)[arm], ref[arm], atol=1e-9)


def test_palm_weight_is_removed_in_free_air(default_scenario) -> None:
    scene, d = _squeezing(default_scenario, 0.03)  # 3 cm off the faces: no contact
    raw = np.linalg.norm(d.sensordata[scene.ft_force_adr["left"]:scene.ft_force_adr["left"] + 3])
    assert raw > 5.0  # the sensor does carry the palm (0.6 kg)
    for arm in ("left", "right"):
        np.testing.assert_allclose(_sensed(scene, d, arm), 0.0, atol=0.1)  # < 2 % of the 5.9 N it removes
        np.testing.assert_allclose(ContactWrenches(scene)(d)[arm], 0.0)


def test_a_listed_contact_without_a_force_row_pushes_nothing(default_scenario) -> None:
    """With a detection margin on the plates (1 mm, and as large a gap), MuJoCo lists contacts it leaves out of
    the solver (exclude, efc_address -1): they count as no push, and the palms' wrenches still agree with
    mj_contactForce contact by contact."""
    def detect_early(spec: mujoco.MjSpec) -> None:
        for arm in ("left", "right"):
            plate = spec.geom(f"{arm}_palm_plate")
            plate.margin = plate.gap = 1e-3

    scene, d = _squeezing(default_scenario, 0.0003, detect_early)
    plates = set(scene.palm_geoms.values())
    assert any(d.contact[i].efc_address == -1 for i in range(d.ncon)
               if {int(d.contact[i].geom1), int(d.contact[i].geom2)} & plates)
    ref = _by_mj_contact_force(scene, d)
    for arm in scene.palm_geoms:
        np.testing.assert_allclose(ContactWrenches(scene)(d)[arm], ref[arm], atol=1e-9)


def test_the_object_contact_stiffness_of_a_scenario_reaches_the_scene(default_scenario) -> None:
    """simulation.object_contact sets the palms' and the object's solref in MuJoCo's direct form; without it they
    keep the time-constant form."""
    from capturecli.robot.scene import CONTACT_SOLREF

    sim = type(default_scenario.simulation).model_validate(
        {**default_scenario.simulation.model_dump(), "object_contact": {"stiffness_1_s2": 1e5, "damping_1_s": 1200.0}})
    for s, want in ((default_scenario, CONTACT_SOLREF),
                    (default_scenario.model_copy(update={"simulation": sim}), (-1e5, -1200.0))):
        scene = build_scene(s)
        for g in (*scene.palm_geoms.values(), int(scene.model.body_geomadr[scene.object_body])):
            np.testing.assert_allclose(scene.model.geom_solref[g], want)
