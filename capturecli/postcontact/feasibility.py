"""The `hold` problem as a convex second-order cone program, solved by Clarabel: the held orientation's solver
and its proof of infeasibility.

With the orientation held, eq 16's translational part and the Euler equation are linear in the contact
forces, so the collocated eq 18-23 is a convex quadratic program over second-order cones. Its rows are the
casadi transcription's (transcription.py, the same IPOPT solves for `orientation: free`), with the cone rows
replaced by the exact second-order cones (friction_cone.py); Clarabel returns the optimum or a proof of
primal infeasibility.

The program's data are built once per structure and filled per solve (socp.py). `ConicSolver` keeps one
Clarabel solver and updates its data in place for repeated solves (the diagnosis' bisection, receding-horizon
re-optimisation).

`scale=` turns the program into "the smallest factor s by which one group of limits must be widened for
a solution to exist" (a linear objective in s), which the diagnosis reports in words.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import clarabel
import numpy as np

from capturecli.postcontact.collocation import NlpData, nlp_data
from capturecli.postcontact.conic import ATTEMPTS, RETRY, clarabel_settings
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.postcontact.socp import (
    ConicStructure,
    LinearValues,
    Numbers,
    ScaleGroup,
    linear_values,
    numbers_of,
    structure_of,
)
from capturecli.spatial import Array

SOLVED = ("Solved", "AlmostSolved")


@dataclass(frozen=True)
class ConicResult:
    """Clarabel's answer: status "solved" / "infeasible" / "failed", the point z (scaled, as IPOPT's) and
    the objective (N^2 s), or the limit factor s for a scaled problem; solve_time_s covers Clarabel's
    setup and solve (not the data assembly)."""

    status: str
    solver_status: str
    z: Array | None
    objective_n2s: float | None
    scale: float | None
    iterations: int
    solve_time_s: float
    data: NlpData  # the problem's numbers (layout, force unit) as solved
    structure: ConicStructure


class ConicSolver:
    """Clarabel kept between solves of one conic structure, its data updated in place (no new solver, no new
    symbolic analysis); a solve of another structure starts a new one. Deterministic for a fixed sequence
    of solves; the stage starts a new one per call."""

    def __init__(self) -> None:
        self.structure: ConicStructure | None = None
        self._solver: clarabel.DefaultSolver | None = None

    def solve(self, structure: ConicStructure, numbers: Numbers,
              lin: LinearValues) -> tuple[clarabel.DefaultSolution, float]:
        """Clarabel's solution for `numbers` (and the linear values at them), and the time (s) of its setup
        and solve."""
        P, q, A, b = structure.matrices(numbers, lin)
        t0 = time.perf_counter()
        if self._solver is not None and structure is self.structure:
            self._solver.update(P=P.data, q=q, A=A.data, b=b)
            sol = self._solver.solve()
            if str(sol.status) not in RETRY:
                return sol, time.perf_counter() - t0
        self.structure = structure
        for attempt in ATTEMPTS:  # a new solver; on a numerical error, the next settings
            self._solver = clarabel.DefaultSolver(P, q, A, b, list(structure.cones), clarabel_settings(attempt))
            sol = self._solver.solve()
            if str(sol.status) not in RETRY:
                break
        return sol, time.perf_counter() - t0


def solve_conic(pb: PostcontactProblem, scale: ScaleGroup | None = None, solver: ConicSolver | None = None,
                feasibility: bool = False) -> ConicResult:
    """Solve the held-orientation eq 18-23 (or, with `scale`, the smallest widening of one limit group; with
    `feasibility`, any feasible point: the verdict only, no objective). `solver`: a ConicSolver to reuse
    (repeated solves of one structure), else a new one."""
    pb = replace(pb, orientation="hold")
    data = nlp_data(pb)
    lin = linear_values(pb, data)
    structure = structure_of(pb, data, scale, feasibility, lin)
    sol, wall = (solver or ConicSolver()).solve(structure, numbers_of(pb, data), lin)
    st, x, it = str(sol.status), np.asarray(sol.x), int(sol.iterations)
    n = structure.n
    if "PrimalInfeasible" in st:
        return ConicResult("infeasible", st, None, None, None, it, wall, data, structure)
    if st not in SOLVED:
        return ConicResult("failed", st, None, None, None, it, wall, data, structure)
    x = x.copy()
    x[structure.fixed] = data.lbz[structure.fixed]  # the ends: equality rows met to ~1e-12, set exactly
    if scale:
        return ConicResult("solved", st, x[:n], None, float(x[-1]), it, wall, data, structure)
    if feasibility:
        return ConicResult("solved", st, x, None, None, it, wall, data, structure)
    return ConicResult("solved", st, x, float(sol.obj_val) * data.force_unit_n**2 * pb.horizon_s, None, it, wall,
                       data, structure)
