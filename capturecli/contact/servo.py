"""The joint servos' inputs over one control period (how a UR5 is driven, robot/mjcf.py).

Each joint servo tracks a position set-point that moves at the commanded joint velocity over the control
period (the servo's activation, integrated by MuJoCo), torque-limited. The set-point leads the commanded
angle by (kv / kp) qdot_c + tau_ff / kp, which feeds the commanded velocity and the torques of the desired
palm wrenches (eq 12-13) forward: torque = kp (q_c - q) + kv (qdot_c - qdot) + tau_ff.
"""

from __future__ import annotations

import numpy as np

from capturecli.robot.scene import MjScene
from capturecli.spatial import Array


def servo_gains(scene: MjScene) -> tuple[Array, Array]:
    """(kp (N m/rad), kv (N m s/rad)) of the 12 joint servos, left then right."""
    m, act = scene.model, scene.robot_actuators
    return m.actuator_gainprm[act, 0].copy(), -m.actuator_biasprm[act, 2]


def servo_commands(q_c: Array, v_prev: Array, v: Array, tau_prev: Array, tau: Array, kp: Array, kv: Array,
                   period_s: float, n_sub: int) -> tuple[Array, Array, Array]:
    """The servo inputs over one control period, a first-order hold: (activation at its start, ctrl at the
    first physics step, ctrl increment per step).

    The velocity reference ramps from the previous command v_prev to v over the period, and the torque
    feedforward from tau_prev to tau, so the servo torque kp (act - q) - kv qdot never jumps (a staircase
    velocity command would kick the palms by kv dv at every control instant: ~10 N on the box while it is
    braked). The activation (set-point + (kv qdot_ref + tau_ff) / kp) still ends the period exactly at
    q_c + period v + (kv v + tau) / kp, the commanded angle the controller integrated."""
    dv = v - v_prev
    lead_rate = (kv * dv + (tau - tau_prev)) / (kp * period_s)
    act0 = q_c + (kv * v_prev + tau_prev) / kp
    return act0, v_prev + dv * (0.5 / n_sub) + 0.5 * dv + lead_rate, dv / n_sub


def servo_commands_held(q_c: Array, v: Array, tau: Array, kp: Array, kv: Array) -> tuple[Array, Array, Array]:
    """The servo inputs over one control period with the command held (a staircase, `controller.servo_command:
    hold`): (activation at its start, ctrl, zero increment). The activation moves at v and ends the period at
    the same q_c + period v + (kv v + tau) / kp as `servo_commands`; the torque jumps by kv dv + dtau at
    each control instant instead of ramping."""
    return q_c + (kv * v + tau) / kp, v.copy(), np.zeros_like(v)
