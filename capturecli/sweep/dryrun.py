"""A sweep without running it: what `capture validate SWEEP` and `capture sweep --dry-run` print."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from capturecli.sweep.cases import Case, build_cases, load_sweep
from capturecli.sweep.model import Sweep
from capturecli.sweep.results import read_result


def case_listing(cases: list[Case], out_dir: Path | None = None) -> list[dict[str, Any]]:
    """One entry per case: index, id, inputs, whether its scenario is valid (and why not), and, given the
    output folder of a run, whether it has finished there (a rerun skips it)."""
    rows = []
    for c in cases:
        row: dict[str, Any] = {"index": c.index, "case_id": c.case_id, "inputs": c.inputs,
                               "valid": c.scenario is not None, "error": c.error or ""}
        if out_dir is not None:
            done = read_result(out_dir / "cases" / c.case_id, c.case_id)
            row["finished"] = done["status"] if done is not None else ""
        rows.append(row)
    return rows


def sweep_plan(path: Path, out_dir: Path | None = None) -> dict[str, Any]:
    """The sweep file checked (BadInput if it or its base scenario is bad) and every case listed."""
    sweep, base = load_sweep(path)
    cases = build_cases(sweep, base)
    listing = case_listing(cases, out_dir)
    return {"file": str(path), "kind": "sweep", **_header(sweep), "base_scenario": base.name,
            "cases": len(cases), "valid": sum(r["valid"] for r in listing),
            "invalid": sum(not r["valid"] for r in listing),
            **({"finished": sum(bool(r["finished"]) for r in listing)} if out_dir is not None else {}),
            "case_list": listing}


def _header(sweep: Sweep) -> dict[str, Any]:
    return {"name": sweep.name, "description": sweep.description, "base": sweep.base, "mode": sweep.mode,
            "parameters": [p.name for p in sweep.parameters], "stages": list(sweep.stages),
            "metrics": list(sweep.metrics)}
