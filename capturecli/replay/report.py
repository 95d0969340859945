"""report.md of `capture paper`: the reproduced numbers, read back from the artifacts' summaries, beside the
paper's (section V), with the figures."""

from __future__ import annotations

import json
import math
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from capturecli import __version__
from capturecli.artifacts import open_artifact
from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory
from capturecli.artifacts.precontact_plan import read_precontact_plan
from capturecli.jsonio import to_jsonable
from capturecli.postcontact.table import PAPER_VB, MethodOutcome, Row, vb_findings
from capturecli.replay.paper import FIG6_SETTINGS, Optimisation, PaperRun
from capturecli.replay.plotting import case_label, force_limit_n, state_limit_m

# What section V of the paper reports (Yan et al., IROS 2018); the reproduced values come from artifacts.
PAPER_TRACKING_ERROR_MM = 2.48
PAPER_NAIVE_PEAK_N = 144.0
PAPER_DESIRED_FORCE_N = 65.0
PAPER_FIRST_CONTACT_S = 12.5
PAPER_SETTLED_S = 13.2
PAPER_VB_PEAK_N = 16.66


def _summary(path: Path | None) -> dict[str, Any]:
    return open_artifact(path).summary if path is not None and path.is_file() else {}


def _n(v: Any, fmt: str = ".2f", unit: str = "") -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f"{format(v, fmt)}{(' ' + unit) if unit else ''}"


def _rel(run: PaperRun, p: Path | None) -> str:
    return "-" if p is None else str(p.relative_to(run.out))


def _stage_table(run: PaperRun) -> list[str]:
    lines = ["| run | stage | status | time (s) | artifact | message |", "|---|---|---|---|---|---|"]
    for name, outcomes in run.va.items():
        for o in outcomes:
            lines.append(f"| {name} | {o.stage} | {o.status} | {o.time_s:.2f} | {_rel(run, o.artifact)} | "
                         f"{o.message.splitlines()[0] if o.message else ''} |")
    return lines


def _spread(x: list[float], fmt: str = ".1f", unit: str = "") -> str:
    """median (min-max) of x."""
    if not x:
        return "-"
    u = f" {unit}" if unit else ""
    if len(x) == 1:
        return f"{format(x[0], fmt)}{u}"
    return f"{format(float(np.median(x)), fmt)}{u} ({format(min(x), fmt)}-{format(max(x), fmt)})"


def fig6_ratios(records: list[dict[str, Any]]) -> dict[str, dict[str, list[float]]]:
    """Per setting, over its runs (paired by run index: the same plan offset for both methods): the peaks,
    the desired squeeze, naive peak / desired squeeze and naive peak / optimised peak, and whether each
    capture succeeded (lists, run order)."""
    out: dict[str, dict[str, list[float]]] = {}
    for setting in dict.fromkeys(r["setting"] for r in records):
        by = {(r["method"], r["run"]): r for r in records if r["setting"] == setting}
        runs = sorted(i for m, i in by if m == "naive" and ("optimal", i) in by)
        naive = [by[("naive", i)]["peak_palm_force_n"] for i in runs]
        opt = [by[("optimal", i)]["peak_palm_force_n"] for i in runs]
        desired = [by[("naive", i)]["relative_force_target_n"] for i in runs]
        out[setting] = {"naive_peak_n": naive, "optimal_peak_n": opt, "desired_squeeze_n": desired,
                        "naive_over_desired": [n / d for n, d in zip(naive, desired, strict=True)],
                        "naive_over_optimal": [n / o for n, o in zip(naive, opt, strict=True)],
                        "success_optimal": [float(by[("optimal", i)]["success"]) for i in runs],
                        "success_naive": [float(by[("naive", i)]["success"]) for i in runs]}
    return out


def fig6_medians(run: PaperRun) -> dict[str, tuple[float, float, int]]:
    """Per Fig 6 setting: the medians of naive / desired and naive / optimised over its runs, and the number
    of runs (empty before fig6_spread.json is written)."""
    if not run.spread_path.is_file():
        return {}
    table = fig6_ratios(json.loads(run.spread_path.read_text())["records"])
    return {k: (float(np.median(t["naive_over_desired"])), float(np.median(t["naive_over_optimal"])),
                len(t["naive_over_optimal"])) for k, t in table.items() if t["naive_over_optimal"]}


def _fig6_section(run: PaperRun) -> list[str]:
    """Fig 6 both ways: the naive and optimised peaks with their spread, the two ratios beside the paper's."""
    path = run.spread_path
    if not path.is_file():
        return []
    spread = json.loads(path.read_text())
    table = fig6_ratios(spread["records"])
    n = spread["runs_per_setting_and_method"]
    lines = ["### Fig 6 both ways: the naive peak", "",
             f"Each setting's two capture runs (above) and {n - 1} more per method with the whole pre-contact plan "
             f"moved by a seeded uniform offset of at most {spread['plan_offset_rad']:g} rad per joint (the same "
             "offsets for both methods: the ratios are per run). Median (range) over the runs, from "
             f"`{path.name}` (run 0: the sim.mcap summaries).", "",
             "| setting | scenario | runs | naive peak | optimised peak | desired squeeze | naive / desired | "
             "naive / optimised | captures succeeded (optimised, naive) | unmet criteria |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for setting, t in table.items():
        unmet = Counter(f"{r['method']}: {r['failure_kind']}" for r in spread["records"]
                        if r["setting"] == setting and not r["success"])
        lines.append(
            f"| {setting} | {FIG6_SETTINGS[setting][0]} | {len(t['naive_peak_n'])} | "
            f"{_spread(t['naive_peak_n'], unit='N')} | {_spread(t['optimal_peak_n'], unit='N')} | "
            f"{_spread(t['desired_squeeze_n'], unit='N')} | {_spread(t['naive_over_desired'], '.2f')}x | "
            f"{_spread(t['naive_over_optimal'], '.2f')}x | {int(sum(t['success_optimal']))}/"
            f"{len(t['success_optimal'])}, {int(sum(t['success_naive']))}/{len(t['success_naive'])} | "
            + (", ".join(f"{k} ({c})" for k, c in sorted(unmet.items())) or "-") + " |")
    lines.append(f"| paper (MATLAB + ADAMS co-simulation, Valkyrie) | - | - | {PAPER_NAIVE_PEAK_N:g} N | not stated "
                 f"(\"no large force\") | {PAPER_DESIRED_FORCE_N:g} N | "
                 f"{PAPER_NAIVE_PEAK_N / PAPER_DESIRED_FORCE_N:.2f}x | not stated | - | - |")
    lines += ["", "The paper's 2.2x is its naive peak against the *desired* squeeze (\"144N, which is more than twice "
              "the desired value 65N\"); it gives no optimised peak. The UR5-like setting is the project's default "
              "(compliant servos, ramped commands, the naive plan's impulse fed forward over one 10 ms period); the "
              "co-simulation setting drives the joints ten times as stiffly with held commands and feeds no "
              "impulse forward (docs/contact.md, \"Fig 6 as the paper ran it\"). The paper states a 10 ms control "
              "period only for its UR5 hardware experiment, none for its co-simulation. A capture's success is "
              "`simulate-contact`'s (docs/closedloop.md): a naive run fails it when its spike puts the squeeze "
              "more than 20 % off its target after the switch, the spike measured here.", "",
              "![Fig 6a, co-simulation](figures/cosim/fig6a_box_trajectory.png)", "",
              "*Fig 6a in the co-simulation setting.*", "",
              "![Fig 6b, co-simulation](figures/cosim/fig6b_relative_force.png)", "",
              "*Fig 6b in the co-simulation setting.*", ""]
    return lines


def _same_plan(run: PaperRun) -> str:
    """Whether both V-A runs planned the same motion (same scenario and seed: they should)."""
    paths = [run.va_dir(m) / "pre.mcap" for m in ("optimal", "naive")]
    if not all(p.is_file() for p in paths):
        return "-"
    a, b = (read_precontact_plan(p) for p in paths)
    if a.q_rad.shape != b.q_rad.shape:
        return "a different plan"
    return f"the same plan (largest joint difference {float(np.abs(a.q_rad - b.q_rad).max()):.1e} rad)"


def _va_section(run: PaperRun) -> list[str]:
    sim = {m: _summary(run.va_dir(m) / "sim.mcap") for m in ("optimal", "naive")}
    post = {m: _summary(run.va_dir(m) / "post.mcap") for m in ("optimal", "naive")}
    pre = _summary(run.va_dir("optimal") / "pre.mcap")
    fine = _summary(run.naive_fine.artifact if run.naive_fine else None)
    so, sn = sim["optimal"], sim["naive"]
    recheck = pre.get("recheck", {})
    ratio = (sn.get("peak_palm_force_n", math.nan) / so["peak_palm_force_n"]) if so and sn else math.nan
    over_desired = (sn.get("peak_palm_force_n", math.nan) / sn["relative_force_target_n"]) if sn else math.nan
    impulse_s = post["naive"].get("impulse_duration_s")
    track = so.get("max_box_tracking_error_post_mm")
    rows = [
        ("pre-contact: both palms at their pre-contact posture at 10 s, no collision", "yes (Fig 5)",
         f"min clearance {_n(pre.get('min_clearance_m', math.nan) * 1e3, '.1f', 'mm')}, "
         f"{recheck.get('collisions', '-')} collisions in the {_n(recheck.get('rate_hz'), 'g', 'Hz')} re-check",
         _same_plan(run),
         "pre.mcap: min_clearance_m, recheck"),
        ("first contact", f"oscillations at {PAPER_FIRST_CONTACT_S:g} s",
         f"{_n(so.get('first_contact_s'), '.2f', 's')}, impact {_n(so.get('peak_impact_force_n'), '.1f', 'N')}",
         f"{_n(sn.get('first_contact_s'), '.2f', 's')}", "first_contact_s, peak_impact_force_n"),
        ("relative force follows the desired force from", f"{PAPER_SETTLED_S:g} s",
         f"{_n(so.get('relative_force_settled_s'), '.2f', 's')} (within "
         f"{_n(so.get('relative_force_settle_tolerance_n'), '.2f', 'N')})",
         _n(sn.get("relative_force_settled_s"), ".2f", "s"), "relative_force_settled_s"),
        ("desired squeeze (relative force in the capturing direction)", f"{PAPER_DESIRED_FORCE_N:g} N",
         _n(so.get("relative_force_target_n"), ".1f", "N"), _n(sn.get("relative_force_target_n"), ".1f", "N"),
         "relative_force_target_n"),
        ("relative force error in contact / post-contact (max)", "-",
         f"{_n(so.get('relative_force_max_error_n'))} / {_n(so.get('relative_force_max_error_post_n'))} N",
         f"{_n(sn.get('relative_force_max_error_n'))} / {_n(sn.get('relative_force_max_error_post_n'))} N",
         "relative_force_max_error_n, _post_n"),
        ("max box tracking error in post-contact", f"{PAPER_TRACKING_ERROR_MM:g} mm", _n(track, ".2f", "mm"),
         _n(sn.get("max_box_tracking_error_post_mm"), ".2f", "mm"), "max_box_tracking_error_post_mm"),
        ("peak operational (palm) force, simulated", f"no large force (optimised); {PAPER_NAIVE_PEAK_N:g} N (naive)",
         _n(so.get("peak_palm_force_n"), ".1f", "N"), _n(sn.get("peak_palm_force_n"), ".1f", "N"),
         "peak_palm_force_n (every physics step)"),
        ("naive peak / desired squeeze", f"{PAPER_NAIVE_PEAK_N / PAPER_DESIRED_FORCE_N:.2f}x (144 / 65 N)", "-",
         f"{over_desired:.2f}x", "peak_palm_force_n / relative_force_target_n"),
        ("naive peak / optimised peak (simulated)", "> 2x", "-", f"{ratio:.2f}x", "peak_palm_force_n"),
        ("peak force of the planned trajectory", "-", _n(post["optimal"].get("peak_force_n"), ".1f", "N"),
         f"{_n(post['naive'].get('peak_force_n'), '.1f', 'N')} ("
         + (f"impulse over {_n(impulse_s * 1e3, 'g', 'ms')}" if impulse_s is not None else "no impulse") + "); "
         f"{_n(fine.get('peak_force_n'), '.1f', 'N')} over "
         f"{_n(fine.get('impulse_duration_s', math.nan) * 1e3, 'g', 'ms')}",
         "post.mcap: peak_force_n; va_naive_2p5ms/post.mcap"),
        ("integral of squared force (eq 18)", "-", _n(post["optimal"].get("cost_n2s"), ".1f", "N^2 s"),
         _n(post["naive"].get("cost_n2s"), ".1f", "N^2 s"), "post.mcap: cost_n2s"),
        ("box at the goal at the end (0.2 m up)", "yes", f"{_n(so.get('final_box_position_error_mm'), '.2f', 'mm')} "
         f"from the goal, {'held' if so.get('held_at_end') else 'NOT held'}",
         f"{_n(sn.get('final_box_position_error_mm'), '.2f', 'mm')}, {'held' if sn.get('held_at_end') else 'NOT held'}",
         "final_box_position_error_mm, held_at_end"),
    ]
    lines = ["## V-A: a 5 kg box on a platform at 0.04 m/s, lifted 0.2 m (Table I)", "",
             "Each run is `capture run` (same plan and seed for both methods), with the optimised and with the "
             "naive post-contact trajectory: on `scenarios/paper_va_5kg.yaml` (UR5-like servos; the table below) "
             "and on `scenarios/paper_va_5kg_cosim.yaml` (the model of the paper's co-simulation; Fig 6 both "
             "ways, further down).", ""]
    lines += _stage_table(run)
    lines += ["", "| quantity | paper | here, optimised | here, naive | from (artifact summary) |",
              "|---|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} | `{e}` |" for a, b, c, d, e in rows]
    verdict = []
    if track is not None:
        verdict.append(f"- tracking error: {track:.2f} mm here vs {PAPER_TRACKING_ERROR_MM} mm in the paper: "
                       f"{'reproduced (smaller)' if track <= PAPER_TRACKING_ERROR_MM else 'NOT reproduced (larger)'}.")
    if not math.isnan(ratio):
        verdict.append(f"- naive peak with UR5-like servos: {over_desired:.2f}x the desired squeeze (the paper's "
                       f"measure: {PAPER_NAIVE_PEAK_N / PAPER_DESIRED_FORCE_N:.2f}x) and {ratio:.2f}x the optimised "
                       "peak. The naive reference stops the box's 0.2 N s of momentum at the switch; the force that "
                       "takes is set by how stiffly the joints are driven and by what the naive plan feeds forward "
                       "(its impulse over one control period), not by the period alone: Fig 6 both ways below, "
                       "docs/contact.md (\"The naive peak\"). The planned peak over a 2.5 ms step (row above) is the "
                       "plan's arithmetic, 0.2 N s / 2.5 ms, not a model of the paper's run.")
    lines += ["", *verdict, "", "![Fig 5](figures/fig5_capture.png)", "",
              "*Fig 5: the simulated capture at its key instants (optimised post-contact trajectory).*", "",
              "![Fig 6a](figures/fig6a_box_trajectory.png)", "",
              "*Fig 6a: the box's centroid, desired vs actual, optimised vs naive.*", "",
              "![Fig 6b](figures/fig6b_relative_force.png)", "",
              "*Fig 6b: the relative force in the capturing direction, desired vs actual, with the phases; the peak "
              "palm force; the box's tracking error. Right: the switch to post-contact.*", ""]
    return lines + _fig6_section(run)


def _outcome(o: Optimisation) -> tuple[MethodOutcome, dict[str, Any]]:
    sm = _summary(o.artifact)
    if o.status == "infeasible":
        return MethodOutcome("infeasible", note=(sm.get("details") or [""])[0]), sm
    if o.artifact is None:
        return MethodOutcome("failed", note=o.message), sm
    knots = read_postcontact_trajectory(o.artifact).knots.x
    return MethodOutcome(sm["status"], sm.get("peak_force_n"), sm.get("peak_component_n"), sm.get("cost_n2s"),
                         sm.get("squeeze_force_n"), sm.get("solve_time_s"), sm.get("iterations"), knots_x=knots), sm


def _fig7_section(run: PaperRun) -> list[str]:
    lines = ["## V-B, Fig 7: different mass and speed (gravity on)", "",
             "| case | scenario | force limit (N) | optimised: status | peak force (N) | squeeze (N) | "
             "integral F^2 (N^2 s) | naive: peak force (N) | naive: integral F^2 (N^2 s) | artifact |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    by = {(o.scenario.name, o.method): o for o in run.fig7}
    for name in dict.fromkeys(o.scenario.name for o in run.fig7):
        opt, nai = by[(name, "optimal")], by.get((name, "naive"))
        (mo, _), (mn, _) = _outcome(opt), (_outcome(nai) if nai else (MethodOutcome("not run"), {}))
        lines.append(f"| {case_label(opt.scenario)} | {name} | {force_limit_n(opt.scenario):g} | {mo.status} | "
                     f"{_n(mo.peak_force_n, '.1f')} | {_n(mo.squeeze_force_n, '.1f')} | {_n(mo.cost_n2s, '.0f')} | "
                     f"{_n(mn.peak_force_n, '.1f')} | {_n(mn.cost_n2s, '.0f')} | {_rel(run, opt.artifact)} |")
    lines += ["", "The paper: \"a significant amount of the forces has been used to compensate the object's gravity\" "
              "(Fig 7b): here too the normal forces hold the weight by friction, and the three cases differ only "
              "in the first fraction of a second, where the momentum is taken.", "",
              "![Fig 7a](figures/fig7a_trajectories.png)", "", "![Fig 7b](figures/fig7b_forces.png)", "",
              "![Fig 7c](figures/fig7c_peak_forces.png)", ""]
    return lines


def _fig8_section(run: PaperRun) -> list[str]:
    rows, table = [], ["| case | scenario | status | peak force component (N) | integral F^2 (N^2 s) | "
                       "certificate / diagnosis | artifact |", "|---|---|---|---|---|---|---|"]
    for o in run.fig8:
        mo, sm = _outcome(o)
        rows.append(Row(o.scenario, mo, MethodOutcome("not run")))
        why = sm.get("certificate", "") + (f": {mo.note}" if mo.note else "") if mo.status == "infeasible" else ""
        table.append(f"| {case_label(o.scenario)} | {o.scenario.name} | {mo.status} | {_n(mo.peak_component_n)} | "
                     f"{_n(mo.cost_n2s, '.1f')} | {why or o.message} | {_rel(run, o.artifact)} |")
    findings = vb_findings(rows)
    lines = ["## V-B, Fig 8: a 20 kg box at 1 m/s without gravity, different force and state limits", "", *table, "",
             "| V-B case (force limit, state limit) | the paper says | here | reproduced |", "|---|---|---|---|"]
    lines += [f"| {f.case} | {f.paper} | {f.here} | {f.reproduced} |" for f in findings]
    at30 = next((r.optimal for r in rows if not r.scenario.postcontact.gravity
                 and (force_limit_n(r.scenario), state_limit_m(r.scenario)) == (30.0, 1.0)), None)
    if at30 is not None and at30.peak_component_n is not None:
        lines += ["", f"The largest force the (30 N, 1 m) optimum needs: {at30.peak_component_n:.2f} N here, "
                  f"{PAPER_VB_PEAK_N} N in the paper. The value follows from choices the paper does not give "
                  "(contact geometry, friction, horizon: docs/postcontact.md, \"The V-B choices\"); the finding that "
                  "a limit above it changes nothing holds when the (20 N, 1 m) and (30 N, 1 m) optima coincide."]
    missing = [k for k in PAPER_VB if k not in {(force_limit_n(r.scenario), state_limit_m(r.scenario)) for r in rows}]
    if missing:
        lines += ["", f"Not run here: {', '.join(f'({a:g} N, {b:g} m)' for a, b in missing)}."]
    lines += ["", "![Fig 8a](figures/fig8a_trajectories.png)", "", "![Fig 8b](figures/fig8b_forces.png)", "",
              "![Fig 8c](figures/fig8c_peak_forces.png)", ""]
    return lines


def write_report(run: PaperRun) -> Path:
    """Write report.md (and numbers.json: the summaries it quotes) into run.out."""
    lines = ["# Reproducing Yan et al., IROS 2018, section V", "",
             f"Written by `capture paper` (capture {__version__}). Every number below is read from the artifacts "
             "in this directory (their summaries); the paper's numbers are quoted from its text. Times: "
             + ", ".join(f"{k} {v:.1f} s" for k, v in run.times_s.items()) + ". Scenarios: `scenarios/` (copies).",
             ""]
    lines += _va_section(run) + _fig7_section(run) + _fig8_section(run)
    lines += ["## Files", ""] + [f"- `{_rel(run, f.path)}`: {f.caption}" for f in run.figures]
    path = run.out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    numbers = {"va": {m: _summary(run.va_dir(m) / "sim.mcap") for m in ("optimal", "naive")},
               "va_cosim": {m: _summary(run.va_dir(m, "va_cosim") / "sim.mcap") for m in ("optimal", "naive")},
               "fig6": (fig6_ratios(json.loads(run.spread_path.read_text())["records"])
                        if run.spread_path.is_file() else {}),
               "fig7": {f"{o.scenario.name}:{o.method}": _summary(o.artifact) for o in run.fig7},
               "fig8": {o.scenario.name: _summary(o.artifact) for o in run.fig8},
               "naive_2p5ms": _summary(run.naive_fine.artifact if run.naive_fine else None)}
    (run.out / "numbers.json").write_text(json.dumps(to_jsonable(numbers), indent=1, sort_keys=True))
    return path
