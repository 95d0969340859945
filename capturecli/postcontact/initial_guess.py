"""IPOPT's initial guess where no held optimum is available (the free orientation when the held problem has
none, the fallback when Clarabel ends without a verdict): the cubic through both ends of eq 19 (the start
with its velocity, the goal at its rate) in every pose coordinate, with the contact forces that motion
needs (inverse dynamics of eq 16 split between the palms by `allocate_wrench`). Measured when IPOPT solved
the held problem: 10-19 iterations from it, against 21-28 from the naive path or from rest.
"""

from __future__ import annotations

import numpy as np

from capturecli.postcontact.allocation import allocate_wrench
from capturecli.postcontact.dynamics import required_wrench
from capturecli.postcontact.hermite import boundary_hermite
from capturecli.postcontact.motion import Motion
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.spatial import Array


def boundary_cubic_motion(pb: PostcontactProblem, tau_s: Array) -> Motion:
    """The boundary-consistent cubic at times tau_s (s from the start of post-contact)."""
    tau = np.asarray(tau_s, float)
    x, xdot, xddot = boundary_hermite(tau, pb.horizon_s, pb.x0, pb.xdot0, pb.xf, pb.xdotf)
    w = required_wrench(x, xdot, xddot, pb.mass_kg, pb.inertia_object_kg_m2, pb.gravity_world_m_s2,
                        pb.wrench_ext_world)
    return Motion(tau, x, xdot, xddot, allocate_wrench(pb, w, tau))
