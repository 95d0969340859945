"""CLI command `capture robustness`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from capturecli.cli.common import JsonOpt, QuietOpt, ScenarioArg, key_value_table, report
from capturecli.cli.progress import stage_progress
from capturecli.scenario import load_scenario


def robustness(
    scenario: ScenarioArg,
    trials: Annotated[int, typer.Option("--trials", "-n", min=1, max=100_000, metavar="N",
                                        help="How many worlds to draw and simulate.")],
    out: Annotated[Path, typer.Option("--output", "-o", "--out", metavar="DIR",
                                      help="Folder for plans/, cases/ and the results.")],
    workers: Annotated[int, typer.Option("--workers", min=1, metavar="N", help="Local worker processes.")] = 1,
    dask: Annotated[str | None, typer.Option("--dask", metavar="ADDRESS", show_default=False,
                                             help="Address of a running Dask scheduler (tcp://host:8786).")] = None,
    seed: Annotated[int | None, typer.Option("--seed", min=0, max=2**32 - 1, metavar="S", show_default=False,
                                             help="Study seed (default: the scenario's).")] = None,
    keep_logs: Annotated[bool, typer.Option("--keep-logs", help="Write each trial's sim.mcap too.")] = False,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Monte-Carlo robustness: draw the scenario's `world` and `sensing` distributions N times, simulate each
    capture with the same plans, and report the success rate with its 95 % confidence interval, the failure
    causes and success against each drawn value (results.parquet/.csv/.png, summary.json). Resumable: a rerun
    runs only the trials that have no result for this scenario and seed."""
    from capturecli.robustness.study import run_robustness

    s = load_scenario(scenario)
    with stage_progress("robustness", 1.0, quiet=quiet) as progress:
        def on_progress(done: int, total: int, counts: dict[str, int]) -> None:
            progress.update(done / max(total, 1), f"{done}/{total} trials (success {counts['ok']}, failed "
                            f"{counts['failed']})")

        r = run_robustness(s, out, trials, seed=seed, workers=workers, dask_address=dask, keep_logs=keep_logs,
                           on_progress=on_progress)
    t = key_value_table(f"robustness of {s.name}")
    rate = r.rate
    t.add_row("success", f"{rate.successes} of {rate.trials} trials: {100 * rate.rate:.1f} % "
              f"(95 % CI {100 * rate.ci_low:.1f} - {100 * rate.ci_high:.1f} %)")
    for kind, count in sorted(r.causes.items(), key=lambda kv: -kv[1]):
        t.add_row("failed", f"{count} x {kind}")
    if r.summary.get("median_trial_s") is not None:
        t.add_row("time", f"{r.summary['median_trial_s']:.1f} s per trial (median, in its worker)")
    if r.summary.get("max_retarget_decision_cpu_s") is not None:
        t.add_row("re-target decisions", f"longest {r.summary['max_retarget_decision_cpu_s']:.2f} s CPU "
                  f"({r.summary['max_retarget_decision_s']:.2f} s wall), budget {r.summary['retarget_budget_s']:g} s "
                  "CPU (retarget.replan_lead_s)")
    report({**r.summary, "files": [str(p) for p in r.files]}, t, "wrote " + ", ".join(str(p) for p in r.files),
           json_out=json_out, quiet=quiet)


def register(app: typer.Typer) -> None:
    app.command()(robustness)
