"""CLI commands on finished artifacts: `capture replay` (Rerun), `capture figures` (PNG), `capture paper`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from capturecli.cli.common import console, err_console, key_value_table

ArtifactsArg = Annotated[list[Path], typer.Argument(help="Artifact (.mcap) files.", show_default=False)]


def replay(
    artifacts: ArtifactsArg,
    output: Annotated[Path, typer.Option("--output", "-o", help="Rerun recording (.rrd) to write.")] = Path(
        "capture.rrd"),
    spawn: Annotated[bool, typer.Option("--spawn", help="Open the Rerun viewer on the recording.")] = False,
) -> None:
    """Turn artifacts (any subset of one scenario's: scene timeline, plan, post-contact trajectories, report,
    simulation log) into one Rerun recording: the arms, palms, box, platform and obstacles in 3D on the
    scenario timeline, force arrows, planned paths, and the time series."""
    from capturecli.replay.recording import write_recording
    from capturecli.replay.rrd import spawn_viewer

    with err_console.status(f"replay: {len(artifacts)} artifact(s) -> {output}"):
        sm = write_recording(artifacts, output)
    t = key_value_table()
    t.add_row("from", ", ".join(f"{a['kind']} ({Path(a['path']).name})" for a in sm["artifacts"]))
    t.add_row("scenario", sm["scenario"])
    t.add_row("content", f"{sm['entities']} time-varying entities, {sm['rows']} rows, t = {sm['time_range_s'][0]:g} .. "
              f"{sm['time_range_s'][1]:g} s; arms posed from {sm['poses_from']['arms']}, box from "
              f"{sm['poses_from']['box']}")
    t.add_row("file", f"{sm['size_bytes'] / 1e6:.1f} MB written in {sm['write_time_s']:.2f} s")
    console.print(t)
    console.print(f"wrote {output}", highlight=False, soft_wrap=True)
    if spawn:
        console.print(spawn_viewer(output), highlight=False, soft_wrap=True)
    else:
        console.print(f"open it with: rerun {output}", highlight=False, soft_wrap=True)


def figures(
    artifacts: ArtifactsArg,
    out_dir: Annotated[Path, typer.Option("--output", "-o", help="Directory for the PNG figures.")] = Path(
        "figures"),
) -> None:
    """Write PNG figures of what the artifacts hold, after the paper's Fig 5-8: the capture at key instants,
    relative force desired vs actual with the phases (optimised vs naive), tracking error, and the families of
    post-contact trajectories and forces (infeasible cases marked)."""
    from capturecli.replay.figures import write_figures

    with err_console.status(f"figures: {len(artifacts)} artifact(s) -> {out_dir}"):
        written = write_figures(artifacts, out_dir)
    if not written:
        console.print("no figure: these artifacts hold nothing to plot (a scene timeline alone?)")
    for f in written:
        console.print(f"wrote {f.path}: {f.caption}", highlight=False, soft_wrap=True)


def paper(
    out: Annotated[Path, typer.Option("--out", help="Directory for the reproduction.")] = Path("out/paper"),
    scenarios: Annotated[Path, typer.Option("--scenarios", help="Directory holding the paper's scenarios.")] = Path(
        "scenarios"),
) -> None:
    """Reproduce the paper's evaluation (section V) into OUT: V-A end to end with the optimised and the naive
    post-contact trajectory, with UR5-like servos and in the model of the paper's co-simulation (Fig 6 both
    ways, each repeated with the plan's start perturbed), the Fig 7 and Fig 8 optimisations, the figures and
    report.md with the reproduced numbers beside the paper's."""
    from capturecli.replay.paper import reproduce_paper
    from capturecli.replay.report import fig6_medians

    with err_console.status("capture paper") as status:
        run = reproduce_paper(out, scenarios, on_step=lambda m: status.update(f"capture paper: {m}"))
    for method, outcomes in run.va.items():
        console.print(f"V-A ({method}): " + ", ".join(f"{o.stage} {o.status}" for o in outcomes), highlight=False,
                      soft_wrap=True)
    for setting, (over_desired, over_optimal, n) in fig6_medians(run).items():
        console.print(f"Fig 6, {setting}: naive peak {over_desired:.2f}x the desired squeeze, {over_optimal:.2f}x "
                      f"the optimised peak (medians of {n} runs)", highlight=False, soft_wrap=True)
    for fig, runs in (("Fig 7", [o for o in run.fig7 if o.method == "optimal"]), ("Fig 8", run.fig8)):
        by = {st: [o.scenario.name for o in runs if o.status == st] for st in ("solved", "infeasible", "failed")}
        console.print(f"{fig}: {len(by['solved'])} solved" + "".join(
            f", {st}: {', '.join(names)}" for st, names in by.items() if st != "solved" and names),
            highlight=False, soft_wrap=True)
    console.print(f"wrote {len(run.figures)} figures in {out / 'figures'} and {out / 'report.md'}", highlight=False,
                  soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add the replay, figures and paper commands to the app."""
    app.command()(replay)
    app.command()(figures)
    app.command()(paper)
