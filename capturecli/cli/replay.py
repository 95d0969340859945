"""CLI commands on finished artifacts: `capture replay` (Rerun), `capture figures` (PNG), `capture paper`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from capturecli.cli.common import JsonOpt, QuietOpt, key_value_table, report
from capturecli.cli.progress import stage_progress

ArtifactsArg = Annotated[list[Path], typer.Argument(help="Artifact (.mcap) files.", metavar="ARTIFACT",
                                                    show_default=False)]


def replay(
    artifacts: ArtifactsArg,
    output: Annotated[Path, typer.Option("--output", "-o", metavar="FILE", help="Rerun recording (.rrd) to write.")
                      ] = Path("capture.rrd"),
    spawn: Annotated[bool, typer.Option("--spawn", help="Open the Rerun viewer on the recording.")] = False,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Turn artifacts (any subset of one scenario's: scene timeline, plan, post-contact trajectories, report,
    simulation log) into one Rerun recording: the arms, palms, box, platform and obstacles in 3D on the
    scenario timeline, force arrows, planned paths, and the time series."""
    from capturecli.replay.recording import write_recording
    from capturecli.replay.rrd import spawn_viewer

    with stage_progress("replay", quiet=quiet) as progress:
        progress.step(f"{len(artifacts)} artifact(s) -> {output}")
        sm = write_recording(artifacts, output)
    t = key_value_table()
    t.add_row("from", ", ".join(f"{a['kind']} ({Path(a['path']).name})" for a in sm["artifacts"]))
    t.add_row("scenario", sm["scenario"])
    t.add_row("content", f"{sm['entities']} time-varying entities, {sm['rows']} rows, t = {sm['time_range_s'][0]:g} .. "
              f"{sm['time_range_s'][1]:g} s; arms posed from {sm['poses_from']['arms']}, box from "
              f"{sm['poses_from']['box']}")
    t.add_row("file", f"{sm['size_bytes'] / 1e6:.1f} MB written in {sm['write_time_s']:.2f} s")
    viewer = spawn_viewer(output) if spawn else f"open it with: rerun {output}"
    report({"output": output, **sm, "viewer": viewer}, t, f"wrote {output}", viewer, json_out=json_out, quiet=quiet)


def figures(
    artifacts: ArtifactsArg,
    out_dir: Annotated[Path, typer.Option("--output", "-o", metavar="DIR", help="Directory for the PNG figures.")
                       ] = Path("figures"),
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Write PNG figures of what the artifacts hold, after the paper's Fig 5-8: the capture at key instants,
    relative force desired vs actual with the phases (optimised vs naive), tracking error, and the families of
    post-contact trajectories and forces (infeasible cases marked)."""
    from capturecli.replay.figures import write_figures

    with stage_progress("figures", quiet=quiet) as progress:
        progress.step(f"{len(artifacts)} artifact(s) -> {out_dir}")
        written = write_figures(artifacts, out_dir)
    lines = [f"wrote {f.path}: {f.caption}" for f in written] or [
        "no figure: these artifacts hold nothing to plot (a scene timeline alone?)"]
    report({"output": out_dir, "figures": [{"path": f.path, "caption": f.caption} for f in written]}, *lines,
           json_out=json_out, quiet=quiet)


def paper(
    out: Annotated[Path, typer.Option("--output", "-o", "--out", metavar="DIR",
                                      help="Directory for the reproduction.")] = Path("out/paper"),
    scenarios: Annotated[Path | None, typer.Option(
        "--scenarios", metavar="DIR", show_default=False,
        help="Directory holding the paper's scenarios [default: the shipped ones].")] = None,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Reproduce the paper's evaluation (section V) into OUT: V-A end to end with the optimised and the naive
    post-contact trajectory, the Fig 7 and Fig 8 optimisations, the figures and report.md with the reproduced
    numbers beside the paper's."""
    from capturecli.data import data_dir
    from capturecli.replay.paper import reproduce_paper

    with stage_progress("capture paper", quiet=quiet) as progress:
        run = reproduce_paper(out, scenarios if scenarios is not None else data_dir("scenarios"),
                              on_step=progress.step)
    lines = [f"V-A ({method}): " + ", ".join(f"{o.stage} {o.status}" for o in outcomes)
             for method, outcomes in run.va.items()]
    groups = {"fig7": [o for o in run.fig7 if o.method == "optimal"], "fig8": run.fig8}
    for fig, runs in groups.items():
        by = {st: [o.scenario.name for o in runs if o.status == st] for st in ("solved", "infeasible", "failed")}
        lines.append(f"Fig {fig[3:]}: {len(by['solved'])} solved" + "".join(
            f", {st}: {', '.join(names)}" for st, names in by.items() if st != "solved" and names))
    lines.append(f"wrote {len(run.figures)} figures in {out / 'figures'} and {out / 'report.md'}")
    data = {"output": out, "report": out / "report.md",
            "va": {m: [{"stage": o.stage, "status": o.status, "artifact": o.artifact, "summary": o.summary}
                       for o in outcomes] for m, outcomes in run.va.items()},
            **{fig: [{"scenario": o.scenario.name, "method": o.method, "status": o.status, "artifact": o.artifact,
                      "message": o.message} for o in runs] for fig, runs in groups.items()},
            "figures": [{"path": f.path, "caption": f.caption} for f in run.figures], "times_s": run.times_s}
    report(data, *lines, json_out=json_out, quiet=quiet)


def register(app: typer.Typer) -> None:
    """Add the replay, figures and paper commands to the app."""
    app.command()(replay)
    app.command()(figures)
    app.command()(paper)
