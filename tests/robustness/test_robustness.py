"""`capture robustness` on a few trials: the same seed gives the same table, a rerun resumes, the CLI reports
the rate and refuses a scenario with nothing to draw."""

from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml

from capturecli.robustness.study import run_robustness, success_rate
from capturecli.sweep.results import reproducible_columns
from tests.helpers import run_cli, with_sections

WORLD = {"platform": {"speed_scale": {"uniform": [0.9, 1.1]}},
         "object": {"mass_scale": {"uniform": [0.8, 1.2]}, "start_offset_m": [{"uniform": [-0.02, 0.02]}, 0.0]}}
SENSOR = {"object_pose": {"rate_hz": 30.0, "latency_s": 0.05, "position_noise_m": 0.002}}


@pytest.fixture(scope="module")
def short(default_scenario):
    """V-A compressed to 10 s (4 s pre-contact), with a drawn world and an object sensor."""
    return with_sections(default_scenario, phases={"precontact_end_s": 4.0, "contact_end_s": 8.0,
                                                   "postcontact_end_s": 10.0}, world=WORLD, sensing=SENSOR)


@pytest.fixture(scope="module")
def study(short, tmp_path_factory):
    out = tmp_path_factory.mktemp("robust")
    return out, run_robustness(short, out, 2, seed=11, show_progress=False)


def test_trials_are_reproducible_and_resume(short, study, tmp_path) -> None:
    out, first = study
    df = first.table
    assert list(df.trial) == [0, 1]
    assert {"platform.speed_scale", "object.mass_scale", "object.start_offset_m[0]", "success", "failure_kind",
            "max_box_tracking_error_post_mm"} <= set(df.columns)
    assert df["platform.speed_scale"].between(0.9, 1.1).all() and df["platform.speed_scale"].nunique() == 2
    # a fresh folder, the same seed: the same drawn values and the same results
    again = run_robustness(short, tmp_path, 2, seed=11, show_progress=False).table
    cols = reproducible_columns(df)
    pd.testing.assert_frame_equal(df[cols], again[cols])
    # a rerun of the first folder runs nothing; a lost trial is run again and comes back the same
    trial_dirs = sorted((out / "cases").iterdir())
    stamps = {p.name: (p / "result.json").stat().st_mtime_ns for p in trial_dirs}
    (trial_dirs[1] / "result.json").unlink()
    resumed = run_robustness(short, out, 2, seed=11, show_progress=False).table
    pd.testing.assert_frame_equal(df[cols], resumed[cols])
    for p in trial_dirs:
        changed = (p / "result.json").stat().st_mtime_ns != stamps[p.name]
        assert changed == (p == trial_dirs[1])
    # another seed draws other worlds
    assert run_robustness(short, tmp_path / "other", 1, seed=12, show_progress=False).table[
        "platform.speed_scale"].iloc[0] != df["platform.speed_scale"].iloc[0]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["trials"] == 2 and summary["successes"] == int(df.success.sum())
    assert (out / "results.png").stat().st_size > 10_000


def test_the_success_rate_has_a_wilson_interval() -> None:
    r = success_rate(190, 200)
    assert r.rate == pytest.approx(0.95)
    assert r.ci_low == pytest.approx(0.9102, abs=1e-3) and r.ci_high == pytest.approx(0.9726, abs=1e-3)
    assert success_rate(0, 5).ci_low == 0.0 and success_rate(5, 5).ci_high == 1.0


def test_the_command_reports_and_refuses_what_has_nothing_to_draw(short, study, default_scenario, tmp_path) -> None:
    out, _ = study
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(short.model_dump(mode="json"), sort_keys=False))
    r = run_cli("robustness", str(path), "--trials", "2", "--seed", "11", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "success" in r.stdout and "95 % CI" in r.stdout
    plain = tmp_path / "plain.yaml"
    plain.write_text(yaml.safe_dump(default_scenario.model_dump(mode="json"), sort_keys=False))
    r = run_cli("robustness", str(plain), "--trials", "2", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "no `world` or `sensing` section" in r.stderr
    assert not (tmp_path / "x").exists()  # refused before anything was written
