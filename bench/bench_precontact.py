"""plan-precontact against a plain OMPL RRT-Connect on the same collision checker, side by side in one run.

For every case of precontact_cases.py and every seed: the pre-contact posture is found once (the same goal for
both), then, interleaved,
- capture: RRT-Connect with the distance-based motion checks (every instant keeps its clearance), then
  shortcutting and timing within the speed and acceleration limits: "planning" is the RRT-Connect solve,
  "path" everything that makes the timed path;
- baseline (precontact_baseline.py): RRT-Connect with fixed linear steps, no time law, no guarantee between
  its checked states.
Reported per case: seeds solved, median planning time (wall clock; and the ratio of this process's CPU time,
which the other jobs on a shared machine disturb less) and collision checks per plan of each, and the ratios
capture / baseline of the medians (targets, issue 15: planning <= 1.5x, checks <= 2x; 20/20 on the narrow gap).
Cases that are impossible in time are run through the whole stage: they must be refused as impossible.
With --stage, the whole stage (posture, planning, 1 kHz re-check) is timed too. The load average is printed:
other processes share the CPU.

    .venv/bin/python bench/bench_precontact.py [--seeds 20] [--timeout 10] [--case NAME]... [--stage]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from typing import NamedTuple

import numpy as np
from precontact_baseline import STEP_RAD, baseline_checker, plan_baseline
from precontact_cases import CASES, Case

from capturecli.errors import Infeasible, StageFailed
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.deadline import Deadline
from capturecli.precontact.edges import scenario_edge_checker
from capturecli.precontact.plan import plan_path, plan_precontact
from capturecli.precontact.postures import precontact_posture
from capturecli.robot.model import load_dual_arm
from capturecli.scenario import Scenario


class Run(NamedTuple):
    solved: bool
    planning_s: float
    planning_cpu_s: float
    checks: int
    path_s: float = float("nan")
    path_cpu_s: float = float("nan")
    path_checks: int = 0


def _ours(s: Scenario, q_goal: np.ndarray, timeout_s: float) -> Run:
    checker = SceneChecker(s)
    edges = scenario_edge_checker(s, checker)
    q0 = s.robot.q_init_rad
    try:
        p = plan_path(s, edges, q0, q_goal, Deadline(timeout_s))
    except StageFailed:
        return Run(False, float("nan"), float("nan"), 0)
    return Run(True, p.stats.planning_time_s, p.stats.planning_cpu_s, p.stats.collision_checks, p.path_time_s,
               p.path_cpu_s, p.path_checks)


def _baseline(s: Scenario, q_goal: np.ndarray, timeout_s: float) -> Run:
    b = plan_baseline(s, baseline_checker(s), q_goal, timeout_s=timeout_s, seed=s.seed)
    return Run(b.solved, b.planning_time_s, b.planning_cpu_s, b.collision_checks)


def _median(runs: list[Run], field: str) -> float:
    vals = [getattr(r, field) for r in runs if r.solved]
    return statistics.median(vals) if vals else float("nan")


def _solvable(case: Case, seeds: int, timeout_s: float, stage: bool) -> tuple[list[Run], list[Run]]:
    ours, base, wall = [], [], []
    for seed in range(seeds):
        s = case.build().model_copy(update={"seed": seed})
        goal = precontact_posture(s, load_dual_arm(s.robot), SceneChecker(s)).q_rad
        ours.append(_ours(s, goal, timeout_s))
        base.append(_baseline(s, goal, timeout_s))
        if stage:
            t0 = time.perf_counter()
            plan_precontact(s, timeout_s=timeout_s)
            wall.append(time.perf_counter() - t0)
    n_o, n_b = sum(r.solved for r in ours), sum(r.solved for r in base)
    m = {f: (_median(ours, f), _median(base, f)) for f in ("planning_s", "planning_cpu_s", "checks")}
    (po, pb), (co_cpu, cb_cpu), (co, cb) = m["planning_s"], m["planning_cpu_s"], m["checks"]
    path, path_cpu, path_checks = _median(ours, "path_s"), _median(ours, "path_cpu_s"), _median(ours, "path_checks")
    robot = load_dual_arm(case.build().robot).name
    print(f"| {case.name} | {robot} | {n_o}/{seeds} | {n_b}/{seeds} | {po * 1e3:.1f} | {pb * 1e3:.1f} | {po / pb:.2f} "
          f"({co_cpu / cb_cpu:.2f}) | {co:.0f} | {cb:.0f} | {co / cb:.2f} | {path * 1e3:.1f} | {path / pb:.2f} "
          f"({path_cpu / cb_cpu:.2f}) | {path_checks / cb:.2f} | "
          + (f"{statistics.median(wall):.2f} s |" if wall else "- |"), flush=True)
    return ours, base


def _pooled(ours: list[Run], base: list[Run], ratios: list[float]) -> None:
    """Every seed of every solvable case together: medians and their ratio, and the median per-case ratio."""
    (po, pb), (co, cb) = ((_median(ours, f), _median(base, f)) for f in ("planning_s", "checks"))
    (qo, qb) = (_median(ours, "planning_cpu_s"), _median(base, "planning_cpu_s"))
    print(f"| all cases pooled | | {sum(r.solved for r in ours)}/{len(ours)} | "
          f"{sum(r.solved for r in base)}/{len(base)} "
          f"| {po * 1e3:.1f} | {pb * 1e3:.1f} | {po / pb:.2f} ({qo / qb:.2f}) | {co:.0f} | {cb:.0f} | {co / cb:.2f} | "
          f"median of the per-case planning ratios {statistics.median(ratios):.2f} | | | |", flush=True)


def _impossible(case: Case, timeout_s: float) -> None:
    s = case.build()
    t0 = time.perf_counter()
    try:
        plan_precontact(s, timeout_s=timeout_s)
        verdict = "PLANNED (expected: impossible)"
    except Infeasible as e:
        verdict = ("refused as impossible (exit 3)" if e.message.startswith("impossible")
                   else f"INFEASIBLE: {e.message[:80]}")
    except StageFailed as e:
        verdict = f"FAILED (expected: impossible): {e.message[:80]}"
    print(f"| {case.name} | {load_dual_arm(s.robot).name} | {verdict} in {time.perf_counter() - t0:.2f} s "
          "(whole stage) |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--case", action="append", help="run only these cases (names in precontact_cases.py)")
    ap.add_argument("--stage", action="store_true", help="also time the whole stage (posture and re-check too)")
    args = ap.parse_args()
    cases = [c for c in CASES if not args.case or c.name in args.case]
    print(f"cpus {os.cpu_count()}, load average at start {os.getloadavg()[0]:.2f}; baseline step "
          f"{STEP_RAD:g} rad; medians over solved seeds; times in ms\n")
    print("| case | robot | capture solved | baseline solved | capture planning (ms) | baseline planning (ms) | "
          "ratio (CPU) | capture checks | baseline checks | ratio | capture path (ms) | "
          "path / baseline planning (CPU) | path checks / baseline | whole stage |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    all_ours, all_base, ratios = [], [], []
    for case in cases:
        if case.solvable:
            ours, base = _solvable(case, args.seeds, args.timeout, args.stage)
            all_ours += ours
            all_base += base
            ratios.append(_median(ours, "planning_s") / _median(base, "planning_s"))
    if ratios:
        _pooled(all_ours, all_base, ratios)
    for case in cases:
        if not case.solvable:
            _impossible(case, args.timeout)
    print(f"\nload average at end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
