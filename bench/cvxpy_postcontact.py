"""An independent model of the held-orientation post-contact problem in cvxpy (solved by Clarabel), written
from the equations, not from the project's transcription: the benchmark's baseline and the tests' second
opinion. Physical units (N, N m, m, s), no scaling.

Variables: X (N, 6) = [p (m, P), v (m/s)] at the knots; U (N, 8) = both palms' contact forces
[f_n, f_t1, f_t2, tau_n] (left, then right), linear between knots. Compressed Hermite-Simpson collocation
of m p'' = R(t) f_O + f_ext + m g with the held orientation R(t); at each knot the palms' moment about the
centroid equals what the held rotation needs (Euler's equation); |f_t| <= mu (f_n -+ tau_n / mu'),
f_n -+ tau_n / mu' >= f_min; eq 22 as bounds on U; eq 23 at the interior knots; eq 18 by Simpson's rule.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import cvxpy as cp
import numpy as np

from capturecli.postcontact.grasp import grasp_matrix
from capturecli.postcontact.orientation import held_orientation, required_body_torque
from capturecli.postcontact.problem import PostcontactProblem


@dataclass(frozen=True)
class CvxpyOutcome:
    status: str  # cvxpy's: "optimal", "infeasible", ...
    objective_n2s: float | None
    X: np.ndarray | None
    U: np.ndarray | None  # (N, 2, 4)
    build_s: float  # building the cvxpy problem
    total_s: float  # build + cvxpy's canonicalisation + Clarabel


def solve_with_cvxpy(pb: PostcontactProblem) -> CvxpyOutcome:
    """Build the problem from scratch and solve it with Clarabel through cvxpy."""
    t0 = time.perf_counter()
    N, T = pb.knots, pb.horizon_s
    h = T / (N - 1)
    G = np.hstack([grasp_matrix(c) for c in pb.contacts])  # (6, 8): U -> total centroid wrench in O
    ev = held_orientation(pb, np.linspace(0.0, T, 2 * N - 1))  # knots and midpoints
    R = ev.R_W_O  # (2N-1, 3, 3)
    a_free = pb.gravity_world_m_s2 + pb.wrench_ext_world[:3] / pb.mass_kg
    X, U = cp.Variable((N, 6)), cp.Variable((N, 8))

    def accel(u: cp.Expression, Rs: np.ndarray) -> cp.Expression:
        f = u @ G[:3].T  # (n, 3) in O
        cols = [sum(cp.multiply(Rs[:, i, j], f[:, j]) for j in range(3)) for i in range(3)]
        return cp.vstack(cols).T / pb.mass_kg + a_free

    def ode(x: cp.Expression, u: cp.Expression, Rs: np.ndarray) -> cp.Expression:
        return cp.hstack([x[:, 3:], accel(u, Rs)])

    fk = ode(X, U, R[0::2])
    xm = (X[:-1] + X[1:]) / 2 + h / 8 * (fk[:-1] - fk[1:])
    um = (U[:-1] + U[1:]) / 2
    fm = ode(xm, um, R[1::2])
    cons = [X[1:] - X[:-1] == h / 6 * (fk[:-1] + 4 * fm + fk[1:]),
            X[0] == np.r_[pb.x0[:3], pb.xdot0[:3]], X[-1] == np.r_[pb.xf[:3], pb.xdotf[:3]],
            U @ G[3:].T == required_body_torque(pb, held_orientation(pb, np.linspace(0.0, T, N)))]
    mu, mut = pb.mu, pb.mu_torsion_m
    for a in range(2):
        fn, ft, tau = U[:, 4 * a], U[:, 4 * a + 1:4 * a + 3], U[:, 4 * a + 3]
        for c in (fn - tau / mut, fn + tau / mut):
            cons += [cp.SOC(mu * c, ft, axis=1), c >= pb.min_normal_force_n]
        for k in range(4):
            lo, hi = pb.u_min[a, k], pb.u_max[a, k]
            if np.isfinite(lo):
                cons.append(U[:, 4 * a + k] >= lo)
            if np.isfinite(hi):
                cons.append(U[:, 4 * a + k] <= hi)
    for i in range(6):
        lo, hi = (np.r_[pb.x_min[:3], pb.xdot_min[:3]][i], np.r_[pb.x_max[:3], pb.xdot_max[:3]][i])
        if np.isfinite(lo):
            cons.append(X[1:-1, i] >= lo)
        if np.isfinite(hi):
            cons.append(X[1:-1, i] <= hi)
    cost = h / 6 * (cp.sum_squares(U[:-1]) + 4 * cp.sum_squares(um) + cp.sum_squares(U[1:]))
    prob = cp.Problem(cp.Minimize(cost), cons)
    build = time.perf_counter() - t0
    prob.solve(solver=cp.CLARABEL, canon_backend=cp.SCIPY_CANON_BACKEND)
    total = time.perf_counter() - t0
    if prob.status in ("optimal", "optimal_inaccurate"):
        return CvxpyOutcome(prob.status, float(prob.value), X.value, U.value.reshape(N, 2, 4), build, total)
    return CvxpyOutcome(prob.status, None, None, None, build, total)
