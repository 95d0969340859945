"""Computed-torque feedforward: the torques the arms' own inertia needs along the commanded motion.

The joint servos (contact/servo.py) track their set-points with torque = kp (q_c - q) + kv (qdot_c - qdot) +
tau_ff. With tau_ff the palm wrenches' torques alone (eq 12-13), a fast arm lags its command by the torque its own
inertia needs over kp: measured on the Fig 8 object at 1 m/s on two UR10s (docs/contact.md) the box ran up to
2.5 mm ahead of its trajectory while the arms braked it. Gravity is not included: the scene compensates the arms'
weight through their actuators (robot/scene.py).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from capturecli.spatial import Array


def inertia_torques(model: pin.Model, data: pin.Data, q_rad: Array, qd_rad_s: Array, qdd_rad_s2: Array) -> Array:
    """M(q) qddot + C(q, qdot) qdot (N m, per joint of `model`): the inverse dynamics of the arms without
    gravity (pinocchio's RNEA with and without the motion; the model's armature included)."""
    zero = np.zeros(model.nv)
    tau = pin.rnea(model, data, q_rad, qd_rad_s, qdd_rad_s2).copy()
    return tau - pin.rnea(model, data, q_rad, zero, zero)
