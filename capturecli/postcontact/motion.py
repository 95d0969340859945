"""The object's post-contact motion and the palms' contact forces at n instants, and its resampling.

Both methods (optimal, naive) produce `Motion`s; result.py turns them into the artifact's records.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicHermiteSpline, PPoly

from capturecli.postcontact.dynamics import acceleration
from capturecli.postcontact.grasp import grasp_matrix
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.spatial import Array


@dataclass(frozen=True)
class Motion:
    """tau_s (n,): time from the start of post-contact (s); x, xdot, xddot (n, 6): pose [p (m, P), roll,
    pitch, yaw] and its rates; u (n, 2, 4): contact forces [f_n, f_t1, f_t2, tau_n] of left, right palm."""

    tau_s: Array
    x: Array
    xdot: Array
    xddot: Array
    u: Array


def total_wrench_O(pb: PostcontactProblem, u: Array) -> Array:
    """The palms' total wrench at the centroid, in O (n, 6), from contact forces u (n, 2, 4)."""
    G = [grasp_matrix(c) for c in pb.contacts]
    return u[:, 0] @ G[0].T + u[:, 1] @ G[1].T


def accelerations(pb: PostcontactProblem, x: Array, xdot: Array, u: Array) -> Array:
    """xddot (n, 6) of eq 16 at each instant."""
    return acceleration(x, xdot, total_wrench_O(pb, u), pb.mass_kg, pb.inertia_object_kg_m2, pb.gravity_world_m_s2,
                        pb.wrench_ext_world)


def resample(pb: PostcontactProblem, knots: Motion, tau_s: Array) -> Motion:
    """The collocation's own interpolants at times tau_s: contact forces linear between knots; the state
    [x; xdot] the cubic Hermite of (state, derivative) at both knots for Hermite-Simpson, the quadratic of
    the trapezoid rule otherwise; xddot from eq 16 at the interpolated state and forces."""
    tk = knots.tau_s
    tau = np.clip(np.asarray(tau_s, float), tk[0], tk[-1])
    S, D = np.c_[knots.x, knots.xdot], np.c_[knots.xdot, knots.xddot]
    if pb.scheme == "hermite_simpson":
        state = CubicHermiteSpline(tk, S, D)(tau)
    else:  # the trapezoid rule's quadratic: slope D_k at the start of each interval, D_k+1 at its end
        h = np.diff(tk)[:, None]
        state = PPoly(np.stack([np.diff(D, axis=0) / (2 * h), D[:-1], S[:-1]]), tk)(tau)
    u = PPoly(np.stack([np.diff(knots.u, axis=0) / np.diff(tk)[:, None, None], knots.u[:-1]]), tk)(tau)
    x, xdot = state[:, :6], state[:, 6:]
    return Motion(tau, x, xdot, accelerations(pb, x, xdot, u), u)
