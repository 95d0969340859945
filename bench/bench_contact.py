"""Closed-loop capture speed: the full default scenario (20 s) through simulate_capture, against bare MuJoCo
stepping of the same model with the same (logged) servo commands, measured in the same run.

Targets (issue 5): >= 20x faster than real time; the controller adds <= half of the bare physics time.

--scenario picks the capture (and with it the robot: scenarios/valkyrie_va_5kg.yaml for Valkyrie's 7 + 7 joints).
Inputs: --pre / --post artifacts if given; else the real pipeline is run first (`capture plan-precontact`
and `capture optimise-postcontact` into a temporary directory); if that fails, a plan and a lift trajectory
built directly (tests/contact/inputs.py).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory  # noqa: E402
from capturecli.artifacts.precontact_plan import read_precontact_plan  # noqa: E402
from capturecli.contact.simulate import replay_physics, simulate_capture  # noqa: E402
from capturecli.robot.model import load_dual_arm  # noqa: E402
from capturecli.scenario import load_scenario  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", default=str(ROOT / "scenarios/paper_va_5kg.yaml"))
    ap.add_argument("--pre", help="precontact-plan artifact")
    ap.add_argument("--post", help="postcontact-trajectory artifact")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    s = load_scenario(args.scenario)
    tmp = tempfile.TemporaryDirectory()
    pre, post_path = args.pre, args.post
    if not (pre and post_path):
        pre, post_path = str(Path(tmp.name) / "pre.mcap"), str(Path(tmp.name) / "post.mcap")
        stages = (["plan-precontact", args.scenario, "-o", pre],
                  ["optimise-postcontact", args.scenario, "-o", post_path])
        for cmd in stages:
            if subprocess.run([sys.executable, "-m", "capturecli", *cmd], capture_output=True).returncode != 0:
                pre = post_path = None
                break
    if pre and post_path:
        plan, post = read_precontact_plan(pre, s), read_postcontact_trajectory(post_path, s)
        source = f"artifacts {pre}, {post_path} (method {post.summary.get('method', '?')})"
    else:
        from tests.contact.inputs import joint_plan, lift_trajectory, precontact_posture

        plan, post = joint_plan(s, precontact_posture(s)), lift_trajectory(s)
        source = "inputs built directly (tests/contact/inputs.py)"
    load0 = os.getloadavg()
    rows: dict[str, list[float]] = {k: [] for k in ("total", "loop", "controller", "physics in loop", "bare physics")}
    steps = calls = 0.0
    sim_s = 0.0
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        log = simulate_capture(s, plan, post)
        rows["total"].append(time.perf_counter() - t0)
        tm = log.timing
        rows["loop"].append(tm["loop_s"])
        rows["controller"].append(tm["controller_s"])
        rows["physics in loop"].append(tm["physics_s"])
        rows["bare physics"].append(replay_physics(s, plan, log).physics_s)
        steps, calls, sim_s = tm["physics_steps"], tm["controller_steps"], tm["sim_time_s"]
    load1 = os.getloadavg()
    med = {k: statistics.median(v) for k, v in rows.items()}
    bare = med["bare physics"]
    robot = load_dual_arm(s.robot)
    print(f"capture simulate-contact benchmark: {s.name}, robot {robot.name} ({robot.nq} joints), {sim_s:g} s "
          f"simulated, {steps:.0f} physics steps, {calls:.0f} controller steps; {source}")
    print(f"median of {args.repeats} runs; load average {load0[0]:.2f} before, {load1[0]:.2f} after "
          f"(2 cores shared with other work)")
    print(f"{'':<34}{'median s':>10}{'x real time':>13}{'/ bare physics':>16}")
    for k, v in med.items():
        print(f"{k:<34}{v:>10.3f}{sim_s / v:>13.1f}{v / bare:>16.2f}")
    per_step = med["controller"] / max(calls, 1.0) * 1e6
    print(f"controller per control step: {per_step:.0f} us (sensing + eq 2-15 + set-points); bare physics per "
          f"step {bare / steps * 1e6:.1f} us")
    rtf = sim_s / med["total"]
    ok_rtf, ok_ctrl = rtf >= 20.0, med["controller"] <= 0.5 * bare
    print(f"target >= 20x real time: {'met' if ok_rtf else 'NOT met'} ({rtf:.1f}x); controller <= 0.5 x bare "
          f"physics: {'met' if ok_ctrl else 'NOT met'} ({med['controller'] / bare:.2f})")


if __name__ == "__main__":
    main()
