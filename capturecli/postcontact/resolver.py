"""Re-solving the post-contact problem from new initial states: the library API for receding-horizon
re-optimisation.

    from capturecli.postcontact.resolver import PostcontactSolver, Solved
    solver = PostcontactSolver.from_scenario(scenario)          # once per structure (scenario + knots)
    r = solver.solve(x0, xdot0, horizon_s=4.2, mass_kg=5.3)      # each control cycle
    if isinstance(r, Solved):
        u = solver.resample(r, [0.0, 0.01]).u                    # contact forces at the next instants

x0 = [p (m, frame P), roll, pitch, yaw (rad)] and xdot0 its rate (paper eq 19, as
`scenario.env.object_state_at_contact_end`); the goal, the limits, the contacts and the friction stay the
scenario's. A new horizon keeps the knot count (the step changes). Every verdict is a typed result: an
infeasible problem returns `Infeasible` (diagnose it off the hot path with `diagnose(r.problem)`).

With the orientation held (the default) each solve is one Clarabel call on the structure built at the first
solve, its data updated in place (no rebuild, no new solver). Clarabel is an interior-point method with no
warm start (its API takes no initial point), so "warm" here means the built structure and solver are
reused; the previous solution is not an input. With `orientation: free`, IPOPT starts from the previous
solution (the first solve starts from the held optimum, as the stage does).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from capturecli.errors import BadInput
from capturecli.postcontact.collocation import guess_vector, nlp_data, solve_ipopt
from capturecli.postcontact.constraints import palm_wrenches_O
from capturecli.postcontact.diagnose import precheck
from capturecli.postcontact.feasibility import ConicSolver, solve_conic
from capturecli.postcontact.motion import Motion, resample
from capturecli.postcontact.optimal import free_start, held_path_check, held_solution, knot_motion
from capturecli.postcontact.problem import PostcontactProblem, problem_from_scenario
from capturecli.postcontact.verdict import CertifiedInfeasible
from capturecli.scenario import Scenario
from capturecli.spatial import Array


@dataclass(frozen=True)
class Solved:
    """An optimum. knots: the motion and contact forces at the knots (tau_s from this solve's start);
    wrenches_object (N, 2, 6): each palm's wrench on the object at its contact point, in O [f (N); tau (N m)];
    objective_n2s: eq 18 as minimised; solver_time_s: the solver's own time (Clarabel's setup and solve, or
    IPOPT's call); call_time_s: the whole `solve` call (problem update, solve, knots)."""

    problem: PostcontactProblem
    knots: Motion
    wrenches_object: Array
    objective_n2s: float
    solver: str
    solver_status: str
    iterations: int
    solver_time_s: float
    call_time_s: float


@dataclass(frozen=True)
class Infeasible:
    """No solution exists (proven: the certificate says how). `problem` is what was solved."""

    problem: PostcontactProblem
    certificate: str
    solver_time_s: float
    call_time_s: float


@dataclass(frozen=True)
class Failed:
    """The solver ended without a verdict (neither a solution nor a proof)."""

    problem: PostcontactProblem
    reason: str
    solver_time_s: float
    call_time_s: float


Result = Solved | Infeasible | Failed


def _vector(name: str, v: Array | None, default: Array, n: int) -> Array:
    if v is None:
        return default
    a = np.asarray(v, float).reshape(-1)
    if a.size != n or not np.isfinite(a).all():
        raise BadInput(f"PostcontactSolver.solve: {name} must be {n} finite numbers; got {v!r}.")
    return a


class PostcontactSolver:
    """The post-contact problem of one structure (scenario + knots), re-solved from new initial states."""

    def __init__(self, problem: PostcontactProblem) -> None:
        self.problem = problem
        self._conic = ConicSolver()
        self._previous_z: Array | None = None

    @classmethod
    def from_scenario(cls, s: Scenario) -> PostcontactSolver:
        return cls(problem_from_scenario(s))

    def problem_at(self, x0: Array, xdot0: Array, horizon_s: float | None = None, mass_kg: float | None = None,
                   inertia_object_kg_m2: Array | None = None) -> PostcontactProblem:
        """The problem from initial pose x0 (6,) and rate xdot0 (6,), optionally a new horizon (s; same knot
        count), mass (kg) and principal inertia (3,) (kg m^2, frame O)."""
        pb = self.problem
        for name, v in (("horizon_s", horizon_s), ("mass_kg", mass_kg)):
            if v is not None and not (np.isfinite(v) and v > 0):
                raise BadInput(f"PostcontactSolver.solve: {name} must be a positive number; got {v!r}.")
        inertia = _vector("inertia_object_kg_m2", inertia_object_kg_m2, pb.inertia_object_kg_m2, 3)
        if (inertia <= 0).any():
            raise BadInput(f"PostcontactSolver.solve: the inertia must be positive; got {inertia_object_kg_m2!r}.")
        return replace(pb, x0=_vector("x0", x0, pb.x0, 6), xdot0=_vector("xdot0", xdot0, pb.xdot0, 6),
                       horizon_s=float(horizon_s or pb.horizon_s), mass_kg=float(mass_kg or pb.mass_kg),
                       inertia_object_kg_m2=inertia)

    def solve(self, x0: Array, xdot0: Array, horizon_s: float | None = None, mass_kg: float | None = None,
              inertia_object_kg_m2: Array | None = None) -> Result:
        """The optimum from this initial state (see `problem_at`), or why there is none."""
        t0 = time.perf_counter()
        pb = self.problem_at(x0, xdot0, horizon_s, mass_kg, inertia_object_kg_m2)
        evident = held_path_check(pb) if pb.orientation == "hold" else None
        if evident is None and (pre := precheck(pb)) is not None:
            evident = CertifiedInfeasible(pre, "the limits contradict the contact model")
        if evident is not None:
            return Infeasible(pb, evident.certificate, 0.0, time.perf_counter() - t0)
        if pb.orientation == "free":
            return self._solve_free(pb, t0)
        c = solve_conic(pb, solver=self._conic)
        if c.status == "infeasible":
            return Infeasible(pb, f"Clarabel: {c.solver_status}", c.solve_time_s, time.perf_counter() - t0)
        if c.status != "solved":
            return Failed(pb, f"Clarabel: {c.solver_status}", c.solve_time_s, time.perf_counter() - t0)
        sol = held_solution(pb, c)
        return Solved(pb, sol.knots, palm_wrenches_O(pb, sol.knots.u), sol.objective_n2s, sol.solver,
                      sol.solver_status, sol.iterations, sol.solve_time_s, time.perf_counter() - t0)

    def _solve_free(self, pb: PostcontactProblem, t0: float) -> Result:
        data = nlp_data(pb)
        solver_s = 0.0  # IPOPT's call (the start's solves are not counted)
        if self._previous_z is None:
            start, verdict = free_start(pb)
            if start is None:
                return Failed(pb, "no start for IPOPT: the held problem has no solution"
                              + (f" ({verdict.certificate})" if verdict else ""), 0.0, time.perf_counter() - t0)
            guess = guess_vector(pb, data, np.c_[start.x, start.xdot], start.u)
        else:
            guess = self._previous_z
        r = solve_ipopt(pb, data, guess)
        solver_s += r.solve_time_s
        if not r.success:
            return Failed(pb, f"IPOPT: {r.status} (not a proof)", solver_s, time.perf_counter() - t0)
        self._previous_z = r.z
        knots = knot_motion(pb, r.X, r.U)
        return Solved(pb, knots, palm_wrenches_O(pb, knots.u), r.objective_n2s, "ipopt", r.status, r.iterations,
                      solver_s, time.perf_counter() - t0)

    @staticmethod
    def resample(result: Solved, tau_s: Array) -> Motion:
        """The solution at times tau_s (s from the solve's start) by the collocation's own interpolants."""
        return resample(result.problem, result.knots, tau_s)
