"""CLI command `capture robustness`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from capturecli.cli.common import ScenarioArg, console, key_value_table
from capturecli.scenario import load_scenario


def robustness(
    scenario: ScenarioArg,
    trials: Annotated[int, typer.Option("--trials", "-n", min=1, max=100_000, metavar="N",
                                        help="How many worlds to draw and simulate.")],
    out: Annotated[Path, typer.Option("--out", "-o", metavar="DIR", help="Folder for plans/, trials/ and the "
                                      "results.")],
    workers: Annotated[int, typer.Option("--workers", min=1, metavar="N", help="Local worker processes.")] = 1,
    dask: Annotated[str | None, typer.Option("--dask", metavar="ADDRESS",
                                             help="Address of a running Dask scheduler.")] = None,
    seed: Annotated[int | None, typer.Option("--seed", min=0, max=2**32 - 1, metavar="S",
                                             help="Study seed (default: the scenario's).")] = None,
    keep_logs: Annotated[bool, typer.Option("--keep-logs", help="Write each trial's sim.mcap too.")] = False,
) -> None:
    """Monte-Carlo robustness: draw the scenario's `world` and `sensing` distributions N times, simulate each
    capture with the same plans, and report the success rate with its 95 % confidence interval, the failure
    causes and success against each drawn value (results.parquet/.csv/.png, summary.json). Resumable."""
    from capturecli.robustness.study import run_robustness

    s = load_scenario(scenario)
    r = run_robustness(s, out, trials, seed=seed, workers=workers, dask_address=dask, keep_logs=keep_logs)
    t = key_value_table(f"robustness of {s.name}")
    rate = r.rate
    t.add_row("success", f"{rate.successes} of {rate.trials} trials: {100 * rate.rate:.1f} % "
              f"(95 % CI {100 * rate.ci_low:.1f} - {100 * rate.ci_high:.1f} %)")
    for kind, count in sorted(r.causes.items(), key=lambda kv: -kv[1]):
        t.add_row("failed", f"{count} x {kind}")
    if r.summary.get("median_trial_s") is not None:
        t.add_row("time", f"{r.summary['median_trial_s']:.1f} s per trial (median, in its worker)")
    console.print(t)
    console.print("wrote " + ", ".join(str(p) for p in r.files))


def register(app: typer.Typer) -> None:
    app.command()(robustness)
