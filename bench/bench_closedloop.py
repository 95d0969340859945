"""Closed-loop capture under uncertainty (issue 10): what a trial costs, how fast a study runs, and what the
loops it closes take per decision.

In one run, on a scenario with `world` and `sensing` (default: V-A with the issue's distribution):
- trials in-process (simulate_capture), their wall time, and the same capture with the world as the scenario
  and no sensor (the open-loop baseline of the paper's controller) for the ratio;
- per decision: pre-contact re-targets (IK, posture search, collision checks) and receding-horizon re-solves
  (the whole call, and the solver's part), medians and maxima against the 50 ms budget of issue 10;
- `capture robustness` with 1 and 2 workers on the same trials: trials per second and the speed-up.

    .venv/bin/python bench/bench_closedloop.py [--scenario FILE] [--trials 6]   (default: scenarios/robust_va_5kg.yaml)
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory  # noqa: E402
from capturecli.artifacts.precontact_plan import read_precontact_plan  # noqa: E402
from capturecli.contact.metrics import capture_metrics  # noqa: E402
from capturecli.contact.simulate import simulate_capture  # noqa: E402
from capturecli.pipeline import run_stages  # noqa: E402
from capturecli.robustness.study import run_robustness  # noqa: E402
from capturecli.scenario import Scenario, load_scenario  # noqa: E402

MS = re.compile(r"\(([\d.]+) checks, ([\d.]+) ms CPU, ([\d.]+) ms wall\)")
RESOLVE = re.compile(r"solver ([\d.]+) ms, call ([\d.]+) ms")


def _uncertain(path: str | None) -> Scenario:
    return load_scenario(path or str(ROOT / "scenarios/robust_va_5kg.yaml"))


def _stats(xs: list[float]) -> str:
    return f"median {statistics.median(xs):.1f}, max {max(xs):.1f} (n = {len(xs)})" if xs else "-"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", help="a scenario with world/sensing sections (default: V-A, the issue's)")
    ap.add_argument("--trials", type=int, default=6)
    args = ap.parse_args()
    s = _uncertain(args.scenario)
    tmp = Path(tempfile.mkdtemp(prefix="bench_closedloop_"))
    for o in run_stages(s, tmp / "plans", ["optimise-postcontact", "plan-precontact"]):
        if o.status != "ok":
            sys.exit(f"cannot plan the scenario: {o.stage}: {o.message}")
    plan = read_precontact_plan(tmp / "plans/pre.mcap", s)
    post = read_postcontact_trajectory(tmp / "plans/post.mcap", s)
    nominal = s.model_copy(update={"world": None, "sensing": None})
    load0 = os.getloadavg()

    t0 = time.perf_counter()
    simulate_capture(nominal, plan, post)
    open_loop_s = time.perf_counter() - t0
    trial_s, retarget_ms, checks, replan_ms, replan_checks, resolve_ms, solver_ms, ok = [], [], [], [], [], [], [], 0
    retarget_wall_ms: list[float] = []
    for i in range(args.trials):
        t0 = time.perf_counter()
        log = simulate_capture(s, plan, post, trial=i)
        trial_s.append(time.perf_counter() - t0)
        ok += capture_metrics(s, log).success
        for e in log.events:
            if e.kind == "retarget" and (m := MS.search(e.detail)):
                replanned = "re-plan" in e.detail  # a re-plan, or a refusal after trying one
                (replan_checks if replanned else checks).append(float(m.group(1)))
                (replan_ms if replanned else retarget_ms).append(float(m.group(2)))
                retarget_wall_ms.append(float(m.group(3)))
            elif e.kind == "resolve" and (m := RESOLVE.search(e.detail)):
                solver_ms.append(float(m.group(1)))
                resolve_ms.append(float(m.group(2)))

    rates = {}
    for workers in (1, 2):
        out = tmp / f"study_{workers}"
        run_robustness(s, out, args.trials, workers=workers)  # plans
        for p in (out / "cases").iterdir():
            (p / "result.json").unlink()
        t0 = time.perf_counter()
        run_robustness(s, out, args.trials, workers=workers)
        rates[workers] = args.trials / (time.perf_counter() - t0)
    load1 = os.getloadavg()
    print(f"scenario {s.name} with world and sensing; {args.trials} trials; load average {load0[0]:.1f} -> "
          f"{load1[0]:.1f}")
    print(f"trial (in-process, wall): median {statistics.median(trial_s):.2f} s; open-loop capture of the nominal "
          f"world {open_loop_s:.2f} s (x{statistics.median(trial_s) / open_loop_s:.2f}); {ok}/{args.trials} succeed")
    print(f"re-target decisions (CPU ms): {_stats(retarget_ms)}; collision checks each: {_stats(checks)}")
    print(f"decisions that re-planned (CPU ms, posture search + OMPL + checks; the stated lead is "
          f"{s.estimation.retarget.replan_lead_s * 1e3:.0f} ms): {_stats(replan_ms)}; checks each: "
          f"{_stats(replan_checks)}")
    print(f"every decision in wall ms (CPU plus waiting for a core): {_stats(retarget_wall_ms)}")
    print(f"receding-horizon re-solves (ms): whole call {_stats(resolve_ms)}; solver {_stats(solver_ms)}; "
          f"budget 50 ms: {sum(x <= 50.0 for x in resolve_ms)}/{len(resolve_ms)} within")
    print(f"capture robustness: 1 worker {rates[1]:.3f} trials/s, 2 workers {rates[2]:.3f} trials/s "
          f"(x{rates[2] / rates[1]:.2f})")


if __name__ == "__main__":
    main()
