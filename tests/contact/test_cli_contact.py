"""`capture simulate-contact` as a user runs it: real input artifacts in, a simulation log out; bad inputs
give exit 2 and no output file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from capturecli.artifacts import POSTCONTACT_TRAJECTORY, PRECONTACT_PLAN, ArtifactWriter
from capturecli.artifacts.postcontact_trajectory import write_trajectory_channels
from capturecli.artifacts.precontact_plan import write_plan_channels
from capturecli.artifacts.simulation_log import PHASE_NAMES, read_simulation_log
from capturecli.contact.references import Phase
from capturecli.scenario import load_scenario
from tests.contact.inputs import joint_plan, lift_trajectory, precontact_posture
from tests.helpers import DEFAULT_SCENARIO, SCENARIOS, run_cli


@pytest.fixture(scope="module")
def artifacts(tmp_path_factory) -> tuple[Path, Path]:
    s = load_scenario(DEFAULT_SCENARIO)
    d = tmp_path_factory.mktemp("contact")
    pre, post = d / "pre.mcap", d / "post.mcap"
    with ArtifactWriter(pre, PRECONTACT_PLAN, s) as w:
        write_plan_channels(w, joint_plan(s, precontact_posture(s)))
    result = lift_trajectory(s)
    with ArtifactWriter(post, POSTCONTACT_TRAJECTORY, s) as w:
        write_trajectory_channels(w, result)
        w.summary.update(result.summary)
    return pre, post


def test_simulate_contact_writes_a_simulation_log(artifacts, tmp_path: Path) -> None:
    pre, post = artifacts
    out = tmp_path / "sim.mcap"
    p = run_cli("simulate-contact", str(DEFAULT_SCENARIO), "--pre", str(pre), "--post", str(post), "-o", str(out))
    assert p.returncode == 0, p.stderr
    assert "success" in p.stdout and "box tracking" in p.stdout
    record, summary = read_simulation_log(out, load_scenario(DEFAULT_SCENARIO))
    assert record.t_s.shape == (2001,) and record.q_rad.shape == (2001, 12)
    assert summary["success"] is True and summary["max_box_tracking_error_post_mm"] <= 2.5
    assert [e.kind for e in record.events if e.kind == "contact_made"] == ["contact_made"] * 2
    assert [PHASE_NAMES[i] for i in np.unique(record.phase)] == [p.name.lower() for p in Phase]
    post_rows = record.phase == Phase.POSTCONTACT
    assert np.all(np.isfinite(record.F_r[post_rows])) and np.all(np.isnan(record.F_r[record.phase == 0]))
    assert np.nanmax(np.linalg.norm(record.box_position_error_m[post_rows], axis=1)) <= 2.5e-3
    arms = summary["arm_check"]  # the carried trajectory was checked against the arms before the simulation
    assert arms["feasible"] is True and 0.0 < arms["peak_torque_ratio"]["left"]["ratio"] < 1.0
    assert "arms (planned)" in p.stdout


def test_bad_inputs_exit_2_and_write_nothing(artifacts, tmp_path: Path) -> None:
    pre, post = artifacts
    out = tmp_path / "sim.mcap"
    swapped = run_cli("simulate-contact", str(DEFAULT_SCENARIO), "--pre", str(post), "--post", str(pre), "-o", str(out))
    assert swapped.returncode == 2 and "expected a precontact-plan artifact" in swapped.stderr
    other = run_cli("simulate-contact", str(SCENARIOS / "paper_fig7_10kg_004.yaml"), "--pre", str(pre), "--post",
                    str(post), "-o", str(out))
    assert other.returncode == 2 and "differs from the given scenario" in other.stderr
    missing = run_cli("simulate-contact", str(DEFAULT_SCENARIO), "--pre", str(tmp_path / "nope.mcap"), "--post",
                      str(post), "-o", str(out))
    assert missing.returncode == 2 and "no such artifact" in missing.stderr
    assert "Traceback" not in swapped.stderr + other.stderr + missing.stderr
    assert not out.exists()


def test_a_failed_capture_exits_1_and_keeps_its_log(artifacts, tmp_path: Path) -> None:
    """Squeezing with 8 N (friction holds 6 N per palm, the box weighs 49 N): the box slips and falls."""
    pre, _ = artifacts
    s = load_scenario(DEFAULT_SCENARIO)
    weak = tmp_path / "weak.mcap"
    result = lift_trajectory(s, squeeze_n=8.0)
    with ArtifactWriter(weak, POSTCONTACT_TRAJECTORY, s) as w:
        write_trajectory_channels(w, result)
        w.summary.update(result.summary)
    out = tmp_path / "sim.mcap"
    p = run_cli("simulate-contact", str(DEFAULT_SCENARIO), "--pre", str(pre), "--post", str(weak), "-o", str(out))
    assert p.returncode == 1 and "the capture failed" in p.stderr
    record, summary = read_simulation_log(out)
    kinds = {e.kind for e in record.events}
    assert summary["success"] is False and kinds & {"slip", "dropped", "contact_lost"}
