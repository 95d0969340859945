"""A resumed sweep never serves a stale row: its rows answer to the whole case scenario (the base
scenario's content, not only the varied values), the stages and the metrics."""

from __future__ import annotations

import shutil
from pathlib import Path

from capturecli.sweep.study import run_sweep
from tests.helpers import SCENARIOS

SWEEP = """
name: stale
base: base.yaml
mode: grid
parameters:
  - name: force_limit_n
    values: [20.0]
    targets:
      - {{path: "postcontact.wrench_limits.max[*]"}}
      - {{path: "postcontact.wrench_limits.min[*]", scale: -1}}
stages: [optimise-postcontact]
metrics: [{metrics}]
"""


def test_resumed_sweep_follows_the_base_scenario_and_the_metrics(tmp_path: Path) -> None:
    base = tmp_path / "base.yaml"
    shutil.copyfile(SCENARIOS / "paper_fig8_f30_s1.yaml", base)
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(SWEEP.format(metrics="peak_force_n"))
    out = tmp_path / "out"
    first = run_sweep(sweep, out).table
    assert list(first.status) == ["ok"]

    # the varied values are unchanged, the base scenario is not: the case must run again
    base.write_text(base.read_text().replace("mass_kg: 20.0", "mass_kg: 10.0"))
    assert "mass_kg: 10.0" in base.read_text()
    resumed = run_sweep(sweep, out).table
    fresh = run_sweep(sweep, tmp_path / "fresh").table
    assert resumed["post.peak_force_n"].iloc[0] == fresh["post.peak_force_n"].iloc[0]
    assert abs(resumed["post.peak_force_n"].iloc[0] - first["post.peak_force_n"].iloc[0]) > 1.0

    # a metric added to the sweep file appears in the resumed table
    sweep.write_text(SWEEP.format(metrics="peak_force_n, cost_n2s"))
    more = run_sweep(sweep, out).table
    assert "post.cost_n2s" in more.columns and more["post.cost_n2s"].iloc[0] > 0
    assert "case_key" not in more.columns
