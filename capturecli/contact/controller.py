"""One step of the dual-arm coordinated compliance controller: measured state in, joint set-points out.

Per control period: the master palm tracks its reference (eq 3); the relative force from both wrist sensors
(eq 10, fixed) drives the impedance (eq 14) whose offset moves the desired relative pose; the relative task
(eq 15 fixed) runs in the master's null space with the compensation term (eq 4-6); the commanded angles
are integrated. Both kinematic loops close on the COMMANDED joint angles (closing the relative one on the
measured angles winds the force up against the servos' compliance, math.md), and the servos' sag under the
planned loads is removed by feeding the desired palm wrenches forward as joint torques (eq 12-13: tau_ff);
docs/contact.md compares this with a master loop on the measured angles and without the feedforward.
While the load transfers, the master reference rises until the palms' measured net vertical force is the
desired one (load_transfer.py), so the platform lets go of the box before post-contact starts.
Arms with more joints than the two 6-D tasks need (Valkyrie: 7 + 7) spend the joint motion both tasks leave
free on joint-limit avoidance (nullspace.py: joint_limit_velocity, JOINT_LIMIT_GAIN_RAD2_S); two 6-joint arms
have none left, and their commands are those of the two tasks alone.
Joint vectors outside this module are [left (n_left), right (n_right)] (nq,); inside, [master (n_a), slave (n_b)].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.contact.box_motion import BoxState, master_reference, net_force_world_desired
from capturecli.contact.feedforward import inertia_torques
from capturecli.contact.impedance import (
    DiscreteImpedance,
    ImpedanceGains,
    commanded_relative_velocity,
    impedance_force_input,
    offset_relative_pose,
    relative_pose_error,
)
from capturecli.contact.load_transfer import E_UP_WORLD, LiftOffset, LoadTransferAdmittance, net_palm_force_world
from capturecli.contact.nullspace import coordinated_joint_velocities, joint_limit_velocity
from capturecli.contact.references import ReferenceTrack
from capturecli.contact.relative import relative_jacobian, relative_operational_force
from capturecli.robot.model import DualArm
from capturecli.scenario import Scenario
from capturecli.spatial import Array

_LOCAL = pin.ReferenceFrame.LOCAL
TASK_DIMENSIONS = 6 + 6  # the master palm's twist (eq 3) and the relative twist (eq 6)


class ControlOutput(NamedTuple):
    """What one step commands and what it saw (frames: a = master palm)."""

    q_cmd_rad: Array  # (nq,) commanded angles at the START of the period (left, right)
    qd_cmd_rad_s: Array  # (nq,) commanded joint velocity over the period
    F_r: Array  # (6,) measured relative force, frame a
    F_rd: Array  # (6,) desired relative force, frame a
    dx_r: Array  # (6,) impedance offset of the relative pose, frame a
    master_error: Array  # (6,) master palm pose error [m; rad], commanded angles, in the palm frame
    relative_error: Array  # (6,) relative pose error vs x_rd + dx_r, commanded angles, frame a
    # (nq,) feedforward joint torques, left, right: the desired palm wrenches' (eq 12-13), with
    # controller.inertia_feedforward also the arms' own inverse dynamics (contact/feedforward.py)
    tau_ff_nm: Array
    lift_offset_m: float  # the load-transfer offset of the master reference along world z (load_transfer.py)


def impedance_gains(s: Scenario) -> ImpedanceGains:
    imp = s.controller.impedance
    return ImpedanceGains(np.asarray(imp.mass), np.asarray(imp.damping), np.asarray(imp.stiffness),
                          np.asarray(imp.force_controlled, dtype=bool))


def master_pose_error(R_W_a: Array, p_W_a: Array, R_W_d: Array, p_W_d: Array) -> Array:
    """[R_a^T (p_d - p_a); log3(R_a^T R_d)] (6,): the desired pose seen from the palm (its local frame)."""
    return np.concatenate([R_W_a.T @ (p_W_d - p_W_a), pin.log3(R_W_a.T @ R_W_d)])


class CoordinatedController:
    """The contact- and post-contact-phase controller; holds the commanded angles and the impedance state."""

    def __init__(self, s: Scenario, arm_model: DualArm, refs: ReferenceTrack, q_cmd0_rad: Array) -> None:
        c = s.controller
        self.arm_model = arm_model
        self.refs = refs
        self.dt = c.period_s
        self.master, self.slave = s.robot.master, s.robot.slave
        sl_a, sl_b = arm_model.q_slice[self.master], arm_model.q_slice[self.slave]
        nq = arm_model.nq
        self.order = np.r_[np.arange(nq)[sl_a], np.arange(nq)[sl_b]]  # master-slave index -> left-right index
        self.n_a = sl_a.stop - sl_a.start  # the master's joints (the first n_a of the master-slave order)
        self.frame_a, self.frame_b = arm_model.palm_frame[self.master], arm_model.palm_frame[self.slave]
        self.sl_a, self.sl_b = sl_a, sl_b
        self.k_master = np.asarray(c.tracking_gain_1_s)
        self.k_relative = np.asarray(c.relative_gain_1_s)
        self.eps, self.lambda_max, self.threshold = c.singular_value_threshold, c.damping_max, c.projector_threshold
        self.compensate = c.null_space_compensation
        self.impedance = DiscreteImpedance(impedance_gains(s), self.dt)
        self.lift = (LoadTransferAdmittance(c.load_transfer_mass_kg, c.load_transfer_damping_n_s_m, self.dt,
                                            refs.load_transfer) if c.load_transfer_force_feedback else None)
        lim = arm_model.limits
        self.q_min = lim.position_min_rad
        self.q_max = lim.position_max_rad
        self.qd_max = lim.velocity_max_rad_s
        # the secondary task, where the two tasks leave joint motion free (the dual UR5's 6 + 6 joints: none)
        self.avoid_limits = nq > TASK_DIMENSIONS
        self._q_min_ms, self._q_max_ms = self.q_min[self.order], self.q_max[self.order]
        self.q_cmd = np.array(q_cmd0_rad, dtype=float)
        self.inertia_feedforward = c.inertia_feedforward
        self._qd_prev: Array | None = None  # the previous period's commanded rates (the feedforward's qddot)
        self._data_cmd = arm_model.new_data()
        self._data_meas = arm_model.new_data()

    def step(self, k: int, q_measured_rad: Array, W_master: Array, W_slave: Array, box: BoxState) -> ControlOutput:
        """Control step at reference instant k: measured joint angles (nq,), each palm's measured wrench on
        the box (6,: about its palm origin, in its palm frame) and the box motion the master rides on (the
        prediction or estimate during contact, the desired trajectory after) in; the commanded motion over the
        period out."""
        r, model = self.refs, self.arm_model.model
        ref = master_reference(r, k, box)
        # Commanded angles: Jacobians and the relative pose the kinematic loop closes on.
        dc = self._data_cmd
        pin.computeJointJacobians(model, dc, self.q_cmd)
        pin.updateFramePlacements(model, dc)
        J_a = pin.getFrameJacobian(model, dc, self.frame_a, _LOCAL)[:, self.sl_a]
        J_b = pin.getFrameJacobian(model, dc, self.frame_b, _LOCAL)[:, self.sl_b]
        Ta_c, Tb_c = dc.oMf[self.frame_a], dc.oMf[self.frame_b]
        Ra_c = Ta_c.rotation
        R_ab_c = Ra_c.T @ Tb_c.rotation
        p_ab_c = Ra_c.T @ (Tb_c.translation - Ta_c.translation)
        # Measured angles: the geometry of the measured wrenches.
        dm = self._data_meas
        pin.framesForwardKinematics(model, dm, q_measured_rad)
        Ta_m, Tb_m = dm.oMf[self.frame_a], dm.oMf[self.frame_b]
        Ra_m = Ta_m.rotation
        # Load transfer: the master reference rises until the palms carry the box's weight (load_transfer.py).
        if self.lift is None:
            lift = LiftOffset(0.0, 0.0)
        elif self.lift.active[k]:
            f_up = E_UP_WORLD @ net_palm_force_world(Ra_m, W_master, Tb_m.rotation, W_slave)
            lift = self.lift.step(k, float(E_UP_WORLD @ net_force_world_desired(r, k, box.R_world)), float(f_up))
        else:  # outside the load transfer the offset is held (the force error is not used)
            lift = self.lift.step(k, 0.0, 0.0)
        R_Wd = ref.R_world
        e_a = master_pose_error(Ra_c, Ta_c.translation, R_Wd, ref.p_world_m + lift.dz_m * E_UP_WORLD)
        R_ad = Ra_c.T @ R_Wd
        tw = ref.twist_local
        v_d = tw[:3] + lift.rate_m_s * (R_Wd.T @ E_UP_WORLD) if lift.rate_m_s else tw[:3]  # desired palm frame
        xdot_ad = np.concatenate([R_ad @ v_d, R_ad @ tw[3:]]) + self.k_master * e_a  # eq 3's task
        F_r = relative_operational_force(W_master, W_slave, Ra_m.T @ Tb_m.rotation,
                                         Ra_m.T @ (Tb_m.translation - Ta_m.translation))
        # Impedance (eq 14): offset now, and its mean rate over the coming period.
        F_rd = r.F_rd[k]
        dx_now = self.impedance.dx.copy()
        dx_next, _ = self.impedance.step(impedance_force_input(F_r, F_rd))
        R_t, p_t = offset_relative_pose(r.R_ab[k], r.p_ab_m[k], dx_now)
        e_r = relative_pose_error(R_t, p_t, R_ab_c, p_ab_c)
        xdot_rc = commanded_relative_velocity(r.xdot_rd[k], (dx_next - dx_now) / self.dt, self.k_relative, e_r)
        # Eq 3-6 with the compensation term.
        J_r = relative_jacobian(J_a, J_b, R_ab_c, p_ab_c)
        Jbar_a = np.zeros((6, self.order.size))
        Jbar_a[:, :self.n_a] = J_a
        wish = joint_limit_velocity(self.q_cmd[self.order], self._q_min_ms, self._q_max_ms) \
            if self.avoid_limits else None
        qd_ms = coordinated_joint_velocities(Jbar_a, J_r, xdot_ad, xdot_rc, eps=self.eps,
                                             lambda_max=self.lambda_max, threshold=self.threshold,
                                             compensate=self.compensate, qdot_wish=wish).qdot
        qd = np.empty(self.order.size)
        qd[self.order] = qd_ms
        over = float((np.abs(qd) / self.qd_max).max())
        if over > 1.0:  # keep the direction, respect the joint speed limits
            qd /= over
        tau_ff = np.empty(self.order.size)
        tau_ff[self.order[:self.n_a]] = J_a.T @ r.W_master_d[k]  # eq 12 (the contact phase: J_r^T F_rd)
        tau_ff[self.order[self.n_a:]] = J_b.T @ r.W_slave_d[k]
        q_start = self.q_cmd.copy()
        self.q_cmd = np.clip(q_start + self.dt * qd, self.q_min, self.q_max)
        if self.inertia_feedforward:  # the arms' own inertia along the commanded motion (contact/feedforward.py)
            qd_cmd = (self.q_cmd - q_start) / self.dt
            qdd = np.zeros_like(qd_cmd) if self._qd_prev is None else (qd_cmd - self._qd_prev) / self.dt
            tau_ff += inertia_torques(model, self._data_cmd, q_start, qd_cmd, qdd)
            self._qd_prev = qd_cmd
        return ControlOutput(q_start, (self.q_cmd - q_start) / self.dt, F_r, F_rd, dx_now, e_a, e_r, tau_ff,
                             lift.dz_m)
