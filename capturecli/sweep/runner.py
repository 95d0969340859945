"""One sweep case, run in a worker: the pipeline's stages on the case's scenario, then its results row."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

from capturecli.jsonio import write_json_atomic
from capturecli.sweep.results import KEY_FIELD, RESULT_FILE

STAGE_PREFIX = {"optimise-postcontact": "post", "plan-precontact": "pre", "simulate-contact": "sim"}


def _scalars(summary: dict[str, Any]) -> dict[str, Any]:
    """The summary fields that fit in a table cell (numbers, booleans, short strings)."""
    out = {}
    for k, v in summary.items():
        if isinstance(v, bool) or (isinstance(v, (int, float)) and math.isfinite(float(v))):
            out[k] = v
        elif isinstance(v, str) and len(v) <= 80:
            out[k] = v
    return out


def collect_metrics(outcomes: list[Any], wanted: list[str]) -> dict[str, Any]:
    """Metrics from the stages' summaries, as `{prefix}.{field}` columns (e.g. post.peak_force_n).

    `wanted` names fields (`peak_force_n`, or `post.peak_force_n` to pick a stage); empty: every scalar."""
    available: dict[str, Any] = {}
    for o in outcomes:
        prefix = STAGE_PREFIX.get(o.stage, o.stage)
        for k, v in _scalars(o.summary).items():
            available[f"{prefix}.{k}"] = v
        available[f"{prefix}.time_s"] = o.time_s
    if not wanted:
        return available
    out = {}
    for name in wanted:
        keys = [k for k in available if k == name or k.split(".", 1)[1] == name]
        for k in keys:
            out[k] = available[k]
    return out


def run_case(case_dir: str, case_id: str, index: int, inputs: dict[str, Any], scenario_json: str | None,
             error: str | None, stages: list[str], metrics: list[str], key: str = "") -> dict[str, Any]:
    """Run the stages of one case into case_dir; write and return its row (with its `key`, see
    sweep.cases.case_key). Never raises for a stage's failure: the row's status is ok, infeasible or
    failed (with the reason)."""
    from capturecli.pipeline import run_stages
    from capturecli.scenario import Scenario

    d = Path(case_dir)
    d.mkdir(parents=True, exist_ok=True)
    row: dict[str, Any] = {"index": index, "case_id": case_id, **inputs}
    t0 = time.perf_counter()
    if scenario_json is None:
        row.update(status="failed", error=error or "invalid scenario")
    else:
        s = Scenario.model_validate_json(scenario_json)
        outcomes = run_stages(s, d, stages)
        bad = next((o for o in outcomes if o.status in ("infeasible", "failed")), None)
        row.update(status=bad.status if bad else "ok", error=(f"{bad.stage}: {bad.message}" if bad else ""))
        row.update(collect_metrics(outcomes, metrics))
    row["case_time_s"] = time.perf_counter() - t0
    row[KEY_FIELD] = key
    write_json_atomic(d / RESULT_FILE, row)
    return row
