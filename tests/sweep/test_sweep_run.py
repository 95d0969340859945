"""Sweeps run for real (the post-contact optimiser in worker processes): local processes and a Dask
LocalCluster give the same results table; a killed sweep resumes without redoing finished cases."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from capturecli.sweep.results import RESULT_FILE, reproducible_columns
from capturecli.sweep.study import run_sweep
from tests.helpers import ROOT

SWEEP = """
name: small
base: {base}
mode: zip
parameters:
  - name: force_limit_n
    values: {forces}
    targets:
      - {{path: "postcontact.wrench_limits.max[*]"}}
      - {{path: "postcontact.wrench_limits.min[*]", scale: -1}}
  - name: state_limit_m
    values: {limits}
    path: "postcontact.state_limits.x_max[0:3]"
stages: [optimise-postcontact]
metrics: [peak_force_n, cost_n2s, solve_time_s]
"""


def _sweep_file(tmp_path: Path, forces: list[float], limits: list[float]) -> Path:
    p = tmp_path / "small.yaml"
    p.write_text(SWEEP.format(base=ROOT / "scenarios/paper_fig8_f30_s1.yaml", forces=forces, limits=limits))
    return p


def _comparable(df: pd.DataFrame) -> pd.DataFrame:
    cols = [c for c in reproducible_columns(df) if c != "error"]
    return df[cols].round(6)


def test_local_processes_and_dask_localcluster_agree(tmp_path: Path) -> None:
    from distributed import LocalCluster

    # feasible, certified infeasible (10 N), and an invalid scenario (goal 0.2 m above a 0.1 m limit)
    sweep = _sweep_file(tmp_path, [20, 10, 30], [1.0, 1.0, 0.1])
    local = run_sweep(sweep, tmp_path / "local", workers=2)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        dask = run_sweep(sweep, tmp_path / "dask", dask_address=cluster.scheduler_address)
    assert list(local.table.status) == ["ok", "infeasible", "failed"]
    assert "invalid scenario" in local.table.error.iloc[2]
    assert "Value error" not in local.table.error.iloc[2] and ": :" not in local.table.error.iloc[2]  # the field
    assert local.counts == {"ok": 1, "infeasible": 1, "failed": 1}
    # The row holds what the optimiser gives for that case's scenario, computed here directly.
    from capturecli.postcontact import optimise_postcontact
    from capturecli.sweep.cases import build_cases, load_sweep

    case = build_cases(*load_sweep(sweep))[0]
    direct = optimise_postcontact(case.scenario, "optimal").summary
    assert local.table["post.peak_force_n"].iloc[0] == pytest.approx(direct["peak_force_n"], rel=1e-9)
    assert local.table["post.cost_n2s"].iloc[0] == pytest.approx(direct["cost_n2s"], rel=1e-9)
    pd.testing.assert_frame_equal(_comparable(local.table), _comparable(dask.table))
    for f in (local.parquet, local.csv, local.plot):
        assert f.is_file() and f.stat().st_size > 0
    assert pd.read_parquet(local.parquet).shape == local.table.shape


def _finished(out: Path) -> list[Path]:
    return sorted(out.glob(f"cases/*/{RESULT_FILE}"))


def test_killed_sweep_resumes_and_skips_finished_cases(tmp_path: Path) -> None:
    sweep = _sweep_file(tmp_path, [20, 25, 30, 35, 40, 45], [1.0] * 6)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "capturecli", "sweep", str(sweep), "--out", str(out)],
                            cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 120
    while len(_finished(out)) < 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done = {p: p.stat().st_mtime_ns for p in _finished(out)}
    if len(done) == 6:
        pytest.skip("the sweep finished before it could be killed")
    assert len(done) >= 2
    r = subprocess.run([sys.executable, "-m", "capturecli", "sweep", str(sweep), "--out", str(out)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert len(_finished(out)) == 6
    assert all(p.stat().st_mtime_ns == t for p, t in done.items()), "finished cases were run again"
    table = pd.read_csv(out / "results.csv")
    assert len(table) == 6 and set(table.status) == {"ok"} and table.case_id.is_unique


def crash_on_odd_cases(case_dir: str, case_id: str, index: int, *args: object) -> dict:
    """Sweep work that kills its worker process on odd cases (a segfault, an OOM kill) the first time."""
    marker = Path(case_dir).parent / f".crashed-{index}"
    if index % 2 == 1 and not marker.exists():
        Path(case_dir).mkdir(parents=True, exist_ok=True)
        marker.touch()
        os._exit(1)
    from capturecli.sweep.runner import run_case

    return run_case(case_dir, case_id, index, *args)  # type: ignore[arg-type]


def test_a_crashed_worker_fails_its_cases_and_a_rerun_completes_them(tmp_path: Path) -> None:
    from capturecli.sweep.cases import build_cases, load_sweep
    from capturecli.sweep.executor import run_cases

    sweep, base = load_sweep(_sweep_file(tmp_path, [20, 25, 30, 35], [1.0] * 4))
    cases = build_cases(sweep, base)
    out = tmp_path / "out"
    rows = run_cases(cases, out, ["optimise-postcontact"], [], workers=1, work=crash_on_odd_cases)
    assert any(r["status"] == "failed" and "crashed" in r["error"] for r in rows)
    finished = {p: p.stat().st_mtime_ns for p in _finished(out)}
    assert 0 < len(finished) < 4  # the crash took down some cases; they have no result yet
    rows = run_cases(cases, out, ["optimise-postcontact"], [], workers=1, work=crash_on_odd_cases)
    assert [r["status"] for r in rows] == ["ok"] * 4 and len(_finished(out)) == 4
    assert all(p.stat().st_mtime_ns == t for p, t in finished.items()), "finished cases were run again"


ONE_PARAMETER = """
name: one
base: {base}
parameters:
  - name: force_limit_n
    values: [10.0, 20.0, 30.0]
    targets:
      - {{path: "postcontact.wrench_limits.max[*]"}}
      - {{path: "postcontact.wrench_limits.min[*]", scale: -1}}
stages: [optimise-postcontact]
metrics: [peak_force_n, cost_n2s]
figure: {figure}
"""


def test_a_one_parameter_sweep_plots_a_panel_per_figure_metric(tmp_path: Path) -> None:
    """`figure` names the metrics plotted against the one parameter, a panel each: the PNG grows a panel per
    metric and the infeasible case (10 N, as in Fig 8) is among the plotted ones; more than 4 is bad input."""
    import matplotlib.image as mpimg

    base = ROOT / "scenarios/paper_fig8_f30_s1.yaml"
    heights = []
    for n, figure in enumerate((["peak_force_n"], ["peak_force_n", "cost_n2s"]), start=1):
        f = tmp_path / f"one{n}.yaml"
        f.write_text(ONE_PARAMETER.format(base=base, figure=figure))
        out = run_sweep(f, tmp_path / f"out{n}")
        assert out.counts["infeasible"] >= 1 and out.counts["ok"] >= 1
        heights.append(mpimg.imread(out.plot).shape[0])
    assert heights[1] > 1.5 * heights[0]
    bad = tmp_path / "bad.yaml"
    bad.write_text(ONE_PARAMETER.format(base=base, figure=["peak_force_n"] * 5))
    r = subprocess.run([sys.executable, "-m", "capturecli", "validate", str(bad)], capture_output=True, text=True)
    assert r.returncode == 2 and "figure" in r.stderr and "Traceback" not in r.stderr
