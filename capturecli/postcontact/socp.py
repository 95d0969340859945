"""The held problem (orientation `hold`) as Clarabel's data, built once per structure and filled per solve.

min 1/2 z'Pz + q'z s.t. A z + s = b, s in the cones: the casadi transcription's linear rows g0 + J z
(defects, Euler equation, eq 22's f_n and tau_n rows) and its quadratic objective 1/2 z'Hz, the bounds on z,
and one SOC(3) per friction budget, (mu c, f_t1, f_t2). Two levels of building:
- `linear_parts` (per scheme and knot count): one casadi function of the parameters p -> (J's nonzeros,
  g0, H's nonzeros), with fixed sparsities;
- `conic_structure` (per pattern of finite bounds, scaled group, and which of J's and H's structural
  nonzeros are nonzero numbers): numpy index maps from those values and the bounds to A and b with a fixed
  CSC sparsity.
A solve evaluates the function and fills the arrays (`ConicStructure.matrices`); nothing is re-assembled.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import casadi as ca
import clarabel
import numpy as np
import scipy.sparse as sp

from capturecli.postcontact.collocation import CONE_ROWS, NU, NlpData, transcription
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.spatial import Array

ScaleGroup = Literal["force", "position", "rate"]
HOLD_EQ_PATH_ROWS = 3  # the Euler equation rows at the head of each knot's path rows (hold model)


@dataclass(frozen=True)
class LinearParts:
    """The hold transcription's linear rows g_lin(z) = g0 + J z (the defects, the Euler equation, eq 22's
    f_n and tau_n rows, knot after knot) and its quadratic objective 1/2 z' H z, as one casadi function of
    the parameters p -> (J's nonzeros, g0, H's upper-triangle nonzeros) with fixed sparsities."""

    function: ca.Function
    J_row: Array  # (nnz,) row and column of each of J's nonzeros
    J_col: Array
    H_pattern: sp.csc_matrix
    rows: int
    equality: Array  # (rows,) bool: defects and the Euler equation (= 0); the others are eq 22 rows
    limit_index: Array  # (rows,) which of the 4 eq 22 rows of a knot (-1: an equality)
    build_time_s: float


@lru_cache(maxsize=8)
def linear_parts(scheme: str, knots: int) -> LinearParts:
    """Build (once per scheme and knot count) the casadi function of the held problem's linear data."""
    t0 = time.perf_counter()
    tr = transcription("hold", scheme, knots)
    n_def, n_path = tr.defect_rows, tr.path_rows
    n_lin = n_path - CONE_ROWS  # per knot: the Euler equation, then eq 22's rows; the cones follow
    local = np.arange(n_lin)
    rows = np.r_[np.arange(n_def), (n_def + np.arange(knots)[:, None] * n_path + local).reshape(-1)]
    g = tr.g[rows.tolist()]
    zero = ca.DM.zeros(tr.z.shape[0])
    J = ca.jacobian(g, tr.z)
    H = ca.triu(ca.hessian(tr.f, tr.z)[0])
    fn = ca.Function("held_linear_parts", [tr.p], [J.nz[:], ca.substitute(g, tr.z, zero), H.nz[:]])
    Jc = _pattern(J.sparsity()).tocoo()
    limit_index = np.r_[np.full(n_def, -1), np.tile(np.where(local < HOLD_EQ_PATH_ROWS, -1, local - HOLD_EQ_PATH_ROWS),
                                                    knots)]
    return LinearParts(fn, Jc.row, Jc.col, _pattern(H.sparsity()), len(rows), limit_index < 0, limit_index,
                       time.perf_counter() - t0)


def _pattern(s: ca.Sparsity) -> sp.csc_matrix:
    """A scipy CSC matrix with casadi's (compressed-column) sparsity and zero values."""
    return sp.csc_matrix((np.zeros(s.nnz()), np.array(s.row()), np.array(s.colind())), shape=s.shape)


LinearValues = tuple[Array, Array, Array]  # J's nonzeros, g0, H's nonzeros (LinearParts' output)


@dataclass(frozen=True)
class Numbers:
    """The numbers of one solve: the parameters p, the bounds on z (lbz, ubz), eq 22's f_n/tau_n bounds
    of one knot (lim_lb, lim_ub, 4 each), the friction coefficient mu and the scaled group's centre (on z)."""

    p: Array
    lbz: Array
    ubz: Array
    lim_lb: Array
    lim_ub: Array
    mu: float
    centre: Array


@dataclass(frozen=True)
class ConicStructure:
    """Clarabel's A (fixed CSC sparsity) and b as numpy index maps over the held problem's linear parts and
    the numbers: built once per structure, filled per solve (`matrices`). Rows: equalities (zero cone:
    defects, Euler equation, fixed ends), inequalities (eq 22 rows, bounds on z, s >= 0), then one SOC(3)
    per friction budget: (mu c, f_t1, f_t2)."""

    lin: LinearParts
    n: int
    scale: ScaleGroup | None
    feasibility: bool  # no objective: only whether a solution exists
    A_pattern: sp.csc_matrix
    csc_order: Array  # A.data = values (in assembly order)[csc_order]
    P_pattern: sp.csc_matrix  # the objective's nonzeros (none for a scaled or feasibility problem)
    H_take: Array  # P.data = H's nonzeros[H_take]
    cones: tuple[object, ...]
    # the index maps (assembly order): which J nonzeros with which sign; the rows of each block
    J_take: Array
    J_sign: Array
    eq_rows: Array  # lin rows that are equalities
    ub_rows: Array  # lin rows with a finite upper bound, and which eq 22 row (0..3) each is
    lb_rows: Array
    fixed: Array  # z indices fixed (the ends)
    zub: Array  # z indices with a finite upper bound (not fixed)
    zlb: Array
    group: Array  # (n,) bool: bounds the scaled group widens
    budgets: Array  # (2 N, 2) z indices of c+ and c- of each palm at each knot
    tangents: Array  # (2 N, 2) z indices of f_t1 and f_t2
    build_time_s: float

    @property
    def variables(self) -> int:
        return self.n + (1 if self.scale else 0)

    @property
    def build_time_total_s(self) -> float:
        return self.lin.build_time_s + self.build_time_s

    def matrices(self, v: Numbers, lin: LinearValues) -> tuple[sp.csc_matrix, Array, sp.csc_matrix, Array]:
        """(P, q, A, b) of one solve, from its numbers and the linear parts' values at them."""
        J_nz, g0, H_nz = lin
        force = self.scale == "force"
        ub = v.lim_ub[self.lin.limit_index[self.ub_rows]]
        lb = v.lim_lb[self.lin.limit_index[self.lb_rows]]
        wide_ub, wide_lb = (ub >= 0) & force, (lb <= 0) & force
        c = v.centre
        zub_g, zlb_g = self.group[self.zub], self.group[self.zlb]
        ones_soc = np.ones(self.budgets.size * 2)
        vals = [J_nz[self.J_take] * self.J_sign, np.ones(self.fixed.size), np.ones(self.zub.size),
                -np.ones(self.zlb.size)]
        b = [-g0[self.eq_rows], v.lbz[self.fixed], np.where(wide_ub, 0.0, ub) - g0[self.ub_rows],
             g0[self.lb_rows] - np.where(wide_lb, 0.0, lb),
             np.where(zub_g, c[self.zub], v.ubz[self.zub]), -np.where(zlb_g, c[self.zlb], v.lbz[self.zlb])]
        if self.scale:
            vals += [np.where(wide_ub, -ub, 0.0), np.where(wide_lb, lb, 0.0),
                     -(v.ubz[self.zub] - c[self.zub])[zub_g], (v.lbz[self.zlb] - c[self.zlb])[zlb_g], [-1.0]]
            b.append([0.0])
        vals += [np.full(self.budgets.size, -v.mu), -ones_soc]
        b.append(np.zeros(3 * self.budgets.size))
        A = self.A_pattern.copy()
        A.data = np.concatenate(vals)[self.csc_order]
        P = self.P_pattern.copy()
        P.data = H_nz[self.H_take]
        q = np.r_[np.zeros(self.n), 1.0] if self.scale else np.zeros(self.n)
        return P, q, A, np.concatenate(b)


@lru_cache(maxsize=32)
def conic_structure(scheme: str, knots: int, scale: ScaleGroup | None, feasibility: bool, lb_finite: bytes,
                    ub_finite: bytes, fixed: bytes, lim_lb_finite: bytes, lim_ub_finite: bytes, J_nonzero: bytes,
                    H_nonzero: bytes) -> ConicStructure:
    """Build (once per structure) the index maps of Clarabel's data. J_nonzero, H_nonzero: which of the
    linear parts' structural nonzeros are nonzero numbers (casadi's parameters make entries structural that
    the problem's numbers leave zero: about half of them; dropping them halves Clarabel's time)."""
    lin = linear_parts(scheme, knots)
    t0 = time.perf_counter()
    tr = transcription("hold", scheme, knots)
    n, N, nx = tr.z.shape[0], knots, tr.layout.nx
    lbf, ubf, fix = (np.frombuffer(m, bool) for m in (lb_finite, ub_finite, fixed))
    llf, luf = (np.frombuffer(m, bool) for m in (lim_lb_finite, lim_ub_finite))
    li = lin.limit_index
    eq_rows = np.flatnonzero(lin.equality)
    ub_rows = np.flatnonzero(~lin.equality & luf[np.maximum(li, 0)])
    lb_rows = np.flatnonzero(~lin.equality & llf[np.maximum(li, 0)])
    fixed_z, zub, zlb = np.flatnonzero(fix), np.flatnonzero(ubf & ~fix), np.flatnonzero(lbf & ~fix)
    group = np.zeros(n, bool)
    if scale == "force":
        group[nx * N:] = np.tile(np.isin(np.arange(NU), [2, 3, 6, 7]), N)  # tangential bounds (eq 22)
    elif scale in ("position", "rate"):
        X_group = np.zeros((N, nx), bool)
        X_group[1:-1, :3] = scale == "position"
        X_group[1:-1, 3:6] = scale == "rate"
        group[:nx * N] = X_group.reshape(-1)
    # rows in order; COO (row, col) in assembly order, matching `matrices`' value segments
    r_eq = np.arange(eq_rows.size)
    r_fix = eq_rows.size + np.arange(fixed_z.size)
    n_zero = eq_rows.size + fixed_z.size
    r_ub = n_zero + np.arange(ub_rows.size)
    r_lb = n_zero + ub_rows.size + np.arange(lb_rows.size)
    r0 = n_zero + ub_rows.size + lb_rows.size
    r_zub = r0 + np.arange(zub.size)
    r_zlb = r0 + zub.size + np.arange(zlb.size)
    r_s = r0 + zub.size + zlb.size
    n_nonneg = ub_rows.size + lb_rows.size + zub.size + zlb.size + (1 if scale else 0)
    V = nx * N + np.arange(N * NU).reshape(N, 2, 4)  # z index of [c+, c-, f_t1, f_t2] per knot and palm
    budgets, tangents = V[..., :2].reshape(-1, 2), V[..., 2:].reshape(-1, 2)
    r_soc = n_zero + n_nonneg + 3 * np.arange(2 * budgets.shape[0]).reshape(-1, 2)  # first row of each cone
    row_of = np.full((3, lin.rows), -1)  # where each lin row goes, per block (eq, ub, lb)
    row_of[0, eq_rows], row_of[1, ub_rows], row_of[2, lb_rows] = r_eq, r_ub, r_lb
    J_take, J_sign, rows, cols = [], [], [], []
    J_nz = np.frombuffer(J_nonzero, bool)
    for block, sign in ((0, 1.0), (1, 1.0), (2, -1.0)):
        take = np.flatnonzero((row_of[block, lin.J_row] >= 0) & J_nz)
        J_take.append(take)
        J_sign.append(np.full(take.size, sign))
        rows.append(row_of[block, lin.J_row[take]])
        cols.append(lin.J_col[take])
    rows += [r_fix, r_zub, r_zlb]
    cols += [fixed_z, zub, zlb]
    if scale:
        s_col = n
        rows += [r_ub, r_lb, r_zub[group[zub]], r_zlb[group[zlb]], [r_s]]
        cols += [np.full(r_ub.size, s_col), np.full(r_lb.size, s_col), np.full(int(group[zub].sum()), s_col),
                 np.full(int(group[zlb].sum()), s_col), [s_col]]
    rows += [r_soc.reshape(-1), np.c_[r_soc + 1, r_soc + 2].reshape(-1)]
    cols += [budgets.reshape(-1), np.repeat(tangents, 2, axis=1).reshape(-1)]  # f_t1, f_t1, f_t2, f_t2
    rows_a, cols_a = np.concatenate(rows).astype(int), np.concatenate(cols).astype(int)
    m, nv = n_zero + n_nonneg + 3 * 2 * budgets.shape[0], n + (1 if scale else 0)
    order = sp.csc_matrix((np.arange(1, rows_a.size + 1, dtype=float), (rows_a, cols_a)), shape=(m, nv))
    assert order.nnz == rows_a.size, "duplicate entries in the conic program"
    csc_order = order.data.astype(int) - 1
    pattern = sp.csc_matrix((np.zeros(rows_a.size), order.indices, order.indptr), shape=(m, nv))
    cones = (clarabel.ZeroConeT(n_zero), clarabel.NonnegativeConeT(n_nonneg),
             *(clarabel.SecondOrderConeT(3) for _ in range(2 * budgets.shape[0])))
    H_take = np.zeros(0, int) if scale or feasibility else np.flatnonzero(np.frombuffer(H_nonzero, bool))
    Hc = lin.H_pattern.tocoo()
    P_pattern = sp.csc_matrix((np.zeros(H_take.size), (Hc.row[H_take], Hc.col[H_take])), shape=(nv, nv))
    assert P_pattern.nnz == H_take.size
    return ConicStructure(lin, n, scale, feasibility, pattern, csc_order, P_pattern, H_take, cones,
                          np.concatenate(J_take),
                          np.concatenate(J_sign), eq_rows, ub_rows, lb_rows, fixed_z, zub, zlb, group, budgets,
                          tangents, time.perf_counter() - t0)


def _finite(a: Array) -> bytes:
    return np.isfinite(np.asarray(a, float)).tobytes()


def _limit_rows(data: NlpData) -> slice:
    n_lim = len(data.path_lb) - CONE_ROWS - HOLD_EQ_PATH_ROWS
    return slice(HOLD_EQ_PATH_ROWS, HOLD_EQ_PATH_ROWS + n_lim)


def linear_values(pb: PostcontactProblem, data: NlpData) -> LinearValues:
    """The held problem's linear parts (J's nonzeros, g0, H's nonzeros) at `pb`'s parameters."""
    J_nz, g0, H_nz = linear_parts(pb.scheme, pb.knots).function(data.p)
    return J_nz.full().reshape(-1), g0.full().reshape(-1), H_nz.full().reshape(-1)


def structure_of(pb: PostcontactProblem, data: NlpData, scale: ScaleGroup | None, feasibility: bool = False,
                 lin: LinearValues | None = None) -> ConicStructure:
    """The (cached) conic structure of `pb`'s held problem (`lin`: its linear values, if evaluated)."""
    lim = _limit_rows(data)
    J_nz, _, H_nz = lin if lin is not None else linear_values(pb, data)
    return conic_structure(pb.scheme, pb.knots, scale, feasibility, _finite(data.lbz), _finite(data.ubz),
                           (data.lbz == data.ubz).tobytes(), _finite(data.path_lb[lim]), _finite(data.path_ub[lim]),
                           (J_nz != 0).tobytes(), (H_nz != 0).tobytes())


def numbers_of(pb: PostcontactProblem, data: NlpData) -> Numbers:
    """The numbers of `pb`'s held problem (the scaled groups' centre: the start state, zero forces)."""
    lim = _limit_rows(data)
    N = data.layout.knots
    centre = data.layout.pack(np.tile(np.r_[pb.x0[:3], pb.xdot0[:3]], (N, 1)), np.zeros((N, NU)))
    return Numbers(data.p, data.lbz, data.ubz, data.path_lb[lim], data.path_ub[lim], pb.mu, centre)
