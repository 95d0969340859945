"""`write_recording`: the .rrd verifies, and its content read back by the rerun-sdk (entities, row counts)
matches the artifacts' message counts, for the whole capture and for any subset of artifacts."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
import rerun as rr

from capturecli.artifacts import open_artifact
from capturecli.artifacts.simulation_log import read_simulation_log
from capturecli.errors import BadInput
from capturecli.replay.recording import write_recording
from capturecli.replay.rrd import rrd_rows, verify_rrd
from capturecli.robot.scene import build_scene, set_robot

ROBOT_LINKS = [f"world/{arm}_{link}" for arm in ("left", "right") for link in (
    "base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link",
    "palm_link")]


def _count(path: Path, topic: str) -> int:
    return open_artifact(path).channels[topic].message_count


@pytest.fixture(scope="module")
def full(va: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict, dict]:
    out = tmp_path_factory.mktemp("rrd") / "capture.rrd"
    summary = write_recording([va["pre"], va["post"], va["sim"]], out)
    return out, summary, rrd_rows(out)


def test_the_recording_verifies_and_lists_every_part_of_the_capture(full, va) -> None:
    out, summary, rows = full
    assert verify_rrd(out) == 1
    assert summary["size_bytes"] == out.stat().st_size > 100_000
    n_sim = _count(va["sim"], "/sim/joints")
    for link in ROBOT_LINKS + ["world/object", "world/platform", "world/palms/left", "world/palms/right"]:
        assert rows[link]["Transform3D:translation"] == n_sim, link
    # collision geometry: static children of the links (one row each)
    assert rows["world/left_upper_arm_link/left_upper_arm_link_c1"]["Capsules3D:lengths"] == 1
    assert rows["world/object/object"]["Boxes3D:half_sizes"] == 1
    assert rows["world/forces/left"]["Arrows3D:vectors"] == n_sim
    assert rows["world/paths/precontact/left_palm"]["LineStrips3D:strips"] == 1
    assert rows["world/paths/postcontact/optimal"]["LineStrips3D:strips"] == 1
    assert rows["plots/relative_force/actual_n"]["Scalars:scalars"] == _count(va["sim"], "/sim/relative_force")
    assert rows["plots/tracking/box_error_mm"]["Scalars:scalars"] == _count(va["sim"], "/sim/errors")
    # rows without a value are left out, as in the artifacts: the controller's before contact, the peak
    # force at the last instant (nothing comes after it)
    assert rows["plots/relative_force/actual_n"]["Scalars:scalars"] < n_sim
    peak = read_simulation_log(va["sim"])[0].peak_force_n["right"]
    assert rows["plots/palm_force/right_peak"]["Scalars:scalars"] == int(np.isfinite(peak).sum()) == n_sim - 1
    assert rows["plots/plan/q/left"]["Scalars:scalars"] == _count(va["pre"], "/plan/joints")
    assert rows["plots/post/optimal/position_m"]["Scalars:scalars"] == _count(va["post"], "/post/trajectory")
    assert rows["plots/post/optimal/squeeze_ramp_n"]["Scalars:scalars"] == _count(va["post"], "/post/squeeze_ramp")
    # the events log: each phase start, each logged event, and the verdict
    n_events = _count(va["sim"], "/sim/phase") + _count(va["sim"], "/sim/events") + 1
    assert rows["events"]["TextLog:text"] == n_events


def test_the_summary_row_counts_are_what_the_file_holds(full) -> None:
    _, summary, rows = full
    assert summary["entities"] == len(summary["entity_rows"]) > 40
    for entity, n in summary["entity_rows"].items():
        counted = {c: r for c, r in rows[entity].items() if r == n}
        assert counted, f"{entity}: {n} rows sent, the file has {rows[entity]}"
    assert summary["poses_from"] == {"arms": "simulation", "box": "simulation"}
    assert summary["time_range_s"] == [0.0, 20.0]


def test_joint_rows_of_several_values_keep_one_row_per_instant(full, va) -> None:
    _, _, rows = full
    n = _count(va["sim"], "/sim/joints")
    # 6 joint angles per row: the partition keeps n rows, not 6 n
    assert rows["plots/joints/q/left"]["Scalars:scalars"] == n
    assert rows["plots/joints/qd/right"]["Scalars:scalars"] == n


def test_the_arms_are_posed_where_the_simulation_logged_its_palms(va) -> None:
    """The link poses sent are MuJoCo kinematics of the logged joint angles: the palm sites they place match
    the palm poses the simulation logged, to round-off (a joint-order or left/right mix-up would not)."""
    rec, _ = read_simulation_log(va["sim"])
    scene = build_scene(open_artifact(va["sim"]).scenario())
    d = mujoco.MjData(scene.model)
    for i in np.linspace(0, rec.t_s.size - 1, 12).astype(int):
        set_robot(scene, d, rec.q_rad[i])
        mujoco.mj_kinematics(scene.model, d)
        for arm in ("left", "right"):
            np.testing.assert_allclose(d.site_xpos[scene.palm_site[arm]], rec.palm_position_m[arm][i], atol=1e-9)


def test_no_time_series_is_logged_row_by_row(va, tmp_path, monkeypatch) -> None:
    """Everything that changes over time goes through send_columns; `log` is only for static data."""
    temporal_logs: list[str] = []
    real_log = rr.RecordingStream.log

    def log(self, entity_path, *args, static: bool = False, **kwargs):
        if not static and entity_path.split("/")[0] in ("world", "plots", "events"):  # not the blueprint's
            temporal_logs.append(entity_path)
        return real_log(self, entity_path, *args, static=static, **kwargs)

    monkeypatch.setattr(rr.RecordingStream, "log", log)
    write_recording([va["pre"], va["post"], va["sim"]], tmp_path / "c.rrd")
    assert temporal_logs == []


@pytest.mark.parametrize("subset", ["pre", "post", "post+naive", "sim", "scene", "obstacles", "report"])
def test_any_subset_of_artifacts_makes_a_recording(subset, va, scenes, paper_run, tmp_path) -> None:
    report = next(o.artifact for o in paper_run.fig8 if o.status == "infeasible")
    paths = {"pre": [va["pre"]], "post": [va["post"]], "post+naive": [va["post"], va["post_naive"]],
             "sim": [va["sim"]], "scene": [scenes["default"]], "obstacles": [scenes["obstacles"]],
             "report": [report]}[subset]
    out = tmp_path / f"{subset}.rrd"
    summary = write_recording(paths, out)
    assert verify_rrd(out) == 1
    rows = rrd_rows(out)
    for entity, n in summary["entity_rows"].items():
        assert n in rows[entity].values(), entity
    # the arms and the box are always drawn
    assert "world/left_upper_arm_link/left_upper_arm_link_c1" in rows
    assert "world/object/object" in rows
    if subset == "pre":
        n = _count(va["pre"], "/plan/joints")
        assert rows["world/right_wrist_3_link"]["Transform3D:translation"] == n
        assert summary["poses_from"]["arms"] == "plan"
    if subset == "post+naive":
        assert rows["plots/post/naive/force_left_n"]["Scalars:scalars"] == _count(va["post_naive"], "/post/trajectory")
        assert "world/paths/postcontact/naive" in rows
        # arms without joint angles: fixed at q_init (static)
        assert "Transform3D:translation" in rows["world/left_upper_arm_link"]
        assert "world/left_upper_arm_link" not in summary["entity_rows"]
    if subset == "obstacles":
        for name in ("overhead_load", "hover_sphere"):
            assert (rows[f"world/obstacle_{name}"]["Transform3D:translation"]
                    == _count(scenes["obstacles"], f"/env/obstacles/{name}"))
    if subset == "scene":
        assert rows["world/platform"]["Transform3D:translation"] == _count(scenes["default"], "/env/platform")
    if subset == "report":
        assert rows["events/post/infeasible"]["TextLog:text"] == 1


def test_the_pipeline_replay_stage_wrote_a_verified_recording(va) -> None:
    assert verify_rrd(va["rrd"]) == 1
    assert rrd_rows(va["rrd"])["world/object"]["Transform3D:translation"] == _count(va["sim"], "/sim/box")


def test_bad_inputs_leave_the_old_recording_alone(va, paper_run, tmp_path) -> None:
    out = tmp_path / "keep.rrd"
    out.write_bytes(b"old")
    other = next(o.artifact for o in paper_run.fig8 if o.status == "infeasible")
    with pytest.raises(BadInput, match="different scenarios"):
        write_recording([va["pre"], other], out)
    with pytest.raises(BadInput, match="second"):
        write_recording([va["post"], va["post"]], out)
    with pytest.raises(BadInput, match="no artifacts"):
        write_recording([], out)
    with pytest.raises(BadInput, match=r"\*\.rrd"):
        write_recording([va["pre"]], tmp_path / "x.mcap")
    garbage = tmp_path / "garbage.mcap"
    garbage.write_bytes(b"not an mcap file at all")
    with pytest.raises(BadInput, match="not an MCAP artifact"):
        write_recording([garbage], out)
    assert out.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["garbage.mcap", "keep.rrd"]  # no temporary left


def test_same_artifacts_same_recording_content(va, tmp_path) -> None:
    a = write_recording([va["post"], va["pre"]], tmp_path / "a.rrd")
    b = write_recording([va["pre"], va["post"]], tmp_path / "b.rrd")
    assert a["entity_rows"] == b["entity_rows"]

    def data(path: Path) -> dict:  # blueprint entities (views, containers) carry random ids: left out
        return {k: v for k, v in rrd_rows(path).items() if k.split("/")[0] in ("world", "plots", "events")}

    assert data(tmp_path / "a.rrd") == data(tmp_path / "b.rrd")
