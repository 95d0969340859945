"""What the controller tracks, precomputed on the control grid from the end of pre-contact: the grasp, the
master palm's placement relative to the box and its rate, the desired relative pose and rate, the desired
relative force and palm wrenches, and the desired box motion after contact.

The master palm's world reference is composed at each step from the box motion it rides on (box_motion.py):
the prediction or the estimate during contact, the desired trajectory afterwards. Every rate here is the
analytic derivative of its pose (no finite differences).

Timeline (scenario phases): pre-contact ends at T = phases.precontact_end_s with the palms `standoff_m`
off their faces; approach [T, T + approach_duration_s]: both palms close in along their normals while
riding the box (fifth-order blend); squeeze: the desired relative force ramps (fifth order, the
paper's section IV) from zero to the one of the first post-contact wrenches over force_ramp_duration_s,
then holds until contact_end_s; load transfer: over the last load_transfer_s of contact the wrench
feedforward blends to the first post-contact pair (the controller's force loop, load_transfer.py, raises
the master until the palms carry that weight); post-contact: the master carries the box along the
optimised trajectory and the relative force follows the optimised wrenches.
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory, PostcontactTrajectory
from capturecli.contact.box_motion import BoxState, riding_box_states
from capturecli.contact.relative import internal_wrench_pair, relative_operational_force
from capturecli.errors import BadInput
from capturecli.interpolation import quintic_blend, quintic_blend_rates, quintic_ramp
from capturecli.robot.grasp import contact_frame, palm_in_object, palm_rotation_in_object
from capturecli.robot.model import DualArm, palm_placement
from capturecli.scenario import Scenario
from capturecli.scenario.env import frame_P_origin_world_m
from capturecli.spatial import Array, euler_rate_matrix, rotation_from_rpy


class Phase(IntEnum):
    """The capture's phases, as logged."""

    PRECONTACT = 0
    APPROACH = 1
    SQUEEZE = 2
    POSTCONTACT = 3


class Grasp(NamedTuple):
    """Where each palm holds the box (frame O): its pre-contact placement (from the plan's last posture)
    and its contact placement (on the scenario's contact point, the plan's roll about the normal)."""

    master: str
    slave: str
    T_O_pre: dict[str, pin.SE3]
    T_O_contact: dict[str, pin.SE3]
    roll_rad: dict[str, float]

    def relative_contact(self) -> tuple[Array, Array]:
        """(R_ab, p_ab_m): the slave palm's contact placement in the master palm's frame."""
        T = self.T_O_contact[self.master].inverse() * self.T_O_contact[self.slave]
        return T.rotation.copy(), T.translation.copy()


def palm_roll(s: Scenario, arm: str, R_O_palm: Array) -> float:
    """The palm's rotation about its contact normal (rad), as `robot.grasp.palm_rotation_in_object` defines it."""
    R0 = palm_rotation_in_object(contact_frame(s, arm).normal_in, 0.0)
    x = R_O_palm[:, 0]
    return float(np.arctan2(x @ R0[:, 1], x @ R0[:, 0]))


def grasp_from_posture(s: Scenario, arm_model: DualArm, q_precontact_rad: Array, T_world_object: pin.SE3 | None = None,
                       *, check: bool = True) -> Grasp:
    """The grasp the plan set up: each palm's placement on the box at the end of pre-contact.

    T_world_object: where the box is then (default: the scenario's prediction). check: refuse (BadInput) a
    posture that does not face the box; a closed-loop run passes False (a miss is the capture's failure)."""
    if T_world_object is None:
        b = riding_box_states(s, np.array([s.phases.precontact_end_s])).at(0)
        T_world_object = pin.SE3(b.R_world, b.p_world_m)
    T_O_W = T_world_object.inverse()
    data = arm_model.new_data()
    pre, contact, roll = {}, {}, {}
    for arm in ("left", "right"):
        T_pre = T_O_W * palm_placement(arm_model, data, q_precontact_rad, arm)
        c = contact_frame(s, arm)
        along = float(c.normal_in @ T_pre.rotation[:, 2])
        gap = float(c.normal_in @ (c.point_m - T_pre.translation))
        if check and (along < 0.97 or not -0.01 < gap < s.contact.standoff_m + 0.05):
            raise BadInput(
                f"the pre-contact plan does not end facing the box: the {arm} palm's normal is "
                f"{np.degrees(np.arccos(np.clip(along, -1, 1))):.1f} deg off the {s.contact.palm(arm).face} face's "
                f"normal and {gap * 1e3:.1f} mm from it (expected about {s.contact.standoff_m * 1e3:.0f} mm). "
                "Re-plan with `capture plan-precontact` for this scenario."
            )
        roll[arm] = palm_roll(s, arm, T_pre.rotation)
        pre[arm] = T_pre
        contact[arm] = palm_in_object(s, arm, 0.0, roll[arm])
    master = s.robot.master
    return Grasp(master, s.robot.slave, pre, contact, roll)


class ReferenceTrack(NamedTuple):
    """References at the n control instants t_s (from the end of pre-contact to the end of post-contact).

    Master palm relative to the box (frame O): placement (p (n, 3), R (n, 3, 3)), the rate of p in O and its
    angular velocity relative to the box, in O; the velocity-match offset of its world reference (e_p, e_w:
    world, with their rates). Relative: slave palm in the master palm frame (R_ab, p_ab), its rate [d/dt p_ab;
    omega_b - omega_a] in frame a (n, 6), and the desired relative force F_rd (n, 6) in frame a.
    Desired palm wrenches on the box W_{master,slave}_d (n, 6), about each palm origin in its palm frame:
    during contact the internal pair of F_rd's force-controlled part (the platform carries the box),
    afterwards the optimised pair. net_force_object_d (n, 3): the desired palms' net force on the box, in O.
    Box (W): the motion the master rides on, (p, R, twist [v; omega]); the scenario's prediction in contact
    rows (the simulation overwrites them with what it used) and the desired trajectory in post-contact rows.
    Load transfer: its instants (n,) bool."""

    t_s: Array
    phase: Array  # (n,) int, Phase
    p_object_master_m: Array
    R_object_master: Array
    v_object_master_m_s: Array
    w_object_master_rad_s: Array
    e_p_m: Array
    e_w_rad: Array
    e_p_rate_m_s: Array
    e_w_rate_rad_s: Array
    R_ab: Array
    p_ab_m: Array
    xdot_rd: Array
    F_rd: Array
    W_master_d: Array
    W_slave_d: Array
    net_force_object_d: Array
    p_world_box_m: Array
    R_world_box: Array
    twist_world_box: Array
    t_ramp_s: tuple[float, float]
    load_transfer: Array

    def box(self, k: int) -> BoxState:
        """Row k's box motion (W)."""
        tw = self.twist_world_box[k]
        return BoxState(self.p_world_box_m[k], self.R_world_box[k], tw[:3], tw[3:])


class PalmInBox(NamedTuple):
    """A palm's placement in the box frame O over the approach and its rates (all in O): p (n, 3), R (n, 3, 3),
    dp/dt (n, 3), angular velocity relative to the box (n, 3)."""

    p_m: Array
    R: Array
    v_m_s: Array
    w_rad_s: Array


def palm_in_box(grasp: Grasp, arm: str, s_blend: Array, s_rate_1_s: Array) -> PalmInBox:
    """T_O_palm(b) = (p_pre + b (p_contact - p_pre), R_pre exp(b phi)), b = quintic_blend(s), from the
    pre-contact to the contact placement; with s' = s_rate_1_s, the rates are b' s' times the step
    (position) and R_pre phi b' s' (angular velocity in O: exp(b phi) phi = phi)."""
    T0, T1 = grasp.T_O_pre[arm], grasp.T_O_contact[arm]
    b = quintic_blend(s_blend)
    db = quintic_blend_rates(s_blend)[0] * s_rate_1_s
    dp = T1.translation - T0.translation
    phi = pin.log3(T0.rotation.T @ T1.rotation)
    p = T0.translation[None, :] + b[:, None] * dp[None, :]
    R = np.stack([T0.rotation @ pin.exp3(bi * phi) for bi in b])
    return PalmInBox(p, R, db[:, None] * dp[None, :], db[:, None] * (T0.rotation @ phi)[None, :])


def box_trajectory_in_world(traj: ObjectTrajectory, p_W_P_m: Array, t_s: Array) -> BoxState:
    """Desired box pose and world twist at t_s from the post-contact trajectory (positions in frame P with
    origin p_W_P_m and the world's axes, Z-Y-X Euler angles)."""
    x = np.column_stack([np.interp(t_s, traj.t_s, traj.x[:, i]) for i in range(6)])
    xd = np.column_stack([np.interp(t_s, traj.t_s, traj.xdot[:, i]) for i in range(6)])
    w = np.einsum("nij,nj->ni", euler_rate_matrix(x[:, 3:]), xd[:, 3:])
    return BoxState(p_W_P_m[None, :] + x[:, :3], rotation_from_rpy(x[:, 3:]), xd[:, :3], w)


def desired_wrench_pair(traj: ObjectTrajectory, grasp: Grasp, t_s: Array) -> tuple[Array, Array]:
    """The optimised palm wrenches on the box at t_s, each about its palm's origin in its palm frame:
    (W_master (n, 6), W_slave (n, 6)). The artifact gives them at the contact points, in frame O."""
    out = []
    for arm in (grasp.master, grasp.slave):
        w_O = getattr(traj, f"wrench_{arm}_object")
        w = np.column_stack([np.interp(t_s, traj.t_s, w_O[:, i]) for i in range(6)])
        R = grasp.T_O_contact[arm].rotation  # R_O_palm
        out.append(np.column_stack([w[:, :3] @ R, w[:, 3:] @ R]))
    return out[0], out[1]


def first_wrench_pair(post: PostcontactTrajectory, grasp: Grasp) -> tuple[Array, Array]:
    """The palms' wrenches the post-contact phase starts with (W_master, W_slave), palm frames: the
    artifact summary's first wrenches (without a naive start impulse), else the trajectory's first row."""
    keys = [f"first_wrench_{arm}_object" for arm in (grasp.master, grasp.slave)]
    if all(k in post.summary for k in keys):
        out = []
        for arm, k in zip((grasp.master, grasp.slave), keys, strict=True):
            w, R = np.asarray(post.summary[k], dtype=float), grasp.T_O_contact[arm].rotation
            out.append(np.concatenate([R.T @ w[:3], R.T @ w[3:]]))
        return out[0], out[1]
    W_a, W_b = desired_wrench_pair(post.trajectory, grasp, post.trajectory.t_s[:1])
    return W_a[0], W_b[0]


def _relative_force(W_a: Array, W_b: Array, R_ab: Array, p_ab: Array) -> Array:
    return np.stack([relative_operational_force(a, b, R_ab, p_ab) for a, b in zip(W_a, W_b, strict=True)])


def net_force_object(grasp: Grasp, W_a: Array, W_b: Array) -> Array:
    """The palms' net force on the box (n, 3), N, in O, from wrench pairs in the palms' contact frames."""
    R_a, R_b = grasp.T_O_contact[grasp.master].rotation, grasp.T_O_contact[grasp.slave].rotation
    return W_a[:, :3] @ R_a.T + W_b[:, :3] @ R_b.T


def frame_P_origin(s: Scenario, post: PostcontactTrajectory) -> Array:
    """Origin of frame P in W: from the artifact's summary, else the riding box at the end of contact."""
    if "frame_P_origin_world_m" in post.summary:
        return np.asarray(post.summary["frame_P_origin_world_m"], dtype=float)
    return frame_P_origin_world_m(s)


def velocity_match(tau_s: Array, duration_s: float, dv: Array) -> tuple[Array, Array]:
    """Offset e(tau) = dv tau (1 - tau / D)^3 (n, k) for tau in [0, D], 0 after, and its rate: added to a
    reference it changes the reference's rate by dv at tau = 0 and leaves pose, rate and acceleration
    untouched from tau = D on (the palm starts at the plan's final velocity, then rides the box)."""
    x = np.clip(tau_s / duration_s, 0.0, 1.0)
    inside = (tau_s >= 0.0) & (tau_s < duration_s)
    rate = np.where(inside, (1.0 - x) ** 3 - 3.0 * x * (1.0 - x) ** 2, 0.0)
    return np.outer(tau_s * (1.0 - x) ** 3, dv), np.outer(rate, dv)


def postcontact_rows(grasp: Grasp, traj: ObjectTrajectory, p_W_P_m: Array, t_s: Array
                     ) -> tuple[BoxState, Array, Array, Array, Array]:
    """The post-contact part of a track at t_s: the desired box (W), F_rd (n, 6), the wrench pair
    (W_master, W_slave) (n, 6) each, and their net force on the box in O (n, 3)."""
    box = box_trajectory_in_world(traj, p_W_P_m, t_s)
    W_a, W_b = desired_wrench_pair(traj, grasp, t_s)
    R_ab_c, p_ab_c = grasp.relative_contact()
    return box, _relative_force(W_a, W_b, R_ab_c, p_ab_c), W_a, W_b, net_force_object(grasp, W_a, W_b)


def check_trajectory_fits(s: Scenario, traj: ObjectTrajectory) -> None:
    """The post-contact trajectory must cover the scenario's post-contact phase (BadInput if not)."""
    ph = s.phases
    if traj.t_s[0] > ph.contact_end_s + 1e-6 or traj.t_s[-1] < ph.postcontact_end_s - 1e-6:
        raise BadInput(
            f"the post-contact trajectory covers t = {traj.t_s[0]:g} .. {traj.t_s[-1]:g} s, but this scenario's "
            f"post-contact phase is {ph.contact_end_s:g} .. {ph.postcontact_end_s:g} s; re-run "
            "`capture optimise-postcontact` for it."
        )


def build_references(s: Scenario, grasp: Grasp, post: PostcontactTrajectory,
                     master_twist_start: Array | None = None, box_at_T: BoxState | None = None) -> ReferenceTrack:
    """All references on the control grid from the end of pre-contact to the end of post-contact.

    master_twist_start: the master palm's twist [v; omega] (world) at the end of the plan (default: at rest,
    as plans end); the approach reference starts with it and matches the box's motion over
    controller.velocity_match_s, instead of asking for a jump to the box's velocity. box_at_T: the box (W)
    at the end of pre-contact (default: the scenario's prediction); its twist sets that velocity match."""
    ph, c = s.phases, s.controller
    dt = c.period_s
    n = int(round((ph.postcontact_end_s - ph.precontact_end_s) / dt)) + 1
    t = ph.precontact_end_s + np.arange(n) * dt
    t_touch = ph.precontact_end_s + c.approach_duration_s
    t_ramp = (t_touch, t_touch + c.force_ramp_duration_s)
    traj = post.trajectory
    check_trajectory_fits(s, traj)
    contact = t < ph.contact_end_s - 1e-9
    tc, tp = t[contact], t[~contact]
    phase = _phases(t, t_touch, ph.contact_end_s)
    a, b = grasp.master, grasp.slave
    T0 = ph.precontact_end_s

    # Box: the prediction during contact, then the optimised trajectory.
    p_box, R_box, tw_box = np.empty((n, 3)), np.empty((n, 3, 3)), np.empty((n, 6))
    ride = riding_box_states(s, tc)
    p_box[contact], R_box[contact], tw_box[contact] = ride.p_world_m, ride.R_world, np.column_stack(
        [ride.v_world_m_s, ride.w_world_rad_s])
    box_p, F_rd_p, W_a, W_b, net_p = postcontact_rows(grasp, traj, frame_P_origin(s, post), tp)
    p_box[~contact], R_box[~contact] = box_p.p_world_m, box_p.R_world
    tw_box[~contact] = np.column_stack([box_p.v_world_m_s, box_p.w_world_rad_s])

    # Palms in the box frame: blended during the approach, at the contact placements afterwards.
    s_blend = (t - T0) / c.approach_duration_s
    s_rate = np.where((s_blend > 0.0) & (s_blend < 1.0), 1.0 / c.approach_duration_s, 0.0)
    pa, pb = palm_in_box(grasp, a, s_blend, s_rate), palm_in_box(grasp, b, s_blend, s_rate)
    R_aO = np.swapaxes(pa.R, 1, 2)
    R_ab = R_aO @ pb.R
    p_ab = np.einsum("nij,nj->ni", R_aO, pb.p_m - pa.p_m)
    w_a = np.einsum("nij,nj->ni", R_aO, pa.w_rad_s)  # palm a's angular velocity relative to the box, in a
    xdot_rd = np.column_stack([np.einsum("nij,nj->ni", R_aO, pb.v_m_s - pa.v_m_s) - np.cross(w_a, p_ab),
                               np.einsum("nij,nj->ni", R_aO, pb.w_rad_s - pa.w_rad_s)])

    # Velocity match: from the plan's final master velocity to riding the box.
    box0 = box_at_T if box_at_T is not None else riding_box_states(s, np.array([T0])).at(0)
    tw0 = np.zeros(6) if master_twist_start is None else np.asarray(master_twist_start, dtype=float)
    v_ride0 = box0.v_world_m_s + np.cross(box0.w_world_rad_s, box0.R_world @ grasp.T_O_pre[a].translation)
    tau = t - T0
    e_p, e_p_rate = velocity_match(tau, c.velocity_match_s, tw0[:3] - v_ride0)
    e_w, e_w_rate = velocity_match(tau, c.velocity_match_s, tw0[3:] - box0.w_world_rad_s)

    # Desired relative force: ramp to the first optimised wrench pair's, then follow the optimised pairs.
    R_ab_c, p_ab_c = grasp.relative_contact()
    W_a0, W_b0 = first_wrench_pair(post, grasp)
    F_r0 = relative_operational_force(W_a0, W_b0, R_ab_c, p_ab_c)
    F_rd = np.empty((n, 6))
    F_rd[contact] = quintic_ramp(tc, t_ramp[0], t_ramp[1], np.zeros(6), F_r0)
    F_rd[~contact] = F_rd_p
    W_ad, W_bd = np.empty((n, 6)), np.empty((n, 6))
    mask = np.asarray(c.impedance.force_controlled, dtype=float)
    # Load transfer: over the last load_transfer_s of contact the feedforward blends from the squeeze alone
    # (the platform carries the box) to the first post-contact pair (the palms carry it).
    W_a0i, W_b0i = internal_wrench_pair(mask * F_r0, R_ab_c, p_ab_c)
    load = quintic_blend((t - (ph.contact_end_s - c.load_transfer_s)) / c.load_transfer_s)
    for i in np.flatnonzero(contact):
        W_ad[i], W_bd[i] = internal_wrench_pair(mask * F_rd[i], R_ab_c, p_ab_c)
        W_ad[i] += load[i] * (W_a0 - W_a0i)
        W_bd[i] += load[i] * (W_b0 - W_b0i)
    W_ad[~contact], W_bd[~contact] = W_a, W_b
    transfer = contact & (t >= ph.contact_end_s - c.load_transfer_s - 1e-9)
    net = np.empty((n, 3))
    net[contact] = net_force_object(grasp, W_ad[contact], W_bd[contact])
    net[~contact] = net_p
    return ReferenceTrack(t, phase, pa.p_m, pa.R, pa.v_m_s, pa.w_rad_s, e_p, e_w, e_p_rate, e_w_rate, R_ab, p_ab,
                          xdot_rd, F_rd, W_ad, W_bd, net, p_box, R_box, tw_box, t_ramp, transfer)


def _phases(t: Array, t_touch: float, t_post: float) -> Array:
    out = np.full(t.shape, int(Phase.SQUEEZE))
    out[t < t_touch - 1e-9] = int(Phase.APPROACH)
    out[t >= t_post - 1e-9] = int(Phase.POSTCONTACT)
    return out
