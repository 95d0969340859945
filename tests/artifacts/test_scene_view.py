"""The Foxglove 3D view of every artifact (obstacles_crossing: robot, box, platform, two obstacles): the
`/scene` entities and the `/tf` frames they hang on, checked against the artifacts' own poses (which other
code computed: the planner's palm poses with pinocchio, the simulator's box and palms); the late channels
of a simulation log; the MuJoCo model export."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from capturecli.artifacts import open_artifact
from capturecli.artifacts.simulation_log import (
    BOX_DESIRED_TOPIC,
    ERRORS_TOPIC,
    JOINTS_TOPIC,
    RELATIVE_FORCE_TOPIC,
    read_simulation_log,
)
from capturecli.pipeline import run_stages
from capturecli.robot.export import START_KEY, scene_mjcf
from capturecli.robot.mjcf import ARMS
from capturecli.robot.scene import build_scene
from capturecli.robot.ur5 import JOINT_NAMES
from capturecli.scenario import Scenario, load_scenario
from capturecli.spatial import rotation_from_quat_wxyz
from capturecli.timeline import write_scene_timeline
from tests.helpers import SCENARIOS

LINKS = [f"{arm}_{link}_link" for arm in ARMS for link in ("shoulder", "upper_arm", "forearm", "wrist_1", "wrist_2",
                                                          "wrist_3", "palm")]


@pytest.fixture(scope="module")
def crossing() -> Scenario:
    return load_scenario(SCENARIOS / "obstacles_crossing.yaml")


@pytest.fixture(scope="module")
def artifacts(crossing: Scenario, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("crossing")
    outcomes = run_stages(crossing, d, ["optimise-postcontact", "plan-precontact", "simulate-contact"])
    assert [o.status for o in outcomes] == ["ok"] * 3, [o.message for o in outcomes]
    write_scene_timeline(crossing, d / "scene.mcap")
    return {"scene": d / "scene.mcap", "pre": d / "pre.mcap", "post": d / "post.mcap", "sim": d / "sim.mcap"}


def _transforms(path: Path) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Times (n,) and each frame's positions (n, 3) and quaternions wxyz (n, 4) from /tf."""
    t, pos, quat = [], {}, {}
    for ti, msg in open_artifact(path).messages("/tf"):
        t.append(ti)
        for tf in msg.transforms:
            assert tf.parent_frame_id == "world"
            pos.setdefault(tf.child_frame_id, []).append([tf.translation.x, tf.translation.y, tf.translation.z])
            quat.setdefault(tf.child_frame_id, []).append([tf.rotation.w, tf.rotation.x, tf.rotation.y, tf.rotation.z])
    return np.array(t), {k: np.array(v) for k, v in pos.items()}, {k: np.array(v) for k, v in quat.items()}


@pytest.mark.parametrize("kind", ["scene", "pre", "post", "sim"])
def test_every_artifact_shows_robot_box_platform_and_obstacles(artifacts, crossing, kind) -> None:
    a = open_artifact(artifacts[kind])
    (_, update), = list(a.messages("/scene"))
    entities = {e.id: e for e in update.entities}
    wanted = ["object", "platform", *(f"obstacle_{o.name}" for o in crossing.obstacles), *LINKS]
    assert set(wanted) <= set(entities), sorted(set(wanted) - set(entities))
    for name in wanted:
        e = entities[name]
        assert e.frame_id == name and e.frame_locked
        assert len(e.cubes) + len(e.cylinders) + len(e.spheres) > 0, name
    # every collision geom of the MuJoCo scene is drawn: a capsule as a cylinder and two end spheres
    m = build_scene(crossing).model
    for name in wanted:
        kinds = [m.geom_type[g] for g in range(m.ngeom) if m.body(m.geom_bodyid[g]).name == name]
        e, G = entities[name], mujoco.mjtGeom
        assert len(e.cylinders) == kinds.count(G.mjGEOM_CAPSULE) + kinds.count(G.mjGEOM_CYLINDER), name
        assert len(e.spheres) == 2 * kinds.count(G.mjGEOM_CAPSULE) + kinds.count(G.mjGEOM_SPHERE), name
        assert len(e.cubes) == kinds.count(G.mjGEOM_BOX), name
    (box,) = entities["object"].cubes
    assert [box.size.x, box.size.y, box.size.z] == pytest.approx(crossing.object.size_m)
    # every entity's frame is on /tf at every sample of the artifact
    t, pos, _ = _transforms(artifacts[kind])
    assert len(t) > 100 and all(len(pos[name]) == len(t) for name in wanted)


def test_the_plans_robot_is_where_the_planner_put_its_palms(artifacts) -> None:
    """/tf comes from MuJoCo kinematics of /plan/joints; /plan/palms from the planner's pinocchio model."""
    a = open_artifact(artifacts["pre"])
    palms = a.table("/plan/palms")
    t, pos, quat = _transforms(artifacts["pre"])
    assert np.allclose(t, palms["t_s"], rtol=0, atol=1e-9)  # log times, to the nanosecond
    for arm in ARMS:
        assert np.abs(pos[f"{arm}_palm"] - palms[f"{arm}_position_m"]).max() < 1e-9
        R_tf, R_plan = rotation_from_quat_wxyz(quat[f"{arm}_palm"]), rotation_from_quat_wxyz(palms[f"{arm}_quat_wxyz"])
        assert np.abs(R_tf - R_plan).max() < 1e-9
    # the arms move in the plan (not a static robot) and the box rides the platform
    assert np.ptp(pos["left_wrist_3_link"], axis=0).max() > 0.05
    assert np.abs(pos["object"][:, :2] - pos["platform"][:, :2]).max() < 1e-12


def test_the_simulated_scene_follows_the_simulation(artifacts) -> None:
    record, _ = read_simulation_log(artifacts["sim"])
    t, pos, quat = _transforms(artifacts["sim"])
    assert np.allclose(t, record.t_s, rtol=0, atol=1e-9)
    assert np.abs(pos["object"] - record.box_position_m).max() < 1e-12
    assert np.abs(pos["platform"] - record.platform_position_m).max() < 1e-12
    for arm in ARMS:  # the simulator logged its palm sites; /tf recomputes them from the logged joint angles
        assert np.abs(pos[f"{arm}_palm"] - record.palm_position_m[arm]).max() < 1e-9
    obstacle = open_artifact(artifacts["scene"]).table("/env/obstacles/overhead_load")
    assert np.abs(pos["obstacle_overhead_load"] - obstacle["position_m"][:len(t)]).max() < 1e-12


def test_the_post_contact_scene_carries_the_box_along_the_trajectory(artifacts) -> None:
    a = open_artifact(artifacts["post"])
    tr = a.table("/post/trajectory")
    t, pos, _ = _transforms(artifacts["post"])
    origin = np.asarray(a.summary["frame_P_origin_world_m"])
    assert np.allclose(t, tr["t_s"], rtol=0, atol=1e-9)
    assert np.abs(pos["object"] - (origin + tr["x"][:, :3])).max() < 1e-12


def test_controller_channels_start_when_they_have_values(artifacts) -> None:
    a = open_artifact(artifacts["sim"])
    record, _ = read_simulation_log(artifacts["sim"])
    n = a.channels[JOINTS_TOPIC].message_count
    first = np.flatnonzero(~np.isnan(record.F_r[:, 0]))[0]
    for topic in (BOX_DESIRED_TOPIC, RELATIVE_FORCE_TOPIC, ERRORS_TOPIC):
        table = a.table(topic)
        assert 0 < len(table["t_s"]) < n, topic
        values = np.column_stack([np.asarray(v, dtype=float).reshape(len(table["t_s"]), -1)
                                  for k, v in table.items() if k != "t_s"])
        assert np.isfinite(values).any(axis=1).all(), f"{topic} has a message without values"
    assert a.table(RELATIVE_FORCE_TOPIC)["t_s"][0] == record.t_s[first]
    # the reader gives the record its full length back (NaN before the controller starts)
    assert record.F_r.shape == (n, 6) and np.isnan(record.F_r[:first]).all()
    assert record.box_position_desired_m.shape == (n, 3)


def test_the_exported_model_loads_in_mujoco_with_the_scene_at_t0(crossing, tmp_path: Path) -> None:
    path = tmp_path / "scene.xml"
    path.write_text(scene_mjcf(crossing))
    m = mujoco.MjModel.from_xml_path(str(path))
    bodies = {m.body(i).name for i in range(m.nbody)}
    assert {"robot", "object", "platform", *(f"obstacle_{o.name}" for o in crossing.obstacles), *LINKS} <= bodies
    assert m.body("object").mass[0] == pytest.approx(crossing.object.mass_kg)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key(START_KEY).id)
    q0 = np.r_[crossing.robot.arm("left").q_init_rad, crossing.robot.arm("right").q_init_rad]
    joints = [m.joint(f"{arm}_{j}").qposadr[0] for arm in ARMS for j in JOINT_NAMES]
    assert np.allclose(d.qpos[joints], q0)
    mujoco.mj_forward(m, d)
    box0 = crossing.object.pose.position_m
    assert np.allclose(d.xpos[m.body("object").id], box0)
    for _ in range(200):  # the servos hold the start posture
        mujoco.mj_step(m, d)
    assert np.abs(d.qpos[joints] - q0).max() < 1e-3
