"""How far the planner's MuJoCo distances are from coal's, per pair type: with multi-contact CCD off (what
SceneChecker uses) and on (MuJoCo's default), on random states and along a planned trajectory.

The figures back `resolution.DISTANCE_TOLERANCE_M` and the distance claims of docs/precontact.md. Every pair
MuJoCo reports within the checker's margins (each pair's clearance, check margin and look-ahead) is compared
with coal's distance of the same pair at the same state (recheck.CoalScene); pairs in contact are skipped.

    .venv/bin/python bench/study_distance_errors.py [SCENARIO_NAME ...]   (default: three shipped ones)
"""

from __future__ import annotations

import collections
import sys

import mujoco
import numpy as np

from capturecli.data import data_dir
from capturecli.precontact.collision import SceneChecker
from capturecli.precontact.plan import plan_precontact
from capturecli.precontact.recheck import CoalScene
from capturecli.robot.scene import set_env, set_robot
from capturecli.scenario import Scenario, load_scenario

NEAR_M = 0.05  # "near contact": coal's distance below this
RANDOM_STATES = 400
PLAN_STATES = 2001


class Worst(collections.namedtuple("Worst", "error_m mujoco_m coal_m pair")):
    pass


def _type(m: mujoco.MjModel, name: str) -> str:
    return mujoco.mjtGeom(m.geom_type[m.geom(name).id]).name[len("mjGEOM_"):]


def errors(s: Scenario, q: np.ndarray, t: np.ndarray, *, ccd: bool) -> tuple[dict[tuple[str, str], Worst], float]:
    """The worst |MuJoCo - coal| per pair type over the states, and the worst within NEAR_M of contact (m)."""
    checker = SceneChecker(s)
    coal_scene = CoalScene(s, checker.policy)
    m, d = checker.model, checker.scene.new_data()
    if ccd:
        m.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
    index = {(p.geom_a, p.geom_b): k for k, p in enumerate(checker.policy.checked)}
    worst: dict[tuple[str, str], Worst] = collections.defaultdict(lambda: Worst(0.0, 0.0, 0.0, ""))
    near = 0.0
    for qi, ti in zip(q, t, strict=True):
        set_robot(checker.scene, d, qi)
        set_env(checker.scene, d, s, float(ti))
        mujoco.mj_kinematics(m, d)
        mujoco.mj_collision(m, d)
        true = coal_scene.pair_distances(qi, ti)
        best: dict[int, float] = {}
        for c in d.contact[: d.ncon]:
            a, b = m.geom(c.geom1).name, m.geom(c.geom2).name
            k = index.get((a, b), index.get((b, a)))
            best[k] = min(best.get(k, np.inf), float(c.dist))
        for k, dist in best.items():
            if true[k] <= 0.0:
                continue
            p = checker.policy.checked[k]
            key = (_type(m, p.geom_a), _type(m, p.geom_b))
            err = abs(dist - true[k])
            if err > worst[key].error_m:
                worst[key] = Worst(err, dist, float(true[k]), f"{p.geom_a} - {p.geom_b}")
            if true[k] < NEAR_M:
                near = max(near, err)
    return dict(worst), near


def main() -> None:
    names = sys.argv[1:] or ["paper_va_5kg", "obstacles_crossing", "obstacles_narrow_gap"]
    rng = np.random.default_rng(5)
    print("| scenario | states | multi-contact CCD | worst error (mm) | MuJoCo / coal there (mm), pair | "
          f"worst within {NEAR_M * 1e3:.0f} mm of contact (mm) |")
    print("|---|---|---|---|---|---|")
    for name in names:
        s = load_scenario(data_dir("scenarios") / f"{name}.yaml")
        q0 = np.r_[s.robot.left.q_init_rad, s.robot.right.q_init_rad]
        T = s.phases.precontact_end_s
        states = {"random": (q0 + rng.normal(scale=1.2, size=(RANDOM_STATES, 12)), rng.uniform(0.0, T, RANDOM_STATES))}
        t_plan = np.linspace(0.0, T, PLAN_STATES)
        states["along the plan"] = (plan_precontact(s, timeout_s=60.0).trajectory.sample(t_plan).q_rad, t_plan)
        for label, (q, t) in states.items():
            for ccd in (False, True):
                worst, near = errors(s, q, t, ccd=ccd)
                w = max(worst.values(), key=lambda x: x.error_m)
                print(f"| {name} | {len(t)} {label} | {'on' if ccd else 'off'} | {w.error_m * 1e3:.4f} | "
                      f"{w.mujoco_m * 1e3:.2f} / {w.coal_m * 1e3:.2f}, {w.pair} | {near * 1e3:.4f} |", flush=True)


if __name__ == "__main__":
    main()
