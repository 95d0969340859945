"""`capture robustness`: plan once, simulate N drawn worlds, report the success rate and its causes.

Layout of the output folder: plans/ (post.mcap, pre.mcap and the pipeline manifest: planned once, re-used
while the scenario's planning part is unchanged), cases/<id>/result.json (one per trial, written when it
ends, so a rerun resumes), results.parquet / results.csv (one row per trial: the drawn values, success,
the failure's kind and sentence, every metric), summary.json and results.png (success against each drawn
value).
"""

from __future__ import annotations

from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
from scipy.stats import binomtest

from capturecli.errors import BadInput, Infeasible, StageFailed
from capturecli.fileio import ensure_output_dir, locked_dir
from capturecli.jsonio import write_json_atomic
from capturecli.pipeline import run_stages
from capturecli.robustness.plot import plot_robustness
from capturecli.robustness.trials import build_trials, run_trial
from capturecli.scenario import Scenario
from capturecli.scenario.world import varied_names
from capturecli.sweep.executor import Progress, run_cases
from capturecli.sweep.results import results_frame, write_results

MAX_TRIALS = 100_000
PLANNING = ["optimise-postcontact", "plan-precontact"]


class SuccessRate(NamedTuple):
    """k successes of n trials, the rate and its 95 % confidence interval (Wilson score)."""

    successes: int
    trials: int
    rate: float
    ci_low: float
    ci_high: float


def success_rate(successes: int, trials: int) -> SuccessRate:
    """The success rate with its Wilson 95 % interval (scipy.stats.binomtest)."""
    if trials == 0:
        return SuccessRate(0, 0, float("nan"), float("nan"), float("nan"))
    ci = binomtest(successes, trials).proportion_ci(confidence_level=0.95, method="wilson")
    return SuccessRate(successes, trials, successes / trials, float(ci.low), float(ci.high))


class RobustnessOutcome(NamedTuple):
    table: pd.DataFrame
    rate: SuccessRate
    causes: dict[str, int]
    summary: dict[str, Any]
    files: list[Path]


def _plan(s: Scenario, plan_dir: Path) -> None:
    """The study's plans (once; up to date ones are kept). Raises if the scenario cannot be planned."""
    for o in run_stages(s, plan_dir, PLANNING):
        if o.status == "infeasible":
            raise Infeasible(f"the scenario cannot be captured as planned: {o.stage}: {o.message}")
        if o.status == "failed":
            raise StageFailed(f"the scenario cannot be planned, so no trial can run: {o.stage}: {o.message}")


def run_robustness(s: Scenario, out_dir: str | Path, trials: int, *, seed: int | None = None, workers: int = 1,
                   dask_address: str | None = None, keep_logs: bool = False, on_progress: Progress | None = None
                   ) -> RobustnessOutcome:
    """Run (or resume) `trials` trials of scenario `s` (module docstring); `on_progress(done, total, counts)`
    follows the trials (counts: ok = the capture succeeded, failed = it did not)."""
    if not 1 <= trials <= MAX_TRIALS:
        raise BadInput(f"--trials must be between 1 and {MAX_TRIALS}, got {trials}.")
    if s.world is None and s.sensing is None:
        raise BadInput(f"scenario {s.name!r} has no `world` or `sensing` section: every trial would be the same "
                       "run. Describe how the world may differ (see docs/robustness.md).")
    study_seed = s.seed if seed is None else seed
    out = ensure_output_dir(out_dir)
    with locked_dir(out, "capture robustness"):
        plan_dir = out / "plans"
        _plan(s, plan_dir)
        cases = build_trials(s, study_seed, trials)
        work = partial(run_trial, plan_dir=str(plan_dir.resolve()), seed=study_seed, keep_log=keep_logs)
        rows = run_cases(cases, out, [], [], workers=workers, dask_address=dask_address, on_progress=on_progress,
                         work=work, task_prefix=f"robustness-{s.name}")
    names = varied_names(s)
    df = results_frame(rows, ["trial", *names])
    parquet, csv = write_results(df, out)
    ok = df["success"].fillna(False).astype(bool) if "success" in df else pd.Series(False, index=df.index)
    rate = success_rate(int(ok.sum()), len(df))
    causes = {str(k): int(v) for k, v in df.loc[~ok, "failure_kind"].value_counts().items()} \
        if "failure_kind" in df else {}
    png = plot_robustness(df, names, out / "results.png", f"{s.name}: {rate.successes}/{rate.trials} succeed")
    times = df["case_time_s"].to_numpy(dtype=float) if "case_time_s" in df else np.zeros(0)
    summary = {"scenario": s.name, "seed": study_seed, "trials": rate.trials, "successes": rate.successes,
               "success_rate": rate.rate, "ci95": [rate.ci_low, rate.ci_high], "failure_causes": causes,
               "drawn": names, "median_trial_s": float(np.median(times)) if times.size else None,
               "max_retarget_decision_s": _max_finite(df, "retarget_max_decision_time_s"),
               "max_retarget_decision_cpu_s": _max_finite(df, "retarget_max_decision_cpu_time_s"),
               "retarget_budget_s": s.estimation.retarget.replan_lead_s}
    write_json_atomic(out / "summary.json", summary)
    return RobustnessOutcome(df, rate, causes, summary, [parquet, csv, png, out / "summary.json"])


def _max_finite(df: pd.DataFrame, column: str) -> float | None:
    """The largest finite value of `column` (None if there is none)."""
    x = df[column].to_numpy(dtype=float) if column in df else np.zeros(0)
    x = x[np.isfinite(x)]
    return float(x.max()) if x.size else None
