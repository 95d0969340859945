"""Fig 5: the capture at its key instants, drawn in 3D from the MuJoCo scene's collision geometry.

Each panel poses the scene (arms from the logged joint angles, the box and platform from the log,
obstacles from env(t)) and draws capsules as thick round-capped lines, palm plates as discs and boxes as
translucent cuboids, with the box's and palms' paths up to that instant.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from capturecli.replay.plotting import plt, save
from capturecli.robot.scene import MjScene, set_env, set_free_body, set_robot
from capturecli.scenario import Scenario
from capturecli.spatial import Array, rotation_from_quat_wxyz

_ROBOT_RGB = (0.55, 0.6, 0.68)
_PALM_RGB = (0.15, 0.15, 0.2)
_COLOURS = {"object": (0.8, 0.55, 0.25), "platform": (0.3, 0.45, 0.7)}
_OBSTACLE_RGB = (0.85, 0.3, 0.2)
_CUBE_FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))


_ARM_PATH = {"left": "tab:blue", "right": "tab:red"}


def _legend_handles(s: Scenario, palms: bool) -> list[Line2D | Patch]:
    # the dual UR5's links are collision capsules; a robot file's may be any shape (boxes for Valkyrie)
    links = "arm links (collision capsules)" if s.robot.is_dual_ur5 else "robot links (collision geometry)"
    h: list[Line2D | Patch] = [Patch(color=_ROBOT_RGB, label=links),
                               Patch(color=_PALM_RGB, label="palms (force/torque sensor + plate)"),
                               Patch(color=_COLOURS["object"], alpha=0.6, label=f"box ({s.object.mass_kg:g} kg)"),
                               Patch(color=_COLOURS["platform"], alpha=0.4 if s.platform.solid else 0.1,
                                     label="moving platform" if s.platform.solid else "no platform: the box's drift")]
    if s.obstacles:
        h.append(Line2D([], [], color=_OBSTACLE_RGB, lw=3, label="obstacles"))
    h.append(Line2D([], [], color=_COLOURS["object"], ls="--", label="box centroid path so far"))
    if palms:
        h += [Line2D([], [], color=_ARM_PATH[a], lw=1, label=f"{a} palm path so far") for a in ("left", "right")]
    return h


class CaptureState(NamedTuple):
    """Everything Fig 5 draws, at n instants: joint angles (n, nq) in the robot's q order, box and platform
    poses in W."""

    t_s: Array
    q_rad: Array
    box_position_m: Array
    box_quat_wxyz: Array
    platform_position_m: Array | None  # None: from env(t)


class Instant(NamedTuple):
    t_s: float
    caption: str


def _pose_scene(scene: MjScene, d: mujoco.MjData, s: Scenario, st: CaptureState, i: int) -> None:
    set_env(scene, d, s, float(st.t_s[i]), place_object=False)
    set_robot(scene, d, st.q_rad[i])
    zero = np.zeros(3)
    set_free_body(d, scene.object_qpos, scene.object_dof, st.box_position_m[i],
                  rotation_from_quat_wxyz(st.box_quat_wxyz[i]), zero, zero)
    if st.platform_position_m is not None:
        d.qpos[scene.platform_qpos:scene.platform_qpos + 3] = st.platform_position_m[i]
    mujoco.mj_kinematics(scene.model, d)


def _geom_colour(scene: MjScene, g: int) -> tuple[float, float, float] | None:
    m = scene.model
    body = m.body(int(m.geom_bodyid[g])).name
    if g in scene.robot_geoms:
        name = m.geom(g).name
        return _PALM_RGB if ("palm" in name or "_ft_" in name) else _ROBOT_RGB
    if body.startswith("obstacle_"):
        return _OBSTACLE_RGB
    return _COLOURS.get(body)


def _cuboid(ax: plt.Axes, p: Array, R: Array, half: Array, colour: tuple[float, float, float], alpha: float) -> None:
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    v = p + corners @ R.T
    ax.add_collection3d(Poly3DCollection([v[list(f)] for f in _CUBE_FACES], facecolor=(*colour, alpha),
                                         edgecolor=(0.2, 0.2, 0.2, 0.6), linewidths=0.5))


def _draw_geoms(ax: plt.Axes, scene: MjScene, d: mujoco.MjData, pts_per_m: float) -> None:
    m = scene.model
    for g in range(m.ngeom):
        colour = _geom_colour(scene, g)
        if colour is None:
            continue
        p, R, size, kind = d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3), m.geom_size[g], m.geom_type[g]
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            alpha = 0.55 if g in scene.robot_geoms else 0.35
            if int(m.geom_bodyid[g]) == scene.platform_body:  # a platform that is no body is translucent: fainter
                alpha *= float(m.geom_rgba[g, 3])
            _cuboid(ax, p, R, size[:3], colour, alpha)
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE or (kind == mujoco.mjtGeom.mjGEOM_CYLINDER and size[1] > size[0]):
            a, b = p - R[:, 2] * size[1], p + R[:, 2] * size[1]
            cap = "round" if kind == mujoco.mjtGeom.mjGEOM_CAPSULE else "butt"
            ax.plot(*np.c_[a, b], color=colour, lw=max(1.0, 2 * size[0] * pts_per_m), solid_capstyle=cap)
        elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:  # a disc (palm plate, sensor body)
            phi = np.linspace(0, 2 * np.pi, 24)
            ring = p + size[0] * (np.outer(np.cos(phi), R[:, 0]) + np.outer(np.sin(phi), R[:, 1]))
            ax.add_collection3d(Poly3DCollection([ring], facecolor=(*colour, 0.9), edgecolor=colour))
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 16), np.linspace(0, np.pi, 9))
            r = size[0]
            ax.plot_wireframe(p[0] + r * np.cos(u) * np.sin(v), p[1] + r * np.sin(u) * np.sin(v),
                              p[2] + r * np.cos(v), color=colour, lw=0.5)


def _bounds(scene: MjScene, d: mujoco.MjData) -> tuple[Array, Array]:
    """Axis-aligned bounds of the drawn geoms' centres (plus their size)."""
    m = scene.model
    keep = [g for g in range(m.ngeom) if _geom_colour(scene, g) is not None]
    r = np.array([m.geom_rbound[g] if m.geom_rbound[g] > 0 else 0.1 for g in keep])[:, None]
    pts = d.geom_xpos[keep]
    return (pts - np.minimum(r, 0.3)).min(axis=0), (pts + np.minimum(r, 0.3)).max(axis=0)


def capture_instants(s: Scenario, t_first_contact_s: float | None, t_end_s: float) -> list[Instant]:
    """The instants the paper's Fig 5 shows: start, pre-contact posture, first contact, end of contact, end."""
    ph = s.phases
    out = [Instant(0.0, "start"), Instant(ph.precontact_end_s, "pre-contact posture reached")]
    if t_first_contact_s is not None and ph.precontact_end_s < t_first_contact_s < ph.contact_end_s:
        out.append(Instant(t_first_contact_s, "first contact"))
    out += [Instant(ph.contact_end_s, "end of contact: post-contact starts"), Instant(t_end_s, "end: box at its goal")]
    return [i for i in out if i.t_s <= t_end_s + 1e-9]


def capture_at_instants(s: Scenario, scene: MjScene, st: CaptureState, instants: Sequence[Instant], path: Path,
                        title: str, palm_paths: dict[str, Array] | None = None) -> Path:
    """Fig 5: one 3D panel per instant (nearest logged sample), paths so far drawn thin."""
    d = mujoco.MjData(scene.model)
    idx = [int(np.argmin(np.abs(st.t_s - i.t_s))) for i in instants]
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for i in idx:
        _pose_scene(scene, d, s, st, i)
        a, b = _bounds(scene, d)
        lo, hi = np.minimum(lo, a), np.maximum(hi, b)
    lo[2] = 0.0
    span = hi - lo
    n = len(instants)
    cols = n + 1 if n + 1 <= 4 else 3
    rows = int(np.ceil((n + 1) / cols))
    fig = plt.figure(figsize=(5.2 * cols, 4.9 * rows))
    pts_per_m = 0.6 * 5.2 * 72 / float(span.max())
    for k, (inst, i) in enumerate(zip(instants, idx, strict=True)):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        _pose_scene(scene, d, s, st, i)
        _draw_geoms(ax, scene, d, pts_per_m)
        ax.plot(*st.box_position_m[: i + 1].T, color=_COLOURS["object"], lw=1.2, ls="--")
        for arm, trail in (palm_paths or {}).items():
            ax.plot(*trail[: i + 1].T, lw=0.9, color=_ARM_PATH[arm])
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(tuple(span))
        ax.view_init(elev=20, azim=-58)
        for axis in "xyz":
            getattr(ax, f"set_{axis}label")(f"{axis} (m)", fontsize=8, labelpad=-4)
        ax.tick_params(labelsize=7, pad=-1)
        ax.set_title(f"t = {st.t_s[i]:.2f} s: {inst.caption}", fontsize=10)
    legend = fig.add_subplot(rows, cols, n + 1)
    legend.axis("off")
    legend.legend(handles=_legend_handles(s, palm_paths is not None), loc="center", fontsize=9, frameon=False)
    fig.suptitle(title, fontsize=12)
    fig.subplots_adjust(left=0.02, right=0.98, wspace=0.05, hspace=0.08, top=1 - 0.75 / (4.9 * rows), bottom=0.02)
    return save(fig, path)
