"""CLI commands of the postcontact stage: `capture optimise-postcontact` and `capture postcontact-table`."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import typer
from rich.table import Table

from capturecli.cli.common import (
    JsonOpt,
    OutputOpt,
    QuietOpt,
    ScenarioArg,
    ScenariosArg,
    command_line,
    fmt_vec,
    key_value_table,
    report,
)
from capturecli.cli.progress import stage_progress
from capturecli.fileio import check_output_path, write_text_atomic
from capturecli.scenario import load_scenario

if TYPE_CHECKING:
    from capturecli.postcontact.table import MethodOutcome, ReproductionTable

MethodOpt = Annotated[Literal["optimal", "naive"], typer.Option(
    "--method", metavar="optimal|naive",
    help="optimal: trajectory optimisation (paper section IV); naive: the paper's baseline.")]


def _active_text(active: list[dict[str, Any]]) -> str:
    parts = []
    for a in active:
        what = " ".join(str(a[k]) for k in ("palm", "component", "bound") if k in a)
        parts.append(f"{a['constraint']} {what} ({a['knots']} knots)".replace("  ", " "))
    return "; ".join(parts) or "none"


def _summary_table(sm: dict[str, Any], output: Path) -> Table:
    t = key_value_table(f"post-contact trajectory ({sm['method']}) -> {output}")
    if sm["method"] == "optimal":
        t.add_row("solver", f"{sm['solver']} ({sm['solver_status']}), {sm['iterations']} iterations, "
                  f"{sm['variables']} variables, {sm['constraints']} constraint rows")
        t.add_row("time", f"solver {sm['solve_time_s'] * 1e3:.1f} ms, stage {sm['stage_time_s'] * 1e3:.1f} ms "
                  f"(problem, solve and post-processing; the build, once per process: "
                  f"{sm['build_time_s'] * 1e3:.0f} ms)")
        t.add_row("problem", f"{sm['knots']} knots, {sm['collocation']}, orientation {sm['orientation']}, "
                  f"design mu {sm['mu_design']:.3g}")
    else:
        t.add_row("method", f"quintic path + inverse dynamics; start impulse {sm['impulse_n_s']:.3g} N s over "
                  f"{sm['impulse_duration_s'] * 1e3:g} ms")
    integral = "the optimised objective" if sm["method"] == "optimal" else "over the control samples"
    t.add_row("effort", f"integral of squared force {sm['cost_n2s']:.1f} N^2 s ({integral}), peak force "
              f"{sm['peak_force_n']:.2f} N (largest component {sm['peak_component_n']:.2f} N)")
    t.add_row("squeeze", f"{sm['squeeze_force_n']:.2f} N to reach in the contact phase; first wrenches (O) left "
              f"{fmt_vec(sm['first_wrench_left_object'])}, right {fmt_vec(sm['first_wrench_right_object'])}")
    t.add_row("frame P", f"origin {fmt_vec(sm['frame_P_origin_world_m'])} m in the world")
    t.add_row("active", _active_text(sm["active_constraints"]))
    if sm.get("limits_exceeded"):
        t.add_row("exceeds", "; ".join(f"{e['limit']} {e.get('palm', '')} {e['component']} by "
                                        f"{e['worst_excess']:.3g}" for e in sm["limits_exceeded"]))
    return t


def _table_data(table: ReproductionTable, output: Path | None) -> dict[str, Any]:
    """What `postcontact-table --json` prints: each row's outcomes by method (the markdown's figures) and the
    V-B findings."""
    def outcome(o: MethodOutcome) -> dict[str, Any]:
        return {k: v for k, v in asdict(o).items() if k != "knots_x"}

    rows = [{"scenario": r.scenario.name, "mass_kg": r.scenario.object.mass_kg, "speed_m_s": r.speed_m_s,
             "gravity": r.scenario.postcontact.gravity, "force_limit_n": r.force_limit_n,
             "state_limit_m": r.state_limit_m, "optimal": outcome(r.optimal), "naive": outcome(r.naive)}
            for r in table.rows]
    return {"output": output, "rows": rows, "findings": [asdict(f) for f in table.findings]}


def optimise_postcontact(scenario: ScenarioArg, output: OutputOpt = Path("post.mcap"),
                         method: MethodOpt = "optimal", json_out: JsonOpt = False, quiet: QuietOpt = False) -> None:
    """Compute how the palms take the object's momentum away and carry it to the goal with the least effort
    (paper section IV); write a postcontact-trajectory artifact. Infeasible (exit 3): nothing is written to
    OUTPUT; a postcontact-report artifact beside it says why."""
    from capturecli.postcontact import run_optimise_postcontact

    s = load_scenario(scenario)
    with stage_progress(f"optimise-postcontact ({method})", quiet=quiet) as progress:
        progress.step(s.name)
        result = run_optimise_postcontact(s, output, method, command=command_line())
    report({"output": output, **result.summary}, _summary_table(result.summary, output), json_out=json_out,
           quiet=quiet)


def postcontact_table(
    scenarios: ScenariosArg,
    output: Annotated[Path | None, typer.Option("--output", "-o", metavar="FILE", help="Markdown file to write.")
                      ] = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Solve each scenario by both methods and print the paper-reproduction table (optimal vs naive: peak
    force, integral of squared force) with the V-B (Fig 8) findings when those cases are given."""
    from capturecli.postcontact.table import build_table, markdown

    if output is not None:
        check_output_path(output)
    loaded = [load_scenario(p) for p in scenarios]
    done: list[str] = []

    def on_done(name: str) -> None:
        done.append(name)
        progress.update(len(done), f"done {name}")

    with stage_progress("postcontact-table", len(loaded), quiet=quiet) as progress:
        table = build_table(loaded, on_done=on_done)
    text = markdown(table)
    if output is not None:
        write_text_atomic(output, text)
    report(_table_data(table, output), *([f"wrote {output}"] if output is not None else []), text,
           json_out=json_out, quiet=quiet)


def register(app: typer.Typer) -> None:
    """Add this stage's commands to the app."""
    app.command("optimise-postcontact")(optimise_postcontact)
    app.command("postcontact-table")(postcontact_table)
