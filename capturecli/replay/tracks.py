"""World-frame tracks the viewers draw, derived from the artifacts' own frames (plain numpy, no viewer).

A track is a time series of world poses: t_s (n,), p_world_m (n, 3), quaternions [w, x, y, z] (n, 4).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory, object_poses_world
from capturecli.robot.grasp import contact_frame
from capturecli.scenario import Scenario
from capturecli.scenario.env import control_times, object_pose_riding
from capturecli.spatial import Array, quat_wxyz_from_rotation, rotation_from_quat_wxyz

ARMS = ("left", "right")


class PoseTrack(NamedTuple):
    """World poses at n instants, and where they come from (for the user: 'simulation', 'plan', ...)."""

    t_s: Array
    p_world_m: Array  # (n, 3)
    quat_wxyz: Array  # (n, 4)
    source: str


def riding_object_track(s: Scenario, t_s: Array) -> PoseTrack:
    """The object as if it rode the platform (env(t), the planner's prediction) at t_s."""
    poses = object_pose_riding(s, t_s)
    return PoseTrack(np.asarray(t_s, dtype=float), poses.p_world_m, quat_wxyz_from_rotation(poses.R_world),
                     "env(t): riding the platform")


def postcontact_object_track(tr: ObjectTrajectory, frame_P_origin_world_m: Array) -> PoseTrack:
    """The planned object pose in W (artifacts.postcontact_trajectory.object_poses_world)."""
    p, R = object_poses_world(tr, frame_P_origin_world_m)
    return PoseTrack(tr.t_s, p, quat_wxyz_from_rotation(R), "post-contact trajectory")


def carried_object_track(s: Scenario, tr: ObjectTrajectory, frame_P_origin_world_m: Array) -> PoseTrack:
    """The object riding the platform at the control instants before the end of contact, then carried along
    the post-contact trajectory (the two meet at the end of contact: eq 19's initial state)."""
    t_before = control_times(s)
    t_before = t_before[t_before < tr.t_s[0] - 1e-9]
    a, b = riding_object_track(s, t_before), postcontact_object_track(tr, frame_P_origin_world_m)
    return PoseTrack(np.r_[a.t_s, b.t_s], np.vstack([a.p_world_m, b.p_world_m]),
                     np.vstack([a.quat_wxyz, b.quat_wxyz]), "env(t), then the post-contact trajectory")


def contact_points_world(s: Scenario, track: PoseTrack) -> dict[str, Array]:
    """Each palm's contact point on the object (face centre, or the scenario's point) in W along a track."""
    R = rotation_from_quat_wxyz(track.quat_wxyz)
    return {arm: track.p_world_m + R @ contact_frame(s, arm).point_m for arm in ARMS}


def palm_forces_world(wrench_palm: Array, palm_quat_wxyz: Array) -> Array:
    """A palm's force on the box in W (n, 3) from its wrench [f; m] in its palm frame (n, 6): R_W_palm f."""
    R = rotation_from_quat_wxyz(palm_quat_wxyz)
    return np.einsum("nij,nj->ni", R, np.nan_to_num(wrench_palm[:, :3]))


def squeeze_n(F_r: Array) -> Array:
    """The squeeze in the relative force (n,), N: -F_r,z. F_r (frame a, the master palm frame: z = its
    outward normal, into the box) is the wrench the slave palm applies, which pushes along -z_a."""
    return -np.asarray(F_r)[:, 2]
