"""Joint vectors in artifacts are the robot's: a 7 + 7 joint robot (Valkyrie) round-trips, its joints recorded;
the dual UR5's artifacts record nothing new; a reader refuses vectors of other joints than the robot has."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from capturecli.artifacts import PRECONTACT_PLAN, SIMULATION_LOG, ArtifactWriter, open_artifact
from capturecli.artifacts.joints import ROBOT_METADATA, JointLayout, artifact_layout
from capturecli.artifacts.precontact_plan import (
    JOINTS_TOPIC,
    JointTrajectoryPoint,
    check_plan_shape,
    read_precontact_plan,
    write_plan_channels,
)
from capturecli.artifacts.scene_view import TF_TOPIC, body_frames
from capturecli.artifacts.simulation_log import read_simulation_log, write_simulation_channels
from capturecli.errors import BadInput, DamagedArtifact
from capturecli.robot.model import palm_placement
from capturecli.robot.scene import build_scene
from capturecli.robot.stage_model import dual_arm_of_robot_file
from tests.artifacts.joint_samples import sample_plan, sample_record, valkyrie_scenario


@pytest.fixture(scope="module")
def valkyrie():
    return valkyrie_scenario()


@pytest.fixture(scope="module")
def arms():
    return dual_arm_of_robot_file("valkyrie")


def test_a_valkyrie_plan_round_trips_with_its_joints_recorded(tmp_path: Path, valkyrie, arms) -> None:
    assert arms.nq == 14 and arms.n_joints("left") == arms.n_joints("right") == 7
    plan = sample_plan(valkyrie, arms.nq)
    check_plan_shape(plan, arms.nq)
    p = tmp_path / "pre.mcap"
    with ArtifactWriter(p, PRECONTACT_PLAN, valkyrie) as w:
        write_plan_channels(w, plan)
    back = read_precontact_plan(p, valkyrie)
    for name in ("t_s", "q_rad", "qd_rad_s", "qdd_rad_s2"):
        np.testing.assert_array_equal(getattr(back, name), getattr(plan, name))
    assert back.q_precontact_rad.shape == (14,)
    a = open_artifact(p)
    assert a.joints == JointLayout.of(arms)
    assert a.joints.names["left"][0] == "leftShoulderPitch" and a.joints.q_slice("right") == slice(7, 14)
    assert artifact_layout(a) == artifact_layout(a, valkyrie) == JointLayout.of(arms)
    # the 3D view poses Valkyrie's bodies from the plan: its palms move as the plan's joints do
    tf = [m for _, m in a.messages(TF_TOPIC)]
    frames = {t.child_frame_id for t in tf[0].transforms}
    assert {"left_palm", "right_palm", "leftShoulderPitchLink"} <= frames


def test_a_valkyrie_simulation_log_round_trips(tmp_path: Path, valkyrie, arms) -> None:
    r = sample_record(valkyrie, arms.nq)
    p = tmp_path / "sim.mcap"
    with ArtifactWriter(p, SIMULATION_LOG, valkyrie) as w:
        write_simulation_channels(w, r)
    back, _ = read_simulation_log(p, valkyrie)
    for name in ("q_rad", "qd_rad_s", "q_cmd_rad", "qd_cmd_rad_s"):
        assert getattr(back, name).shape == (r.t_s.size, 14)
        np.testing.assert_array_equal(getattr(back, name), getattr(r, name))
    np.testing.assert_array_equal(back.F_r, r.F_r)
    assert open_artifact(p).joints == JointLayout.of(arms)


def test_writers_refuse_joint_vectors_of_another_robot(tmp_path: Path, valkyrie, default_scenario) -> None:
    with pytest.raises(ValueError, match=r"q_rad must be \(n, 14\)"), ArtifactWriter(
            tmp_path / "a.mcap", PRECONTACT_PLAN, valkyrie) as w:
        write_plan_channels(w, sample_plan(valkyrie, 12))
    with pytest.raises(ValueError, match="12"), ArtifactWriter(tmp_path / "b.mcap", SIMULATION_LOG,
                                                               default_scenario) as w:
        write_simulation_channels(w, sample_record(default_scenario, 14))
    assert not (tmp_path / "a.mcap").exists() and not (tmp_path / "b.mcap").exists()
    with pytest.raises(ValueError, match=r"\(40, 14\)"):
        check_plan_shape(sample_plan(valkyrie, 12), 14)


def test_the_dual_ur5_records_no_robot_and_reads_its_own_joints(tmp_path: Path, default_scenario) -> None:
    p = tmp_path / "pre.mcap"
    with ArtifactWriter(p, PRECONTACT_PLAN, default_scenario) as w:
        write_plan_channels(w, sample_plan(default_scenario, 12))
    a = open_artifact(p)
    assert a.joints is None
    layout = artifact_layout(a)
    assert layout.nq == 12 and layout.names["right"] == tuple(f"right_{j}" for j in (
        "shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"))


def test_a_reader_refuses_joint_vectors_the_robot_does_not_have(tmp_path: Path, valkyrie) -> None:
    p = tmp_path / "pre.mcap"
    plan = sample_plan(valkyrie, 12)  # written past the writer's check: 12 values a row for a 14-joint robot
    with ArtifactWriter(p, PRECONTACT_PLAN, valkyrie) as w:
        w.joint_layout()
        w.write_rows(JOINTS_TOPIC, JointTrajectoryPoint, plan.t_s, q_rad=plan.q_rad, qd_rad_s=plan.qd_rad_s,
                     qdd_rad_s2=plan.qdd_rad_s2)
    with pytest.raises(DamagedArtifact, match="q_rad has 12 values per row, but the robot 'valkyrie' has 14"):
        read_precontact_plan(p)


def test_a_robot_whose_joints_changed_since_is_refused(tmp_path: Path, valkyrie, arms) -> None:
    p = tmp_path / "pre.mcap"
    with ArtifactWriter(p, PRECONTACT_PLAN, valkyrie) as w:
        write_plan_channels(w, sample_plan(valkyrie, arms.nq))
    a = open_artifact(p)
    renamed = dataclasses.replace(a, joints=JointLayout({"left": ("a",) * 7, "right": ("b",) * 7}, "valkyrie"))
    with pytest.raises(BadInput, match="robot file changed"):
        artifact_layout(renamed, valkyrie)
    assert artifact_layout(renamed) == renamed.joints  # without a scenario: what the file says


def test_the_robot_record_name_is_reserved(tmp_path: Path, valkyrie) -> None:
    with pytest.raises(ValueError, match="reserved"), ArtifactWriter(tmp_path / "c.mcap", PRECONTACT_PLAN,
                                                                     valkyrie) as w:
        w.add_metadata(ROBOT_METADATA, {"name": "x"})


def test_body_frames_take_the_robots_joint_count(valkyrie, arms) -> None:
    scene = build_scene(valkyrie)
    t = np.array([0.0, 1.0])
    lim = arms.limits
    q = np.random.default_rng(1).uniform(lim.position_min_rad, lim.position_max_rad, (2, arms.nq))
    names, pos, _ = body_frames(scene, valkyrie, t, q)
    for arm in ("left", "right"):  # the palm sites where pinocchio puts them at q
        for i in range(2):
            np.testing.assert_allclose(pos[i, names.index(f"{arm}_palm")],
                                       palm_placement(arms, arms.new_data(), q[i], arm).translation, atol=1e-9)
    _, pos0, _ = body_frames(scene, valkyrie, t)  # q_init: 7 + 7 angles
    np.testing.assert_allclose(pos0[0, names.index("left_palm")], palm_placement(
        arms, arms.new_data(), np.asarray(valkyrie.robot.q_init_rad), "left").translation, atol=1e-9)
    with pytest.raises(ValueError, match=r"\(2, 14\)"):
        body_frames(scene, valkyrie, t, np.zeros((2, 12)))
