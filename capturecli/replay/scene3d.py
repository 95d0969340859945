"""The 3D part of a recording: arms, palms, box, platform and obstacles moving on the scenario timeline,
force arrows at the palms, and the planned paths as lines. All poses in the world frame W (z up).

Entities: world/<MuJoCo body> (the arms' links, `platform`, `object` (the box), `obstacle_<name>`) with their
collision geoms as static children; world/object_desired (the box's reference in a simulation);
world/palms/<arm> (the palm sites' frames); world/forces/<arm> (each palm's force on the box, as an arrow
of FORCE_SCALE_M_PER_N); world/paths/... (static line strips).
"""

from __future__ import annotations

import mujoco
import numpy as np
import rerun as rr

from capturecli.replay.columns import ColumnSender
from capturecli.replay.geometry import (
    WORLD,
    body_entity,
    body_poses,
    log_geometry,
    log_static_poses,
    robot_bodies,
    scene_bodies,
    send_body_poses,
    xyzw,
)
from capturecli.replay.inputs import ReplayInputs
from capturecli.replay.tracks import (
    ARMS,
    PoseTrack,
    carried_object_track,
    contact_points_world,
    palm_forces_world,
    postcontact_object_track,
    riding_object_track,
)
from capturecli.robot.scene import MjScene, set_robot
from capturecli.scenario.env import control_times
from capturecli.spatial import Array, quat_wxyz_from_rotation

FORCE_SCALE_M_PER_N = 0.002  # arrow length per newton: 100 N draws 0.2 m
ARM_COLOURS = {"left": (40, 120, 220), "right": (220, 80, 40)}
PATH_COLOURS = {"precontact": (60, 170, 90), "optimal": (150, 60, 200), "naive": (120, 120, 120),
                "box": (190, 140, 75)}


def _send_track(sender: ColumnSender, entity: str, track: PoseTrack) -> None:
    sender.send(entity, track.t_s, rr.Transform3D.columns(translation=track.p_world_m,
                                                          quaternion=xyzw(track.quat_wxyz)))


def object_track(inp: ReplayInputs) -> PoseTrack:
    """The box's pose: simulated > carried along a post-contact trajectory > the scene timeline's > env(t)."""
    s = inp.scenario
    if inp.sim is not None:
        r = inp.sim.record
        return PoseTrack(r.t_s, r.box_position_m, r.box_quat_wxyz, "simulation")
    post = inp.posts.get("optimal") or inp.posts.get("naive")
    if post is not None:
        origin = post.trajectory.summary["frame_P_origin_world_m"]
        return carried_object_track(s, post.trajectory.trajectory, np.asarray(origin))
    if inp.scene is not None:
        o = inp.scene.table("/env/object")
        return PoseTrack(o["t_s"], o["position_m"], o["quat_wxyz"], "scene timeline")
    return riding_object_track(s, control_times(s))


def log_environment(sender: ColumnSender, inp: ReplayInputs, scene: MjScene) -> str:
    """Platform, obstacles and the box (geometry once, poses column-wise); returns the box pose's source."""
    s, m = inp.scenario, scene.model
    log_geometry(sender, scene, scene_bodies(scene))
    if inp.sim is not None:
        r = inp.sim.record
        platform = PoseTrack(r.t_s, r.platform_position_m, r.platform_quat_wxyz, "simulation")
    elif inp.scene is not None:
        pl = inp.scene.table("/env/platform")
        platform = PoseTrack(pl["t_s"], pl["position_m"], pl["quat_wxyz"], "scene timeline")
    else:
        t = control_times(s)
        p, R = s.platform.motion.pose_at(t)
        platform = PoseTrack(t, p, quat_wxyz_from_rotation(R), "env(t)")
    _send_track(sender, body_entity(m, scene.platform_body), platform)
    for o in s.obstacles:
        if inp.scene is not None and f"/env/obstacles/{o.name}" in inp.scene.channels:
            ob = inp.scene.table(f"/env/obstacles/{o.name}")
            track = PoseTrack(ob["t_s"], ob["position_m"], ob["quat_wxyz"], "scene timeline")
        else:
            t = inp.sim.record.t_s if inp.sim is not None else control_times(s)
            p, R = o.motion.pose_at(t)
            track = PoseTrack(t, p, quat_wxyz_from_rotation(R), "env(t)")
        _send_track(sender, f"{WORLD}/obstacle_{o.name}", track)
    box = object_track(inp)
    _send_track(sender, body_entity(m, scene.object_body), box)
    if inp.sim is not None:
        r = inp.sim.record
        entity = f"{WORLD}/object_desired"
        sender.static(entity, rr.Boxes3D(half_sizes=[np.asarray(s.object.size_m) / 2], colors=[(60, 200, 90)],
                                         fill_mode=rr.components.FillMode.MajorWireframe))
        _send_track(sender, entity, PoseTrack(r.t_s, r.box_position_desired_m, r.box_quat_desired_wxyz, "reference"))
    return box.source


def log_robot(sender: ColumnSender, inp: ReplayInputs, scene: MjScene) -> str:
    """The arms' links posed by the simulated joint angles, else the plan's, else fixed at q_init. Returns
    the source used."""
    bodies = robot_bodies(scene)
    log_geometry(sender, scene, bodies)
    if inp.sim is not None:
        t, q, source = inp.sim.record.t_s, inp.sim.record.q_rad, "simulation"
    elif inp.plan is not None:
        t, q, source = inp.plan.plan.t_s, inp.plan.plan.q_rad, "plan"
    else:
        s = inp.scenario
        q0 = np.asarray(s.robot.q_init_rad, dtype=float)  # (nq,) [left, right]
        pos, quat = body_poses(scene, np.zeros(1), lambda d, _t, _i: set_robot(scene, d, q0), bodies)
        log_static_poses(sender, scene, bodies, pos[0], quat[0])
        return "q_init (no joint angles in these artifacts)"

    def pose(d: mujoco.MjData, _t: float, i: int) -> None:
        set_robot(scene, d, q[i])

    pos, quat = body_poses(scene, t, pose, bodies)
    send_body_poses(sender, scene, t, bodies, pos, quat)
    return source


def log_palms_and_forces(sender: ColumnSender, inp: ReplayInputs) -> None:
    """Palm frames (sim, else plan) and palm force arrows (sim: the sensed forces at the palms; else the
    optimised wrenches at the contact points of the carried box)."""
    palms: tuple[Array, dict[str, Array], dict[str, Array]] | None = None
    if inp.sim is not None:
        r = inp.sim.record
        palms = (r.t_s, r.palm_position_m, r.palm_quat_wxyz)
    elif inp.plan is not None:
        palms = (inp.plan.plan.t_s, inp.plan.palm_position_m, inp.plan.palm_quat_wxyz)
    if palms is not None:
        t, p, q = palms
        for arm in ARMS:
            entity = f"{WORLD}/palms/{arm}"
            sender.static(entity, rr.TransformAxes3D(0.06))
            sender.send(entity, t, rr.Transform3D.columns(translation=p[arm], quaternion=xyzw(q[arm])))
    if inp.sim is not None:
        r = inp.sim.record
        origins = r.palm_position_m
        vectors = {a: palm_forces_world(r.wrench_measured[a], r.palm_quat_wxyz[a]) for a in ARMS}
        t = r.t_s
    else:
        post = inp.posts.get("optimal") or inp.posts.get("naive")
        if post is None:
            return
        tr = post.trajectory.trajectory
        track = postcontact_object_track(tr, np.asarray(post.trajectory.summary["frame_P_origin_world_m"]))
        origins = contact_points_world(inp.scenario, track)
        vectors = {"left": tr.wrench_left_world[:, :3], "right": tr.wrench_right_world[:, :3]}
        t = tr.t_s
    for arm in ARMS:
        entity = f"{WORLD}/forces/{arm}"
        sender.static(entity, rr.Arrows3D.from_fields(colors=[ARM_COLOURS[arm]], radii=[0.004]))
        sender.send(entity, t, rr.Arrows3D.columns(vectors=vectors[arm] * FORCE_SCALE_M_PER_N, origins=origins[arm]))


def log_paths(sender: ColumnSender, inp: ReplayInputs) -> None:
    """Static lines: the palms' pre-contact paths, each post-contact object path, the simulated box path."""
    if inp.plan is not None:
        for arm in ARMS:
            sender.static(f"{WORLD}/paths/precontact/{arm}_palm", rr.LineStrips3D(
                [inp.plan.palm_position_m[arm]], colors=[PATH_COLOURS["precontact"]], radii=[0.002]))
    for method, post in inp.posts.items():
        origin = np.asarray(post.trajectory.summary["frame_P_origin_world_m"])
        p = origin + post.trajectory.trajectory.x[:, :3]
        sender.static(f"{WORLD}/paths/postcontact/{method}", rr.LineStrips3D(
            [p], colors=[PATH_COLOURS.get(method, (0, 0, 0))], radii=[0.003]))
    if inp.sim is not None:
        sender.static(f"{WORLD}/paths/box", rr.LineStrips3D([inp.sim.record.box_position_m],
                                                            colors=[PATH_COLOURS["box"]], radii=[0.0015]))


def log_3d(sender: ColumnSender, inp: ReplayInputs, scene: MjScene) -> dict[str, str]:
    """Everything in the 3D view; returns where the arms' and the box's poses came from."""
    sender.static(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP)
    box = log_environment(sender, inp, scene)
    arms = log_robot(sender, inp, scene)
    log_palms_and_forces(sender, inp)
    log_paths(sender, inp)
    return {"arms": arms, "box": box}
