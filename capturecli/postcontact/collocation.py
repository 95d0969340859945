"""Paper eq 18-23 by direct collocation, solved with IPOPT (casadi, exact sparse derivatives).

Two models share the transcription (transcription.py):
- `hold` (the default orientation policy, see orientation.py): state [p (m, P); v (m/s)] (6); the Euler
  equation along the held orientation is an equality path row. Every row but the cone is linear.
- `free`: state [x; xdot] (12) with the full eq 16 (Euler angles, omega x I omega).
Controls are both palms' friction budgets v = [c+, c-, f_t1, f_t2] (left then right; friction_cone.py),
scaled by a force unit F_ref (the largest finite force limit), so variables, rows and objective are O(1).
Path rows at every knot: [hold only: Euler equation (3) = 0]; f_n and tau_n of each palm within eq 22's
limits (4); the cones (4) >= 0. The floor and the tangential limits are bounds on v. State limits (eq 23)
are bounds at the knots.

Built solvers are cached per (model, scheme, knots): scenario numbers enter as parameters and bounds.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from capturecli.postcontact.dynamics import acceleration_sx
from capturecli.postcontact.friction_cone import budget_map, cone_rows_sx
from capturecli.postcontact.grasp import CONTACT_DOF, grasp_matrix
from capturecli.postcontact.orientation import held_orientation, required_body_torque
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.postcontact.transcription import Layout, Transcription, transcribe
from capturecli.spatial import Array

NU = 2 * CONTACT_DOF
PITCH_MAX_RAD = np.radians(85.0)  # `free`: |pitch| bound, away from the Euler-angle singularity at 90 deg
CONE_ROWS = 4  # the last rows of each knot's path rows (nonlinear); the others are linear
IPOPT_OPTIONS = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "print_time": False,
    "ipopt.tol": 1e-8,
    "ipopt.max_iter": 500,
    "ipopt.mu_strategy": "adaptive",
}


class ParamBlocks:
    """Named blocks of a parameter vector: symbols for the model, packing for the solve."""

    def __init__(self, blocks: dict[str, int]) -> None:
        self.blocks = blocks
        self.size = sum(blocks.values())

    def views(self, P: ca.SX) -> dict[str, ca.SX]:
        out, i = {}, 0
        for name, n in self.blocks.items():
            out[name] = P[i:i + n]
            i += n
        return out

    def pack(self, **values: object) -> Array:
        parts = [np.asarray(values[name], float).reshape(-1, order="F") for name in self.blocks]
        for (name, n), v in zip(self.blocks.items(), parts, strict=True):
            if v.size != n:
                raise ValueError(f"parameter {name!r}: {v.size} values, expected {n}")
        return np.concatenate(parts)


# GT_l, GT_r: grasp matrices times the budget map (6, 4), column-major; T: the budget map (4, 4)
_COMMON = {"GT_l": 24, "GT_r": 24, "T": 16, "mu": 1}
HOLD_P = ParamBlocks({"F_over_m": 1, **_COMMON, "inv_L": 1})
# per evaluation point: R_W_O (9, column-major), the Euler-equation moment / F_ref (3), the acceleration
# without the palms (3)
HOLD_Q = ParamBlocks({"R": 9, "tau_req": 3, "a_free": 3})
FREE_P = ParamBlocks({"m": 1, "I": 3, "g": 3, "w_ext": 6, **_COMMON, "F_ref": 1})


def force_unit_n(pb: PostcontactProblem) -> float:
    """F_ref (N): the largest finite force limit, or the weight (at least 1 N) when none is finite."""
    lim = np.abs(np.r_[pb.wrench_min_object[:3], pb.wrench_max_object[:3]])
    lim = lim[np.isfinite(lim)]
    return float(lim.max()) if lim.size and lim.max() > 0 else max(1.0, pb.mass_kg * 9.81)


def _palm_rows(v: ca.SX, p: dict[str, ca.SX]) -> tuple[ca.SX, ca.SX, ca.SX]:
    """(total centroid wrench in O (6), eq 22 rows [f_n, tau_n] of both palms (4), cone rows (4))."""
    T = ca.reshape(p["T"], 4, 4)
    vl, vr = v[:4], v[4:]
    w = ca.reshape(p["GT_l"], 6, 4) @ vl + ca.reshape(p["GT_r"], 6, 4) @ vr
    ul, ur = T @ vl, T @ vr
    limits = ca.vertcat(ul[0], ul[3], ur[0], ur[3])
    return w, limits, ca.vertcat(cone_rows_sx(vl, p["mu"]), cone_rows_sx(vr, p["mu"]))


def _running_cost(blocks: ParamBlocks) -> ca.Function:
    v, P = ca.SX.sym("v", NU), ca.SX.sym("P", blocks.size)
    T = ca.reshape(blocks.views(P)["T"], 4, 4)
    ul, ur = T @ v[:4], T @ v[4:]
    return ca.Function("l", [v, P], [ca.sumsqr(ul) + ca.sumsqr(ur)])


def _hold_model() -> tuple[ca.Function, ca.Function]:
    x, v, q, P = ca.SX.sym("x", 6), ca.SX.sym("v", NU), ca.SX.sym("q", HOLD_Q.size), ca.SX.sym("P", HOLD_P.size)
    p, qq = HOLD_P.views(P), HOLD_Q.views(q)
    w, limits, cones = _palm_rows(v, p)
    R = ca.reshape(qq["R"], 3, 3)
    ode = ca.Function("ode", [x, v, q, P], [ca.vertcat(x[3:], p["F_over_m"] * (R @ w[:3]) + qq["a_free"])])
    rows = ca.vertcat((w[3:] - qq["tau_req"]) * p["inv_L"], limits, cones)
    return ode, ca.Function("path", [x, v, q, P], [rows])


def _free_model() -> tuple[ca.Function, ca.Function]:
    x, v, q, P = ca.SX.sym("x", 12), ca.SX.sym("v", NU), ca.SX.sym("q", 0), ca.SX.sym("P", FREE_P.size)
    p = FREE_P.views(P)
    w, limits, cones = _palm_rows(v, p)
    xddot = acceleration_sx(x[:6], x[6:], w * p["F_ref"], p["m"], p["I"], p["g"], p["w_ext"])
    ode = ca.Function("ode", [x, v, q, P], [ca.vertcat(x[6:], xddot)])
    return ode, ca.Function("path", [x, v, q, P], [ca.vertcat(limits, cones)])


@lru_cache(maxsize=16)
def transcription(model: str, scheme: str, knots: int) -> Transcription:
    """The collocated problem of a model (casadi SX expressions), cached per (model, scheme, knots)."""
    hold = model == "hold"
    ode, path = _hold_model() if hold else _free_model()
    blocks = HOLD_P if hold else FREE_P
    layout = Layout(6 if hold else 12, NU, knots, scheme)  # type: ignore[arg-type]
    return transcribe(layout, ode, path, _running_cost(blocks), blocks.size, HOLD_Q.size if hold else 0)


@lru_cache(maxsize=16)
def built_transcription(model: str, scheme: str, knots: int) -> tuple[Transcription, ca.Function, float]:
    """The transcription, its IPOPT solver and the build time (s) of both for a model, cached."""
    t0 = time.perf_counter()
    tr = transcription(model, scheme, knots)
    solver = ca.nlpsol(f"postcontact_{model}", "ipopt", {"x": tr.z, "p": tr.p, "f": tr.f, "g": tr.g},
                       IPOPT_OPTIONS)
    return tr, solver, time.perf_counter() - t0


# -------------------------------------------------------------------------------------------- parameters
@dataclass(frozen=True)
class NlpData:
    """Numbers for one solve: parameters, bounds on z and on the path rows, and the force unit."""

    model: str
    layout: Layout
    p: Array
    lbz: Array
    ubz: Array
    path_lb: Array
    path_ub: Array
    force_unit_n: float


def _common_params(pb: PostcontactProblem) -> dict[str, object]:
    T = budget_map(pb.mu_torsion_m)
    return {"GT_l": grasp_matrix(pb.contacts[0]) @ T, "GT_r": grasp_matrix(pb.contacts[1]) @ T, "T": T,
            "mu": pb.mu}


def nlp_data(pb: PostcontactProblem) -> NlpData:
    """Parameters and bounds of the collocated problem for `pb` (eq 19 ends, eq 22 and 23 as bounds)."""
    F_ref = force_unit_n(pb)
    hold = pb.orientation == "hold"
    layout = Layout(6 if hold else 12, NU, pb.knots, pb.scheme)
    N = layout.knots
    if hold:
        L_ref = max(float(np.abs(c.point_object_m).max()) for c in pb.contacts) or 1.0
        P = HOLD_P.pack(F_over_m=F_ref / pb.mass_kg, inv_L=1.0 / L_ref, **_common_params(pb))
        path = held_orientation(pb, layout.eval_times(pb.horizon_s))
        a_free = pb.gravity_world_m_s2 + pb.wrench_ext_world[:3] / pb.mass_kg
        tau_req = required_body_torque(pb, path) / F_ref
        # per evaluation point, in HOLD_Q's order: R_W_O column-major (9), tau_req (3), a_free (3)
        Q = np.concatenate([path.R_W_O.transpose(0, 2, 1).reshape(-1, 9), tau_req,
                            np.broadcast_to(a_free, tau_req.shape)], axis=1).reshape(-1)
        lo, hi = np.r_[pb.x_min[:3], pb.xdot_min[:3]], np.r_[pb.x_max[:3], pb.xdot_max[:3]]
        start, goal = np.r_[pb.x0[:3], pb.xdot0[:3]], np.r_[pb.xf[:3], pb.xdotf[:3]]
    else:
        P = FREE_P.pack(m=pb.mass_kg, I=pb.inertia_object_kg_m2, g=pb.gravity_world_m_s2, w_ext=pb.wrench_ext_world,
                        F_ref=F_ref, **_common_params(pb))
        Q = np.zeros(0)
        lo, hi = np.r_[pb.x_min, pb.xdot_min], np.r_[pb.x_max, pb.xdot_max]
        lo[4], hi[4] = max(lo[4], -PITCH_MAX_RAD), min(hi[4], PITCH_MAX_RAD)  # Z-Y-X angles: singular at +-pi/2
        start, goal = np.r_[pb.x0, pb.xdot0], np.r_[pb.xf, pb.xdotf]
    lbx, ubx = np.tile(lo, (N, 1)), np.tile(hi, (N, 1))
    lbx[0] = ubx[0] = start
    lbx[-1] = ubx[-1] = goal
    # v = [c+, c-, f_t1, f_t2]: floor on the budgets, eq 22 on the tangents (bounds); f_n, tau_n are rows
    lbv = np.r_[[np.r_[pb.min_normal_force_n, pb.min_normal_force_n, pb.u_min[a, 1:3]] for a in (0, 1)]]
    ubv = np.r_[[np.r_[np.inf, np.inf, pb.u_max[a, 1:3]] for a in (0, 1)]]
    lim_lb = np.r_[pb.u_min[0, [0, 3]], pb.u_min[1, [0, 3]]] / F_ref
    lim_ub = np.r_[pb.u_max[0, [0, 3]], pb.u_max[1, [0, 3]]] / F_ref
    row_lb = np.r_[np.zeros(3) if hold else [], lim_lb, np.zeros(CONE_ROWS)]
    row_ub = np.r_[np.zeros(3) if hold else [], lim_ub, np.full(CONE_ROWS, np.inf)]
    return NlpData(pb.orientation, layout, np.r_[P, pb.step_s, Q],
                   layout.pack(lbx, np.tile(lbv.reshape(-1) / F_ref, (N, 1))),
                   layout.pack(ubx, np.tile(ubv.reshape(-1) / F_ref, (N, 1))), row_lb, row_ub, F_ref)


# ----------------------------------------------------------------------------------------------- solving
@dataclass(frozen=True)
class IpoptResult:
    """One IPOPT solve: the point z, the physical states X (N, nx) and contact forces U (N, 2, 4), status."""

    z: Array
    X: Array
    U: Array
    status: str
    success: bool
    iterations: int
    solve_time_s: float
    build_time_s: float
    objective_n2s: float  # eq 18 in N^2 s (collocation quadrature)
    variables: int
    constraints: int


def contact_forces_n(pb: PostcontactProblem, data: NlpData, V: Array) -> Array:
    """Contact forces u (N, 2, 4) in N from scaled budgets V (N, 8)."""
    T = budget_map(pb.mu_torsion_m)
    return np.asarray(V).reshape(-1, 2, 4) @ T.T * data.force_unit_n


def solve_ipopt(pb: PostcontactProblem, data: NlpData, z_guess: Array) -> IpoptResult:
    """Solve the collocated eq 18-23 from the initial guess z_guess (scaled units, see `guess_vector`)."""
    tr, solver, build_s = built_transcription(data.model, pb.scheme, pb.knots)
    z0 = np.clip(z_guess, data.lbz, data.ubz)
    lbg, ubg = tr.g_bounds(data.path_lb, data.path_ub)
    t0 = time.perf_counter()
    sol = solver(x0=z0, p=data.p, lbx=data.lbz, ubx=data.ubz, lbg=lbg, ubg=ubg)
    wall = time.perf_counter() - t0
    st = solver.stats()
    z = np.asarray(sol["x"]).reshape(-1)
    X, V = data.layout.unpack(z)
    return IpoptResult(
        z=z, X=X, U=contact_forces_n(pb, data, V), status=str(st["return_status"]), success=bool(st["success"]),
        iterations=int(st["iter_count"]), solve_time_s=wall, build_time_s=build_s,
        objective_n2s=float(sol["f"]) * data.force_unit_n**2 * pb.horizon_s,
        variables=int(tr.z.shape[0]), constraints=int(tr.g.shape[0]),
    )


def guess_vector(pb: PostcontactProblem, data: NlpData, X: Array, U_n: Array) -> Array:
    """z from physical states X (N, nx) and contact forces U_n (N, 2, 4) in N at the knots."""
    from capturecli.postcontact.friction_cone import budgets

    V = budgets(np.asarray(U_n, float), pb.mu_torsion_m).reshape(-1, NU) / data.force_unit_n
    return data.layout.pack(X, V)
