"""Wrench allocation: split the total wrench the object needs between the two soft-finger palms.

At each instant: minimise |u_left|^2 + |u_right|^2 (eq 18's integrand) subject to G_l u_l + G_r u_r = w_O
(the total wrench at the centroid, in O), the exact friction cones and the normal-force floor
(friction_cone.py). The force limits (eq 22) are not imposed: the naive baseline reports where it
exceeds them. All instants are one block-diagonal second-order cone program (Clarabel); when it is primal
infeasible, the certificate's nonzero blocks are the instants where no split exists.
"""

from __future__ import annotations

import clarabel
import numpy as np
import scipy.sparse as sp

from capturecli.errors import StageFailed
from capturecli.postcontact.conic import solve_clarabel
from capturecli.postcontact.friction_cone import budget_map, second_order_cone_rows
from capturecli.postcontact.grasp import grasp_matrix
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.postcontact.verdict import CertifiedInfeasible, Diagnosis
from capturecli.spatial import Array

CERTIFICATE_REL = 1e-6  # an instant is in the infeasibility certificate when its dual entries exceed this


def _infeasible_instants(y: Array, n: int) -> Array:
    """Instants (indices) whose rows carry Clarabel's primal-infeasibility certificate y (equalities 6 per
    instant, floors 4, cones 12, in that order)."""
    y = np.abs(np.asarray(y, float))
    blocks = np.c_[y[:6 * n].reshape(n, 6), y[6 * n:10 * n].reshape(n, 4), y[10 * n:].reshape(n, 12)]
    return np.flatnonzero(blocks.max(axis=1) > CERTIFICATE_REL * max(y.max(), 1e-300))


def allocate_wrench(pb: PostcontactProblem, w_O: Array, tau_s: Array | None = None) -> Array:
    """Contact forces u (n, 2, 4) (N, N m) of the least-squares split of total wrenches w_O (n, 6) at times
    tau_s (s from the start of post-contact, for the message). Raises CertifiedInfeasible when no split
    exists at some instant (Clarabel's certificate), StageFailed when Clarabel fails."""
    w = np.atleast_2d(np.asarray(w_O, float))
    n = w.shape[0]
    T = budget_map(pb.mu_torsion_m)
    GT = np.hstack([grasp_matrix(c) @ T for c in pb.contacts])  # (6, 8) on v = [v_left, v_right]
    scale = max(1.0, float(np.abs(w).max()))
    eye = sp.identity(n, format="csc")
    TT = sp.block_diag([T, T])
    P = sp.kron(eye, sp.csc_matrix(2.0 * (TT.T @ TT)), format="csc")
    blocks = [sp.kron(eye, sp.csc_matrix(GT))]
    b = [w.reshape(-1) / scale]
    cones: list[object] = [clarabel.ZeroConeT(6 * n)]
    floor = np.zeros((4, 8))
    floor[[0, 1, 2, 3], [0, 1, 4, 5]] = -1.0
    blocks.append(sp.kron(eye, sp.csc_matrix(floor)))
    b.append(np.full(4 * n, -pb.min_normal_force_n / scale))
    cones.append(clarabel.NonnegativeConeT(4 * n))
    soc = np.zeros((12, 8))
    for a in range(2):
        for i, Mc in enumerate(second_order_cone_rows(pb.mu)):
            soc[6 * a + 3 * i: 6 * a + 3 * i + 3, 4 * a: 4 * a + 4] = -Mc
    blocks.append(sp.kron(eye, sp.csc_matrix(soc)))
    b.append(np.zeros(12 * n))
    cones.extend(clarabel.SecondOrderConeT(3) for _ in range(4 * n))
    sol = solve_clarabel(P, np.zeros(8 * n), sp.vstack(blocks, format="csc"), np.concatenate(b), cones)
    if "PrimalInfeasible" in str(sol.status):
        bad = _infeasible_instants(sol.z, n)
        t = np.arange(n, dtype=float) if tau_s is None else np.asarray(tau_s, float)
        when = f"at {bad.size} of {n} instants, t = {t[bad].min():.4g} to {t[bad].max():.4g} s after contact" \
            if bad.size else f"at some of {n} instants"
        raise CertifiedInfeasible(Diagnosis(
            f"no split of the object's wrench between the palms exists {when}: the friction cones (design mu "
            f"{pb.mu:.3g}, mu' {pb.mu_torsion_m:.3g} m) and the {pb.min_normal_force_n:g} N normal-force floor "
            "leave no solution there.", [], {"instants_without_split": float(bad.size)}),
            f"Clarabel: {sol.status} (wrench allocation)")
    if str(sol.status) not in ("Solved", "AlmostSolved"):
        raise StageFailed(f"cannot split the object's wrench between the palms (Clarabel: {sol.status}); the "
                          "friction cones and the normal-force floor leave no solution at some instant.")
    V = np.asarray(sol.x).reshape(n, 2, 4) * scale
    return V @ T.T
