"""optimise-postcontact end to end: the artifact, its summary and squeeze ramp, infeasibility reports, the
reproduction table, through the library and the CLI."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from capturecli.artifacts import open_artifact
from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory
from capturecli.errors import BadInput
from capturecli.interpolation import quintic_ramp
from capturecli.postcontact import optimise_postcontact, report_path
from capturecli.postcontact.table import build_table, markdown
from tests.helpers import DEFAULT_SCENARIO, SCENARIOS, run_cli
from tests.postcontact.conftest import scenario

SUMMARY_FIELDS = ("method", "status", "iterations", "solve_time_s", "stage_time_s", "cost_n2s", "peak_force_n",
                  "frame_P_origin_world_m", "first_wrench_left_object", "first_wrench_right_object",
                  "squeeze_force_n", "active_constraints")


def test_default_scenario_result(va_optimal, default_scenario) -> None:  # noqa: ANN001
    r, s = va_optimal, default_scenario
    assert all(k in r.summary for k in SUMMARY_FIELDS)
    assert r.summary["status"] == "solved" and r.summary["solver"] == "clarabel"
    # 5 kg held by friction mu 0.75 / margin 2 between two palms: each presses m g / (2 mu) = 65.4 N
    assert r.summary["squeeze_force_n"] == pytest.approx(65.4, abs=3.0)
    assert r.knots.t_s[0] == s.phases.contact_end_s and r.knots.t_s[-1] == pytest.approx(s.phases.postcontact_end_s)
    assert np.diff(r.trajectory.t_s) == pytest.approx(s.controller.period_s)
    np.testing.assert_allclose(r.knots.x[0], 0.0, atol=1e-12)  # frame P: the start is the origin
    np.testing.assert_allclose(r.knots.x[-1], np.r_[s.postcontact.goal.position_m, 0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(r.summary["frame_P_origin_world_m"], [0.1, 0.45, 0.6], atol=1e-12)
    assert r.summary["max_violation"]["friction_cone_n"] < 1e-4 and r.summary["max_violation"]["force_limits"] < 1e-4
    assert {a["constraint"] for a in r.summary["active_constraints"]} >= {"friction cone"}


def test_world_wrenches_are_the_object_wrenches_rotated(va_optimal) -> None:  # noqa: ANN001
    k = va_optimal.knots
    np.testing.assert_allclose(k.wrench_left_world, k.wrench_left_object, atol=1e-9)  # level box: O = W axes


def test_the_squeeze_ramp_reaches_the_first_wrench(va_optimal, default_scenario) -> None:  # noqa: ANN001
    r, s = va_optimal, default_scenario
    t0 = s.phases.precontact_end_s + s.controller.approach_duration_s
    squeeze = r.summary["squeeze_force_n"]
    assert r.squeeze_t_s[0] == pytest.approx(s.phases.precontact_end_s)
    assert r.squeeze_t_s[-1] == pytest.approx(s.phases.contact_end_s)
    np.testing.assert_allclose(r.squeeze_force_n, quintic_ramp(r.squeeze_t_s, t0, t0 + 1.0, 0.0, squeeze))
    assert np.all(r.squeeze_force_n[r.squeeze_t_s < t0] == 0.0) and r.squeeze_force_n[-1] == pytest.approx(squeeze)
    normals = [r.summary["first_wrench_left_object"][0], -r.summary["first_wrench_right_object"][0]]
    assert squeeze == pytest.approx(np.mean(normals))


def test_optimal_beats_naive_on_peak_force(va_optimal, va_naive) -> None:  # noqa: ANN001
    assert va_naive.summary["method"] == "naive"
    assert va_naive.summary["peak_force_n"] > va_optimal.summary["peak_force_n"] + 10.0
    assert va_naive.summary["cost_n2s"] >= va_optimal.summary["cost_n2s"] * (1 - 1e-3)
    assert va_naive.summary["limits_exceeded"]  # 0.2 N s in 10 ms pushes f_x past 80 N


def test_deterministic() -> None:
    a, b = (optimise_postcontact(scenario("paper_fig8_f20_s1")) for _ in range(2))
    np.testing.assert_array_equal(a.trajectory.x, b.trajectory.x)
    np.testing.assert_array_equal(a.trajectory.wrench_right_object, b.trajectory.wrench_right_object)


def test_cli_writes_a_readable_artifact(tmp_path: Path, default_scenario) -> None:  # noqa: ANN001
    out = tmp_path / "post.mcap"
    r = run_cli("optimise-postcontact", str(DEFAULT_SCENARIO), "-o", str(out))
    assert r.returncode == 0, r.stderr
    back = read_postcontact_trajectory(out, default_scenario)
    assert back.summary["method"] == "optimal" and len(back.knots.t_s) == default_scenario.postcontact.knots
    assert "squeeze" in r.stdout
    r = run_cli("optimise-postcontact", str(DEFAULT_SCENARIO), "-o", str(tmp_path / "naive.mcap"), "--method",
                "naive")
    assert r.returncode == 0 and read_postcontact_trajectory(tmp_path / "naive.mcap").summary["method"] == "naive"


def test_cli_infeasible_exits_3_with_a_report_and_no_artifact(tmp_path: Path) -> None:
    out = tmp_path / "post.mcap"
    r = run_cli("optimise-postcontact", str(SCENARIOS / "paper_fig8_f10_s1.yaml"), "-o", str(out))
    assert r.returncode == 3 and "Traceback" not in r.stderr
    text = " ".join(r.stderr.split())
    assert "13.3 N" in text and "10 N per component" in text
    assert not out.exists()
    rep = open_artifact(report_path(out), kind="postcontact-report")
    assert rep.summary["status"] == "infeasible" and rep.summary["force_limit_factor"] == pytest.approx(1.333, 1e-3)
    with pytest.raises(BadInput, match="postcontact-report"):
        read_postcontact_trajectory(report_path(out))


def test_cli_bad_input_exits_2(tmp_path: Path) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(DEFAULT_SCENARIO.read_text().replace("knots: 51", "knots: 1"))
    r = run_cli("optimise-postcontact", str(p), "-o", str(tmp_path / "x.mcap"))
    assert r.returncode == 2 and "postcontact.knots" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("optimise-postcontact", str(DEFAULT_SCENARIO), "--method", "magic")
    assert r.returncode == 2


def test_reproduction_table_reports_the_vb_findings() -> None:
    names = ["paper_fig8_f10_s1", "paper_fig8_f15_s1", "paper_fig8_f20_s1", "paper_fig8_f30_s1",
             "paper_fig8_f30_s06", "paper_fig8_f30_s04"]
    t = build_table([scenario(n) for n in names])
    found = {f.case: f.reproduced for f in t.findings}
    assert found == {"(10 N, 1 m)": "yes", "(15 N, 1 m)": "yes", "(20 N, 1 m)": "yes", "(30 N, 1 m)": "yes",
                     "(30 N, 0.6 m)": "yes", "(30 N, 0.4 m)": "yes"}
    text = markdown(t)
    assert text.count("\n| paper_fig8_") == len(names) and "| V-B case" in text


def test_cli_table_writes_markdown(tmp_path: Path) -> None:
    out = tmp_path / "table.md"
    r = run_cli("postcontact-table", str(DEFAULT_SCENARIO), "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "| paper_va_5kg |" in out.read_text()


def test_a_yawed_box_gives_the_same_capture_in_the_world(va_optimal, default_scenario) -> None:  # noqa: ANN001
    """The default capture with the box turned 90 deg about z (its +y face now faces the left arm): the same
    effort, and its world-frame wrenches are the level box's (whose O is W). Catches R vs R^T mistakes that a
    level box cannot see."""
    from capturecli.scenario import scenario_from_text

    text = DEFAULT_SCENARIO.read_text()
    for old, new in (("size_m: [0.25, 0.2, 0.2]", "size_m: [0.2, 0.25, 0.2]"),
                     ("pose: {position_m: [-0.5, 0.45, 0.6]}",
                      "pose: {position_m: [-0.5, 0.45, 0.6], rpy_rad: [0.0, 0.0, 1.5707963267948966]}"),
                     ('left: {face: "-x"}', 'left: {face: "+y"}'), ('right: {face: "+x"}', 'right: {face: "-y"}'),
                     ("rpy_rad: [0.0, 0.0, 0.0]}\n  wrench", "rpy_rad: [0.0, 0.0, 1.5707963267948966]}\n  wrench")):
        assert old in text, old
        text = text.replace(old, new)
    yawed = optimise_postcontact(scenario_from_text(text), "optimal")
    assert yawed.summary["objective_n2s"] == pytest.approx(va_optimal.summary["objective_n2s"], rel=1e-7)
    for arm in ("left", "right"):
        np.testing.assert_allclose(getattr(yawed.knots, f"wrench_{arm}_world"),
                                   getattr(va_optimal.knots, f"wrench_{arm}_object"), atol=1e-5)
    np.testing.assert_allclose(yawed.knots.x[:, :3], va_optimal.knots.x[:, :3], atol=1e-7)
