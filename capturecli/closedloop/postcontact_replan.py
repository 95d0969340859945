"""Post-contact on the sensed object: the carried trajectory starts where the box really is, and is
re-optimised as the box goes (receding_horizon.py).

The post-contact trajectory is planned in frame P, whose origin is the box's centroid at the end of contact;
the plan put it where the scenario predicts the box. With an object sensor, at the first post-contact
instant the desired trajectory is moved to start at the estimated box (frame P's origin is then the estimate,
and the goal with it), so the master's reference does not jump by the prediction's error. From then on the
box is held: its state is the master palm's (forward kinematics of the measured joints) composed with where
the palm holds it (fixed at that instant from the estimate), and the wrist sensors tell its mass once it is
clear of the platform (LIFT_CLEAR_M above where it was held first).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.closedloop.receding_horizon import RecedingHorizon, held_box_state
from capturecli.contact.load_transfer import net_palm_force_world
from capturecli.contact.references import Grasp, Phase, ReferenceTrack
from capturecli.estimation.kalman import ObjectEstimate
from capturecli.estimation.mass import MassEstimator
from capturecli.scenario import Scenario
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.postcontact.resolver import PostcontactSolver

# The mass is estimated only from samples taken once the held box is this far above where post-contact took
# it (the anchor): before, the platform still carries part of its weight (measured on Fig 7's 10 kg box with
# 1.19x its mass: 6.6 kg estimated 0.2 s after the switch, 11.75 kg for a true 11.86 kg once lifted).
LIFT_CLEAR_M = 0.005


class ReplanEvent(NamedTuple):
    """What the re-planner did at a control instant: kind ('reanchor', 'resolve') and a sentence."""

    kind: str
    detail: str


class PalmsNow(NamedTuple):
    """The palms as measured (W): placements, the master's twist [v; omega] at its origin, and the palms'
    measured wrenches on the box (each in its own frame)."""

    T_world_master: pin.SE3
    T_world_slave: pin.SE3
    twist_world_master: Array
    W_master: Array
    W_slave: Array


def shift_postcontact_rows(r: ReferenceTrack, k: int, p_world_box_m: Array) -> Array:
    """Move the desired box positions of rows k.. so that row k is at p_world_box_m; returns the shift (m)."""
    shift = np.asarray(p_world_box_m, dtype=float) - r.p_world_box_m[k]
    r.p_world_box_m[k:] += shift
    return shift


class PostcontactReplanner:
    """Re-anchors the desired trajectory on the estimated box when post-contact starts, then re-optimises it
    (module docstring)."""

    def __init__(self, s: Scenario, grasp: Grasp, refs: ReferenceTrack, solver: PostcontactSolver | None) -> None:
        self.s = s
        self.solver = solver
        self.grasp = grasp
        self.refs = refs
        self.k_post = int(np.flatnonzero(refs.phase == Phase.POSTCONTACT)[0])
        self.p_world_P_m: Array | None = None
        self.T_palm_object: pin.SE3 | None = None
        self.horizon: RecedingHorizon | None = None
        self.mass = MassEstimator()
        self.g = np.array([0.0, 0.0, -s.postcontact.gravity_m_s2 if s.postcontact.gravity else 0.0])

    def step(self, k: int, t_s: float, est: ObjectEstimate, palms: PalmsNow | None) -> ReplanEvent | None:
        """At reference row k (time t_s) with the current estimate and (post-contact) the measured palms."""
        if k < self.k_post or palms is None:
            return None
        if k == self.k_post:
            return self._anchor(k, est, palms)
        r = self.refs
        assert self.T_palm_object is not None and self.p_world_P_m is not None
        held = held_box_state(palms.T_world_master, palms.twist_world_master, self.T_palm_object)
        if held.p_world_m[2] - self.p_world_P_m[2] >= LIFT_CLEAR_M:
            a = np.zeros(3) if k + 1 >= r.t_s.size else (r.twist_world_box[k + 1, :3] - r.twist_world_box[k, :3]) / (
                r.t_s[k + 1] - r.t_s[k])
            f = net_palm_force_world(palms.T_world_master.rotation, palms.W_master, palms.T_world_slave.rotation,
                                     palms.W_slave)
            self.mass.update(f, a, self.g)
        if self.horizon is None or not self.horizon.due(k):
            return None
        m = self.mass.estimate_kg
        res = self.horizon.step(k, held, m)
        mass = f"the scenario's mass {res.mass_kg:.2f} kg" if m is None or res.mass_kg != m else \
            f"the measured mass {m:.2f} kg"
        return ReplanEvent("resolve", f"re-optimised over the last {self.horizon.t_end - t_s:.2f} s with {mass}: "
                           f"{res.status} (solver {res.solver_time_s * 1e3:.1f} ms, call "
                           f"{res.call_time_s * 1e3:.1f} ms)")

    def _anchor(self, k: int, est: ObjectEstimate, palms: PalmsNow) -> ReplanEvent:
        shift = shift_postcontact_rows(self.refs, k, est.p_world_m)
        self.p_world_P_m = self.refs.p_world_box_m[k].copy()
        self.T_palm_object = palms.T_world_master.inverse() * pin.SE3(est.R_world, est.p_world_m)
        if self.solver is not None:
            self.horizon = RecedingHorizon(self.s, self.grasp, self.refs, k, self.p_world_P_m, self.solver)
        return ReplanEvent("reanchor", f"post-contact trajectory moved {np.linalg.norm(shift) * 1e3:.1f} mm onto "
                           f"the estimated box ({np.round(shift * 1e3, 1).tolist()} mm)")
