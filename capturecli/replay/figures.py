"""`capture figures`: the PNG figures the given artifacts allow, named after the paper's Fig 5-8.

- a simulation log (else a plan): fig5_capture.png, the capture at its key instants;
- simulation logs of one scenario (optimal and/or naive): fig6a_box_trajectory.png, fig6b_relative_force.png;
- post-contact trajectories and infeasibility reports, split into cases with gravity (Fig 7 style: mass and
  speed) and gravity-free cases (Fig 8 style: force and state limits): fig7a/8a_trajectories.png,
  fig7b/8b_forces.png, fig7c/8c_peak_forces.png.
Artifacts may come from several scenarios (a family). Read through capturecli.artifacts only.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

from capturecli.artifacts import (
    POSTCONTACT_REPORT,
    POSTCONTACT_TRAJECTORY,
    PRECONTACT_PLAN,
    SCENE_TIMELINE,
    SIMULATION_LOG,
)
from capturecli.artifacts import open_artifact as _open
from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory
from capturecli.artifacts.precontact_plan import PALMS_TOPIC, PrecontactPlan, read_precontact_plan
from capturecli.artifacts.simulation_log import read_simulation_log
from capturecli.errors import BadInput
from capturecli.fileio import ensure_output_dir
from capturecli.replay.capture_figure import CaptureState, Instant, capture_at_instants, capture_instants
from capturecli.replay.plotting import case_label
from capturecli.replay.postcontact_figures import PostCase, force_family, peak_force_bars, trajectory_family
from capturecli.replay.tracking_figures import SimCase, box_trajectory, force_tracking
from capturecli.robot.scene import build_scene
from capturecli.scenario import Scenario
from capturecli.scenario.env import object_pose_riding
from capturecli.spatial import Array, quat_wxyz_from_rotation


class Figure(NamedTuple):
    """A written figure and a one-line caption."""

    path: Path
    caption: str


class _Collected(NamedTuple):
    sims: list[SimCase]
    posts: list[PostCase]
    plans: list[tuple[Scenario, PrecontactPlan, dict[str, Array]]]  # with the palm positions (n, 3) by arm


def _collect(paths: Sequence[str | Path]) -> _Collected:
    sims: list[SimCase] = []
    posts: list[PostCase] = []
    plans: list[tuple[Scenario, PrecontactPlan, dict[str, Array]]] = []
    for p in paths:
        a = _open(p)
        s = a.scenario()
        if a.kind == SIMULATION_LOG.name:
            record, summary = read_simulation_log(p)
            sims.append(SimCase(str(summary.get("postcontact_method", s.name)), s, record, summary))
        elif a.kind == POSTCONTACT_TRAJECTORY.name:
            post = read_postcontact_trajectory(p)
            suffix = " naive" if post.summary.get("method") == "naive" else ""
            posts.append(PostCase(case_label(s) + suffix, s, post))
        elif a.kind == POSTCONTACT_REPORT.name:
            posts.append(PostCase(case_label(s), s, None, a.summary))
        elif a.kind == SCENE_TIMELINE.name:
            continue  # env(t) alone: nothing the paper's figures show
        elif a.kind == PRECONTACT_PLAN.name:
            palms = a.table(PALMS_TOPIC)
            plans.append((s, read_precontact_plan(p), {x: palms[f"{x}_position_m"] for x in ("left", "right")}))
        else:
            raise BadInput(f"{p}: a {a.kind!r} artifact, which `capture figures` does not plot; give simulation "
                           "logs, post-contact trajectories or reports, or pre-contact plans.")
    return _Collected(sims, posts, plans)


def _fig5(c: _Collected, out: Path) -> list[Figure]:
    if c.sims:
        sim = next((x for x in c.sims if x.label == "optimal"), c.sims[0])
        s, r = sim.scenario, sim.record
        st = CaptureState(r.t_s, r.q_rad, r.box_position_m, r.box_quat_wxyz, r.platform_position_m)
        instants = capture_instants(s, sim.summary.get("first_contact_s"), float(r.t_s[-1]))
        title = (f"{s.name}: the simulated capture ({sim.label} post-contact trajectory); dashed: the box's path, "
                 "thin: the palms' paths")
        path = capture_at_instants(s, build_scene(s), st, instants, out / "fig5_capture.png", title,
                                   palm_paths=r.palm_position_m)
        return [Figure(path, f"Fig 5: {s.name}, the capture at its key instants (simulation, {sim.label})")]
    if c.plans:
        s, plan, palms = c.plans[0]
        riding = object_pose_riding(s, plan.t_s)
        st = CaptureState(plan.t_s, plan.q_rad, riding.p_world_m, quat_wxyz_from_rotation(riding.R_world), None)
        stops = [float(x) for x in plan.summary.get("waypoint_times_s", [])[1:-1]]
        instants = ([Instant(0.0, "start")] + [Instant(x, "at rest at a waypoint") for x in stops]
                    + [Instant(float(plan.t_s[-1]), "pre-contact posture")])
        path = capture_at_instants(s, build_scene(s), st, instants, out / "fig5_capture.png",
                                   f"{s.name}: the pre-contact plan (the box riding the platform, env(t))",
                                   palm_paths=palms)
        return [Figure(path, f"Fig 5: {s.name}, the pre-contact plan at its waypoints")]
    return []


def _fig6(c: _Collected, out: Path) -> list[Figure]:
    if not c.sims:
        return []
    name = c.sims[0].scenario.name
    same = [x for x in c.sims if x.scenario.name == name]
    order = sorted(same, key=lambda x: (x.label != "optimal", x.label))
    what = " vs ".join(x.label for x in order)
    return [
        Figure(box_trajectory(order, out / "fig6a_box_trajectory.png"),
               f"Fig 6a: {name}, box centroid desired vs actual ({what})"),
        Figure(force_tracking(order, out / "fig6b_relative_force.png"),
               f"Fig 6b: {name}, relative force desired vs actual, peak palm force and box tracking error ({what})"),
    ]


def _families(c: _Collected, out: Path) -> list[Figure]:
    figs: list[Figure] = []
    for number, gravity in (("7", True), ("8", False)):
        cases = [p for p in c.posts if p.scenario.postcontact.gravity == gravity]
        if not cases:
            continue
        kind = "mass and speed" if gravity else "force and state limits (gravity-free)"
        figs += [
            Figure(trajectory_family(cases, out / f"fig{number}a_trajectories.png",
                                     f"optimised object trajectories for different {kind}"),
                   f"Fig {number}a: optimised object trajectories, {kind}"),
            Figure(force_family(cases, out / f"fig{number}b_forces.png",
                                f"optimised palm forces for different {kind}"),
                   f"Fig {number}b: optimised palm forces, {kind}"),
            Figure(peak_force_bars(cases, out / f"fig{number}c_peak_forces.png",
                                   f"peak force component vs limit, {kind}"),
                   f"Fig {number}c: peak force component of each case against its limit"),
        ]
    return figs


def write_figures(paths: Sequence[str | Path], out_dir: str | Path) -> list[Figure]:
    """Write every figure the artifacts allow into out_dir (created); returns them. Raises BadInput."""
    if not paths:
        raise BadInput("no artifacts given; pass one or more .mcap files written by capture.")
    out = ensure_output_dir(out_dir, create=False)
    c = _collect(paths)
    ensure_output_dir(out)
    return _fig5(c, out) + _fig6(c, out) + _families(c, out)
