"""`capture paper`: reproduce the paper's evaluation (section V) into one directory.

    out/paper/scenarios/         the scenario files used (copies; plus the 2.5 ms naive variant)
    out/paper/va_optimal/        V-A end to end with the optimised post-contact trajectory (capture run)
    out/paper/va_naive/          the same with the paper's naive baseline
    out/paper/va_naive_2p5ms/    the naive trajectory with its start impulse over 2.5 ms (planned only)
    out/paper/fig7/, fig8/       the optimisations of Fig 7 (mass, speed) and Fig 8 (force and state limits)
    out/paper/figures/           fig5 ... fig8 PNGs
    out/paper/report.md          the figures and the reproduced numbers beside the paper's

The numbers in the report are read back from the artifacts' summaries.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from capturecli.errors import BadInput, CaptureError
from capturecli.fileio import ensure_output_dir, file_id, write_text_atomic
from capturecli.pipeline import STAGES, RunOptions, StageOutcome, run_stages
from capturecli.postcontact import PostcontactInfeasible, report_path, run_optimise_postcontact
from capturecli.replay.figures import Figure, write_figures
from capturecli.scenario import Scenario, load_scenario
from capturecli.yamlio import to_yaml

VA_SCENARIO = "paper_va_5kg"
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
    va: dict[str, list[StageOutcome]] = field(default_factory=dict)  # method -> capture run outcomes
    naive_fine: Optimisation | None = None
    fig7: list[Optimisation] = field(default_factory=list)  # optimal and naive
    fig8: list[Optimisation] = field(default_factory=list)  # optimal
    figures: list[Figure] = field(default_factory=list)
    times_s: dict[str, float] = field(default_factory=dict)

    def va_dir(self, method: str) -> Path:
        return self.out / f"va_{method}"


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
    on_step: Callable[[str], None] | None = None,
) -> PaperRun:
    """Run the paper's evaluation into out_dir and write figures and report.md (see the module docstring).
    Stage failures and infeasible cases are results (in the report); bad inputs raise BadInput."""
    from capturecli.replay.report import write_report

    out, sdir = Path(out_dir), Path(scenarios_dir)
    step = on_step or (lambda _m: None)
    va = _scenario(sdir, VA_SCENARIO)
    cases7 = [_scenario(sdir, n) for n in fig7]
    cases8 = [_scenario(sdir, n) for n in fig8]
    ensure_output_dir(out)
    run = PaperRun(out)
    copies = ensure_output_dir(out / "scenarios")
    for name in dict.fromkeys([VA_SCENARIO, *fig7, *fig8]):
        if file_id(copies / f"{name}.yaml") != file_id(sdir / f"{name}.yaml"):  # --scenarios OUT/scenarios
            write_text_atomic(copies / f"{name}.yaml", (sdir / f"{name}.yaml").read_text(encoding="utf-8"))

    for method in ("optimal", "naive"):
        t0 = time.perf_counter()
        run.va[method] = run_stages(va, run.va_dir(method), STAGES, options=RunOptions(method=method),
                                    on_stage=lambda st, m=method: step(f"V-A ({m}): {st}"))
        run.times_s[f"va_{method}"] = time.perf_counter() - t0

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
    run.times_s["figures"] = time.perf_counter() - t0
    step("report")
    write_report(run)
    return run
