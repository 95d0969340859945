"""Run a sweep end to end: expand the cases, run them, write the results table and its plot."""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import pandas as pd

from capturecli.fileio import ensure_output_dir, locked_dir
from capturecli.sweep.cases import build_cases, load_sweep
from capturecli.sweep.executor import Progress, run_cases
from capturecli.sweep.plot import plot_panels, plot_results
from capturecli.sweep.results import results_frame, write_results

__all__ = ["SweepOutcome", "run_sweep"]


class SweepOutcome(NamedTuple):
    table: pd.DataFrame
    parquet: Path
    csv: Path
    plot: Path
    counts: dict[str, int]


def run_sweep(path: str | Path, out_dir: str | Path, *, workers: int = 1, dask_address: str | None = None,
              on_progress: Progress | None = None) -> SweepOutcome:
    """Run (or resume) the sweep in `path`, writing cases and the results table under out_dir."""
    sweep, base = load_sweep(path)
    out = ensure_output_dir(out_dir)
    cases = build_cases(sweep, base)
    with locked_dir(out, "capture sweep"):
        rows = run_cases(cases, out, list(sweep.stages), list(sweep.metrics), workers=workers,
                         dask_address=dask_address, on_progress=on_progress, task_prefix=sweep.name)
    names = [p.name for p in sweep.parameters]
    df = results_frame(rows, names)
    parquet, csv = write_results(df, out)
    title = f"sweep {sweep.name}: {len(df)} cases"
    if sweep.figure and len(names) == 1 and pd.api.types.is_numeric_dtype(df[names[0]]):
        png = plot_panels(df, names[0], list(sweep.figure), out / "results.png", title)
    else:
        metric = next((c for c in df.columns if c.endswith("peak_force_n")), None)
        png = plot_results(df, names, metric, out / "results.png", title)
    counts = {k: int((df.status == k).sum()) for k in ("ok", "infeasible", "failed")}
    return SweepOutcome(df, parquet, csv, png, counts)
