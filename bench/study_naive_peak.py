"""What sets the naive trajectory's force spike at the switch to post-contact (issue 5's "naive peak >= 2x the
optimised peak"): a sensitivity study on the default scenario. Run on demand (2-4 minutes):

    .venv/bin/python bench/study_naive_peak.py [--pre pre.mcap] [--post post.mcap --naive naive.mcap]

The naive trajectory ignores the box's velocity when post-contact starts, so the arms must remove its momentum
(0.2 N s for 5 kg at 0.04 m/s) at once; the force this takes is that momentum over the time the loop needs to
stop the box. That time is set by the compliance in the loop: the relative impedance (M_d, B_d along the
squeeze axis), the joint servos (stiffness kp, critically damped), how each period's command reaches the
servos (ramped or held), the palm-box contact softness (solref) and the command period itself (the naive
artifact spreads the impulse over one control period). For each setting both trajectories, optimal and naive,
run through the same closed loop; the table gives the peaks, their ratio, the tracking error, what the
platform still carries at the switch, the run's speed and success. A second table gives the squeeze-axis
stiffness and first mode of the arms holding the box for each servo stiffness.

The spike is a short contact event, and MuJoCo's contact dynamics amplify tiny differences: the same
setting with the plan's joint angles moved by 1e-9 rad gives peaks up to a few newtons apart (tens of
newtons for the stiffest, staircase-driven servos). Each setting therefore runs `--samples` times
(default 3) with the plan offset by 0, +1e-9, -1e-9, 2e-9, ... rad; the table gives the median and the
range of the peaks, and the medians' ratio.

Inputs: the artifacts if given, else the real pipeline (plan-precontact by the CLI, optimise-postcontact by
its library call, which also makes the trajectories of the other control periods).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np
from rich.console import Console
from rich.progress import Progress
from rich.table import Table

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from capturecli.artifacts.postcontact_trajectory import (  # noqa: E402
    PostcontactTrajectory,
    read_postcontact_trajectory,
)
from capturecli.artifacts.precontact_plan import PrecontactPlan, read_precontact_plan  # noqa: E402
from capturecli.contact.metrics import CaptureMetrics, capture_metrics  # noqa: E402
from capturecli.contact.simulate import simulate_capture  # noqa: E402
from capturecli.robot.scene import MjScene, build_scene  # noqa: E402
from capturecli.robot.ur5 import SERVO_KP  # noqa: E402
from capturecli.scenario import Scenario, load_scenario  # noqa: E402
from capturecli.yamlio import to_yaml  # noqa: E402

EditSpec = Callable[[mujoco.MjSpec], None]


def servo_stiffness(scale: float) -> EditSpec:
    """Every joint servo's kp times `scale` (kv follows from the damping ratio when MuJoCo compiles)."""
    def edit(spec: mujoco.MjSpec) -> None:
        for a in spec.actuators:
            if a.name.endswith("_servo"):
                a.gainprm[0] *= scale
                a.biasprm[1] *= scale
    return edit


def palm_contact_solref(timeconst_s: float) -> EditSpec:
    """The palm-box contacts' solref time constant (damping ratio 1)."""
    def edit(spec: mujoco.MjSpec) -> None:
        for g in spec.geoms:
            if g.name.endswith("_palm_plate") or g.name == "object":
                g.solref = [timeconst_s, 1.0]
    return edit


def both(*edits: EditSpec) -> EditSpec:
    def edit(spec: mujoco.MjSpec) -> None:
        for e in edits:
            e(spec)
    return edit


def with_controller(s: Scenario, **update: object) -> Scenario:
    return s.model_copy(update={"controller": s.controller.model_copy(update=update)})


def with_impedance(s: Scenario, mass_scale: float = 1.0, damping_scale: float = 1.0) -> Scenario:
    imp = s.controller.impedance
    mass = [m * mass_scale for m in imp.mass[:3]] + list(imp.mass[3:])
    damping = [b * damping_scale for b in imp.damping[:3]] + list(imp.damping[3:])
    return with_controller(s, impedance=imp.model_copy(update={"mass": mass, "damping": damping}))


def with_section(s: Scenario, section: str, **update: object) -> Scenario:
    return s.model_copy(update={section: getattr(s, section).model_copy(update=update)})


def cosim_like(s: Scenario, scale: float) -> Scenario:
    """The co-simulation setting (scenarios/paper_va_5kg_cosim.yaml) on `s` with servos `scale` times as stiff:
    held commands, no naive impulse, the load-transfer admittance's mass and damping times `scale` (its gain
    per period kept against the stiffer arms)."""
    c = s.controller
    held = with_controller(s, servo_command="hold", load_transfer_mass_kg=c.load_transfer_mass_kg * scale,
                           load_transfer_damping_n_s_m=c.load_transfer_damping_n_s_m * scale)
    return with_section(with_section(held, "postcontact", naive_impulse="none"), "simulation",
                        servo_stiffness_scale=scale)


class Variant(NamedTuple):
    name: str
    scenario: Scenario
    edit_spec: EditSpec | None = None
    trajectories_of: Scenario | None = None  # the post-contact artifacts of this scenario (default: its own)


def variants(s: Scenario) -> list[Variant]:
    held = with_controller(s, servo_command="hold")
    no_impulse = with_section(s, "postcontact", naive_impulse="none")
    held_none = with_controller(no_impulse, servo_command="hold")
    fast = with_controller(s, period_s=0.002)
    return [
        Variant("default: ramped commands, load-transfer force loop", s),
        Variant("load transfer by feedforward only (before)",
                with_controller(s, load_transfer_force_feedback=False)),
        Variant("impedance B_d / 4 (500 N s/m)", with_impedance(s, damping_scale=0.25)),
        Variant("impedance B_d x 4 (8000 N s/m)", with_impedance(s, damping_scale=4.0)),
        Variant("impedance M_d / 10 (1 kg)", with_impedance(s, mass_scale=0.1)),
        Variant("servos kp / 2", s, servo_stiffness(0.5)),
        Variant("servos kp x 2", s, servo_stiffness(2.0)),
        Variant("servos kp x 5", s, servo_stiffness(5.0)),
        Variant("palm contact solref 0.005 s", s, palm_contact_solref(0.005)),
        Variant("palm contact solref 0.02 s", s, palm_contact_solref(0.02)),
        Variant("commands held over the period (staircase)", held),
        Variant("held, servos kp x 2", held, servo_stiffness(2.0)),
        Variant("held, servos kp x 5", held, servo_stiffness(5.0)),
        Variant("held, servos kp x 10", held, servo_stiffness(10.0)),
        Variant("held, kp x 5, palm solref 0.005 s", held, both(servo_stiffness(5.0), palm_contact_solref(0.005))),
        Variant("period 8 ms (125 Hz, UR CB3)", with_controller(s, period_s=0.008)),
        Variant("period 5 ms (200 Hz)", with_controller(s, period_s=0.005)),
        Variant("period 2 ms (500 Hz, UR e-Series)", fast),
        # issue 17: the naive impulse, the period and the drive apart
        Variant("naive without impulse (postcontact.naive_impulse: none)", no_impulse),
        Variant("period 2 ms, naive impulse still over 10 ms", fast, trajectories_of=s),
        Variant("period 2 ms, naive without impulse", with_section(fast, "postcontact", naive_impulse="none")),
        Variant("period 1 ms, naive impulse over 1 ms", with_controller(s, period_s=0.001)),
        Variant("period 1 ms, naive without impulse",
                with_controller(no_impulse, period_s=0.001)),
        Variant("held, servos kp x 5, no impulse", held_none, servo_stiffness(5.0)),
        Variant("held, servos kp x 10, no impulse", held_none, servo_stiffness(10.0)),
        Variant("held, servos kp x 20, no impulse", held_none, servo_stiffness(20.0)),
        # the co-simulation setting (scenarios/paper_va_5kg_cosim.yaml) and its neighbours: the load-transfer
        # admittance scaled with the servos, as the scenario does
        Variant("co-simulation (paper_va_5kg_cosim): held, kp x 10, no impulse", cosim_like(s, 10.0)),
        Variant("co-simulation at kp x 5", cosim_like(s, 5.0)),
        Variant("co-simulation at kp x 20", cosim_like(s, 20.0)),
        Variant("co-simulation, impedance M_d, B_d x 5 (50 kg, 10000 N s/m)",
                with_impedance(cosim_like(s, 10.0), 5.0, 5.0)),
        Variant("joint motion imposed (rigid arms), no impulse",
                with_section(no_impulse, "simulation", joint_drive="imposed")),
    ]


class Row(NamedTuple):
    name: str
    opt: list[CaptureMetrics]  # one per sample
    naive: list[CaptureMetrics]
    real_time_factor: float  # median over the samples, optimal runs
    naive_squeeze_peak_n: list[float]  # largest |F_r,z| (the squeeze, at the control instants) after the switch


def perturbed(plan: PrecontactPlan, i: int) -> PrecontactPlan:
    """The plan with every joint angle offset by the i-th of 0, +1e-9, -1e-9, +2e-9, ... rad."""
    delta = ((i + 1) // 2) * (1 if i % 2 else -1) * 1e-9
    return dataclasses.replace(plan, q_rad=plan.q_rad + delta)


def run_setting(v: Variant, plan: PrecontactPlan, posts: dict[str, PostcontactTrajectory], samples: int) -> Row:
    out: dict[str, list[CaptureMetrics]] = {m: [] for m in posts}
    rtf, squeeze = [], []
    sim_s = v.scenario.phases.postcontact_end_s
    for i in range(samples):
        for method, post in posts.items():
            t0 = time.perf_counter()
            log = simulate_capture(v.scenario, perturbed(plan, i), post, edit_spec=v.edit_spec)
            if method == "optimal":
                rtf.append(sim_s / (time.perf_counter() - t0))
            else:
                after = log.t_s >= v.scenario.phases.contact_end_s
                squeeze.append(float(np.nanmax(np.abs(log.F_r[after, 2]))))
            out[method].append(capture_metrics(v.scenario, log))
    return Row(v.name, out["optimal"], out["naive"], float(np.median(rtf)), squeeze)


def _spread(x: list[float]) -> str:
    """median (min-max)"""
    return f"{np.median(x):.1f} ({min(x):.0f}-{max(x):.0f})" if len(x) > 1 else f"{x[0]:.1f}"


def squeeze_axis_mode(s: Scenario, q_rad: np.ndarray, edit_spec: EditSpec | None) -> tuple[float, float, float]:
    """The arms holding the box along the squeeze axis (world x) at joint angles q (12,): each arm's servo
    stiffness at its palm (N/m, J Kq^-1 J^T inverted along x, free rotations), the total moving mass (the two
    arms' operational-space masses along x plus the box, kg) and the first mode sqrt(K / m) (Hz)."""
    sc: MjScene = build_scene(s, edit_spec=edit_spec)
    m, d = sc.model, mujoco.MjData(sc.model)
    d.qpos[sc.robot_qpos] = q_rad
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    kp = m.actuator_gainprm[sc.robot_actuators, 0]
    K_total, mass = 0.0, s.object.mass_kg
    for i, arm in enumerate(("left", "right")):
        dof = sc.robot_dof[6 * i:6 * i + 6]
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, sc.palm_site[arm])
        J = jp[0, dof]
        K_total += 1.0 / float(J @ (J / kp[6 * i:6 * i + 6]))
        mass += 1.0 / float(J @ np.linalg.solve(M[np.ix_(dof, dof)], J))
    return K_total / 2.0, mass, float(np.sqrt(K_total / mass) / (2 * np.pi))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=str(ROOT / "scenarios/paper_va_5kg.yaml"))
    ap.add_argument("--pre", help="precontact-plan artifact (default: run plan-precontact)")
    ap.add_argument("--post", help="optimal postcontact-trajectory artifact (default: optimise)")
    ap.add_argument("--naive", help="naive postcontact-trajectory artifact (default: optimise --method naive)")
    ap.add_argument("--samples", type=int, default=3, help="runs per setting, the plan moved by 1e-9 rad each")
    ap.add_argument("--settings", default="", help="run only the settings whose name matches this regular expression")
    args = ap.parse_args()
    from capturecli.postcontact.stage import optimise_postcontact

    console = Console(width=max(Console().width, 180))
    s = load_scenario(args.scenario)
    tmp = tempfile.TemporaryDirectory()
    pre = args.pre
    if not pre:
        pre = str(Path(tmp.name) / "pre.mcap")
        cmd = [sys.executable, "-m", "capturecli", "plan-precontact", args.scenario, "-o", pre]
        if subprocess.run(cmd, capture_output=True).returncode != 0:
            sys.exit("plan-precontact failed on the scenario")
    plans: dict[float, PrecontactPlan] = {s.controller.period_s: read_precontact_plan(pre, s)}

    def plan_for(v: Variant) -> PrecontactPlan:
        """The pre-contact plan sampled at the variant's control period (planned again for another period)."""
        period = v.scenario.controller.period_s
        if period not in plans:
            yaml_path, out = Path(tmp.name) / f"period_{period:g}.yaml", Path(tmp.name) / f"pre_{period:g}.mcap"
            yaml_path.write_text(to_yaml(v.scenario))
            cmd = [sys.executable, "-m", "capturecli", "plan-precontact", str(yaml_path), "-o", str(out)]
            if subprocess.run(cmd, capture_output=True).returncode != 0:
                sys.exit(f"plan-precontact failed at a {period:g} s period")
            plans[period] = read_precontact_plan(out)
        return plans[period]
    trajectories: dict[tuple[float, str], dict[str, PostcontactTrajectory]] = {}

    def posts_for(v: Variant) -> dict[str, PostcontactTrajectory]:
        of = v.trajectories_of or v.scenario
        key = (of.controller.period_s, of.postcontact.naive_impulse)
        if key not in trajectories:
            if key == (s.controller.period_s, s.postcontact.naive_impulse) and args.post and args.naive:
                trajectories[key] = {"optimal": read_postcontact_trajectory(args.post, s),
                                     "naive": read_postcontact_trajectory(args.naive, s)}
            else:  # the naive impulse is spread over one control period: each period has its own artifacts
                trajectories[key] = {m: optimise_postcontact(of, m) for m in ("optimal", "naive")}
        return trajectories[key]

    load0 = os.getloadavg()
    rows: list[Row] = []
    vs = [v for v in variants(s) if re.search(args.settings, v.name)]
    with Progress(console=console, transient=True) as bar:
        task = bar.add_task("settings", total=len(vs))
        for v in vs:
            rows.append(run_setting(v, plan_for(v), posts_for(v), args.samples))
            bar.advance(task)
    load1 = os.getloadavg()

    base = trajectories.get((s.controller.period_s, s.postcontact.naive_impulse)) or posts_for(vs[0])
    plan_peak = {m: float(p.summary.get("peak_force_n", float("nan"))) for m, p in base.items()}
    t = Table(title=f"naive vs optimised peak palm force, {s.name} (plans' own peaks: optimal "
                    f"{plan_peak['optimal']:.1f} N, naive {plan_peak['naive']:.1f} N)")
    for col in ("setting", "optimal peak N", "naive peak N", "ratio", "naive squeeze peak N (x target)",
                "max tracking mm (opt / naive)", "squeeze error N (contact / post)", "platform N at switch",
                "x real time", "success"):
        t.add_column(col, justify="left" if col == "setting" else "right", no_wrap=col == "setting")
    for r in rows:
        def worst(runs: list[CaptureMetrics], name: str) -> float:
            return max(getattr(m, name) for m in runs)

        peak_o = [m.peak_palm_force_n for m in r.opt]
        peak_n = [m.peak_palm_force_n for m in r.naive]
        target = float(np.median([m.relative_force_target_n for m in r.naive]))
        ok = f"{sum(m.success for m in r.opt)}/{len(r.opt)} / {sum(m.success for m in r.naive)}/{len(r.naive)}"
        t.add_row(r.name, _spread(peak_o), _spread(peak_n), f"{np.median(peak_n) / np.median(peak_o):.2f}",
                  f"{np.median(r.naive_squeeze_peak_n):.1f} ({np.median(r.naive_squeeze_peak_n) / target:.2f})",
                  f"{worst(r.opt, 'max_box_tracking_error_post_mm'):.2f} / "
                  f"{worst(r.naive, 'max_box_tracking_error_post_mm'):.2f}",
                  f"{worst(r.opt, 'relative_force_max_error_n'):.2f} / "
                  f"{worst(r.opt, 'relative_force_max_error_post_n'):.2f}",
                  f"{worst(r.opt, 'platform_load_at_switch_n'):.1f}", f"{r.real_time_factor:.1f}", ok)
    console.print(t)
    console.print(f"load average {load0[0]:.2f} before, {load1[0]:.2f} after (2 cores shared with other work). "
                  "Peaks: largest palm force norm at any physics step, contact and post-contact. Naive squeeze "
                  "peak: the largest relative force |F_r,z| at the control instants after the switch, and its "
                  "ratio to the desired squeeze (the paper's 144 N is against its desired 65 N). Tracking, squeeze "
                  "error (max |F_r,z - F_rd,z| from first contact to the switch / in post-contact, optimal runs) "
                  "and platform load: the worst sample. x real time: the optimal runs' simulate_capture, median. "
                  f"Medians and (ranges) over {args.samples} samples.")

    # The squeeze-axis first mode of the arms holding the box, per servo stiffness.
    plan = plans[s.controller.period_s]
    log = simulate_capture(s, plan, base["optimal"], start_s=s.phases.precontact_end_s - 0.5,
                           end_s=s.phases.contact_end_s)
    q = log.q_rad[-1]
    m = Table(title="arms holding the box, squeeze axis (world x), at the switch")
    for col in ("servos", "kp shoulder / wrist N m/rad", "stiffness per arm kN/m", "moving mass kg", "first mode Hz"):
        m.add_column(col, justify="right")
    for scale in (0.5, 1.0, 2.0, 5.0, 10.0):
        K, mass, f = squeeze_axis_mode(s, q, servo_stiffness(scale) if scale != 1.0 else None)
        m.add_row(f"kp x {scale:g}", f"{SERVO_KP[0] * scale:.0f} / {SERVO_KP[5] * scale:.0f}", f"{K / 1e3:.1f}",
                  f"{mass:.1f}", f"{f:.1f}")
    console.print(m)


if __name__ == "__main__":
    main()
