"""Two arms holding a moving box: their joint speeds, accelerations and torques (inverse dynamics).

Each palm holds the box at its contact placement T_O_palm; the box moves with (v, w) and (a, alpha) at its
centroid (world axes) and each palm applies the wrench [f; m] to it, about the palm origin (the contact point).
With J the palm's 6x6 Jacobian (its origin's velocity and its angular velocity, world axes) and r the palm
origin from the box centroid (W):

    qd = J^-1 [v + w x r; w]
    qdd = J^-1 ([a + alpha x r + w x (w x r); alpha] - Jdot qd)      (classical accelerations)
    tau = RNEA(q, qd, qdd) + J^T [f; m]

Sign: the box pushes back on the palm with -[f; m], and M qdd + h(q, qd) = tau + J^T (-[f; m]). pinocchio's RNEA
includes the rotor armature (as MuJoCo's joints do) and the gravity given. tests/robot/test_holding.py checks
tau against MuJoCo's mj_inverse with the wrenches applied, and against the lever-arm closed form at rest.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.robot.mjcf import ARMS
from capturecli.robot.model import DualArm
from capturecli.robot.redundancy import least_norm_joint_rates
from capturecli.spatial import Array, euler_rate_matrix, euler_rate_matrix_dot

if TYPE_CHECKING:
    from capturecli.artifacts.postcontact_trajectory import ObjectTrajectory


def _cross(a: Array, b: Array) -> Array:
    """a x b of two 3-vectors (np.cross costs 20 us a call; the check makes about 600)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


class BoxMotion(NamedTuple):
    """The box's velocity v (m/s), angular velocity w (rad/s), acceleration a (m/s^2) and angular acceleration
    alpha (rad/s^2) at its centroid, world axes: (3,) each at one instant, (n, 3) at n."""

    v: Array
    w: Array
    a: Array
    alpha: Array


def box_motion(traj: ObjectTrajectory, rows: Array) -> BoxMotion:
    """The desired box's motion at the trajectory's rows (Z-Y-X Euler rates through E(rpy) and its rate)."""
    rpy, rd, rdd = traj.x[rows, 3:6], traj.xdot[rows, 3:6], traj.xddot[rows, 3:6]
    E, Ed = euler_rate_matrix(rpy), euler_rate_matrix_dot(rpy, rd)
    w = np.einsum("nij,nj->ni", E, rd)
    alpha = np.einsum("nij,nj->ni", E, rdd) + np.einsum("nij,nj->ni", Ed, rd)
    return BoxMotion(traj.xdot[rows, :3], w, traj.xddot[rows, :3], alpha)


class JointMotion(NamedTuple):
    """Both arms' joint speeds qd (nq,) rad/s, accelerations qdd (nq,) rad/s^2 and torques tau (nq,) N m."""

    qd: Array
    qdd: Array
    tau: Array


class ArmDynamics:
    """Both arms carrying the box: pinocchio's model of the arms (arm_model's) with the given gravity (m/s^2, W)."""

    def __init__(self, arm_model: DualArm, gravity_m_s2: Array) -> None:
        self.arm_model = arm_model
        self.model = pin.Model(arm_model.model)
        self.model.gravity = pin.Motion(np.asarray(gravity_m_s2, dtype=float), np.zeros(3))
        self.data = self.model.createData()

    def holding(self, q_rad: Array, T_W_O: pin.SE3, T_O_palm: dict[str, pin.SE3], box: BoxMotion,
                wrench_O: dict[str, Array]) -> JointMotion:
        """The joints of both arms holding the box at T_W_O with their palms at T_O_palm (the posture q_rad (nq,)
        puts them there) while it moves with `box` (one instant) and each palm applies wrench_O[arm] = [f (N);
        m (N m)] to it, about the palm origin, in O (the module docstring has the formulas and the sign)."""
        am, model, data = self.arm_model, self.model, self.data
        v, w, a, alpha = box
        qd, qdd = np.zeros(am.nq), np.zeros(am.nq)
        r = {arm: T_W_O.rotation @ T_O_palm[arm].translation for arm in ARMS}
        pin.computeJointJacobians(model, data, q_rad)
        pin.updateFramePlacements(model, data)
        J = {arm: pin.getFrameJacobian(model, data, am.palm_frame[arm], pin.LOCAL_WORLD_ALIGNED)[:, am.q_slice[arm]]
             for arm in ARMS}
        for arm in ARMS:
            qd[am.q_slice[arm]] = least_norm_joint_rates(J[arm], np.r_[v + _cross(w, r[arm]), w])
        pin.forwardKinematics(model, data, q_rad, qd, np.zeros(am.nq))
        for arm in ARMS:
            ra = r[arm]
            bias = pin.getFrameClassicalAcceleration(model, data, am.palm_frame[arm], pin.LOCAL_WORLD_ALIGNED)
            wanted = np.r_[a + _cross(alpha, ra) + _cross(w, _cross(w, ra)), alpha]
            qdd[am.q_slice[arm]] = least_norm_joint_rates(J[arm], wanted - bias.vector)
        tau = pin.rnea(model, data, q_rad, qd, qdd).copy()
        R = T_W_O.rotation
        for arm in ARMS:
            f = wrench_O[arm]
            tau[am.q_slice[arm]] += J[arm].T @ np.r_[R @ f[:3], R @ f[3:]]
        return JointMotion(qd, qdd, tau)
