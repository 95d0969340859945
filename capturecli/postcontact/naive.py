"""The paper's naive baseline (section V-A): interpolate the pose from start to goal, ignoring the object's
initial velocity, and take the wrenches it needs by inverse dynamics.

The path is the fifth-order blend x0 + (xf - x0) b(tau / T) (capturecli.interpolation.quintic_blend), at
rest at both ends. The object arrives with the rate xdot0, so the palms must first remove that momentum:
the path is discontinuous in velocity at the start, an impulse m v0 (0.2 N s for 5 kg at 0.04 m/s). It is
applied over the first control period (a controller at that period cannot act faster), so its force, and
the naive method's peak, depend on that period (the paper's 144 N came from its simulator's step).
The total wrench is split between the palms by `allocate_wrench` (cones and floor held, force limits not:
the summary lists where they are exceeded).
"""

from __future__ import annotations

import numpy as np

from capturecli.interpolation import quintic_blend, quintic_blend_rates
from capturecli.postcontact.allocation import allocate_wrench
from capturecli.postcontact.dynamics import required_wrench
from capturecli.postcontact.motion import Motion
from capturecli.postcontact.problem import PostcontactProblem
from capturecli.spatial import Array


def naive_path(pb: PostcontactProblem, tau_s: Array) -> tuple[Array, Array, Array]:
    """(x, xdot, xddot) (n, 6) of the quintic rest-to-rest blend from x0 to xf over the horizon."""
    T = pb.horizon_s
    s = np.clip(np.asarray(tau_s, float) / T, 0.0, 1.0)[:, None]
    d = pb.xf - pb.x0
    b1, b2 = quintic_blend_rates(s)
    return pb.x0 + d * quintic_blend(s), d * b1 / T, d * b2 / T**2


def naive_motion(pb: PostcontactProblem, tau_s: Array, impulse_duration_s: float | None) -> Motion:
    """The naive path at tau_s with the contact forces it needs; instants in [0, impulse_duration_s) also
    carry the impulse that stops the object's initial rate (None: no impulse, the path alone)."""
    tau = np.asarray(tau_s, float)
    x, xdot, xddot = naive_path(pb, tau)
    a = xddot.copy()
    if impulse_duration_s is not None:
        a[tau < impulse_duration_s - 1e-12] -= pb.xdot0 / impulse_duration_s
    w = required_wrench(x, xdot, a, pb.mass_kg, pb.inertia_object_kg_m2, pb.gravity_world_m_s2, pb.wrench_ext_world)
    return Motion(tau, x, xdot, xddot, allocate_wrench(pb, w, tau))


def impulse_n_s(pb: PostcontactProblem) -> float:
    """|m v0|: the linear impulse (N s) the naive path needs at the start."""
    return float(pb.mass_kg * np.linalg.norm(pb.xdot0[:3]))
