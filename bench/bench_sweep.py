"""Sweep throughput: a 100-case optimisation sweep (force limit x state limit, all feasible) with 1 and
2 local workers, medians over repeats, fresh output directories each run (no resume).

Target (issue 7): speed-up >= 1.7x with 2 workers on this 2-core machine. Reports cases per second.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from capturecli.sweep.study import run_sweep

ROOT = Path(__file__).resolve().parents[1]
SWEEP = """
name: bench100
base: {base}
mode: grid
parameters:
  - name: force_limit_n
    linspace: {{start: 16.0, stop: 40.0, num: 10}}
    targets:
      - {{path: "postcontact.wrench_limits.max[*]"}}
      - {{path: "postcontact.wrench_limits.min[*]", scale: -1}}
  - name: state_limit_m
    linspace: {{start: 0.75, stop: 1.2, num: 10}}
    path: "postcontact.state_limits.x_max[0:3]"
stages: [optimise-postcontact]
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    times: dict[int, list[float]] = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as d:
        sweep = Path(d) / "bench100.yaml"
        sweep.write_text(SWEEP.format(base=ROOT / "scenarios/paper_fig8_f30_s1.yaml"))
        for r in range(args.repeats):
            for workers in (1, 2):
                t0 = time.perf_counter()
                out = run_sweep(sweep, Path(d) / f"out_{workers}_{r}", workers=workers)
                times[workers].append(time.perf_counter() - t0)
                assert len(out.table) == 100, out.counts
                print(f"  run {r + 1}, {workers} worker(s): {times[workers][-1]:.1f} s, {out.counts}")
    one, two = statistics.median(times[1]), statistics.median(times[2])
    print(f"100 cases, median of {args.repeats}:")
    print(f"  1 worker : {one:6.1f} s  {100 / one:5.2f} cases/s")
    print(f"  2 workers: {two:6.1f} s  {100 / two:5.2f} cases/s   speed-up {one / two:.2f}x (target >= 1.7x)")


if __name__ == "__main__":
    main()
