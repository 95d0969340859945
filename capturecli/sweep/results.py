"""The results table of a sweep: one row per case (varied inputs, status, metrics), Parquet and CSV."""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from capturecli.fileio import atomic_file

RESULT_FILE = "result.json"
KEY_FIELD = "case_key"  # the row's key (sweep.cases.case_key); not a column of the results table
STATUSES = ("ok", "infeasible", "failed")
# Columns that measure time: they differ between runs and are left out of reproducibility comparisons.
TIMING_SUFFIXES = ("time_s", "_per_s")


def read_result(case_dir: Path, case_id: str, key: str | None = None) -> dict[str, Any] | None:
    """The finished row of a case, or None if the case has not finished, belongs to other inputs, or is
    stale (its `case_key` is not `key`: see sweep.cases.case_key)."""
    p = case_dir / RESULT_FILE
    try:
        row = json.loads(p.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(row, dict) or row.get("case_id") != case_id or row.get("status") not in STATUSES:
        return None
    if key is not None and row.get(KEY_FIELD) != key:
        return None
    return row


def results_frame(rows: Iterable[dict[str, Any]], input_names: Sequence[str]) -> pd.DataFrame:
    """Rows as a table ordered by case index: case_id, inputs, status, error, then metrics (sorted)."""
    df = pd.DataFrame(sorted(({k: v for k, v in r.items() if k != KEY_FIELD} for r in rows),
                             key=lambda r: r["index"]))
    first = ["index", "case_id", *input_names, "status", "error"]
    rest = sorted(c for c in df.columns if c not in first)
    return df[[c for c in first if c in df.columns] + rest].reset_index(drop=True)


def write_results(df: pd.DataFrame, out_dir: Path) -> tuple[Path, Path]:
    """results.parquet and results.csv in out_dir (each written atomically)."""
    parquet, csv = out_dir / "results.parquet", out_dir / "results.csv"
    with atomic_file(parquet, "wb") as f:
        df.to_parquet(f, index=False)
    with atomic_file(csv, "w") as f:
        df.to_csv(f, index=False)
    return parquet, csv


def reproducible_columns(df: pd.DataFrame) -> list[str]:
    """The columns that must be equal between two runs of the same sweep (everything but timings)."""
    return [c for c in df.columns if not c.endswith(TIMING_SUFFIXES)]
