"""Say which limits make a certified-infeasible post-contact problem infeasible, in words a user acts on.

For each group of limits (force limits eq 22, position and rate limits eq 23) a convex program gives the
smallest factor by which that group alone must be widened (about zero for forces, about the start state
for the state) for a solution to exist (feasibility.solve_conic(scale=...)); the design friction is found
by bisection on feasibility. Each number is reported with the limit it stands for.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from capturecli.postcontact.collocation import nlp_data
from capturecli.postcontact.feasibility import ConicSolver, solve_conic
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.postcontact.verdict import Diagnosis
from capturecli.spatial import Array

AXES = ("x", "y", "z")
FRICTION_BISECTION_STEPS = 12
FRICTION_MAX_FACTOR = 20.0


def _fmt(v: float) -> str:
    return f"{v:.3g}"


def _force_limit_n(pb: PostcontactProblem) -> float:
    lim = np.abs(np.r_[pb.wrench_min_object[:3], pb.wrench_max_object[:3]])
    return float(lim[np.isfinite(lim)].max()) if np.isfinite(lim).any() else float("inf")


def _position_bound_text(pb: PostcontactProblem, scale: float | None = None) -> str:
    """The finite position limits, e.g. "x in [0, 1] m, y in [0, 1] m", optionally widened by `scale`."""
    parts = []
    for i, ax in enumerate(AXES):
        lo, hi = pb.x_min[i], pb.x_max[i]
        if not (np.isfinite(lo) or np.isfinite(hi)):
            continue
        c = pb.x0[i]
        if scale is not None:
            lo = c - scale * (c - lo) if np.isfinite(lo) else lo
            hi = c + scale * (hi - c) if np.isfinite(hi) else hi
        parts.append(f"{ax} in [{_fmt(lo)}, {_fmt(hi)}] m")
    return ", ".join(parts) or "no position limits"


def _binding_position_bounds(pb: PostcontactProblem, z: Array, scale: float) -> list[str]:
    """Which widened position bounds the minimal-widening solution touches, e.g. ["x max 1.21 m"]."""
    data = nlp_data(replace(pb, orientation="hold"))
    X, _ = data.layout.unpack(z)
    out = []
    for i, ax in enumerate(AXES):
        c = pb.x0[i]
        for name, bound in (("max", pb.x_max[i]), ("min", pb.x_min[i])):
            if not np.isfinite(bound) or abs(bound - c) < 1e-12:  # a bound at the start does not widen
                continue
            wide = c + scale * (bound - c)
            if np.abs(X[1:-1, i] - wide).min() < 1e-4 * max(1.0, abs(wide)):
                out.append(f"{ax} {name} {_fmt(wide)} m")
    return out


def _friction_factor(pb: PostcontactProblem) -> float | None:
    """The smallest factor on the design friction (mu and mu') that makes the problem feasible, or None
    (bisection on feasibility alone, no objective; one Clarabel solver, its data updated in place)."""
    solver = ConicSolver()

    def feasible(f: float) -> bool:
        changed = replace(pb, mu=pb.mu * f, mu_torsion_m=pb.mu_torsion_m * f)
        return solve_conic(changed, solver=solver, feasibility=True).status == "solved"

    if not feasible(FRICTION_MAX_FACTOR):
        return None
    lo, hi = 1.0, FRICTION_MAX_FACTOR
    for _ in range(FRICTION_BISECTION_STEPS):
        mid = np.sqrt(lo * hi)
        lo, hi = (lo, mid) if feasible(mid) else (mid, hi)
    return hi


def diagnose(pb: PostcontactProblem) -> Diagnosis:
    """Explain a problem that solve_conic(pb) certified infeasible."""
    speed = float(np.linalg.norm(pb.xdot0[:3]))
    F = _force_limit_n(pb)
    head = (f"no motion of the {pb.mass_kg:g} kg object, arriving at {speed:.3g} m/s, reaches the goal in "
            f"{pb.horizon_s:g} s within the limits: force limits of {_fmt(F)} N per component (eq 22), "
            f"{_position_bound_text(pb)} (eq 23), friction mu {pb.mu:.3g} and mu' {pb.mu_torsion_m:.3g} m "
            "(design values). Certified: Clarabel proves the collocated problem primal infeasible.")
    details, numbers = [], {}
    force = solve_conic(pb, scale="force")
    numbers["force_limit_factor"] = force.scale
    if force.scale is not None:
        details.append(f"with these state limits, the force limits would have to be {force.scale:.3g}x as large "
                       f"(at least {_fmt(force.scale * F)} N per component)")
    else:
        details.append("raising the force limits alone cannot make it feasible")
    pos = solve_conic(pb, scale="position")
    numbers["position_limit_factor"] = pos.scale
    if pos.scale is not None and pos.z is not None:
        touched = _binding_position_bounds(pb, pos.z, pos.scale)
        where = f" ({', '.join(touched)})" if touched else ""
        details.append(f"with these force limits, the position limits would have to be {pos.scale:.3g}x as wide "
                       f"about the start: {_position_bound_text(pb, pos.scale)}{where}")
    else:
        details.append("widening the position limits alone cannot make it feasible: however wide they are, no "
                       f"motion within these forces and this friction reaches the goal in {pb.horizon_s:g} s")
    if np.isfinite(np.r_[pb.xdot_min[:3], pb.xdot_max[:3]]).any():
        rate = solve_conic(pb, scale="rate")
        numbers["rate_limit_factor"] = rate.scale
        details.append(f"with the other limits, the rate limits would have to be {rate.scale:.3g}x as wide"
                       if rate.scale is not None else "widening the rate limits alone cannot make it feasible")
    fr = _friction_factor(pb)
    numbers["friction_factor"] = fr
    if fr is not None:
        details.append(f"or a design friction of at least mu {pb.mu * fr:.3g} (now {pb.mu:.3g}: the scenario's mu "
                       "over postcontact.friction_margin)")
    else:
        details.append(f"more friction alone (up to {FRICTION_MAX_FACTOR:g}x) cannot make it feasible")
    if (aligned := aligned_contacts(pb)) is not None:
        offset = aligned[1]
        numbers["contact_misalignment_m"] = float(np.linalg.norm(offset))
        where = ", ".join(f"{_fmt(abs(d))} m along {AXES[i]}" for i, d in enumerate(offset) if abs(d) > 1e-9)
        at = ", ".join(f"{AXES[i]} {_fmt(v)} m" for i, v in enumerate(aligned[0].contacts[0].point_object_m)
                       if abs(offset[i]) > 1e-9)
        if solve_conic(aligned[0], feasibility=True).status == "solved":
            numbers["aligned_contacts_feasible"] = 1.0
            details.append(f"or contact points facing each other: the palms' points are {where} apart, so the squeeze "
                           "is a moment that friction must cancel; with both at their mean offset (" + at + " in "
                           "frame O; contact.left/right.point_m) it is feasible")
        else:
            numbers["aligned_contacts_feasible"] = 0.0
            details.append(f"aligning the contact points (now {where} apart) alone does not make it feasible")
    return Diagnosis(head, details, numbers)


def aligned_contacts(pb: PostcontactProblem) -> tuple[PostcontactProblem, Array] | None:
    """The problem with both contact points moved across the face to their mean tangential offset (the
    squeeze through them then makes no moment), and the offset right minus left (3,) in O; None when they
    already face each other."""
    left, right = pb.contacts
    normal = int(np.argmax(np.abs(left.n_in_O)))
    tangent = np.arange(3) != normal
    offset = np.where(tangent, right.point_object_m - left.point_object_m, 0.0)
    if np.abs(offset).max() < 1e-9:
        return None
    mean = (left.point_object_m + right.point_object_m) / 2
    moved = tuple(replace(c, point_object_m=np.where(tangent, mean, c.point_object_m)) for c in pb.contacts)
    return replace(pb, contacts=moved), offset


def precheck(pb: PostcontactProblem) -> Diagnosis | None:
    """Infeasibility that needs no solver: limits a soft finger cannot meet, a floor above the normal limit."""
    from capturecli.postcontact.grasp import soft_finger_limit_problems

    problems = []
    comp = ("f_x", "f_y", "f_z", "tau_x", "tau_y", "tau_z")
    for arm, c in zip(("left", "right"), pb.contacts, strict=True):
        lo, hi = pb.wrench_min_object, pb.wrench_max_object
        for j in soft_finger_limit_problems(c, lo, hi):
            problems.append(f"the {arm} palm (a soft finger on face {c.face}) applies no moment {comp[j]}, but "
                            f"postcontact.wrench_limits require {comp[j]} in [{lo[j]:g}, {hi[j]:g}]")
    for a, arm in enumerate(("left", "right")):
        if pb.u_max[a, 0] < pb.min_normal_force_n:
            problems.append(f"the {arm} palm's normal-force limit ({pb.u_max[a, 0]:g} N) is below "
                            f"postcontact.min_normal_force_n ({pb.min_normal_force_n:g} N)")
    if not problems:
        return None
    return Diagnosis("the limits contradict the soft-finger contact model: " + "; ".join(problems) + ".", [])
