"""The platform is kinematic: it follows env(t) at every physics step, and a box left on it stays put."""

from __future__ import annotations

import mujoco
import numpy as np

from capturecli.robot.scene import KinematicPlatform, build_scene, set_env, set_robot
from capturecli.scenario import Scenario
from tests.helpers import with_sections


def _ride(s: Scenario, seconds: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The box's position relative to the platform at the start and after `seconds` of physics (robot at its
    start posture, not touching anything), and the platform's largest deviation from env(t) (m)."""
    scene = build_scene(s)
    m, d = scene.model, scene.new_data()
    set_env(scene, d, s, 0.0)
    q0 = np.r_[s.robot.left.q_init_rad, s.robot.right.q_init_rad]
    set_robot(scene, d, q0, np.zeros(12))
    d.act[m.actuator_actadr[scene.robot_actuators]] = q0
    mujoco.mj_forward(m, d)
    h = m.opt.timestep
    n = int(round(seconds / h))
    plat = KinematicPlatform(scene, s, 0.0, h, n)
    pq, oq = scene.platform_qpos, scene.object_qpos
    rel0 = d.qpos[oq:oq + 3] - d.qpos[pq:pq + 3]
    worst = 0.0
    for i in range(n):
        plat.place(d, i)
        mujoco.mj_step(m, d)
        expected = s.platform.motion.pose_at((i + 1) * h).p_world_m[0]
        worst = max(worst, float(np.abs(d.qpos[pq:pq + 3] - expected).max()))
    rel = d.qpos[oq:oq + 3] - s.platform.motion.pose_at(d.time).p_world_m[0]
    assert not any(scene.model.geom(int(g)).name.startswith(("left_", "right_")) for g in d.contact.geom.ravel())
    return rel0, rel, worst


def test_a_box_off_centre_on_the_moving_platform_does_not_creep(default_scenario: Scenario) -> None:
    data = default_scenario.model_dump(mode="json")
    off = with_sections(default_scenario, object={**data["object"], "pose": {
        "position_m": [data["object"]["pose"]["position_m"][0] + 0.1, *data["object"]["pose"]["position_m"][1:]]}})
    rel0, rel, worst = _ride(off, 10.0)
    drift = np.linalg.norm((rel - rel0)[:2])
    assert drift < 1e-4, f"the box crept {drift * 1e3:.4f} mm on the platform"  # the issue: < 0.1 mm in 10 s
    assert abs((rel - rel0)[2]) < 2e-4  # it settles into the contact (a fraction of a millimetre), no more
    assert worst < 1e-9  # the platform is exactly where env(t) says, step after step
