"""CLI commands of the precontact stage: `capture plan-precontact`."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.table import Table

from capturecli.cli.common import (
    JsonOpt,
    OutputOpt,
    QuietOpt,
    ScenarioArg,
    command_line,
    fmt_vec,
    key_value_table,
    report,
)
from capturecli.cli.progress import stage_progress
from capturecli.errors import BadInput
from capturecli.fileio import check_output_path
from capturecli.precontact.deadline import DEFAULT_TIMEOUT_S
from capturecli.scenario import load_scenario

if TYPE_CHECKING:
    from capturecli.precontact.plan import PrecontactResult

TimeoutOpt = Annotated[float, typer.Option("--timeout", metavar="SECONDS", help="Time limit of the whole stage "
                                           "(s), > 0: the posture search, planning, shortcuts and the re-check.")]
STEPS = ("collision model", "pre-contact posture", "planning", "shortcutting", "re-check")


def _summary_table(result: PrecontactResult, output: Path) -> Table:
    sm = result.plan.summary
    t = key_value_table(f"pre-contact plan -> {output}")
    t.add_row("posture at T", f"t = {sm['t_end_s']:g} s, q {fmt_vec(sm['q_precontact_rad'])} rad")
    for arm in ("left", "right"):
        p = sm["palm_in_object"][arm]
        t.add_row(f"  {arm} palm", f"roll {sm['palm_roll_rad'][arm]:.4f} rad; in the object frame at "
                  f"{fmt_vec(p['position_m'])} m, quat {fmt_vec(p['quat_wxyz'])}")
    c, co = sm["min_clearance_at"], sm["min_object_clearance_at"]
    t.add_row("min clearance", f"{c['distance_m']:.4f} m between {c['between'][0]} and {c['between'][1]} at "
              f"t = {c['t_s']:.3f} s near {fmt_vec(c['point_world_m'])} m (that pair requires {c['required_m']:g} m)")
    t.add_row("  to the object", f"{co['distance_m']:.4f} m ({co['between'][0]}) at t = {co['t_s']:.3f} s "
              f"(required {co['required_m']:g} m)")
    rc = sm["recheck"]
    t.add_row("re-check", f"{rc['samples']} samples at {rc['rate_hz']:g} Hz ({rc['library']}): "
              f"{rc['collisions']} collisions, {rc['below_clearance']} below clearance")
    t.add_row("planner", f"RRT-Connect {sm['planning_time_s'] * 1e3:.1f} ms, {sm['states']} states, "
              f"{sm['collision_checks']} collision checks ({sm['checks_per_s'] / 1e3:.0f} k/s); with shortcuts and "
              f"timing {sm['path_time_s'] * 1e3:.1f} ms, {sm['path_collision_checks']} checks; seed {sm['seed']}"
              + (f", {sm['planning_attempts']} attempts" if sm["planning_attempts"] > 1 else ""))
    t.add_row("trajectory", f"{len(sm['waypoint_times_s'])} waypoints at {fmt_vec(sm['waypoint_times_s'])} s "
              f"({sm['waypoints_planned']} planned); peak speed {sm['peak_speed_fraction']:.0%} and "
              f"acceleration {sm['peak_acceleration_fraction']:.0%} of the limits; "
              f"{len(result.plan.t_s)} samples")
    return t


def plan_precontact(
    scenario: ScenarioArg,
    output: OutputOpt = Path("pre.mcap"),
    timeout: TimeoutOpt = DEFAULT_TIMEOUT_S,
    json_out: JsonOpt = False,
    quiet: QuietOpt = False,
) -> None:
    """Plan both arms from q_init at t = 0 to the pre-contact posture at the end of pre-contact, avoiding the
    moving obstacles (paper section II); write a precontact-plan artifact."""
    from capturecli.precontact.plan import run_plan_precontact

    if not timeout > 0.0:
        raise BadInput(f"--timeout must be a positive number of seconds, got {timeout:g}.")
    from capturecli.robot.scene_conflicts import refuse_obstacle_hits

    s = load_scenario(scenario)
    refuse_obstacle_hits(s, str(scenario))  # the stage checks it too, naming the scenario; here the file
    check_output_path(output)
    with stage_progress("plan-precontact", quiet=quiet) as progress:
        result = run_plan_precontact(s, output, timeout_s=timeout, command=command_line(),
                                     on_step=progress.step)
    report({"output": output, **result.plan.summary}, _summary_table(result, output), json_out=json_out,
           quiet=quiet)


def register(app: typer.Typer) -> None:
    """Add this stage's commands to the app."""
    app.command("plan-precontact")(plan_precontact)
