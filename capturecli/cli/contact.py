"""CLI commands of the contact stage: `capture simulate-contact`."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from capturecli.cli.common import JsonOpt, OutputOpt, QuietOpt, ScenarioArg, command_line, key_value_table, report
from capturecli.cli.progress import stage_progress
from capturecli.errors import StageFailed
from capturecli.fileio import check_output_path
from capturecli.scenario import load_scenario

PreOpt = Annotated[Path, typer.Option("--pre", metavar="FILE",
                                      help="precontact-plan artifact (capture plan-precontact).")]
PostOpt = Annotated[Path, typer.Option("--post", metavar="FILE",
                                       help="postcontact-trajectory artifact (optimal or naive).")]


def _f(x: float, fmt: str = ".2f") -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)


def _milli(x: float | None) -> float | None:
    return None if x is None else 1e3 * x


def metrics_table(summary: dict) -> Table:
    """The printed summary of a capture."""
    t = key_value_table("capture")
    ok = summary["success"]
    t.add_row("result", "[green]success[/green]" if ok else f"[red]failed[/red]: {summary['failure']}")
    t.add_row("post-contact", f"{summary['postcontact_method']} trajectory")
    sm = summary
    touch = " / ".join(_f(_milli(sm[f"touch_speed_{a}_m_s"]), ".1f") for a in ("left", "right"))
    impulse = " / ".join(_f(sm[f"contact_impulse_{a}_n_s"], ".3f") for a in ("left", "right"))
    t.add_row("first contact", f"t = {_f(summary['first_contact_s'])} s, peak impact force "
              f"{_f(summary['peak_impact_force_n'], '.1f')} N; touch speed left / right {touch} mm/s, impulse "
              f"{impulse} N s; squeeze {_f(sm['squeeze_at_postcontact_n'], '.1f')} N when post-contact begins")
    t.add_row("relative force", f"target {_f(sm['relative_force_target_n'], '.1f')} N; within "
              f"+-{_f(sm['relative_force_settle_tolerance_n'], '.2f')} N (2 %) from t = "
              f"{_f(sm['relative_force_settled_s'])} s on; error max {_f(sm['relative_force_max_error_n'])} N, "
              f"RMS {_f(sm['relative_force_rms_error_n'])} N in contact; max "
              f"{_f(sm['relative_force_max_error_post_n'])} N, RMS {_f(sm['relative_force_rms_error_post_n'])} N "
              "in post-contact")
    t.add_row("peak palm force", f"{_f(summary['peak_palm_force_n'], '.1f')} N (around the switch to post-contact: "
              f"{_f(summary['peak_palm_force_switch_n'], '.1f')} N)")
    load, lift = summary.get("platform_load_at_switch_n"), summary.get("lift_offset_mm")
    t.add_row("load transfer", f"the platform carries {_f(load, '.1f')} N of the box at the switch; lift offset "
              f"{_f(lift, '.3f')} mm")
    t.add_row("box tracking", f"max {_f(summary['max_box_tracking_error_post_mm'])} mm, RMS "
              f"{_f(summary['rms_box_tracking_error_post_mm'])} mm, max tilt "
              f"{_f(summary['max_box_rotation_error_post_deg'], '.3f')} deg during post-contact")
    t.add_row("box slip", f"{_f(summary['box_slip_mm'])} mm in the palms while held")
    t.add_row("final pose", f"{_f(summary['final_box_position_error_mm'])} mm and "
              f"{_f(summary['final_box_orientation_error_deg'], '.3f')} deg from the goal; "
              f"{'held' if summary['held_at_end'] else 'NOT held'} at the end")
    arms = summary.get("arm_check")
    if arms:
        torque, speed = arms["peak_torque_ratio"], arms["peak_speed_ratio"]
        t.add_row("arms (planned)", "peak torque / effort limit " + ", ".join(
            f"{a} {p['ratio']:.2f} ({p['joint']}, t = {p['t_s']:.2f} s)" for a, p in torque.items() if p)
            + "; peak speed / limit " + ", ".join(f"{a} {p['ratio']:.2f} ({p['joint']})"
                                                for a, p in speed.items() if p))
    tm = summary["timing"]
    t.add_row("speed", f"{tm['sim_time_s']:.1f} s simulated in {tm['loop_s'] + tm['setup_s'] + tm['assemble_s']:.2f} s "
              f"({tm['real_time_factor']:.1f}x real time; controller {tm['controller_s']:.2f} s, physics "
              f"{tm['physics_s']:.2f} s)")
    failures = [e for e in summary["events"] if e["kind"] not in ("phase", "contact_made", "contact_released")]
    for e in failures[:5]:
        t.add_row("event", f"t = {e['t_s']:.2f} s {e['kind']}: {e['detail']}")
    return t


def simulate_contact(scenario: ScenarioArg, pre: PreOpt, post: PostOpt, output: OutputOpt = Path("sim.mcap"),
                     json_out: JsonOpt = False, quiet: QuietOpt = False) -> None:
    """Simulate the capture in MuJoCo with the dual-arm coordinated compliance controller (paper section
    III): follow the pre-contact plan, squeeze the moving box, carry it along the post-contact trajectory.
    Writes a simulation-log artifact; exit 1 if the capture fails (the log is still written); exit 3, before
    simulating, if the arms cannot carry the planned trajectory (a joint's torque, speed or position limit, or a
    collision along it; the joint, the time and the excess named)."""
    from capturecli.contact.stage import run_simulate_contact

    s = load_scenario(scenario)
    check_output_path(output, inputs=[scenario, pre, post])
    end = s.phases.postcontact_end_s
    with stage_progress("simulate-contact", end, quiet=quiet) as bar:
        result = run_simulate_contact(s, pre, post, output, command=command_line(),
                                      progress=lambda t: bar.update(t, f"t = {t:.1f} / {end:g} s"))
    report({"output": output, **result.summary}, metrics_table(result.summary), f"wrote {output}",
           json_out=json_out, quiet=quiet)
    if not result.metrics.success:
        raise StageFailed(f"the capture failed: {result.metrics.failure}. The simulation log is in {output}.")


def register(app: typer.Typer) -> None:
    """Add this stage's commands to the app."""
    app.command("simulate-contact")(simulate_contact)
