"""`capture robot show`: what a robot file describes (arms, joints, limits, palms), once both models load."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.table import Table

from capturecli.cli.common import JsonOpt, QuietOpt, fmt_vec, key_value_table, report


def _shipped_robots(incomplete: str) -> list[str]:
    """Shell completion of the shipped robots' names (the shell completes file names too)."""
    from capturecli.data import data_dir

    return sorted(p.stem for p in data_dir("robots").glob("*.yaml") if p.stem.startswith(incomplete))


robot_app = typer.Typer(help="Robot files: a dual-arm robot as data (docs/robots.md).", no_args_is_help=True)


@robot_app.command()
def show(
    robot: Annotated[str, typer.Argument(help="Robot YAML file, or a shipped robot's name (ur5_pair, valkyrie).",
                                         metavar="ROBOT", show_default=False, autocompletion=_shipped_robots)],
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Load a robot file (its model in pinocchio and MuJoCo) and print its arms, joint counts, limits and
    palm frames (exit 2 if the file or its model is bad)."""
    from capturecli.robot.loader import load_robot
    from capturecli.robot.summary import robot_summary

    s = robot_summary(load_robot(robot))
    t = key_value_table(f"robot {s['name']!r}")
    if s["description"]:
        t.add_row("description", " ".join(s["description"].split()))
    t.add_row("model file", f"{s['model_file']} ({s['model_kind']}, {s['joints_in_model_file']} joints)")
    counts = ", ".join(f"{a} {v['joint_count']}" for a, v in s["arms"].items())
    t.add_row("driven", f"{s['dof']} joints ({counts}); {len(s['locked'])} locked; {s['mass_kg']:.2f} kg in all")
    t.add_row("base", f"{fmt_vec(s['base']['position_m'])} m, rpy {fmt_vec(s['base']['rpy_rad'])} rad")
    for arm, a in s["arms"].items():
        p = a["plate"]
        t.add_row(f"{arm} palm", f"frame {a['palm_frame']!r}: plate r {p['radius_m']:g} m, {p['thickness_m']:g} m "
                  f"thick, face at {fmt_vec(p['position_m'])} m rpy {fmt_vec(p['rpy_rad'])} rad")
        if a["base"] is not None:
            t.add_row(f"{arm} base", f"body {a['base']['body']!r} at {fmt_vec(a['base']['position_m'])} m, rpy "
                      f"{fmt_vec(a['base']['rpy_rad'])} rad")
    tables: list[Table | str] = [t]
    for arm, a in s["arms"].items():
        j = Table(title=f"{arm} arm ({a['joint_count']} joints; servo damping ratio {a['servo_damping_ratio']:g})",
                  title_justify="left")
        for col in ("joint", "position (rad)", "speed (rad/s)", "accel (rad/s^2)", "effort (N m)", "servo kp"):
            j.add_column(col, justify="left" if col == "joint" else "right")
        for r in a["limits"]:
            j.add_row(r["joint"], f"{r['position_min']:.4g} .. {r['position_max']:.4g}", f"{r['speed_max']:.4g}",
                      f"{r['acceleration_max']:.4g}", f"{r['effort_max']:.4g}", f"{r['servo_kp']:.4g}")
        tables.append(j)
    report(s, *tables, json_out=json_out, quiet=quiet)


def register(app: typer.Typer) -> None:
    app.add_typer(robot_app, name="robot")
