"""How the arm joints are driven over each physics step (scenario `simulation.joint_drive`,
`simulation.servo_stiffness_scale`).

- `servo` (default): the UR5-like joint servos of the robot description track the commanded motion
  (servo.py, ServoDrive), their stiffness kp times `servo_stiffness_scale` (the damping ratio kept). At
  scale 1 the arms holding the box have a 9 Hz first mode along the squeeze axis (docs/contact.md); the
  co-simulation scenario (scenarios/paper_va_5kg_cosim.yaml) runs them ten times as stiff.
- `imposed`: the joints' motion is imposed, as a MATLAB + ADAMS co-simulation does when ADAMS moves the joints
  by the motions MATLAB computes. Before every physics step the robot's joints are placed on the commanded motion,
  the way the platform is placed on env(t) (robot/scene.py, KinematicPlatform): at s seconds into a period

      q(t_k + s) = q_c,k + s qdot_c,k,        qdot(t_k + s) = qdot_c,k,

  the commanded angles linearly interpolated and the commanded velocity held (a zero-order hold of the plant
  inputs, Adams Controls' interpolation order zero). The controller integrates its commanded angles
  (q_c,k+1 = q_c,k + period qdot_c,k), so the positions are continuous and the velocity steps at the
  control instants. Nothing the box does moves the arms: each joint carries IMPOSED_ARMATURE_KG_M2 of
  armature, so within a step the contact solver sees immovable palms, and the palm-box contact is the only
  compliance between the arms and the box. The servos are kept on the imposed motion (activation = q,
  ctrl = qdot); `controller.servo_command` does not apply. For study: the contact-phase controller's force
  loops were designed against the servos' compliance and do not hold the box on rigid arms at a 10 ms
  period (docs/contact.md, "Fig 6 as the paper ran it").
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from typing import TYPE_CHECKING, NamedTuple

import mujoco
import numpy as np

from capturecli.robot.model import load_dual_arm
from capturecli.robot.scene import MjScene
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.contact.servo import ServoDrive
    from capturecli.scenario import Scenario

# Joint armature of imposed motion (kg m^2): with ~0.8 m from a shoulder to a palm, a 200 N palm force moves
# a joint by ~1e-10 rad within a 1 ms step (placed back at the next); the measured angles equal the
# commanded ones to 1e-9 rad at every control instant (tests/contact/test_joint_drive.py).
IMPOSED_ARMATURE_KG_M2 = 1e6

EditSpec = Callable[[mujoco.MjSpec], None]


class PeriodInputs(NamedTuple):
    """A control period's drive inputs, as logged (replay_physics applies them again), each (nq,), left
    then right. Servos: the activation at the period's start, ctrl at its first physics step and the
    increment per step. Imposed motion: the commanded angles at the start, the commanded velocity, zeros."""

    act0: Array
    ctrl0: Array
    dctrl: Array


def consecutive(index: Array) -> bool:
    """Whether the addresses `index` (int) follow each other: index[0], index[0] + 1, ..."""
    return bool(np.array_equal(index, index[0] + np.arange(index.size)))


def servo_views(scene: MjScene, data: mujoco.MjData) -> tuple[Array, Array]:
    """Views (act, ctrl) of `data` on the robot's nq joint servos, left then right (they must be consecutive
    actuators with consecutive activations)."""
    act, act_adr = scene.robot_actuators, scene.model.actuator_actadr[scene.robot_actuators]
    n = act.size
    if not (consecutive(act) and consecutive(act_adr)):
        raise RuntimeError(f"the robot's {n} servos must be consecutive actuators")  # pragma: no cover
    return data.act[act_adr[0]:act_adr[0] + n], data.ctrl[act[0]:act[0] + n]


def stiffer_servos(spec: mujoco.MjSpec, scale: float) -> None:
    """Every joint servo's kp times `scale` (an MjSpec edit; kv follows from the damping ratio at compile)."""
    for a in spec.actuators:
        if a.name.endswith("_servo"):
            a.gainprm[0] *= scale
            a.biasprm[1] *= scale


def heavy_joints(spec: mujoco.MjSpec, joint_names: Collection[str]) -> None:
    """Give every arm joint IMPOSED_ARMATURE_KG_M2 of armature (an MjSpec edit, before compiling: the contact
    softness MuJoCo derives at compile time then sees immovable palms). joint_names: the arms' joints
    (DualArm.joint_names)."""
    names = frozenset(joint_names)
    for j in spec.joints:
        if j.type == mujoco.mjtJoint.mjJNT_HINGE and j.name in names:
            j.armature = IMPOSED_ARMATURE_KG_M2


def drive_spec_edit(s: Scenario, edit_spec: EditSpec | None) -> EditSpec | None:
    """The scene edit a run needs: the drive's own (imposed motion: heavy_joints; servos: stiffer_servos
    unless their scale is 1), then the caller's."""
    sim = s.simulation
    imposed, scale = sim.joint_drive == "imposed", sim.servo_stiffness_scale
    if not imposed and scale == 1.0:
        return edit_spec
    arms = load_dual_arm(s.robot)
    joints = [n for names in arms.joint_names.values() for n in names]

    def edit(spec: mujoco.MjSpec) -> None:
        if imposed:
            heavy_joints(spec, joints)
        elif scale != 1.0:
            stiffer_servos(spec, scale)
        if edit_spec is not None:
            edit_spec(spec)
    return edit


class ImposedJointMotion:
    """The co-simulation's drive (module docstring): places the robot's nq joints on the commanded motion
    before every physics step of the period started last."""

    def __init__(self, scene: MjScene, data: mujoco.MjData, timestep_s: float, n_sub: int) -> None:
        qa, va = scene.robot_qpos, scene.robot_dof
        nq = qa.size
        if not (consecutive(qa) and consecutive(va)):
            raise RuntimeError(f"the robot's {nq} joints must be consecutive in qpos and qvel")  # pragma: no cover
        self._q, self._v = data.qpos[qa[0]:qa[0] + nq], data.qvel[va[0]:va[0] + nq]
        self._act, self._ctrl = servo_views(scene, data)
        self._s = np.arange(n_sub)[:, None] * timestep_s  # time into the period of each physics step
        self._rows = np.zeros((n_sub, nq))
        self._vel = np.zeros(nq)
        self._j = 0

    def reset(self, q_rad: Array, qd_rad_s: Array) -> None:
        """The drive at the run's start: the servos' set-points on q."""
        self._act[:] = q_rad

    def command(self, q_c: Array, qd_c: Array, tau_ff: Array, held: bool) -> PeriodInputs:
        """Start a period imposing q_c + s qd_c (tau_ff and held do not apply: the motion is imposed)."""
        inputs = PeriodInputs(np.array(q_c, dtype=float), np.array(qd_c, dtype=float), np.zeros(len(q_c)))
        self.start(inputs)
        return inputs

    def start(self, inputs: PeriodInputs) -> None:
        """Start a period from its inputs (as logged)."""
        self._rows = inputs.act0[None, :] + self._s * inputs.ctrl0[None, :]
        self._vel = inputs.ctrl0.copy()
        self._j = 0

    def before_step(self) -> None:
        """Place the joints where the motion is at this physics step (and the servos with them)."""
        q = self._rows[self._j]
        self._q[:] = q
        self._v[:] = self._vel
        self._act[:] = q
        self._ctrl[:] = self._vel
        self._j += 1


def joint_drive(s: Scenario, scene: MjScene, data: mujoco.MjData, n_sub: int) -> ServoDrive | ImposedJointMotion:
    """The drive scenario `s` asks for (`simulation.joint_drive`), bound to `data`."""
    from capturecli.contact.servo import ServoDrive

    if s.simulation.joint_drive == "imposed":
        return ImposedJointMotion(scene, data, s.simulation.timestep_s, n_sub)
    return ServoDrive(scene, data, s.controller.period_s, n_sub)
