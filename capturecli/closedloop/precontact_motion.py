"""The pre-contact motion the arms follow in a closed-loop run: the plan, re-planned tails, smooth corrections.

A correction (t0, t1, dq) adds b((t - t0) / (t1 - t0)) dq to the commanded joint angles, b the fifth-order
blend (zero rate and acceleration at both ends), so every correction leaves the motion twice continuously
differentiable, starts where the arms are and moves the final posture by dq.

A re-planned tail (closedloop/replan.py) replaces everything from its start t0 on: a rest-to-rest trajectory
planned from where the motion is at t0, plus a fade that carries the motion's velocity and acceleration at
t0 and vanishes (with its rates) by t0 + fade_s:
    fade(t) = qd0 D f1(tau) + qdd0 D^2 f2(tau),  tau = (t - t0) / D,
    f1 = (1 - tau)^3 (tau + 3 tau^2),  f2 = (1 - tau)^3 tau^2 / 2,
the quintics with f(0) = 0, f'(0) = 1 (f1) or f''(0) = 1 (f2) and zero value, slope and curvature at tau = 1:
the commanded motion stays twice continuously differentiable through a re-plan. Corrections made before a
tail's start do not act after it (the tail starts from the corrected motion). Rates are analytic.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.polynomial import Polynomial

from capturecli.artifacts.precontact_plan import PrecontactPlan
from capturecli.interpolation import quintic_blend, quintic_blend_rates
from capturecli.precontact.timing import RestToRestTrajectory
from capturecli.spatial import Array

_ONE_MINUS_CUBED = Polynomial([1.0, -1.0]) ** 3
FADE_VELOCITY = _ONE_MINUS_CUBED * Polynomial([0.0, 1.0, 3.0])  # f1 of the module docstring
FADE_ACCELERATION = _ONE_MINUS_CUBED * Polynomial([0.0, 0.0, 0.5])  # f2


class Correction(NamedTuple):
    """An offset of the joint angles (nq,) rad blended in from t0_s to t1_s."""

    t0_s: float
    t1_s: float
    dq_rad: Array


class Tail(NamedTuple):
    """The motion from t0_s on: `trajectory` (starting at rest at t0_s) plus the fade of the velocity qd0
    (rad/s) and acceleration qdd0 (rad/s^2) the motion had at t0_s, over fade_s."""

    t0_s: float
    trajectory: RestToRestTrajectory
    qd0_rad_s: Array
    qdd0_rad_s2: Array
    fade_s: float


class JointCommand(NamedTuple):
    q_rad: Array
    qd_rad_s: Array
    qdd_rad_s2: Array


def fade(tail: Tail, t_s: Array) -> JointCommand:
    """The fade term of `tail` and its rates at times t_s (n,) (zero outside [t0, t0 + fade_s])."""
    D = tail.fade_s
    tau = np.clip((np.asarray(t_s, dtype=float) - tail.t0_s) / D, 0.0, 1.0)
    out = []
    for order in range(3):
        f1, f2 = FADE_VELOCITY.deriv(order) if order else FADE_VELOCITY, \
            FADE_ACCELERATION.deriv(order) if order else FADE_ACCELERATION
        scale = D ** (1 - order)
        out.append(np.outer(f1(tau) * scale, tail.qd0_rad_s) + np.outer(f2(tau) * scale * D, tail.qdd0_rad_s2))
    return JointCommand(*out)


class PrecontactMotion:
    """The plan's samples (on the control grid), then re-planned tails, plus corrections."""

    def __init__(self, plan: PrecontactPlan) -> None:
        self.plan = plan
        self.corrections: list[Correction] = []
        self.tails: list[Tail] = []

    def _tail_index(self, t: Array) -> Array:
        """For each time, the index of the tail in force (-1: the plan)."""
        starts = np.array([tl.t0_s for tl in self.tails])
        return np.searchsorted(starts, t + 1e-12, side="right") - 1 if starts.size else np.full(t.shape, -1)

    def offset(self, t_s: Array) -> JointCommand:
        """The corrections' sum and its rates at times t_s (n,) (those in force at each time)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        q, qd, qdd = (np.zeros((t.size, self.plan.q_rad.shape[1])) for _ in range(3))
        active = self._tail_index(t)
        starts = np.array([-np.inf] + [tl.t0_s for tl in self.tails])[active + 1]
        for c in self.corrections:
            on = (c.t0_s >= starts - 1e-12)[:, None]
            d = c.t1_s - c.t0_s
            x = (t - c.t0_s) / d
            db, ddb = quintic_blend_rates(x)
            q += on * np.outer(quintic_blend(x), c.dq_rad)
            qd += on * np.outer(db / d, c.dq_rad)
            qdd += on * np.outer(ddb / (d * d), c.dq_rad)
        return JointCommand(q, qd, qdd)

    def base(self, t_s: Array, rows: Array | None = None) -> JointCommand:
        """The plan, or the tail in force, at times t_s (n,) (plan rows `rows` if given: its samples): the plan's
        samples joined linearly between control instants (off its quintic by less than a dt^2 / 8)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        p = self.plan
        arrays = (p.q_rad, p.qd_rad_s, p.qdd_rad_s2)
        out = [a[rows].copy() for a in arrays] if rows is not None else [
            np.column_stack([np.interp(t, p.t_s, a[:, j]) for j in range(a.shape[1])]) for a in arrays]
        active = self._tail_index(t)
        for i, tail in enumerate(self.tails):
            sel = active == i
            if sel.any():
                smp, fd = tail.trajectory.sample(t[sel]), fade(tail, t[sel])
                out[0][sel] = smp.q_rad + fd.q_rad
                out[1][sel] = smp.qd_rad_s + fd.qd_rad_s
                out[2][sel] = smp.qdd_rad_s2 + fd.qdd_rad_s2
        return JointCommand(*out)

    def sample(self, t_s: Array, rows: Array | None = None) -> JointCommand:
        """The commanded motion at times t_s (n,) (plan rows `rows` if given)."""
        b, off = self.base(t_s, rows), self.offset(t_s)
        return JointCommand(b.q_rad + off.q_rad, b.qd_rad_s + off.qd_rad_s, b.qdd_rad_s2 + off.qdd_rad_s2)

    def at(self, rows: Array) -> JointCommand:
        """The commanded motion at plan rows `rows`."""
        return self.sample(self.plan.t_s[rows], rows)

    @property
    def final_posture_rad(self) -> Array:
        """Where the motion ends (nq,)."""
        return self.at(np.array([self.plan.t_s.size - 1])).q_rad[0]
