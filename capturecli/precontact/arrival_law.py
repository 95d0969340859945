"""The moving arrival's time law (issue 11): one quintic Hermite segment from rest to a joint velocity.

From (q_a, t_a) at rest to (q_b, t_b) with joint velocity qd_b, zero acceleration at both ends:

    q(tau) = q_a + b(tau) dq + h(tau) w,   dq = q_b - q_a,  w = qd_b (t_b - t_a),  tau = (t - t_a) / (t_b - t_a)
    b(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5   (the rest-to-rest blend of timing.py)
    h(tau) = -4 tau^3 + 7 tau^4 - 3 tau^5    (h(0) = h(1) = 0, h'(1) = 1, h'(0) = h''(0) = h''(1) = 0)

so q(1) = q_b, qd(1) = qd_b and the segment joins a rest-to-rest plan twice continuously differentiably at t_a.
It leaves the straight joint-space segment, so the motion checks bound a joint's travel over [tau_0, tau_1] by
|dq| (b(tau_1) - b(tau_0)) + |w| (H(tau_1) - H(tau_0)) <= (|dq| + |w|) (P(tau_1) - P(tau_0)), P = b + H, where
H(tau) = int_0^tau |h'| (h' <= 0 on [0, 2/3], >= 0 after): `bound_progress`. Its peak joint speeds and
accelerations are exact: each is a polynomial in tau whose extrema are the roots of its derivative (a
quadratic) or the ends (`peak_rates`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from capturecli.interpolation import quintic_blend as _b
from capturecli.interpolation import quintic_blend_rates as _b_rates
from capturecli.precontact.timing import JointSamples, RestToRestTrajectory
from capturecli.spatial import Array

_H_TWO_THIRDS = -48.0 / 243.0  # h(2/3), h's minimum on [0, 1]


def hermite_end_velocity(tau: Array) -> Array:
    """h(tau) = -4 tau^3 + 7 tau^4 - 3 tau^5 on tau in [0, 1] (clipped): the end-velocity basis."""
    u = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    return u**3 * (-4.0 + u * (7.0 - 3.0 * u))


def _h_rates(u: Array) -> tuple[Array, Array]:
    return u * u * (-12.0 + u * (28.0 - 15.0 * u)), u * (-24.0 + u * (84.0 - 60.0 * u))


def cumulative_abs_h_rate(tau: Array) -> Array:
    """H(tau) = int_0^tau |h'(u)| du (monotone, H(1) = -2 h(2/3) = 96/243)."""
    u = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    h = hermite_end_velocity(u)
    return np.where(u <= 2.0 / 3.0, -h, h - 2.0 * _H_TWO_THIRDS)


def _unit_roots(a: Array, b: Array, c: Array) -> Array:
    """Real roots in [0, 1] of a u^2 + b u + c per row (n, 2), NaN where there is none."""
    a, b, c = (np.asarray(x, dtype=float) for x in (a, b, c))
    out = np.full((a.size, 2), np.nan)
    quad = np.abs(a) > 1e-12 * (np.abs(b) + np.abs(c) + 1e-300)
    disc = b * b - 4.0 * a * c
    ok = quad & (disc >= 0.0)
    sq = np.sqrt(np.where(ok, disc, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        out[ok, 0] = ((-b - sq) / (2.0 * a))[ok]
        out[ok, 1] = ((-b + sq) / (2.0 * a))[ok]
        lin = ~quad & (np.abs(b) > 0.0)
        out[lin, 0] = (-c / b)[lin]
    out[(out < 0.0) | (out > 1.0)] = np.nan
    return out


class ArrivalSegment(NamedTuple):
    """The segment of the module docstring: from q_a_rad (nq,) at rest at t_a_s to q_b_rad at t_b_s, moving at
    qd_b_rad_s (nq,) there."""

    t_a_s: float
    q_a_rad: Array
    t_b_s: float
    q_b_rad: Array
    qd_b_rad_s: Array

    @property
    def dt_s(self) -> float:
        return self.t_b_s - self.t_a_s

    @property
    def w_rad(self) -> Array:
        return self.qd_b_rad_s * self.dt_s

    def positions(self, tau: Array) -> Array:
        """q (n, nq) at fractions tau (n,) of the segment."""
        u = np.asarray(tau, dtype=float)
        return self.q_a_rad + np.multiply.outer(_b(u), self.q_b_rad - self.q_a_rad) + np.multiply.outer(
            hermite_end_velocity(u), self.w_rad)

    def bound_progress(self, tau: Array) -> Array:
        """P(tau) = b(tau) + H(tau): each joint travels at most (|dq| + |w|) (P(tau_1) - P(tau_0)) in between."""
        u = np.asarray(tau, dtype=float)
        return _b(u) + cumulative_abs_h_rate(u)

    @property
    def travel_rad(self) -> Array:
        """|dq| + |w| (nq,): the joints' travel bound per unit of bound_progress."""
        return np.abs(self.q_b_rad - self.q_a_rad) + np.abs(self.w_rad)

    def sample(self, t_s: Array) -> JointSamples:
        """Positions, velocities and accelerations at t_s inside [t_a, t_b]."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        u = np.clip((t - self.t_a_s) / self.dt_s, 0.0, 1.0)
        dq, w, dt = self.q_b_rad - self.q_a_rad, self.w_rad, self.dt_s
        db, ddb = _b_rates(u)
        dh, ddh = _h_rates(u)
        return JointSamples(t, self.positions(u), (np.multiply.outer(db, dq) + np.multiply.outer(dh, w)) / dt,
                            (np.multiply.outer(ddb, dq) + np.multiply.outer(ddh, w)) / dt**2)

    def peak_rates(self) -> tuple[Array, Array]:
        """The exact peak |qd| (nq,) rad/s and |qdd| (nq,) rad/s^2 over the segment, per joint."""
        dq, w, dt = self.q_b_rad - self.q_a_rad, self.w_rad, self.dt_s
        # qd dt = b' dq + h' w; its extrema: qdd = 0, i.e. u [(60 dq - 24 w) + (84 w - 180 dq) u + (120 dq - 60 w) u^2].
        speed_u = _unit_roots(120.0 * dq - 60.0 * w, 84.0 * w - 180.0 * dq, 60.0 * dq - 24.0 * w)
        # qdd dt^2 = b'' dq + h'' w; its extrema: b''' dq + h''' w = 0,
        # (60 - 360 u + 360 u^2) dq + (-24 + 168 u - 180 u^2) w = 0.
        acc_u = _unit_roots(360.0 * dq - 180.0 * w, 168.0 * w - 360.0 * dq, 60.0 * dq - 24.0 * w)
        ends = np.tile([0.0, 1.0], (dq.size, 1))
        us = np.nan_to_num(np.hstack([speed_u, ends]), nan=0.0)
        ua = np.nan_to_num(np.hstack([acc_u, ends]), nan=0.0)
        db, _ = _b_rates(us)
        dh, _ = _h_rates(us)
        _, ddb = _b_rates(ua)
        _, ddh = _h_rates(ua)
        qd = np.abs(db * dq[:, None] + dh * w[:, None]).max(axis=1) / dt
        qdd = np.abs(ddb * dq[:, None] + ddh * w[:, None]).max(axis=1) / dt**2
        return qd, qdd

    def usage(self, v_max_rad_s: Array, a_max_rad_s2: Array) -> float:
        """The largest fraction of a joint's speed or acceleration limit the segment uses (<= 1: within)."""
        qd, qdd = self.peak_rates()
        return float(max(np.max(qd / v_max_rad_s), np.max(qdd / a_max_rad_s2)))


class ArrivingTrajectory(NamedTuple):
    """A rest-to-rest plan to the arrival segment's start, then the segment: t_s (m,), q_rad (m, nq) are all
    the waypoints (the last at T)."""

    plan: RestToRestTrajectory
    arrival: ArrivalSegment

    @property
    def t_s(self) -> Array:
        return np.r_[self.plan.t_s, self.arrival.t_b_s]

    @property
    def q_rad(self) -> Array:
        return np.vstack([self.plan.q_rad, self.arrival.q_b_rad])

    def sample(self, t_s: Array) -> JointSamples:
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        before = t <= self.arrival.t_a_s
        a, b = self.plan.sample(t[before]), self.arrival.sample(t[~before])
        out = [np.empty((t.size, self.arrival.q_a_rad.size)) for _ in range(3)]
        for x, y, o in zip(a[1:], b[1:], out, strict=True):
            o[before], o[~before] = x, y
        return JointSamples(t, *out)

    def within_limits(self, v_max_rad_s: Array, a_max_rad_s2: Array) -> bool:
        return self.plan.within_limits(v_max_rad_s, a_max_rad_s2) and self.arrival.usage(
            v_max_rad_s, a_max_rad_s2) <= 1.0
