"""Receding-horizon re-optimisation of the carried trajectory (post-contact, paper section IV re-posed).

Every 1 / estimation.receding_horizon.rate_hz during post-contact (not in the last FINAL_HOLD_S), the
post-contact problem is solved again (postcontact/resolver.py: its structure built once, data updated in
place) from the held box's measured state: its pose in frame P and its rate from the master palm's forward
kinematics and joint speeds composed with where the palm holds it; over the remaining time to the end of
post-contact (same knot count); with the mass the wrist sensors measure once they do (estimation/mass.py),
or with the scenario's mass when no motion carries the measured one within the limits (a heavier box on
less friction may need more squeeze than the wrench limits allow at the design friction margin: it is then
carried on the plan's feedforward and the servos' stiffness, as without re-optimisation).
The new solution replaces the rest of the references: the desired box motion, the relative force and the
wrench feedforward. Its first state is where the box is, so the box references do not jump; its wrenches are
blended in from the previous ones over WRENCH_BLEND_S, so the force references do not either.

The compute budget: one solve must fit in a control period of the re-solve rate; bench/bench_closedloop.py
measures the solve times (the simulation itself is not real time: the solution is used from the instant it
was asked for).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory
from capturecli.contact.box_motion import BoxState
from capturecli.contact.references import Grasp, ReferenceTrack, postcontact_rows
from capturecli.interpolation import quintic_blend
from capturecli.scenario import Scenario
from capturecli.spatial import Array, euler_rate_matrix, rpy_from_rotation

if TYPE_CHECKING:
    from capturecli.postcontact.resolver import PostcontactSolver

FINAL_HOLD_S = 0.5  # no re-solve this close to the end: the goal is then where the last solution ends
# The new solution's wrenches (relative force, feedforwards) are blended in from the previous references over
# this long (fifth-order blend), so that a changed mass estimate does not step the commanded squeeze: a 50 N
# step of the desired squeeze left a 44 N transient error of the measured one (Fig 7, 10 kg).
WRENCH_BLEND_S = 0.2


class Resolve(NamedTuple):
    """One re-solve at t_s: its verdict ('solved', 'infeasible', 'failed'), the mass it used (kg), the
    objective (N^2 s, NaN unless solved) and the solver's time and the whole call's (s)."""

    t_s: float
    status: str
    mass_kg: float
    objective_n2s: float
    solver_time_s: float
    call_time_s: float


def state_in_P(box: BoxState, p_world_P_m: Array) -> tuple[Array, Array]:
    """The post-contact state of a box (W) in frame P: x = [p - P origin, roll, pitch, yaw], xdot = [v,
    Euler-angle rates] (eq 19's form)."""
    rpy = rpy_from_rotation(box.R_world)
    rpy_dot = np.linalg.solve(euler_rate_matrix(rpy), box.w_world_rad_s)
    return np.r_[box.p_world_m - p_world_P_m, rpy], np.r_[box.v_world_m_s, rpy_dot]


def receding_horizon_solver(s: Scenario) -> PostcontactSolver:
    """The re-solves' solver, its structure built (one solve from the scenario's own start): call before the
    run, so that building it (about a second) is not counted as a control step."""
    from capturecli.postcontact.resolver import PostcontactSolver

    knots = s.estimation.receding_horizon.knots
    planned = s if knots is None else s.model_copy(update={"postcontact": s.postcontact.model_copy(
        update={"knots": knots})})
    solver = PostcontactSolver.from_scenario(planned)
    solver.solve(solver.problem.x0, solver.problem.xdot0)
    return solver


class RecedingHorizon:
    """The re-solves of one run (module docstring)."""

    def __init__(self, s: Scenario, grasp: Grasp, refs: ReferenceTrack, k_post: int, p_world_P_m: Array,
                 solver: PostcontactSolver) -> None:
        self.s = s
        self.grasp = grasp
        self.refs = refs
        self.k_post = k_post
        self.p_world_P_m = np.asarray(p_world_P_m, dtype=float)
        self.solver = solver
        self.every = max(1, int(round(1.0 / (s.estimation.receding_horizon.rate_hz * s.controller.period_s))))
        self.t_end = s.phases.postcontact_end_s
        self.resolves: list[Resolve] = []

    def due(self, k: int) -> bool:
        """Whether row k (post-contact) re-solves."""
        return (k >= self.k_post and (k - self.k_post) % self.every == 0
                and self.refs.t_s[k] <= self.t_end - FINAL_HOLD_S + 1e-9)

    def step(self, k: int, held: BoxState, mass_kg: float | None) -> Resolve:
        """Re-solve at row k from the held box's state `held` (W) with `mass_kg` (None: the scenario's)."""
        from capturecli.postcontact.constraints import palm_wrenches_O
        from capturecli.postcontact.resolver import Solved

        t = float(self.refs.t_s[k])
        x0, xdot0 = state_in_P(held, self.p_world_P_m)
        if self.s.postcontact.orientation == "hold":
            # The orientation is held (a path, not optimised): the re-solve keeps the current reference's, at
            # rest, and the controller's rotational impedance corrects the box towards it. Re-started from the
            # measured orientation, every re-solve accepted the tilt the box had taken (V-A, palms on the x
            # faces: pitch 3 mrad at the first re-solve, 22 mrad 1.4 s later), and the optimum moved the box
            # along x to turn it back (60 mm out and back), which carried an arm into a singularity.
            x0[3:] = rpy_from_rotation(self.refs.R_world_box[k])
            xdot0[3:] = 0.0
        nominal = self.s.object.mass_kg
        masses = [nominal] if mass_kg is None or abs(mass_kg - nominal) < 1e-9 else [float(mass_kg), nominal]
        solver_s = call_s = 0.0
        for mass in masses:  # the measured mass; if no plan carries it within the limits, the scenario's
            inertia = self.s.object.inertia_diag_kg_m2 * (mass / nominal)
            r = self.solver.solve(x0, xdot0, horizon_s=self.t_end - t, mass_kg=mass, inertia_object_kg_m2=inertia)
            solver_s, call_s = solver_s + r.solver_time_s, call_s + r.call_time_s
            if isinstance(r, Solved):
                break
        if not isinstance(r, Solved):
            out = Resolve(t, type(r).__name__.lower(), masses[0], float("nan"), solver_s, call_s)
            self.resolves.append(out)
            return out
        rows = np.arange(k, self.refs.t_s.size)
        tau = self.refs.t_s[rows] - t
        m = self.solver.resample(r, tau)
        w = palm_wrenches_O(r.problem, m.u)
        zeros = np.zeros_like(w[:, 0])
        traj = ObjectTrajectory(t + m.tau_s, m.x, m.xdot, m.xddot, w[:, 0], w[:, 1], zeros, zeros)
        box, F_rd, W_a, W_b, net = postcontact_rows(self.grasp, traj, self.p_world_P_m, self.refs.t_s[rows])
        rf = self.refs
        rf.p_world_box_m[rows], rf.R_world_box[rows] = box.p_world_m, box.R_world
        rf.twist_world_box[rows] = np.column_stack([box.v_world_m_s, box.w_world_rad_s])
        b = quintic_blend(np.clip(tau / WRENCH_BLEND_S, 0.0, 1.0))[:, None]
        for old, new in ((rf.F_rd, F_rd), (rf.W_master_d, W_a), (rf.W_slave_d, W_b), (rf.net_force_object_d, net)):
            old[rows] += b * (new - old[rows])
        out = Resolve(t, "solved", mass, r.objective_n2s, solver_s, call_s)
        self.resolves.append(out)
        return out


def held_box_state(T_world_palm: pin.SE3, twist_world_palm: Array, T_palm_object: pin.SE3) -> BoxState:
    """The held box (W) from its holding palm's placement and twist [v (at the palm origin); omega] (W)."""
    T = T_world_palm * T_palm_object
    r = T.translation - T_world_palm.translation
    v = twist_world_palm[:3] + np.cross(twist_world_palm[3:], r)
    return BoxState(T.translation.copy(), T.rotation.copy(), v, twist_world_palm[3:].copy())
