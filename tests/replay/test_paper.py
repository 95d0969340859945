"""`capture paper`: the report quotes the artifacts' summaries (not typed-in numbers) beside the paper's."""

from __future__ import annotations

import json
import re

import numpy as np

from capturecli.artifacts import open_artifact
from capturecli.replay.report import (
    PAPER_DESIRED_FORCE_N,
    PAPER_NAIVE_PEAK_N,
    PAPER_TRACKING_ERROR_MM,
    PAPER_VB_PEAK_N,
    fig6_medians,
)


def test_the_report_quotes_the_simulations(paper_run, va) -> None:
    text = (paper_run.out / "report.md").read_text()
    opt, naive = open_artifact(va["sim"]).summary, open_artifact(va["sim_naive"]).summary
    row = next(line for line in text.splitlines() if line.startswith("| max box tracking error"))
    assert f"{PAPER_TRACKING_ERROR_MM:g} mm" in row
    assert f"{opt['max_box_tracking_error_post_mm']:.2f} mm" in row
    assert f"{naive['max_box_tracking_error_post_mm']:.2f} mm" in row
    row = next(line for line in text.splitlines() if line.startswith("| peak operational (palm) force"))
    assert f"{PAPER_NAIVE_PEAK_N:g} N" in row and f"{naive['peak_palm_force_n']:.1f} N" in row
    assert f"{opt['peak_palm_force_n']:.1f} N" in row
    ratio = naive["peak_palm_force_n"] / opt["peak_palm_force_n"]
    assert f"{ratio:.2f}x" in text
    fine = open_artifact(paper_run.naive_fine.artifact).summary
    assert fine["impulse_duration_s"] == 0.0025
    assert f"{fine['peak_force_n']:.1f} N over 2.5 ms" in text


def test_the_report_quotes_the_optimisations_and_the_vb_findings(paper_run) -> None:
    text = (paper_run.out / "report.md").read_text()
    for o in paper_run.fig8:
        sm = open_artifact(o.artifact).summary
        line = next(x for x in text.splitlines() if f"| {o.scenario.name} |" in x)
        if o.status == "infeasible":
            assert "infeasible" in line and sm["certificate"] in line
        else:
            assert f"{sm['peak_component_n']:.2f}" in line and f"{sm['cost_n2s']:.1f}" in line
    findings = [x for x in text.splitlines() if re.match(r"\| \(\d+ N, [\d.]+ m\) \| (?!paper_)", x)]
    assert len(findings) == len(paper_run.fig8)
    assert all(x.rstrip(" |").endswith(("yes", "no", "n/a")) for x in findings)
    # the paper's 16.66 N beside the (30 N, 1 m) optimum's largest force
    at30 = next(o for o in paper_run.fig8 if o.scenario.name == "paper_fig8_f30_s1")
    assert f"{open_artifact(at30.artifact).summary['peak_component_n']:.2f} N here, {PAPER_VB_PEAK_N} N" in text
    assert "Not run here:" in text  # the session runs a subset of the seven cases
    for o in paper_run.fig7:
        sm = open_artifact(o.artifact).summary
        if o.method == "optimal":
            assert f"| {sm['peak_force_n']:.1f} | {sm['squeeze_force_n']:.1f} |" in text


def test_every_figure_the_report_links_exists(paper_run) -> None:
    text = (paper_run.out / "report.md").read_text()
    links = re.findall(r"!\[[^]]*\]\(([^)]+)\)", text)
    assert len(links) == 11  # Fig 5-8, and Fig 6a/b of the co-simulation setting
    for link in links:
        assert (paper_run.out / link).is_file(), link


def test_the_run_directory_holds_scenarios_artifacts_and_numbers(paper_run) -> None:
    out = paper_run.out
    assert (out / "scenarios" / "paper_va_5kg.yaml").is_file()
    assert (out / "scenarios" / "paper_va_5kg_naive_2p5ms.yaml").is_file()
    assert (out / "scenarios" / "paper_va_5kg_cosim.yaml").is_file()
    for prefix in ("va", "va_cosim"):
        for method in ("optimal", "naive"):
            outcomes = paper_run.va[f"{prefix}_{method}"]
            # a capture that misses its criteria (the naive spike can put the squeeze > 20 % off) is a result:
            # exit 1 with its log kept
            sim = outcomes[2]
            assert sim.stage == "simulate-contact" and (sim.status, sim.exit_code) in (("ok", 0), ("failed", 1))
            assert [o.status for o in outcomes[:2] + outcomes[3:]] == ["ok"] * 3
            for name in ("post.mcap", "pre.mcap", "sim.mcap", "capture.rrd", "pipeline.json"):
                assert (out / f"{prefix}_{method}" / name).is_file()
    numbers = json.loads((out / "numbers.json").read_text())
    assert numbers["va"]["optimal"]["max_box_tracking_error_post_mm"] == open_artifact(
        out / "va_optimal" / "sim.mcap").summary["max_box_tracking_error_post_mm"]
    assert {o.status for o in paper_run.fig8} == {"solved", "infeasible"}


def test_fig6_both_ways_reports_both_ratios_from_the_runs(paper_run) -> None:
    """For each setting the report's naive / desired and naive / optimised ratios (median and range over the
    runs, paired by run) are the ones the runs' own figures give: run 0 from the capture run's sim.mcap
    summary, the perturbed runs (real simulations with the plan moved by a seeded offset) from
    fig6_spread.json; and the paper's 144 / 65 N beside them."""
    text = (paper_run.out / "report.md").read_text()
    spread = json.loads(paper_run.spread_path.read_text())
    records = spread["records"]
    for prefix, setting in (("va", "UR5-like servos"), ("va_cosim", "co-simulation")):
        runs = {(r["method"], r["run"]): r for r in records if r["setting"] == setting}
        assert {i for _, i in runs} == set(range(spread["runs_per_setting_and_method"]))
        for method in ("optimal", "naive"):
            sim = open_artifact(paper_run.va_dir(method, prefix) / "sim.mcap").summary
            assert runs[(method, 0)]["peak_palm_force_n"] == sim["peak_palm_force_n"]
            assert runs[(method, 0)]["plan_offset_rad"] == [0.0] * 12
            for i in range(1, spread["runs_per_setting_and_method"]):
                offset = np.array(runs[(method, i)]["plan_offset_rad"])
                assert 0.0 < np.abs(offset).max() <= spread["plan_offset_rad"]
                assert offset.tolist() == runs[("optimal", i)]["plan_offset_rad"]  # paired
        idx = sorted(i for m, i in runs if m == "naive")
        naive = [runs[("naive", i)]["peak_palm_force_n"] for i in idx]
        opt = [runs[("optimal", i)]["peak_palm_force_n"] for i in idx]
        desired = [runs[("naive", i)]["relative_force_target_n"] for i in idx]

        def spread_of(x: list[float]) -> str:
            return f"{np.median(x):.2f} ({min(x):.2f}-{max(x):.2f})x"

        row = next(line for line in text.splitlines() if line.startswith(f"| {setting} |"))
        over_desired = [a / b for a, b in zip(naive, desired, strict=True)]
        over_optimal = [a / b for a, b in zip(naive, opt, strict=True)]
        assert spread_of(over_desired) in row and spread_of(over_optimal) in row
        # what `capture paper` prints
        assert fig6_medians(paper_run)[setting] == (np.median(over_desired), np.median(over_optimal), len(idx))
        assert f"{np.median(naive):.1f} N ({min(naive):.1f}-{max(naive):.1f})" in row
    paper = next(line for line in text.splitlines() if line.startswith("| paper (MATLAB + ADAMS"))
    assert f"{PAPER_NAIVE_PEAK_N / PAPER_DESIRED_FORCE_N:.2f}x" in paper and "144 N" in paper
