"""Commands on files: validate, schema, inspect, scene."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer
from rich.table import Table

from capturecli.cli.common import (
    JsonOpt,
    OutputOpt,
    QuietOpt,
    ScenarioArg,
    console,
    fmt_vec,
    key_value_table,
    report,
)
from capturecli.data import find_example, resolve_input
from capturecli.errors import BadInput, StageFailed
from capturecli.fileio import check_output_path, write_text_atomic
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
    """A one-screen summary of a scenario (loads its robot: BadInput if its robot file does not load)."""
    t = key_value_table(f"scenario {s.name!r}")
    if s.description:
        t.add_row("description", s.description.strip())
    _robot_rows(t, s)
    o = s.object
    t.add_row("object", f"box {fmt_vec(o.size_m)} m, {o.mass_kg:g} kg, inertia "
              f"{fmt_vec(o.inertia_diag_kg_m2, 4)} kg m^2{' (solid box)' if o.inertia_kg_m2 is None else ''}")
    t.add_row("  at t = 0", f"{fmt_vec(o.pose.position_m)} m, rpy {fmt_vec(o.pose.rpy_rad)} rad")
    t.add_row("  friction", f"mu {o.friction.mu:g}, mu' {o.friction.mu_torsion_m:g} m")
    if s.platform.solid:
        t.add_row("platform", f"box {fmt_vec(s.platform.size_m)} m, {_motion_text(s.platform.motion)}")
    else:
        v = s.platform.motion.twist_at(0.0)[0][0]
        t.add_row("platform", f"none (solid: false): the object drifts free from its pose at {fmt_vec(v)} m/s")
    if s.obstacles:
        for ob in s.obstacles:
            t.add_row(f"obstacle {ob.name}", f"{ob.shape.kind}, {_motion_text(ob.motion)}")
    else:
        t.add_row("obstacles", "none")
    ph = s.phases
    t.add_row("phases", f"pre-contact 0-{ph.precontact_end_s:g} s, contact to {ph.contact_end_s:g} s, "
              f"post-contact to {ph.postcontact_end_s:g} s")
    arr = s.precontact.arrival
    if arr.mode == "moving":
        ride = "the first that plans of 0.5-2 s" if arr.ride_s is None else f"{arr.ride_s:g} s"
        lead = "0.03-0.2 m" if arr.lead_m is None else f"{arr.lead_m:g} m"
        t.add_row("arrival", f"moving: the palms reach the box's velocity at T (ride {ride}, lead {lead})")
    else:
        t.add_row("arrival", "at rest at T")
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
              f"friction margin {pc.friction_margin:g}, normal-force floor {pc.min_normal_force_n:g} N; "
              f"naive impulse: {pc.naive_impulse}")
    t.add_row("controller", f"period {s.controller.period_s * 1e3:g} ms; impedance M "
              f"{fmt_vec(s.controller.impedance.mass)} B {fmt_vec(s.controller.impedance.damping)} "
              f"K {fmt_vec(s.controller.impedance.stiffness)}"
              + ("; the arms' inverse dynamics fed forward" if s.controller.inertia_feedforward else ""))
    sim = s.simulation
    drive = ("joint motion imposed" if sim.joint_drive == "imposed" else
             f"joint servos kp x {sim.servo_stiffness_scale:g}, commands {s.controller.servo_command}")
    oc = sim.object_contact
    contacts = ("" if oc is None else
                f", object contacts stiffness {oc.stiffness_1_s2:g} 1/s^2, damping {oc.damping_1_s:g} 1/s")
    t.add_row("simulation", f"timestep {sim.timestep_s * 1e3:g} ms, {drive}{contacts}, seed {s.seed}")
    _closed_loop_rows(t, s)
    t.add_row("hash", scenario_hash(s)[:16])
    return t


def _robot_rows(t: Table, s: Scenario) -> None:
    """The robot: its model (a robot file: its name and file), master arm, each arm's joints and start posture;
    the dual UR5's arm bases (a robot file places its own arms: no base in the scenario)."""
    from capturecli.robot.model import load_dual_arm

    arms = load_dual_arm(s.robot)
    model = s.robot.model if s.robot.is_dual_ur5 or arms.name == s.robot.model else \
        f"{arms.name} (robot file {s.robot.model})"
    counts = " + ".join(str(arms.n_joints(a)) for a in ("left", "right"))
    t.add_row("robot", f"{model}, master arm: {s.robot.master}, {counts} joints")
    for arm in ("left", "right"):
        a = s.robot.arm(arm)
        names = arms.joint_names[arm]
        joints = f"{len(names)} joints {names[0]} .. {names[-1]}"
        if a.base is not None:
            t.add_row(f"  {arm} base", f"{fmt_vec(a.base.position_m)} m, rpy {fmt_vec(a.base.rpy_rad)} rad; "
                      f"{joints}; q0 {fmt_vec(a.q_init_rad)} rad")
        else:
            t.add_row(f"  {arm} arm", f"{joints}; q0 {fmt_vec(a.q_init_rad)} rad")


def _closed_loop_rows(t: Table, s: Scenario) -> None:
    """What differs in the simulated world, and what the robot senses (docs/closedloop.md)."""
    from capturecli.scenario.world import varied_names

    varied = varied_names(s)
    t.add_row("world", ", ".join(varied) if varied else "as the scenario")
    op = s.sensing.object_pose if s.sensing is not None else None
    if op is None:
        t.add_row("sensing", "ideal (the controller acts on the prediction)")
    else:
        t.add_row("sensing", f"object pose at {op.rate_hz:g} Hz, {op.latency_s * 1e3:g} ms late, noise "
                  f"{op.position_noise_m * 1e3:g} mm / {np.degrees(op.orientation_noise_rad):.3g} deg, dropouts "
                  f"{op.dropout_probability:g}; estimator {'on' if s.senses_object else 'off'}")


def _scenario_data(path: Path, s: Scenario) -> dict[str, Any]:
    """What `validate --json` prints for a scenario: the table's figures (the scenario in full, and the
    quantities the table derives from it)."""
    from capturecli.robot.model import load_dual_arm

    x0, xd0 = object_state_at_contact_end(s)
    arms = load_dual_arm(s.robot)
    robot = {"model": s.robot.model, "name": arms.name, "nq": arms.nq,
             "joints": {a: list(arms.joint_names[a]) for a in ("left", "right")}}
    return {"file": str(path), "kind": "scenario", "ok": True, "name": s.name, "hash": scenario_hash(s),
            "robot": robot, "object_inertia_diag_kg_m2": s.object.inertia_diag_kg_m2, "postcontact_start_state": x0,
            "postcontact_start_rate": xd0, "scenario": s.model_dump(mode="json")}


def _workspace_warning(s: Scenario) -> str:
    """The workspace check of the scenario's capture (robot/workspace.py): '' if it fits."""
    from capturecli.robot.model import load_dual_arm
    from capturecli.robot.workspace import workspace_warning

    return workspace_warning(s, load_dual_arm(s.robot))


def _refuse_obstacle_hits(s: Scenario, f: Path) -> None:
    """Exit 2 when an obstacle runs into the predicted object (robot/scene_conflicts.py)."""
    from capturecli.robot.scene_conflicts import refuse_obstacle_hits

    refuse_obstacle_hits(s, str(f))


def _is_sweep(path: Path) -> bool:
    """Whether a YAML file is a sweep (a mapping with `base` and `parameters`) rather than a scenario."""
    from capturecli.yamlio import parse_yaml

    try:
        text = path.read_text()
    except OSError:
        return False  # let the scenario loader report it
    data, _ = parse_yaml(text, str(path))
    return isinstance(data, dict) and "base" in data and "parameters" in data


MAX_LISTED_CASES = 20


def sweep_tables(plan: dict[str, Any], all_cases: bool = False) -> list[Table]:
    """The summary of a sweep file and the table of its cases (the first MAX_LISTED_CASES unless all)."""
    t = key_value_table(f"sweep {plan['name']!r}")
    if plan["description"]:
        t.add_row("description", plan["description"].strip())
    t.add_row("base", f"{plan['base']} (scenario {plan['base_scenario']!r})")
    t.add_row("cases", f"{plan['cases']} ({plan['mode']} over {', '.join(plan['parameters'])}): "
              f"{plan['valid']} valid, {plan['invalid']} invalid"
              + (f"; {plan['finished']} finished in the output folder" if "finished" in plan else ""))
    t.add_row("stages", ", ".join(plan["stages"]))
    t.add_row("metrics", ", ".join(plan["metrics"]) or "every number of the stages' summaries")
    listing = plan["case_list"]
    shown = listing if all_cases else listing[:MAX_LISTED_CASES]
    c = Table(title=f"cases ({len(shown)} of {len(listing)})", title_justify="left")
    c.add_column("case")
    for name in plan["parameters"]:
        c.add_column(name, justify="right")
    c.add_column("scenario")
    if "finished" in plan:
        c.add_column("finished")
    for r in shown:
        cells = [r["case_id"], *(f"{r['inputs'][n]:g}" if isinstance(r["inputs"][n], float) else str(r["inputs"][n])
                                 for n in plan["parameters"])]
        cells.append("valid" if r["valid"] else f"invalid: {r['error']}")
        if "finished" in plan:
            cells.append(r["finished"] or "-")
        c.add_row(*cells)
    return [t, c]


def validate(
    files: Annotated[list[Path], typer.Argument(
        help="Scenario or sweep YAML file(s), or shipped names (`capture examples --list`).", metavar="FILE",
        show_default=False)],
    all_cases: Annotated[bool, typer.Option("--all-cases",
                                            help="List every case of a sweep (default: the first 20).")] = False,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Check scenario and sweep files and print a one-screen summary of each (exit 2 at the first bad one).
    A sweep is checked with its base scenario and every case it makes; its cases are listed (a dry run:
    nothing runs)."""
    from capturecli.sweep.dryrun import sweep_plan

    results = []
    for given in files:
        f = resolve_input(given, "sweep" if find_example(given.name, "sweep") is not None else "scenario")
        if _is_sweep(f):
            plan = sweep_plan(f)
            results.append({**plan, "ok": True})
            report(None, *sweep_tables(plan, all_cases), f"ok {f} (sweep)", quiet=quiet or json_out)
        else:
            s = load_scenario(f)
            _refuse_obstacle_hits(s, f)
            warning = _workspace_warning(s)
            results.append({**_scenario_data(f, s), "warnings": [warning] if warning else []})
            report(None, scenario_table(s), f"ok {f}", quiet=quiet or json_out)
            if warning and not (json_out or quiet):
                console.print(f"[yellow]warning[/] {f}: {warning}", highlight=False, soft_wrap=True)
    if json_out:
        report(results, json_out=True)


def schema(
    output: Annotated[Path | None, typer.Option(
        "--output", "-o", "--out-dir", metavar="DIR",
        help="Directory of the schema files [default: the shipped ones, which are the repository's schemas/].",
        show_default=False)] = None,
    check: Annotated[bool, typer.Option("--check",
                                        help="Only check that the files are up to date (exit 1 if not).")] = False,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Write the JSON Schemas of the input files (scenario.schema.json, sweep.schema.json, robot.schema.json) from
    the models."""
    from capturecli.data import data_dir
    from capturecli.schemas import stale_schemas, write_schemas

    out_dir = output if output is not None else data_dir("schemas")
    if check:
        stale = stale_schemas(out_dir)
        if stale:
            raise StageFailed(f"stale schema files: {', '.join(map(str, stale))}; run `capture schema`.")
        report({"directory": out_dir, "up_to_date": True}, f"ok: the schemas in {out_dir} are up to date",
               json_out=json_out, quiet=quiet)
        return
    written = write_schemas(out_dir)
    report({"directory": out_dir, "written": written}, *(f"wrote {p}" for p in written), json_out=json_out,
           quiet=quiet)


def inspect(
    file: Annotated[Path, typer.Argument(help="Artifact (.mcap) file.", metavar="ARTIFACT", show_default=False)],
    json_out: JsonOpt = False,
) -> None:
    """Print an artifact's kind, provenance, channels, message counts, time range and summary."""
    from capturecli.artifacts import open_artifact

    a = open_artifact(file)
    data = {"file": file, "kind": a.kind, "schema_version": a.schema_version, "tool_version": a.tool_version,
            "command": a.command, "scenario": a.scenario_name, "scenario_hash": a.scenario_hash, "seed": a.seed,
            "time_range_s": [a.start_s, a.end_s], "params": a.params,
            "robot": (None if a.joints is None else {"name": a.joints.robot, "joints": {
                arm: list(names) for arm, names in a.joints.names.items()}}),
            "channels": {c.topic: {"schema": c.schema, "messages": c.message_count} for c in a.channels.values()},
            "summary": a.summary}
    if json_out:
        report(data, json_out=True)
        return
    t = key_value_table(str(file))
    t.add_row("kind", f"{a.kind} (schema version {a.schema_version})")
    t.add_row("made by", f"capture {a.tool_version}: {a.command}")
    t.add_row("scenario", f"{a.scenario_name} (hash {a.scenario_hash[:16]}), seed {a.seed}")
    if a.joints is not None:  # a robot file's robot (the dual UR5's artifacts carry no record)
        t.add_row("robot", f"{a.joints.robot}, " + " + ".join(f"{len(n)} {arm} joints ({n[0]} .. {n[-1]})"
                                                            for arm, n in a.joints.names.items()))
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
            text = "\n".join(lines[:40] + [f"... ({len(lines) - 40} more lines; --json prints all)"])
        console.print("summary:", highlight=False)
        console.print(text, highlight=False, soft_wrap=True)


def scene(scenario: ScenarioArg, output: OutputOpt = Path("scene.mcap"), json_out: JsonOpt = False,
          quiet: QuietOpt = False) -> None:
    """Write the scenario's scene timeline env(t): platform, object and obstacles at every control step."""
    from capturecli.timeline import write_scene_timeline

    s = load_scenario(scenario)
    summary = write_scene_timeline(s, output)
    report({"output": output, **summary._asdict()},
           f"wrote {output}: {summary.bodies} bodies at {summary.steps} control steps over {summary.duration_s:g} s",
           json_out=json_out, quiet=quiet)


def model(scenario: ScenarioArg, output: Annotated[Path, typer.Option(
        "--output", "-o", metavar="FILE", help="MJCF (.xml) file to write.")] = Path("scene.xml"),
          json_out: JsonOpt = False, quiet: QuietOpt = False) -> None:
    """Write the scenario's MuJoCo model (the robot, box, platform and obstacles at t = 0, keyframe `start`) as
    MJCF, for MuJoCo's tools: `python -m mujoco.viewer --mjcf=scene.xml` or `simulate scene.xml`."""
    from capturecli.robot.export import START_KEY, scene_mjcf

    s = load_scenario(scenario)
    check_output_path(output)
    xml = scene_mjcf(s)
    write_text_atomic(output, xml)
    report({"output": output, "scenario": s.name, "keyframe": START_KEY, "bytes": len(xml.encode())},
           f"wrote {output} (MJCF of {s.name!r}; keyframe {START_KEY!r} holds the start posture); view it with: "
           f"python -m mujoco.viewer --mjcf={output}", json_out=json_out, quiet=quiet)


def examples(
    name: Annotated[str | None, typer.Argument(help="A shipped scenario or sweep to write.", metavar="NAME",
                                               show_default=False)] = None,
    output: Annotated[Path | None, typer.Option("--output", "-o", metavar="FILE",
                                                help="Where to write it [default: ./NAME.yaml].",
                                                show_default=False)] = None,
    list_: Annotated[bool, typer.Option(
        "--list", "-l", help="List the shipped scenarios and sweeps (the default without NAME).")] = False,
    force: Annotated[bool, typer.Option("--force", help="Overwrite FILE if it exists.")] = False,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """List the shipped example scenarios and sweeps, or write one to start from: `capture examples
    paper_va_5kg -o my.yaml`, then `capture run my.yaml -o out`. A sweep is written with its base scenario
    named (the shipped one is used unless a file of that name sits beside the sweep)."""
    from capturecli.data import examples as shipped

    if name is None or list_:
        items = shipped()
        t = Table(title="shipped examples (capture examples NAME -o FILE)", title_justify="left")
        for col in ("name", "kind", "description"):
            t.add_column(col)
        for e in items:
            t.add_row(e.name, e.kind, e.description)
        report([{"name": e.name, "kind": e.kind, "description": e.description, "path": e.path} for e in items],
               t, json_out=json_out, quiet=quiet)
        return
    ex = find_example(name)
    if ex is None:
        raise BadInput(f"no shipped example {name!r}; shipped: {', '.join(e.name for e in shipped())}.")
    target = output if output is not None else Path(f"{ex.name}.yaml")
    if target.exists() and not force:
        raise BadInput(f"{target} exists; pass --force to overwrite it, or -o another file.")
    text = ex.path.read_text()
    if ex.kind == "sweep":
        text = _with_shipped_base(text)
    write_text_atomic(target, text)
    report({"name": ex.name, "kind": ex.kind, "output": target}, f"wrote {target} ({ex.kind} {ex.name!r})",
           json_out=json_out, quiet=quiet)


_BASE_LINE = re.compile(r"^base:[ \t]*(\S+)[ \t]*$", re.MULTILINE)


def _with_shipped_base(text: str) -> str:
    """A shipped sweep's text with its base (`../scenarios/NAME.yaml`) as the shipped scenario's name."""
    return _BASE_LINE.sub(lambda m: f"base: {Path(m.group(1)).name}  # a shipped scenario unless this file "
                          "has one of that name beside it", text, count=1)


def register(app: typer.Typer) -> None:
    app.command()(validate)
    app.command()(examples)
    app.command()(schema)
    app.command()(inspect)
    app.command()(scene)
    app.command()(model)
