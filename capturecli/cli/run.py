"""CLI command `capture run`: the whole pipeline on one scenario, with a summary table at the end."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import typer
from rich.table import Table

from capturecli.cli.common import JsonOpt, QuietOpt, ScenarioArg, err_console, report
from capturecli.cli.progress import stage_progress
from capturecli.errors import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INFEASIBLE, EXIT_NO_SPACE
from capturecli.pipeline import STAGES, RunOptions, StageOutcome, run_stages
from capturecli.precontact.deadline import DEFAULT_TIMEOUT_S
from capturecli.robot.scene_conflicts import refuse_obstacle_hits
from capturecli.scenario import load_scenario

_STYLE = {"ok": "green", "up to date": "cyan", "infeasible": "yellow", "failed": "red", "skipped": "dim"}


def _fig(summary: dict[str, Any], key: str, text: str, scale: float = 1.0) -> str | None:
    """`text` formatted with the summary's number at `key` (times `scale`), or None if there is none."""
    v = summary.get(key)
    if not isinstance(v, (int, float)) or isinstance(v, bool):
        return None
    if v != v:  # NaN: the quantity is undefined for this run
        return "squeeze never settled within 2 % before post-contact" if key == "relative_force_rms_error_n" else None
    return text.format(v * scale)


_FIGURES: dict[str, list[tuple[str, str, float]]] = {
    "optimise-postcontact": [("solve_time_s", "solve {:.1f} ms", 1e3), ("peak_force_n", "peak {:.1f} N", 1.0),
                             ("squeeze_force_n", "squeeze {:.1f} N", 1.0), ("cost_n2s", "cost {:.0f} N^2 s", 1.0)],
    "plan-precontact": [("planning_time_s", "planned in {:.0f} ms", 1e3),
                        ("min_clearance_m", "min clearance {:.1f} mm", 1e3)],
    "simulate-contact": [("max_box_tracking_error_post_mm", "tracking {:.2f} mm", 1.0),
                         ("peak_palm_force_n", "peak palm {:.1f} N", 1.0),
                         ("relative_force_rms_error_n", "squeeze RMS error {:.2f} N", 1.0)],
    "replay": [("entities", "{:.0f} entities", 1.0), ("size_bytes", "{:.1f} MB", 1e-6)],
}


def key_figures(o: StageOutcome) -> str:
    """The numbers a user looks at first, per stage (or why the stage did not succeed)."""
    if o.status in ("infeasible", "failed", "skipped"):
        first = o.message.split(". ")[0].split("; ")[0]
        return first if len(first) <= 100 else first[:97] + "..."
    parts = [o.summary.get("method")] if o.stage == "optimise-postcontact" else []
    if o.stage == "simulate-contact":
        parts = ["success" if o.summary.get("success") else "capture failed"]
    parts += [_fig(o.summary, k, text, scale) for k, text, scale in _FIGURES[o.stage]]
    arrival = o.summary.get("arrival") if o.stage == "plan-precontact" else None
    if isinstance(arrival, dict) and isinstance(arrival.get("ride_s"), (int, float)):
        parts.append(f"arriving moving (ride {arrival['ride_s']:g} s)")
    return ", ".join(p for p in parts if p)


def summary_table(outcomes: list[StageOutcome], out: Path) -> Table:
    t = Table(title=f"capture run -> {out}", title_justify="left")
    t.add_column("stage")
    t.add_column("status")
    t.add_column("time", justify="right")
    t.add_column("artifact")
    t.add_column("key figures")
    for o in outcomes:
        style = _STYLE[o.status]
        t.add_row(o.stage, f"[{style}]{o.status}[/{style}]", f"{o.time_s:.2f} s" if o.time_s else "-",
                  o.artifact.name if o.artifact else "-", key_figures(o))
    return t


def run(
    scenario: ScenarioArg,
    out: Annotated[Path, typer.Option("--output", "-o", "--out", metavar="DIR",
                                      help="Directory for the artifacts.")] = Path("out/run"),
    method: Annotated[Literal["optimal", "naive"], typer.Option(
        "--method", metavar="optimal|naive",
        help="Post-contact trajectory: optimal, or the paper's naive baseline.")] = "optimal",
    timeout: Annotated[float, typer.Option(
        "--timeout", min=0.001, metavar="SECONDS",
        help="Time limit of plan-precontact's whole stage (s).")] = DEFAULT_TIMEOUT_S,
    stages: Annotated[list[str] | None, typer.Option(
        "--stage", metavar="STAGE", help=f"Run only these stages (repeatable): {', '.join(STAGES)}.")] = None,
    force: Annotated[bool, typer.Option("--force", help="Rerun stages whose artifacts are up to date.")] = False,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Run optimise-postcontact, plan-precontact, simulate-contact and replay in order into OUT, skipping
    stages whose artifacts are up to date; print one summary table. Exit 4 if the disk was full, else 2 if a
    stage met bad input, else 1 if a stage failed, else 3 if the optimisation is infeasible."""
    s = load_scenario(scenario)
    if "plan-precontact" in (stages or STAGES):  # before any stage runs: nothing is written for such a scenario
        refuse_obstacle_hits(s, str(scenario))
    todo = [st for st in STAGES if st in (stages or STAGES)]
    with stage_progress(f"capture run ({s.name})", quiet=quiet) as progress:
        end = s.phases.postcontact_end_s

        def on_stage(st: str) -> None:
            name = f"{todo.index(st) + 1}/{len(todo)} {st}" if st in todo else st
            progress.step(name, end if st == "simulate-contact" else None)

        outcomes = run_stages(s, out, stages or STAGES, options=RunOptions(method=method, timeout_s=timeout),
                              force=force, on_stage=on_stage,
                              on_sim_progress=lambda t: progress.update(t, f"t = {t:.1f} / {end:g} s"))
    data = {"output": out, "scenario": s.name,
            "stages": [{"stage": o.stage, "status": o.status, "message": o.message, "time_s": o.time_s,
                        "artifact": o.artifact, "exit_code": o.exit_code, "key_figures": key_figures(o),
                        "summary": o.summary} for o in outcomes]}
    report(data, summary_table(outcomes, out), json_out=json_out, quiet=quiet)
    for o in outcomes:
        if o.status in ("infeasible", "failed"):
            err_console.print(f"[bold]{o.stage}[/bold] {o.status}: {o.message}", highlight=False, soft_wrap=True)
    codes = {o.exit_code for o in outcomes}
    for code in (EXIT_NO_SPACE, EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INFEASIBLE):  # the first that applies
        if code in codes:
            raise typer.Exit(code)


def register(app: typer.Typer) -> None:
    app.command()(run)
