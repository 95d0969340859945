"""The optimal method: the collocated eq 18-23, solved by the solver its structure calls for.

- `hold` (the default): a convex SOCP, solved directly by Clarabel (feasibility.py): its optimum, or a
  certificate of primal infeasibility -> `CertifiedInfeasible` with a diagnosis. Only when Clarabel ends
  without a verdict (a numerical failure) is IPOPT run on the same transcription, from the
  boundary-consistent cubic (initial_guess.py).
- `free`: a nonconvex NLP, IPOPT started from the `hold` optimum (a feasible point of the free problem).
  No convex certificate exists for the free orientation; when IPOPT fails, the held problem's verdict is
  reported (StageFailed, exit 1: not proven).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from capturecli.errors import StageFailed
from capturecli.postcontact.collocation import contact_forces_n, guess_vector, nlp_data, solve_ipopt
from capturecli.postcontact.diagnose import diagnose, precheck
from capturecli.postcontact.feasibility import ConicResult, ConicSolver, solve_conic
from capturecli.postcontact.initial_guess import boundary_cubic_motion
from capturecli.postcontact.motion import Motion, accelerations
from capturecli.postcontact.orientation import held_orientation, path_limit_problems
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.postcontact.verdict import CertifiedInfeasible, Diagnosis
from capturecli.spatial import Array

__all__ = ["CertifiedInfeasible", "OptimalSolution", "held_solution", "optimal_knots"]


@dataclass(frozen=True)
class OptimalSolution:
    """The optimum at the knots and how it was found. solve_time_s: the solver's own time (Clarabel's setup
    and solve, or IPOPT's call); build_time_s: building the solver's structure, once per process."""

    knots: Motion
    solver: str  # "clarabel" or "ipopt"
    solver_status: str
    iterations: int
    solve_time_s: float
    build_time_s: float
    objective_n2s: float  # eq 18 (N^2 s) as the solver minimised it (the collocation quadrature)
    variables: int
    constraints: int


def knot_motion(pb: PostcontactProblem, X: Array, U: Array) -> Motion:
    """Full pose/rates at the knots from the solver's states (hold: position states + the held path)."""
    tau = np.linspace(0.0, pb.horizon_s, pb.knots)
    if pb.orientation == "hold":
        path = held_orientation(pb, tau)
        x, xdot = np.c_[X[:, :3], path.rpy], np.c_[X[:, 3:6], path.rpy_dot]
    else:
        x, xdot = X[:, :6], X[:, 6:]
    return Motion(tau, x, xdot, accelerations(pb, x, xdot, U), U)


def _solver_states(pb: PostcontactProblem, m: Motion) -> Array:
    return np.c_[m.x[:, :3], m.xdot[:, :3]] if pb.orientation == "hold" else np.c_[m.x, m.xdot]


def held_path_check(pb: PostcontactProblem) -> CertifiedInfeasible | None:
    """Infeasibility evident before solving the held problem: limits a soft finger cannot meet, a held
    orientation path that leaves the angle limits."""
    pre = precheck(pb)
    if pre is not None:
        return CertifiedInfeasible(pre, "the limits contradict the contact model")
    hold = replace(pb, orientation="hold")
    problems = path_limit_problems(hold, held_orientation(hold, np.linspace(0.0, pb.horizon_s, pb.knots)))
    if problems:
        return CertifiedInfeasible(Diagnosis("with postcontact.orientation: hold, " + "; ".join(problems) + ".",
                                             ["set postcontact.orientation: free, or widen the angle limits"]),
                                   "the held orientation leaves the limits")
    return None


def held_solution(pb: PostcontactProblem, c: ConicResult) -> OptimalSolution:
    """The OptimalSolution of a solved conic result of the held problem `pb`."""
    assert c.z is not None and c.objective_n2s is not None
    data, structure = c.data, c.structure
    X, V = data.layout.unpack(c.z)
    return OptimalSolution(knot_motion(pb, X, contact_forces_n(pb, data, V)), "clarabel", c.solver_status,
                           c.iterations, c.solve_time_s, structure.build_time_total_s, c.objective_n2s,
                           structure.variables, structure.A_pattern.shape[0])


def _ipopt_from_cubic(pb: PostcontactProblem) -> tuple[OptimalSolution | None, str]:
    """IPOPT on `pb` from the boundary-consistent cubic: (the solution or None, IPOPT's status)."""
    guess = boundary_cubic_motion(pb, np.linspace(0.0, pb.horizon_s, pb.knots))
    data = nlp_data(pb)
    r = solve_ipopt(pb, data, guess_vector(pb, data, _solver_states(pb, guess), guess.u))
    if not r.success:
        return None, r.status
    return OptimalSolution(knot_motion(pb, r.X, r.U), "ipopt", r.status, r.iterations, r.solve_time_s,
                           r.build_time_s, r.objective_n2s, r.variables, r.constraints), r.status


def _solve_hold(pb: PostcontactProblem, solver: ConicSolver | None = None) -> OptimalSolution:
    c = solve_conic(pb, solver=solver)
    if c.status == "infeasible":
        raise CertifiedInfeasible(diagnose(pb), f"Clarabel: {c.solver_status}")
    if c.status == "solved":
        return held_solution(pb, c)
    # Clarabel ended without a verdict: IPOPT on the same transcription
    sol, status = _ipopt_from_cubic(pb)
    if sol is None:
        raise StageFailed(f"the post-contact optimisation failed: Clarabel ended with {c.solver_status} and IPOPT "
                          f"with {status}; neither found a solution nor proved that none exists.")
    return replace(sol, iterations=c.iterations + sol.iterations, solve_time_s=c.solve_time_s + sol.solve_time_s)


def free_start(pb: PostcontactProblem) -> tuple[Motion | None, CertifiedInfeasible | None]:
    """Where IPOPT starts the free orientation: the held optimum (a feasible point of the free problem), or
    None with the held problem's verdict when it has none. (The free problem is nonconvex: its local
    optimum depends on the start, to the last digits.)"""
    hold = replace(pb, orientation="hold")
    if (evident := held_path_check(hold)) is not None:
        return None, evident
    c = solve_conic(hold)
    if c.status == "infeasible":
        return None, CertifiedInfeasible(diagnose(hold), f"Clarabel: {c.solver_status}")
    if c.status == "solved":
        return held_solution(hold, c).knots, None
    sol, _ = _ipopt_from_cubic(hold)
    return (None if sol is None else sol.knots), None


def optimal_knots(pb: PostcontactProblem) -> OptimalSolution:
    """Solve eq 18-23 for `pb`; raises CertifiedInfeasible or StageFailed."""
    if pb.orientation == "hold":
        if (evident := held_path_check(pb)) is not None:
            raise evident
        return _solve_hold(pb)
    if (pre := precheck(pb)) is not None:
        raise CertifiedInfeasible(pre, "the limits contradict the contact model")
    start, held_verdict = free_start(pb)
    if start is None:
        try:
            start = boundary_cubic_motion(pb, np.linspace(0.0, pb.horizon_s, pb.knots))
        except CertifiedInfeasible as e:
            raise StageFailed("no start for the free-orientation solve: the boundary cubic's wrenches cannot be "
                              f"split between the palms ({e.diagnosis.message}); this is not a proof.") from None
    data = nlp_data(pb)
    r = solve_ipopt(pb, data, guess_vector(pb, data, _solver_states(pb, start), start.u))
    if r.success:
        return OptimalSolution(knot_motion(pb, r.X, r.U), "ipopt", r.status, r.iterations, r.solve_time_s,
                               r.build_time_s, r.objective_n2s, r.variables, r.constraints)
    if held_verdict is not None:
        raise StageFailed(f"no solution found with postcontact.orientation: free (IPOPT: {r.status}); this is not "
                          "a proof. With the orientation held: " + held_verdict.diagnosis.message,
                          details=held_verdict.diagnosis.details)
    raise StageFailed(f"the free-orientation solve failed (IPOPT: {r.status}); this is not a proof that no "
                      "solution exists. With postcontact.orientation: hold the problem has a solution.")
