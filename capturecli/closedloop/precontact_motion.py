"""The pre-contact motion the arms follow in a closed-loop run: the plan plus smooth corrections.

A correction (t0, t1, dq) adds b((t - t0) / (t1 - t0)) dq to the commanded joint angles, b the fifth-order
blend (zero rate and acceleration at both ends), so every correction leaves the motion twice continuously
differentiable, starts where the arms are and moves the final posture by dq. Rates are analytic.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from capturecli.artifacts.precontact_plan import PrecontactPlan
from capturecli.interpolation import quintic_blend, quintic_blend_rates
from capturecli.spatial import Array


class Correction(NamedTuple):
    """An offset of the joint angles (12,) rad blended in from t0_s to t1_s."""

    t0_s: float
    t1_s: float
    dq_rad: Array


class JointCommand(NamedTuple):
    q_rad: Array
    qd_rad_s: Array
    qdd_rad_s2: Array


class PrecontactMotion:
    """The plan's samples (on the control grid) plus corrections."""

    def __init__(self, plan: PrecontactPlan) -> None:
        self.plan = plan
        self.corrections: list[Correction] = []

    def offset(self, t_s: Array) -> JointCommand:
        """The corrections' sum and its rates at times t_s (n,)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        q, qd, qdd = (np.zeros((t.size, self.plan.q_rad.shape[1])) for _ in range(3))
        for c in self.corrections:
            d = c.t1_s - c.t0_s
            x = (t - c.t0_s) / d
            db, ddb = quintic_blend_rates(x)
            q += np.outer(quintic_blend(x), c.dq_rad)
            qd += np.outer(db / d, c.dq_rad)
            qdd += np.outer(ddb / (d * d), c.dq_rad)
        return JointCommand(q, qd, qdd)

    def at(self, rows: Array) -> JointCommand:
        """The commanded motion at plan rows `rows` (the plan's samples plus the corrections)."""
        p = self.plan
        off = self.offset(p.t_s[rows])
        return JointCommand(p.q_rad[rows] + off.q_rad, p.qd_rad_s[rows] + off.qd_rad_s,
                            p.qdd_rad_s2[rows] + off.qdd_rad_s2)

    @property
    def final_posture_rad(self) -> Array:
        """Where the motion ends (12,)."""
        return self.plan.q_rad[-1] + sum((c.dq_rad for c in self.corrections), np.zeros(self.plan.q_rad.shape[1]))
