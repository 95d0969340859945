"""The box motion the master palm rides on, and the master palm's reference composed from it.

During the contact phase the box moves by itself: the controller rides on the scenario's prediction (the box
riding the platform, env(t)) or, with an object sensor, on the estimate (estimation/kalman.py). During
post-contact it rides on the desired box trajectory. Either way the master palm's reference is the box
placement composed with the palm's placement relative to the box (references.py):

    T_W_a = E(t) T_W_O(t) T_O_a(t),        E = (exp(e_w), e_p): the velocity-match offset (world)

and its twist follows from the rates of the three factors, analytically.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.contact.relative import cross3
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.contact.references import ReferenceTrack
    from capturecli.estimation.kalman import ObjectEstimate
    from capturecli.scenario import Scenario


class BoxState(NamedTuple):
    """The box's centroid pose and twist in the world W: p (m), R, v (m/s), w (rad/s). Arrays of one instant
    ((3,), (3, 3), (3,), (3,)) or of n instants ((n, 3), (n, 3, 3), ...)."""

    p_world_m: Array
    R_world: Array
    v_world_m_s: Array
    w_world_rad_s: Array

    def at(self, k: int) -> BoxState:
        return BoxState(self.p_world_m[k], self.R_world[k], self.v_world_m_s[k], self.w_world_rad_s[k])


def riding_box_states(s: Scenario, t_s: Array) -> BoxState:
    """The scenario's prediction: the box riding the platform at t_s (n instants)."""
    from capturecli.scenario.env import object_pose_riding, object_twist_riding

    p, R = object_pose_riding(s, t_s)
    v, w = object_twist_riding(s, t_s)
    return BoxState(p, R, v, w)


def estimated_box_state(e: ObjectEstimate) -> BoxState:
    """The estimator's box at its instant."""
    return BoxState(e.p_world_m, e.R_world, e.v_world_m_s, e.w_world_rad_s)


def extrapolated(b: BoxState, dt_s: float) -> BoxState:
    """The box dt_s later, moving on with constant twist (W)."""
    return BoxState(b.p_world_m + dt_s * b.v_world_m_s, pin.exp3(b.w_world_rad_s * dt_s) @ b.R_world,
                    b.v_world_m_s, b.w_world_rad_s)


class SensedBoxMotion:
    """The box the master rides on in a run with an object sensor: the estimate until the grasp closes
    (freeze_at_s, the start of the force ramp), then the estimate of that instant moved on at its constant
    twist. Once the palms squeeze the box, where it goes is their doing: following the camera then would
    close a loop through the palms (the reference follows the box the reference moves) that only the
    measurement noise drives."""

    def __init__(self, freeze_at_s: float) -> None:
        self.freeze_at_s = freeze_at_s
        self.frozen: tuple[float, BoxState] | None = None

    def state(self, t_s: float, est: ObjectEstimate) -> BoxState:
        if t_s < self.freeze_at_s - 1e-9:
            return estimated_box_state(est)
        if self.frozen is None:
            self.frozen = (t_s, estimated_box_state(est))
        t0, b0 = self.frozen
        return extrapolated(b0, t_s - t0)


class MasterReference(NamedTuple):
    """The master palm's desired pose in W (p (3,) m, R (3, 3)) and its twist in its own frame (6,)."""

    p_world_m: Array
    R_world: Array
    twist_local: Array


def master_reference(r: ReferenceTrack, k: int, box: BoxState) -> MasterReference:
    """The master palm's reference at row k of r when the box is at `box` (one instant)."""
    R_O, p_O = box.R_world, box.p_world_m
    R_Oa, p_Oa = r.R_object_master[k], r.p_object_master_m[k]
    r_W = R_O @ p_Oa
    v = box.v_world_m_s + cross3(box.w_world_rad_s, r_W) + R_O @ r.v_object_master_m_s[k]
    w = box.w_world_rad_s + R_O @ r.w_object_master_rad_s[k]
    p = p_O + r_W
    R = R_O @ R_Oa
    e_w = r.e_w_rad[k]
    if e_w.any() or r.e_w_rate_rad_s[k].any():
        E = pin.exp3(e_w)
        w = E @ (pin.Jexp3(e_w) @ r.e_w_rate_rad_s[k]) + E @ w
        R = E @ R
    p = p + r.e_p_m[k]
    v = v + r.e_p_rate_m_s[k]
    return MasterReference(p, R, np.concatenate([R.T @ v, R.T @ w]))


def net_force_world_desired(r: ReferenceTrack, k: int, R_world_box: Array) -> Array:
    """The desired net force of both palms on the box at row k (N, W) for the box at R_world_box."""
    return R_world_box @ r.net_force_object_d[k]
