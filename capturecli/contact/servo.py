"""The joint servos' inputs over one control period (how a UR5 is driven, robot/mjcf.py; a robot file's servos alike).

Each joint servo tracks a position set-point that moves at the commanded joint velocity over the control
period (the servo's activation, integrated by MuJoCo), torque-limited. The set-point leads the commanded
angle by (kv / kp) qdot_c + tau_ff / kp, which feeds the commanded velocity and the torques of the desired
palm wrenches (eq 12-13) forward: torque = kp (q_c - q) + kv (qdot_c - qdot) + tau_ff.
"""

from __future__ import annotations

import mujoco
import numpy as np

from capturecli.contact.joint_drive import PeriodInputs, servo_views
from capturecli.robot.scene import MjScene
from capturecli.spatial import Array


def servo_gains(scene: MjScene) -> tuple[Array, Array]:
    """(kp (N m/rad), kv (N m s/rad)) of the robot's nq joint servos, left then right."""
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


class ServoDrive:
    """The UR5-like drive (`simulation.joint_drive: servo`): each period's command reaches the joint servos
    ramped (servo_commands) or held (servo_commands_held); ctrl moves by its increment at every physics step."""

    def __init__(self, scene: MjScene, data: mujoco.MjData, period_s: float, n_sub: int) -> None:
        self._act, self._ctrl = servo_views(scene, data)
        nq = self._act.size
        self.kp, self.kv = servo_gains(scene)
        self.period_s, self.n_sub = period_s, n_sub
        self._v_prev, self._tau_prev = np.zeros(nq), np.zeros(nq)
        self._c, self._dc = np.zeros(nq), np.zeros(nq)

    def reset(self, q_rad: Array, qd_rad_s: Array) -> None:
        """The drive at the run's start: set-points on q, the previous command qd without torque."""
        self._act[:] = q_rad
        self._v_prev, self._tau_prev = np.array(qd_rad_s, dtype=float), np.zeros(len(qd_rad_s))

    def command(self, q_c: Array, qd_c: Array, tau_ff: Array, held: bool) -> PeriodInputs:
        """Start a period commanding q_c, qd_c and the torque feedforward tau_ff (held or ramped)."""
        if held:
            inputs = PeriodInputs(*servo_commands_held(q_c, qd_c, tau_ff, self.kp, self.kv))
        else:
            inputs = PeriodInputs(*servo_commands(q_c, self._v_prev, qd_c, self._tau_prev, tau_ff, self.kp, self.kv,
                                                  self.period_s, self.n_sub))
        self._v_prev, self._tau_prev = qd_c, tau_ff
        self.start(inputs)
        return inputs

    def start(self, inputs: PeriodInputs) -> None:
        """Start a period from its inputs (as logged)."""
        self._act[:] = inputs.act0
        self._c, self._dc = inputs.ctrl0.copy(), inputs.dctrl

    def before_step(self) -> None:
        self._ctrl[:] = self._c
        self._c += self._dc
