"""`capture paper`: reproduce the paper's evaluation (section V) into one directory.

    out/paper/scenarios/         the scenario files used (copies; plus the 2.5 ms naive variant)
    out/paper/va_optimal/        V-A end to end with the optimised post-contact trajectory (capture run),
                                 UR5-like joint servos (scenarios/paper_va_5kg.yaml)
    out/paper/va_naive/          the same with the paper's naive baseline
    out/paper/va_cosim_optimal/, va_cosim_naive/
                                 the same two in the model of the paper's co-simulation
                                 (scenarios/paper_va_5kg_cosim.yaml: stiff held joint drive, no naive impulse)
    out/paper/fig6_spread.json   Fig 6's peaks over FIG6_RUNS runs per setting and method: each capture run
                                 above, and runs with the plan's start moved by a small seeded offset
    out/paper/va_naive_2p5ms/    the naive trajectory with its start impulse over 2.5 ms (planned only)
    out/paper/fig7/, fig8/       the optimisations of Fig 7 (mass, speed) and Fig 8 (force and state limits)
    out/paper/figures/           fig5 ... fig8 PNGs (figures/cosim/: Fig 5-6 of the co-simulation setting)
    out/paper/report.md          the figures and the reproduced numbers beside the paper's

The numbers in the report are read back from the artifacts' summaries (and fig6_spread.json, which holds the
summaries' figures of the perturbed runs).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from capturecli.artifacts import open_artifact
from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory
from capturecli.artifacts.precontact_plan import PrecontactPlan, read_precontact_plan
from capturecli.errors import BadInput, CaptureError
from capturecli.fileio import ensure_output_dir, file_id, write_text_atomic
from capturecli.jsonio import write_json_atomic
from capturecli.pipeline import STAGES, RunOptions, StageOutcome, run_stages
from capturecli.postcontact import PostcontactInfeasible, report_path, run_optimise_postcontact
from capturecli.replay.figures import Figure, write_figures
from capturecli.scenario import Scenario, load_scenario
from capturecli.yamlio import to_yaml

VA_SCENARIO = "paper_va_5kg"
VA_COSIM_SCENARIO = "paper_va_5kg_cosim"
# Fig 6 both ways: the setting's name in the report -> (its scenario, its directory prefix)
FIG6_SETTINGS = {"UR5-like servos": (VA_SCENARIO, "va"), "co-simulation": (VA_COSIM_SCENARIO, "va_cosim")}
FIG6_RUNS = 5  # runs per setting and method: the capture run and FIG6_RUNS - 1 with the plan's start moved
FIG6_OFFSET_RAD = 1e-7  # each joint of a perturbed run's plan moved by a seeded uniform draw in +-this
FIG6_SEED = 17
FIG6_SPREAD = "fig6_spread.json"
FIG7_SCENARIOS = ("paper_va_5kg", "paper_fig7_10kg_004", "paper_fig7_10kg_010")
FIG8_SCENARIOS = ("paper_fig8_f10_s1", "paper_fig8_f11_s1", "paper_fig8_f15_s1", "paper_fig8_f20_s1",
                  "paper_fig8_f30_s1", "paper_fig8_f30_s06", "paper_fig8_f30_s04")
PAPER_STEP_S = 0.0025  # the naive impulse spread over one step of 2.5 ms (see docs/postcontact.md)


@dataclass
class Optimisation:
    """One optimise-postcontact run: the artifact written (a trajectory, or the infeasibility report), or
    the failure message."""

    scenario: Scenario
    method: str
    artifact: Path | None
    status: str  # solved / computed / infeasible / failed
    message: str = ""


@dataclass
class PaperRun:
    """Everything `reproduce_paper` wrote."""

    out: Path
    va: dict[str, list[StageOutcome]] = field(default_factory=dict)  # directory (va_optimal, ...) -> outcomes
    naive_fine: Optimisation | None = None
    fig7: list[Optimisation] = field(default_factory=list)  # optimal and naive
    fig8: list[Optimisation] = field(default_factory=list)  # optimal
    figures: list[Figure] = field(default_factory=list)
    times_s: dict[str, float] = field(default_factory=dict)

    def va_dir(self, method: str, prefix: str = "va") -> Path:
        """A V-A capture run's directory: prefix "va" (UR5-like servos) or "va_cosim" (co-simulation)."""
        return self.out / f"{prefix}_{method}"

    @property
    def spread_path(self) -> Path:
        return self.out / FIG6_SPREAD


def _scenario(scenarios_dir: Path, name: str) -> Scenario:
    path = scenarios_dir / f"{name}.yaml"
    if not path.is_file():
        raise BadInput(f"{path}: the paper scenario {name!r} is missing; `capture paper` needs the shipped "
                       f"scenarios ({scenarios_dir} should hold {name}.yaml); pass --scenarios DIR.")
    return load_scenario(path)


def optimise(s: Scenario, output: Path, method: str) -> Optimisation:
    """optimise-postcontact into `output` (its report beside it when infeasible); never raises a stage's
    verdict."""
    output.parent.mkdir(parents=True, exist_ok=True)
    try:
        r = run_optimise_postcontact(s, output, method, command=f"capture paper ({method})")  # type: ignore[arg-type]
    except PostcontactInfeasible as e:
        return Optimisation(s, method, report_path(output), "infeasible", e.message)
    except CaptureError as e:
        return Optimisation(s, method, None, "failed", e.message)
    return Optimisation(s, method, output, str(r.summary.get("status", "solved")))


def plan_offset_rad(run: int, seed: int = FIG6_SEED, scale_rad: float = FIG6_OFFSET_RAD, *, nq: int) -> np.ndarray:
    """The joint offset (nq,) of Fig 6's perturbed run `run` (run 0: none) for a robot of nq joints: uniform in
    +-scale_rad, drawn from a generator seeded (seed, run), the same for every setting and method (the runs
    are paired)."""
    if run == 0:
        return np.zeros(nq)
    return np.random.default_rng([seed, run]).uniform(-scale_rad, scale_rad, nq)


def fig6_spread(run: PaperRun, settings: dict[str, Scenario], runs: int) -> list[dict[str, Any]]:
    """Fig 6's peak palm force over `runs` runs per setting and method: run 0 is the capture run's summary
    (its sim.mcap), runs 1.. simulate the same artifacts with the whole plan moved by plan_offset_rad (its
    start moved; MuJoCo's contact spike is chaotic in such offsets). One record per run."""
    from capturecli.contact.metrics import capture_metrics
    from capturecli.contact.simulate import simulate_capture

    records: list[dict[str, Any]] = []
    for name, s in settings.items():
        prefix = FIG6_SETTINGS[name][1]
        for method in ("optimal", "naive"):
            d = run.va_dir(method, prefix)
            sim = d / "sim.mcap"
            if not sim.is_file():
                continue
            sm = open_artifact(sim).summary
            plan: PrecontactPlan = read_precontact_plan(d / "pre.mcap", s)
            nq = plan.q_rad.shape[1]
            records.append(_spread_record(name, method, 0, str(sim.relative_to(run.out)), plan_offset_rad(0, nq=nq),
                                          sm))
            post = read_postcontact_trajectory(d / "post.mcap", s)
            for i in range(1, runs):
                off = plan_offset_rad(i, nq=nq)
                m = capture_metrics(s, simulate_capture(s, dataclasses.replace(plan, q_rad=plan.q_rad + off), post))
                records.append(_spread_record(name, method, i, "perturbed plan", off, m._asdict()))
    return records


def _spread_record(setting: str, method: str, i: int, source: str, offset: np.ndarray,
                   summary: dict[str, Any]) -> dict[str, Any]:
    return {"setting": setting, "method": method, "run": i, "source": source, "plan_offset_rad": offset.tolist(),
            **{k: summary[k] for k in ("peak_palm_force_n", "relative_force_target_n", "success", "failure_kind")}}


def fine_step_variant(s: Scenario, step_s: float = PAPER_STEP_S) -> Scenario:
    """The scenario with a control period (and physics step) of `step_s`: the naive start impulse is then
    spread over that step, as in a simulator with the paper's step."""
    d = s.model_dump()
    d["name"] = f"{s.name}_naive_{step_s * 1e3:g}ms".replace(".", "p")
    d["controller"]["period_s"] = step_s
    d["simulation"]["timestep_s"] = min(s.simulation.timestep_s, step_s / 5)
    return Scenario.model_validate(d)


def reproduce_paper(
    out_dir: str | Path,
    scenarios_dir: str | Path = "scenarios",
    *,
    fig7: Sequence[str] = FIG7_SCENARIOS,
    fig8: Sequence[str] = FIG8_SCENARIOS,
    fig6_runs: int = FIG6_RUNS,
    on_step: Callable[[str], None] | None = None,
) -> PaperRun:
    """Run the paper's evaluation into out_dir and write figures and report.md (see the module docstring).
    fig6_runs: runs per Fig 6 setting and method (>= 1: the capture runs alone). Stage failures and
    infeasible cases are results (in the report); bad inputs raise BadInput."""
    from capturecli.replay.report import write_report

    out, sdir = Path(out_dir), Path(scenarios_dir)
    step = on_step or (lambda _m: None)
    if fig6_runs < 1:
        raise BadInput(f"fig6_runs must be at least 1 (the capture runs), not {fig6_runs}")
    settings = {name: _scenario(sdir, file) for name, (file, _) in FIG6_SETTINGS.items()}
    va = settings["UR5-like servos"]
    cases7 = [_scenario(sdir, n) for n in fig7]
    cases8 = [_scenario(sdir, n) for n in fig8]
    ensure_output_dir(out)
    run = PaperRun(out)
    copies = ensure_output_dir(out / "scenarios")
    for name in dict.fromkeys([VA_SCENARIO, VA_COSIM_SCENARIO, *fig7, *fig8]):
        if file_id(copies / f"{name}.yaml") != file_id(sdir / f"{name}.yaml"):  # --scenarios OUT/scenarios
            write_text_atomic(copies / f"{name}.yaml", (sdir / f"{name}.yaml").read_text(encoding="utf-8"))

    for name, s in settings.items():
        prefix = FIG6_SETTINGS[name][1]
        for method in ("optimal", "naive"):
            t0 = time.perf_counter()
            d = run.va_dir(method, prefix)
            run.va[d.name] = run_stages(s, d, STAGES, options=RunOptions(method=method),
                                        on_stage=lambda st, m=method, n=name: step(f"V-A, {n} ({m}): {st}"))
            run.times_s[d.name] = time.perf_counter() - t0
    step(f"Fig 6: {fig6_runs - 1} perturbed runs per setting and method")
    t0 = time.perf_counter()
    write_json_atomic(run.spread_path, {"runs_per_setting_and_method": fig6_runs, "plan_offset_rad": FIG6_OFFSET_RAD,
                                        "seed": FIG6_SEED, "records": fig6_spread(run, settings, fig6_runs)})
    run.times_s["fig6_spread"] = time.perf_counter() - t0

    step("V-A: naive trajectory at a 2.5 ms step")
    fine = fine_step_variant(va)
    write_text_atomic(copies / f"{fine.name}.yaml", to_yaml(fine))
    run.naive_fine = optimise(fine, out / "va_naive_2p5ms" / "post.mcap", "naive")

    t0 = time.perf_counter()
    for s in cases7:
        for method in ("optimal", "naive"):
            step(f"Fig 7: {s.name} ({method})")
            suffix = "" if method == "optimal" else ".naive"
            run.fig7.append(optimise(s, out / "fig7" / f"{s.name}{suffix}.mcap", method))
    for s in cases8:
        step(f"Fig 8: {s.name}")
        run.fig8.append(optimise(s, out / "fig8" / f"{s.name}.mcap", "optimal"))
    run.times_s["optimisations"] = time.perf_counter() - t0

    step("figures")
    t0 = time.perf_counter()
    sims = [run.va_dir(m) / "sim.mcap" for m in ("optimal", "naive")]
    family = [o.artifact for o in run.fig7 + run.fig8 if o.artifact is not None and o.method == "optimal"]
    run.figures = write_figures([p for p in sims if p.is_file()] + family, out / "figures")
    cosim = [p for p in (run.va_dir(m, "va_cosim") / "sim.mcap" for m in ("optimal", "naive")) if p.is_file()]
    if cosim:
        run.figures += write_figures(cosim, out / "figures" / "cosim")
    run.times_s["figures"] = time.perf_counter() - t0
    step("report")
    write_report(run)
    return run
