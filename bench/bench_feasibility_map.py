"""sweeps/feasibility_map.yaml (250 optimisation cases, about half infeasible) with this code and with a
baseline commit, one after the other in the same run and conditions (2 workers each), and the two tables
compared case by case.

The baseline's code is exported from git (`git archive`) into a temporary folder and run with
`python -m capturecli sweep` and PYTHONPATH at it; so is this code (the working tree). Each sweep collects
`objective_n2s` besides the file's metrics, so the optimised objectives can be compared (the meaning of
`cost_n2s` changed with issue 13: it was a sum over the control samples). Reports wall time and the CPU
time of the sweep's processes.

Target (issue 13): at least 5x faster than the code before it (commit 4935c54), with the same table.

    .venv/bin/python bench/bench_feasibility_map.py [--baseline 4935c54] [--workers 2]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ROOT / "sweeps/feasibility_map.yaml"


def export(commit: str, into: Path) -> Path:
    """The code at `commit` in folder `into` (git archive)."""
    into.mkdir(parents=True)
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", commit], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into


def run_sweep(tree: Path, out: Path, workers: int) -> tuple[float, float, pd.DataFrame]:
    """(wall s, CPU s of the sweep's processes, results table) of the feasibility map run from `tree`."""
    sweep = tree / "sweeps/feasibility_map_bench.yaml"
    text = SWEEP.read_text().replace("metrics: [status, peak_force_n, cost_n2s, solve_time_s]",
                                     "metrics: [status, peak_force_n, cost_n2s, objective_n2s, solve_time_s]")
    sweep.write_text(text.replace("base: ../scenarios/", f"base: {tree}/scenarios/"))
    env = {**os.environ, "PYTHONPATH": str(tree)}
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "capturecli", "sweep", str(sweep), "--out", str(out), "--workers",
                    str(workers)], cwd=tree, env=env, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
    return wall, cpu, pd.read_parquet(out / "results.parquet")


def compare(before: pd.DataFrame, after: pd.DataFrame) -> list[str]:
    """Where the two tables differ: status and infeasibility message, peak force and objective (1e-4 and 1e-6
    relative: the optimum is unique, the solvers' tolerances differ)."""
    b, a = before.set_index("case_id"), after.set_index("case_id")
    if set(a.index) != set(b.index):
        return [f"different cases: {len(a)} vs {len(b)}"]
    b = b.loc[a.index]
    out = [f"{i}: {b.loc[i, 'status']} -> {a.loc[i, 'status']}" for i in a.index[a["status"] != b["status"]]]
    same = a.index[a["status"] == b["status"]]
    bad = same[(a.loc[same, "status"] == "infeasible") & (a.loc[same, "error"] != b.loc[same, "error"])]
    out += [f"{i}: message differs" for i in bad]
    ok = same[a.loc[same, "status"] == "ok"]
    for col, tol in (("post.peak_force_n", 1e-4), ("post.objective_n2s", 1e-6)):
        x, y = a.loc[ok, col].astype(float), b.loc[ok, col].astype(float)
        err = np.abs(x - y) / np.abs(y)
        out += [f"{i}: {col} {y[i]:.8g} -> {x[i]:.8g}" for i in ok[err > tol]]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--baseline", default="4935c54", help="commit of the code to compare against")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    print(f"load average at start: {' '.join(f'{v:.2f}' for v in os.getloadavg())} ({os.cpu_count()} CPUs)")
    with tempfile.TemporaryDirectory() as d:
        base = export(args.baseline, Path(d) / "baseline")
        current = Path(d) / "current"
        current.mkdir()
        subprocess.run(["cp", "-r", str(ROOT / "capturecli"), str(ROOT / "scenarios"), str(ROOT / "sweeps"),
                        str(current)], check=True)
        runs = {}
        for name, tree in (("baseline", base), ("current", current)):
            runs[name] = run_sweep(tree, Path(d) / f"out_{name}", args.workers)
            w, c, df = runs[name]
            counts = df["status"].value_counts().to_dict()
            print(f"{name:8s}: {w:7.1f} s wall, {c:7.1f} s CPU, {counts}", flush=True)
    (wb, cb, tb), (wa, ca, ta) = runs["baseline"], runs["current"]
    print(f"speed-up: {wb / wa:.1f}x wall, {cb / ca:.1f}x CPU (target >= 5x)")
    diffs = compare(tb, ta)
    print("tables: the same status, message, peak force (1e-4) and objective (1e-6) in every case" if not diffs else
          f"tables differ in {len(diffs)} places:\n  " + "\n  ".join(diffs[:20]))
    print(f"load average at end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
