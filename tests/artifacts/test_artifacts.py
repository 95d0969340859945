"""Artifact I/O: round trips, provenance, atomic writes, and refusal of wrong or damaged files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from mcap.writer import Writer as McapWriter

from capturecli.artifacts import (
    PRECONTACT_PLAN,
    SCENE_TIMELINE,
    ArtifactKind,
    ArtifactWriter,
    message_type,
    open_artifact,
)
from capturecli.artifacts.foxglove import frame_transforms
from capturecli.errors import BadInput
from capturecli.scenario import scenario_hash
from capturecli.scenario.env import control_times, object_pose_riding
from capturecli.timeline import write_scene_timeline
from tests.helpers import DEFAULT_SCENARIO, run_cli

Sample = message_type("capture.test.Sample", [("t_s", "double"), ("q_rad", "double[]"), ("ok", "bool"),
                                             ("label", "string"), ("n", "int64")])


def _write_sample(path: Path, scenario, n: int = 50) -> np.ndarray:
    q = np.random.default_rng(0).normal(size=(n, 12))
    with ArtifactWriter(path, PRECONTACT_PLAN, scenario, params={"timeout_s": 10.0}) as w:
        w.write_rows("/sample", Sample, np.arange(n) * 0.01, q_rad=q, ok=np.ones(n, bool),
                     label=["a"] * n, n=np.arange(n))
        w.write("/tf", 0.0, frame_transforms(0.0, {"palm": (np.zeros(3), np.eye(3))}))
        w.summary["answer"] = np.float64(42.0)
    return q


def test_round_trip_and_provenance(tmp_path: Path, default_scenario) -> None:
    p = tmp_path / "a.mcap"
    q = _write_sample(p, default_scenario)
    a = open_artifact(p, kind="precontact-plan", scenario=default_scenario)
    assert (a.kind, a.schema_version, a.seed) == ("precontact-plan", PRECONTACT_PLAN.version, 0)
    assert a.scenario_hash == scenario_hash(default_scenario)
    assert a.params == {"timeout_s": 10.0} and a.summary == {"answer": 42.0}
    assert a.scenario() == default_scenario
    assert a.channels["/sample"].message_count == 50 and a.channels["/sample"].schema == "capture.test.Sample"
    assert a.channels["/tf"].schema == "foxglove.FrameTransforms"
    t = a.table("/sample")
    np.testing.assert_array_equal(t["q_rad"], q)
    np.testing.assert_allclose(t["t_s"], np.arange(50) * 0.01)
    assert t["ok"].all() and list(t["n"]) == list(range(50)) and t["label"][0] == "a"
    (_, tf), = list(a.messages("/tf"))
    assert tf.transforms[0].child_frame_id == "palm"


def test_crash_leaves_no_artifact_and_keeps_the_old_one(tmp_path: Path, default_scenario) -> None:
    p = tmp_path / "a.mcap"
    with pytest.raises(RuntimeError):
        with ArtifactWriter(p, PRECONTACT_PLAN, default_scenario) as w:
            w.write_rows("/sample", Sample, np.zeros(3), q_rad=np.zeros((3, 2)))
            raise RuntimeError("stage crashed")
    assert list(tmp_path.iterdir()) == []
    _write_sample(p, default_scenario)
    before = p.read_bytes()
    with pytest.raises(RuntimeError):
        with ArtifactWriter(p, PRECONTACT_PLAN, default_scenario):
            raise RuntimeError("stage crashed")
    assert p.read_bytes() == before and list(tmp_path.iterdir()) == [p]


def test_truncated_and_garbage_files_are_refused(tmp_path: Path, default_scenario) -> None:
    p = tmp_path / "a.mcap"
    _write_sample(p, default_scenario, n=2000)
    data = p.read_bytes()
    (tmp_path / "cut.mcap").write_bytes(data[: len(data) // 2])
    (tmp_path / "junk.mcap").write_bytes(b"not an mcap file at all" * 10)
    for name, why in (("cut.mcap", "cut short"), ("junk.mcap", "not an MCAP artifact")):
        with pytest.raises(BadInput, match=why):
            open_artifact(tmp_path / name)
        r = run_cli("inspect", str(tmp_path / name))
        assert r.returncode == 2 and "Traceback" not in r.stderr and name in r.stderr


def test_wrong_kind_version_scenario_and_foreign_mcap(tmp_path: Path, default_scenario) -> None:
    p = tmp_path / "a.mcap"
    _write_sample(p, default_scenario)
    with pytest.raises(BadInput, match="expected a simulation-log artifact"):
        open_artifact(p, kind="simulation-log")
    other = default_scenario.model_copy(update={"seed": 3})
    with pytest.raises(BadInput, match="differs from the given scenario"):
        open_artifact(p, scenario=other)
    old = tmp_path / "old.mcap"
    with ArtifactWriter(old, ArtifactKind("precontact-plan", 99, "x"), default_scenario):
        pass
    with pytest.raises(BadInput, match="schema version 99"):
        open_artifact(old)
    foreign = tmp_path / "foreign.mcap"
    with open(foreign, "wb") as f:
        w = McapWriter(f)
        w.start()
        w.finish()
    with pytest.raises(BadInput, match="not a capture artifact"):
        open_artifact(foreign)
    with pytest.raises(BadInput, match="no channel"):
        list(open_artifact(p).messages("/nope"))


def test_message_type_redefinition_is_refused() -> None:
    assert message_type("capture.test.Sample", [("t_s", "double"), ("q_rad", "double[]"), ("ok", "bool"),
                                                ("label", "string"), ("n", "int64")]) is Sample
    with pytest.raises(ValueError, match="already defined"):
        message_type("capture.test.Sample", [("t_s", "double")])


def test_scene_timeline_holds_env_t(tmp_path: Path, default_scenario) -> None:
    p = tmp_path / "scene.mcap"
    summary = write_scene_timeline(default_scenario, p)
    a = open_artifact(p, kind=SCENE_TIMELINE.name, scenario=default_scenario)
    t = control_times(default_scenario)
    assert summary.steps == len(t) == a.channels["/env/object"].message_count
    obj = a.table("/env/object")
    np.testing.assert_allclose(obj["t_s"], t, atol=1e-9)
    np.testing.assert_allclose(obj["position_m"], object_pose_riding(default_scenario, t).p_world_m, atol=1e-12)


def test_cli_scene_then_inspect(tmp_path: Path) -> None:
    out = tmp_path / "scene.mcap"
    r = run_cli("scene", str(DEFAULT_SCENARIO), "-o", str(out))
    assert r.returncode == 0, r.stderr
    r = run_cli("inspect", str(out))
    assert r.returncode == 0, r.stderr
    for text in ("scene-timeline", "/env/platform", "foxglove.FrameTransforms", "2001", "0.000 .. 20.000 s"):
        assert text in r.stdout
