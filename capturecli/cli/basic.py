"""Commands on files: validate, schema, inspect, scene."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from capturecli.cli.common import OutputOpt, ScenarioArg, console, fmt_vec, key_value_table
from capturecli.errors import StageFailed
from capturecli.scenario import Scenario, load_scenario, scenario_hash
from capturecli.scenario.env import object_state_at_contact_end
from capturecli.scenario.motion import ConstantVelocityMotion, Motion, StaticMotion


def _motion_text(motion: Motion) -> str:
    if isinstance(motion, StaticMotion):
        return f"static at {fmt_vec(motion.pose.position_m)} m"
    if isinstance(motion, ConstantVelocityMotion):
        return f"from {fmt_vec(motion.pose.position_m)} m at {fmt_vec(motion.velocity_m_s)} m/s"
    wps = motion.waypoints
    return f"{len(wps)} waypoints, t = {wps[0].t_s:g} .. {wps[-1].t_s:g} s"


def scenario_table(s: Scenario) -> Table:
    """A one-screen summary of a scenario."""
    t = key_value_table(f"scenario {s.name!r}")
    if s.description:
        t.add_row("description", s.description.strip())
    t.add_row("robot", f"{s.robot.model}, master arm: {s.robot.master}")
    for arm in ("left", "right"):
        a = s.robot.arm(arm)
        t.add_row(f"  {arm} base", f"{fmt_vec(a.base.position_m)} m, rpy {fmt_vec(a.base.rpy_rad)} rad; "
                  f"q0 {fmt_vec(a.q_init_rad)} rad")
    o = s.object
    t.add_row("object", f"box {fmt_vec(o.size_m)} m, {o.mass_kg:g} kg, inertia "
              f"{fmt_vec(o.inertia_diag_kg_m2, 4)} kg m^2{' (solid box)' if o.inertia_kg_m2 is None else ''}")
    t.add_row("  at t = 0", f"{fmt_vec(o.pose.position_m)} m, rpy {fmt_vec(o.pose.rpy_rad)} rad")
    t.add_row("  friction", f"mu {o.friction.mu:g}, mu' {o.friction.mu_torsion_m:g} m")
    t.add_row("platform", f"box {fmt_vec(s.platform.size_m)} m, {_motion_text(s.platform.motion)}")
    if s.obstacles:
        for ob in s.obstacles:
            t.add_row(f"obstacle {ob.name}", f"{ob.shape.kind}, {_motion_text(ob.motion)}")
    else:
        t.add_row("obstacles", "none")
    ph = s.phases
    t.add_row("phases", f"pre-contact 0-{ph.precontact_end_s:g} s, contact to {ph.contact_end_s:g} s, "
              f"post-contact to {ph.postcontact_end_s:g} s")
    c = s.contact
    t.add_row("contact", f"left palm on {c.left.face}, right palm on {c.right.face}, "
              f"standoff {c.standoff_m:g} m")
    pc = s.postcontact
    x0, xd0 = object_state_at_contact_end(s)
    t.add_row("post-contact", f"start rate {fmt_vec(xd0)}, goal {fmt_vec(pc.goal.position_m)} m "
              f"(frame P) rpy {fmt_vec(pc.goal.rpy_rad)}")
    t.add_row("  limits", f"wrench {fmt_vec(pc.wrench_limits.min)} .. {fmt_vec(pc.wrench_limits.max)}; "
              f"x {fmt_vec(np.array(pc.state_limits.bounds()[0]))} .. {fmt_vec(np.array(pc.state_limits.bounds()[1]))}")
    t.add_row("  solver", f"gravity {'on' if pc.gravity else 'off'}, {pc.knots} knots, {pc.collocation}, "
              f"friction margin {pc.friction_margin:g}; naive impulse: {pc.naive_impulse}")
    t.add_row("controller", f"period {s.controller.period_s * 1e3:g} ms; impedance M "
              f"{fmt_vec(s.controller.impedance.mass)} B {fmt_vec(s.controller.impedance.damping)} "
              f"K {fmt_vec(s.controller.impedance.stiffness)}")
    sim = s.simulation
    drive = ("joint motion imposed" if sim.joint_drive == "imposed" else
             f"joint servos kp x {sim.servo_stiffness_scale:g}, commands {s.controller.servo_command}")
    t.add_row("simulation", f"timestep {sim.timestep_s * 1e3:g} ms, {drive}, seed {s.seed}")
    t.add_row("hash", scenario_hash(s)[:16])
    return t


def validate(files: Annotated[list[Path], typer.Argument(help="Scenario YAML file(s).")]) -> None:
    """Check scenario files and print a one-screen summary of each (exit 2 at the first bad one)."""
    for f in files:
        s = load_scenario(f)
        console.print(scenario_table(s))
        console.print(f"[green]ok[/green] {f}")


def schema(
    out_dir: Annotated[Path, typer.Option("--out-dir", help="Where to write the schemas.")] = Path("schemas"),
    check: Annotated[bool, typer.Option("--check", help="Only check that the files are up to date.")] = False,
) -> None:
    """Write the JSON Schemas of the input files (scenario.schema.json) from the models."""
    from capturecli.schemas import stale_schemas, write_schemas

    if check:
        stale = stale_schemas(out_dir)
        if stale:
            raise StageFailed(f"stale schema files: {', '.join(map(str, stale))}; run `capture schema`.")
        console.print(f"[green]ok[/green] schemas in {out_dir} are up to date")
        return
    for p in write_schemas(out_dir):
        console.print(f"wrote {p}")


def inspect(file: Annotated[Path, typer.Argument(help="Artifact (.mcap) file.")]) -> None:
    """Print an artifact's kind, provenance, channels, message counts, time range and summary."""
    from capturecli.artifacts import open_artifact

    a = open_artifact(file)
    t = key_value_table(str(file))
    t.add_row("kind", f"{a.kind} (schema version {a.schema_version})")
    t.add_row("made by", f"capture {a.tool_version}: {a.command}")
    t.add_row("scenario", f"{a.scenario_name} (hash {a.scenario_hash[:16]}), seed {a.seed}")
    t.add_row("time range", f"{a.start_s:.3f} .. {a.end_s:.3f} s")
    if a.params:
        t.add_row("parameters", json.dumps(a.params, sort_keys=True))
    console.print(t)
    ch = Table(title="channels", title_justify="left")
    ch.add_column("topic")
    ch.add_column("schema")
    ch.add_column("messages", justify="right")
    for c in sorted(a.channels.values(), key=lambda c: c.topic):
        ch.add_row(c.topic, c.schema, str(c.message_count))
    console.print(ch)
    if a.summary:
        text = json.dumps(a.summary, indent=2, sort_keys=True)
        lines = text.splitlines()
        if len(lines) > 40:
            text = "\n".join(lines[:40] + [f"... ({len(lines) - 40} more lines)"])
        console.print("summary:", highlight=False)
        console.print(text, highlight=False, soft_wrap=True)


def scene(scenario: ScenarioArg, output: OutputOpt = Path("scene.mcap")) -> None:
    """Write the scenario's scene timeline env(t): platform, object and obstacles at every control step."""
    from capturecli.timeline import write_scene_timeline

    s = load_scenario(scenario)
    summary = write_scene_timeline(s, output)
    console.print(f"wrote {output}: {summary.bodies} bodies at {summary.steps} control steps over "
                  f"{summary.duration_s:g} s")


def register(app: typer.Typer) -> None:
    app.command()(validate)
    app.command()(schema)
    app.command()(inspect)
    app.command()(scene)
