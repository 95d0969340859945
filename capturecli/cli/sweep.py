"""CLI command `capture sweep`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from capturecli.cli.common import JsonOpt, QuietOpt, SweepArg, err_console, report
from capturecli.cli.progress import stage_progress
from capturecli.errors import EXIT_FAILED


def sweep(
    sweep_file: SweepArg,
    out: Annotated[Path, typer.Option("--output", "-o", "--out", metavar="DIR",
                                      help="Directory for cases/ and the results table.")],
    workers: Annotated[int, typer.Option("--workers", min=1, metavar="N", help="Local worker processes.")] = 1,
    dask: Annotated[str | None, typer.Option("--dask", metavar="ADDRESS", show_default=False,
                                             help="Address of a running Dask scheduler (tcp://host:8786).")] = None,
    dry_run: Annotated[bool, typer.Option(
        "--dry-run", help="List the cases (and which are finished in DIR); run nothing.")] = False,
    allow_failures: Annotated[bool, typer.Option("--allow-failures", help="Exit 0 even when cases failed.")] = False,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Run every case of a sweep (resumable), locally or on a Dask cluster; write results.parquet/.csv/.png.
    Exit 1 if any case failed (an error, a crash or an invalid scenario; infeasible cases are results), unless
    --allow-failures; the results are written either way."""
    if dry_run:
        from capturecli.cli.basic import sweep_tables
        from capturecli.sweep.dryrun import sweep_plan

        plan = sweep_plan(sweep_file, out)
        report(plan, *sweep_tables(plan, all_cases=True), json_out=json_out, quiet=quiet)
        return
    from capturecli.sweep.study import run_sweep

    with stage_progress("sweep", 1.0, quiet=quiet) as progress:
        def on_progress(done: int, total: int, counts: dict[str, int]) -> None:
            progress.update(done / max(total, 1), f"{done}/{total} cases (" + ", ".join(
                f"{k} {v}" for k, v in counts.items()) + ")")

        r = run_sweep(sweep_file, out, workers=workers, dask_address=dask, on_progress=on_progress)
    t = Table(title=f"sweep {sweep_file}", title_justify="left")
    for k in ("ok", "infeasible", "failed"):
        t.add_column(k, justify="right")
    t.add_row(*(str(r.counts[k]) for k in ("ok", "infeasible", "failed")))
    failed = r.table[r.table.status == "failed"]
    data = {"sweep": sweep_file, "output": out, "counts": r.counts, "results": {"parquet": r.parquet, "csv": r.csv,
            "plot": r.plot}, "failed": [{"case_id": c, "error": e} for c, e in zip(failed.case_id, failed.error,
                                                                                   strict=True)]}
    report(data, t, f"wrote {r.parquet}, {r.csv} and {r.plot}", json_out=json_out, quiet=quiet)
    if r.counts["failed"] and not allow_failures:
        if not quiet:
            err_console.print(f"{r.counts['failed']} of {len(r.table)} cases failed (their errors are in {r.csv}); "
                              "exit 1 (--allow-failures: exit 0).", highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_FAILED)


def register(app: typer.Typer) -> None:
    app.command()(sweep)
