"""Replay of a robot other than the dual UR5 (Valkyrie, 7 + 7 arm joints): joint plots per arm with one series
per joint named after it, its bodies in the 3D view, Fig 5 drawn from its scene."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from capturecli.artifacts import PRECONTACT_PLAN, SIMULATION_LOG, ArtifactWriter
from capturecli.artifacts.precontact_plan import write_palm_channels, write_plan_channels
from capturecli.artifacts.simulation_log import write_simulation_channels
from capturecli.replay.figures import write_figures
from capturecli.replay.inputs import load_inputs
from capturecli.replay.recording import write_recording
from capturecli.replay.rrd import rrd_rows
from capturecli.replay.series import log_series
from capturecli.robot.stage_model import dual_arm_of_robot_file
from tests.artifacts.joint_samples import sample_palms, sample_plan, sample_record, valkyrie_scenario


@pytest.fixture(scope="module")
def valkyrie_artifacts(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    s, nq = valkyrie_scenario(), dual_arm_of_robot_file("valkyrie").nq
    d = tmp_path_factory.mktemp("valkyrie")
    out = {"pre": d / "pre.mcap", "sim": d / "sim.mcap"}
    plan = sample_plan(s, nq)
    with ArtifactWriter(out["pre"], PRECONTACT_PLAN, s) as w:
        write_plan_channels(w, plan)
        write_palm_channels(w, sample_palms(s, plan))
    with ArtifactWriter(out["sim"], SIMULATION_LOG, s) as w:
        write_simulation_channels(w, sample_record(s, nq))
        w.summary.update({"success": True, "postcontact_method": "optimal"})
    return out


class _Recorder:
    """A ColumnSender stand-in that keeps the series it is given."""

    def __init__(self) -> None:
        self.series: dict[str, tuple[np.ndarray, list[str]]] = {}

    def scalars(self, entity, t_s, values, names, colors=None) -> None:
        self.series[entity] = (np.asarray(values), list(names))

    def text_log(self, *args, **kwargs) -> None:
        pass


def test_joint_plots_have_one_series_per_joint_of_each_arm(valkyrie_artifacts) -> None:
    arms = dual_arm_of_robot_file("valkyrie")
    rec = _Recorder()
    inp = load_inputs([valkyrie_artifacts["pre"], valkyrie_artifacts["sim"]])
    log_series(rec, inp)  # type: ignore[arg-type]
    for prefix, source in (("plots/joints", inp.sim.record), ("plots/plan", inp.plan.plan)):
        for arm in ("left", "right"):
            values, names = rec.series[f"{prefix}/q/{arm}"]
            assert names == [f"{n} (rad)" for n in arms.joint_names[arm]]
            np.testing.assert_array_equal(values, source.q_rad[:, arms.q_slice[arm]])
            values, names = rec.series[f"{prefix}/qd/{arm}"]
            assert values.shape[1] == 7 and names[0] == f"{arm}ShoulderPitch (rad/s)"


def test_the_recording_poses_the_robots_bodies(valkyrie_artifacts, tmp_path: Path) -> None:
    out = tmp_path / "capture.rrd"
    summary = write_recording([valkyrie_artifacts["pre"], valkyrie_artifacts["sim"]], out)
    assert summary["poses_from"]["arms"] == "simulation"
    rows = rrd_rows(out)
    n = summary["entity_rows"]["plots/joints/q/left"]
    assert n > 0 and summary["entity_rows"]["plots/plan/q/right"] > 0
    assert "world/leftShoulderPitchLink" in rows and "world/rightPalm" in rows


def test_fig5_draws_the_robot_from_its_scene(valkyrie_artifacts, tmp_path: Path) -> None:
    figures = write_figures([valkyrie_artifacts["sim"]], tmp_path)
    names = {f.path.name for f in figures}
    assert "fig5_capture.png" in names
    assert all(f.path.stat().st_size > 10_000 for f in figures)
    plan_only = write_figures([valkyrie_artifacts["pre"]], tmp_path / "plan")
    assert [f.path.name for f in plan_only] == ["fig5_capture.png"]
