"""optimise-postcontact timings against a baseline measured in the same run: an independent cvxpy model of
the same held-orientation problem (bench/cvxpy_postcontact.py), built from scratch each time and solved by
Clarabel through cvxpy.

Per case (the default scenario, the seven V-B cases, two structural infeasibilities), medians over
--repeats:
- stage: the whole library call `optimise_postcontact(scenario)` (problem, solve, post-processing; for an
  infeasible case the certificate and the diagnosis), and its solver time (Clarabel's setup and solve);
- verdict (infeasible cases): problem extraction + `solve_conic`, i.e. the certificate without the diagnosis,
  and the diagnosis alone (`diagnose`);
- baseline: cvxpy build + solve.
Then a receding-horizon re-solve (PostcontactSolver) from perturbed initial states on the default scenario,
and the free orientation once. The structures are built once per process (reported separately).

Targets (issue 13): infeasible verdict with its certificate <= 50 ms, full diagnosis <= 0.3 s, feasible
stage <= the baseline, warm re-solve <= 20 ms.

    .venv/bin/python bench/bench_postcontact.py [--repeats 7] [--resolves 30]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # bench/ helpers when run as a script

from bench.cvxpy_postcontact import solve_with_cvxpy  # noqa: E402
from bench.postcontact_cases import structural_cases  # noqa: E402
from capturecli.postcontact import PostcontactInfeasible, optimise_postcontact  # noqa: E402
from capturecli.postcontact.diagnose import diagnose  # noqa: E402
from capturecli.postcontact.feasibility import solve_conic  # noqa: E402
from capturecli.postcontact.optimal import optimal_knots  # noqa: E402
from capturecli.postcontact.problem import problem_from_scenario  # noqa: E402
from capturecli.postcontact.resolver import PostcontactSolver, Solved  # noqa: E402
from capturecli.scenario import Scenario, load_scenario  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ["paper_va_5kg", "paper_fig8_f10_s1", "paper_fig8_f11_s1", "paper_fig8_f15_s1", "paper_fig8_f20_s1",
           "paper_fig8_f30_s1", "paper_fig8_f30_s06", "paper_fig8_f30_s04"]


def median_s(fn, repeats: int) -> tuple[float, object]:  # noqa: ANN001
    out, times = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def stage(s: Scenario) -> tuple[str, float | None, float | None]:
    """(status, objective N^2 s, solver seconds) of one library call."""
    try:
        sm = optimise_postcontact(s).summary
    except PostcontactInfeasible:
        return "infeasible", None, None
    return sm["status"], sm["objective_n2s"], sm["solve_time_s"]


def case_row(name: str, s: Scenario, repeats: int) -> dict[str, object]:
    pb = problem_from_scenario(s)
    stage(s)  # builds the structures this case needs (once per process)
    t_stage, (status, obj, _) = median_s(lambda: stage(s), repeats)
    solver_s = statistics.median([stage(s)[2] or 0.0 for _ in range(repeats)]) if status == "solved" else None
    row: dict[str, object] = {"case": name, "status": status, "objective": obj, "stage_s": t_stage,
                              "solver_s": solver_s}
    if status == "infeasible":
        row["verdict_s"], verdict = median_s(lambda: solve_conic(problem_from_scenario(s)), repeats)
        row["certificate"] = verdict.solver_status  # type: ignore[union-attr]
        row["diagnosis_s"], _ = median_s(lambda: diagnose(pb), repeats)
    row["baseline_s"], base = median_s(lambda: solve_with_cvxpy(pb), repeats)
    row["baseline_status"], row["baseline_objective"] = base.status, base.objective_n2s  # type: ignore[union-attr]
    return row


def resolve_rows(resolves: int) -> dict[str, float]:
    """Re-solves of the default scenario from perturbed initial states (+-5 mm, +-2 cm/s), a perturbed horizon
    and mass: the warm solver object vs a new one each time (the structure is built either way)."""
    s = load_scenario(ROOT / "scenarios/paper_va_5kg.yaml")
    solver = PostcontactSolver.from_scenario(s)
    pb = solver.problem
    rng = np.random.default_rng(0)
    states = []
    for _ in range(resolves):
        x0 = pb.x0 + np.r_[np.abs(rng.uniform(-0.005, 0.005, 3)), 0.0, 0.0, 0.0]
        xd = pb.xdot0 + np.r_[rng.uniform(-0.02, 0.02, 3), 0.0, 0.0, 0.0]
        states.append((x0, xd, pb.horizon_s * rng.uniform(0.9, 1.0), pb.mass_kg * rng.uniform(0.9, 1.1)))
    solver.solve(pb.x0, pb.xdot0)
    warm, cold = [], []
    for x0, xd, T, m in states:  # interleaved, so that both see the same load
        warm.append(solver.solve(x0, xd, horizon_s=T, mass_kg=m))
        cold.append(PostcontactSolver(pb).solve(x0, xd, horizon_s=T, mass_kg=m))
    assert all(isinstance(r, Solved) for r in warm + cold)
    gap = max(abs(a.objective_n2s / b.objective_n2s - 1) for a, b in zip(warm, cold, strict=True))  # type: ignore
    return {"warm_call_s": statistics.median(r.call_time_s for r in warm),
            "warm_solver_s": statistics.median(r.solver_time_s for r in warm),
            "cold_call_s": statistics.median(r.call_time_s for r in cold),
            "iterations": statistics.median(r.iterations for r in warm),  # type: ignore[union-attr]
            "max_rel_gap": gap}


def _ms(v: object) -> str:
    return "-" if v is None else f"{float(v) * 1e3:.1f}"  # type: ignore[arg-type]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--resolves", type=int, default=30)
    args = ap.parse_args()
    load0 = os.getloadavg()
    print(f"load average at start: {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f} ({os.cpu_count()} CPUs)")
    cases = {n: load_scenario(ROOT / "scenarios" / f"{n}.yaml") for n in SHIPPED} | structural_cases()
    rows = []
    for name, s in cases.items():
        rows.append(case_row(name, s, args.repeats))
        r = rows[-1]
        print(f"{name}: {r['status']} stage {_ms(r['stage_s'])} ms; baseline {r['baseline_status']} "
              f"{_ms(r['baseline_s'])} ms", flush=True)
    print()
    print("| case | result | objective (N^2 s) | stage (ms) | solver (ms) | verdict + certificate (ms) | "
          "diagnosis (ms) | cvxpy + Clarabel (ms) | its result | its objective | stage / cvxpy |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        obj = "-" if r["objective"] is None else f"{r['objective']:.2f}"
        bobj = "-" if r["baseline_objective"] is None else f"{r['baseline_objective']:.2f}"
        print(f"| {r['case']} | {r['status']} | {obj} | {_ms(r['stage_s'])} | {_ms(r['solver_s'])} | "
              f"{_ms(r.get('verdict_s'))} | {_ms(r.get('diagnosis_s'))} | {_ms(r['baseline_s'])} | "
              f"{r['baseline_status']} | {bobj} | {r['stage_s'] / r['baseline_s']:.2f} |")  # type: ignore[operator]
    rs = resolve_rows(args.resolves)
    print(f"\nreceding-horizon re-solve, default scenario, {args.resolves} perturbed states (median): the whole "
          f"call {_ms(rs['warm_call_s'])} ms (Clarabel {_ms(rs['warm_solver_s'])} ms, {rs['iterations']:.0f} "
          f"iterations); a new solver object each time {_ms(rs['cold_call_s'])} ms; objectives agree to "
          f"{rs['max_rel_gap']:.1e}")
    pb = problem_from_scenario(cases["paper_va_5kg"])
    print(f"build of the default scenario's structure, once per process: {optimal_knots(pb).build_time_s * 1e3:.0f} ms")
    load1 = os.getloadavg()
    print(f"load average at end: {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    free = replace(pb, orientation="free")
    t0 = time.perf_counter()
    sol = optimal_knots(free)
    print(f"orientation free (default scenario, angles within +-pi, |pitch| <= 85 deg): {sol.solver}, "
          f"{sol.iterations} iterations, {time.perf_counter() - t0:.2f} s with the build "
          f"({sol.build_time_s:.2f} s), objective {sol.objective_n2s:.0f} N^2 s")


if __name__ == "__main__":
    main()
