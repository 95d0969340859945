"""The MuJoCo scene: the robot description plus the scenario's object, platform, obstacles and floor.

Bodies added to the robot MJCF (via MjSpec):
- `object`: the box, a free body (mass and inertia from the scenario), frame O at its centroid;
- `platform`: a free body whose pose and velocity are prescribed from env(t) (see `set_env`), so contact
  with the box sees the platform's true velocity (a mocap body would look static to the solver);
- `obstacle_{name}`: mocap bodies placed at env(t);
- `floor`: a plane at z = 0 that only the object (if dropped) and the robot touch.

Physics (tuned by the contact stage, docs/contact.md): elliptic cones, impratio 100, Newton, implicitfast,
soft-finger palm contacts (condim 4, torsional friction mu'); the arms' weight compensated through their
actuators; gravity as the scenario says (off for gravity-free cases). Touch sensors `{arm}_palm_touch`
sum each palm plate's normal contact force at every physics step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from capturecli.robot.mjcf import ARMS, ENV_BIT, OBJECT_BIT, ROBOT_BIT
from capturecli.robot.model import DualArm, load_dual_arm
from capturecli.scenario.env import object_pose_riding, object_twist_riding
from capturecli.spatial import Array, quat_wxyz_from_rotation

if TYPE_CHECKING:
    from capturecli.scenario.models import Obstacle, Scenario

# Contact settings measured to hold a squeezed, lifted box without creep (shared/notes/libraries.md).
CONTACT_SOLREF = (0.01, 1.0)
CONTACT_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
IMPRATIO = 100.0
PLATFORM_FRICTION = (1.0, 0.02, 0.0001)
# The arms' own weight is compensated through the joint actuators (within their effort limits), as a UR5
# controller does with its dynamic model; the payload (the box) is not.
ROBOT_GRAVITY_COMPENSATION = 1.0
# The platform is kinematic: it follows env(t) whatever touches it. MuJoCo has no kinematic bodies (a mocap
# body has no velocity, so a box on it would not ride), so the platform is a free body that is placed at its
# env(t) pose and velocity before every physics step (KinematicPlatform) and is too heavy for anything to
# move within a step: 1e7 kg (its weight is compensated). Measured on the V-A box 0.1 m off-centre on its
# platform, 10 s, no robot contact (tests/contact/test_platform.py): 200 kg reset every control period crept
# 18.7 mm, 1e7 kg 0.0002 mm. So heavy a body needs a tighter solver tolerance: at MuJoCo's default 1e-8 the
# Newton solver stops early (its tolerance is scaled by the mean inertia) and the same box crept 7 mm;
# at 1e-12 it does not.
PLATFORM_MASS_KG = 1e7
SOLVER_TOLERANCE = 1e-12


@dataclass(frozen=True)
class MjScene:
    """A compiled MuJoCo model of one scenario and the addresses of its parts."""

    model: mujoco.MjModel
    robot_qpos: Array  # (nq,) int: qpos addresses of the robot joints, left then right (DualArm's q order)
    robot_dof: Array  # (nq,) int: dof addresses of the robot joints
    robot_actuators: Array  # (nq,) int: the joint servos
    object_body: int
    object_qpos: int  # first of 7 (position, quaternion wxyz)
    object_dof: int  # first of 6 (linear velocity in world, angular velocity in body frame)
    platform_body: int
    platform_qpos: int
    platform_dof: int
    obstacle_mocap: dict[str, int]
    palm_site: dict[str, int]
    ft_force_adr: dict[str, int]  # sensordata address of the 3 force components, by arm
    ft_torque_adr: dict[str, int]
    robot_geoms: frozenset[int]
    palm_geoms: dict[str, int]
    robot_bodies: tuple[int, ...]  # the robot's bodies (the world body excluded)
    palm_bodies: dict[str, int]  # the body each palm plate is on (below its wrist sensor)
    arms: DualArm  # the robot's kinematics, joints and limits (the scene's robot is built from arms.mjcf)

    def new_data(self) -> mujoco.MjData:
        return mujoco.MjData(self.model)


def _add_shape(body: mujoco.MjsBody, obstacle: Obstacle) -> None:
    sh = obstacle.shape
    common = dict(name=f"obstacle_{obstacle.name}", contype=ENV_BIT, conaffinity=0, rgba=[0.85, 0.3, 0.2, 0.6])
    if sh.kind == "box":
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[x / 2 for x in sh.size_m], **common)
    elif sh.kind == "sphere":
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[sh.radius_m, 0, 0], **common)
    else:
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[sh.radius_m, sh.length_m / 2, 0], **common)


def object_solref(s: Scenario) -> tuple[float, float]:
    """The palms' and the object's MuJoCo solref: the scenario's direct stiffness and damping
    (simulation.object_contact), or the time-constant form CONTACT_SOLREF."""
    c = s.simulation.object_contact
    return CONTACT_SOLREF if c is None else (-c.stiffness_1_s2, -c.damping_1_s)


def build_scene(
    s: Scenario, robot_margin_m: float = 0.0, edit_spec: Callable[[mujoco.MjSpec], None] | None = None,
    object_com_m: Array | None = None,
) -> MjScene:
    """Compile the MuJoCo scene of a scenario.

    robot_margin_m > 0 makes MuJoCo report robot contacts up to that distance (for clearance checks while
    planning); the physics uses 0. `edit_spec`, if given, may change the finished spec before it is
    compiled (e.g. a collision checker's own pairs and margins); it must not add or remove bodies, joints
    or geoms. object_com_m: the object's centre of mass in frame O (default: its centroid; a simulated truth
    may differ, scenario/world.py).
    """
    arms = load_dual_arm(s.robot)
    spec = mujoco.MjSpec.from_string(arms.mjcf)
    opt = spec.option
    opt.timestep = s.simulation.timestep_s
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = 100
    opt.tolerance = SOLVER_TOLERANCE
    opt.impratio = IMPRATIO
    # One world: the scenario's gravity (off for the paper's gravity-free V-B cases) for the physics too.
    opt.gravity = [0.0, 0.0, -s.postcontact.gravity_m_s2 if s.postcontact.gravity else 0.0]
    fr = s.object.friction
    palm_friction = [fr.mu, fr.mu_torsion_m, 0.0001]
    robot_body_names = {b.name for b in spec.bodies if b.name != "world"}
    robot_world_geoms = {g.name for g in spec.worldbody.geoms}  # fixed robot parts hung on the world body
    for b in spec.bodies:
        if b.name in robot_body_names:
            b.gravcomp = ROBOT_GRAVITY_COMPENSATION
    for j in spec.joints:
        j.actgravcomp = True
    solref = object_solref(s)
    for g in spec.geoms:
        if g.name.endswith("_palm_plate"):
            g.friction = palm_friction
            g.solref, g.solimp = list(solref), list(CONTACT_SOLIMP)
        if robot_margin_m > 0.0:
            g.margin = robot_margin_m

    world = spec.worldbody
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1], contype=ENV_BIT,
                   conaffinity=OBJECT_BIT, rgba=[0.8, 0.8, 0.8, 1])

    plat = world.add_body(name="platform", gravcomp=1.0)
    plat.add_freejoint(name="platform_free")
    solid = s.platform.solid  # not solid: the object's drift only, a body nothing touches (drawn as a ghost)
    plat.add_geom(name="platform", type=mujoco.mjtGeom.mjGEOM_BOX, size=[x / 2 for x in s.platform.size_m],
                  mass=PLATFORM_MASS_KG, contype=ENV_BIT if solid else 0, conaffinity=OBJECT_BIT if solid else 0,
                  friction=list(PLATFORM_FRICTION), condim=4, rgba=[0.3, 0.45, 0.7, 1.0 if solid else 0.15])

    obj = world.add_body(name="object")
    obj.add_freejoint(name="object_free")
    I = s.object.inertia_diag_kg_m2
    obj.mass = s.object.mass_kg
    obj.inertia = I.tolist()
    if object_com_m is not None:
        obj.ipos = np.asarray(object_com_m, dtype=float).tolist()
    obj.explicitinertial = True
    obj.add_geom(name="object", type=mujoco.mjtGeom.mjGEOM_BOX, size=[x / 2 for x in s.object.size_m],
                 contype=OBJECT_BIT, conaffinity=ENV_BIT | ROBOT_BIT, condim=4, friction=palm_friction,
                 solref=list(solref), solimp=list(CONTACT_SOLIMP), density=0.0,
                 rgba=[0.75, 0.55, 0.3, 1])

    for o in s.obstacles:
        b = world.add_body(name=f"obstacle_{o.name}", mocap=True)
        _add_shape(b, o)

    if edit_spec is not None:
        edit_spec(spec)
    # Touch sensors `{arm}_palm_touch`: the palm plate's total normal contact force, every physics step.
    for arm in ARMS:
        plate = spec.geom(f"{arm}_palm_plate")
        plate.parent.add_site(name=f"{arm}_palm_touch_zone", type=mujoco.mjtGeom.mjGEOM_CYLINDER, pos=plate.pos,
                              quat=plate.quat, size=[plate.size[0] * 1.05, plate.size[1] * 3.0, 0], group=4)
        spec.add_sensor(name=f"{arm}_palm_touch", type=mujoco.mjtSensor.mjSENS_TOUCH,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{arm}_palm_touch_zone")
    m = spec.compile()
    jid = [m.joint(n).id for arm in ARMS for n in arms.joint_names[arm]]
    bodies = tuple(m.body(n).id for n in sorted(robot_body_names))
    in_robot = set(bodies)
    robot_geoms = frozenset(int(g) for g in range(m.ngeom) if int(m.geom_bodyid[g]) in in_robot
                            or (m.geom_bodyid[g] == 0 and m.geom(g).name in robot_world_geoms))
    return MjScene(
        model=m,
        robot_qpos=np.array([m.jnt_qposadr[j] for j in jid]),
        robot_dof=np.array([m.jnt_dofadr[j] for j in jid]),
        robot_actuators=np.array([m.actuator(f"{n}_servo").id for arm in ARMS for n in arms.joint_names[arm]]),
        object_body=m.body("object").id,
        object_qpos=int(m.jnt_qposadr[m.joint("object_free").id]),
        object_dof=int(m.jnt_dofadr[m.joint("object_free").id]),
        platform_body=m.body("platform").id,
        platform_qpos=int(m.jnt_qposadr[m.joint("platform_free").id]),
        platform_dof=int(m.jnt_dofadr[m.joint("platform_free").id]),
        obstacle_mocap={o.name: int(m.body_mocapid[m.body(f"obstacle_{o.name}").id]) for o in s.obstacles},
        palm_site={a: m.site(f"{a}_palm").id for a in ARMS},
        ft_force_adr={a: int(m.sensor_adr[m.sensor(f"{a}_ft_force").id]) for a in ARMS},
        ft_torque_adr={a: int(m.sensor_adr[m.sensor(f"{a}_ft_torque").id]) for a in ARMS},
        robot_geoms=robot_geoms,
        palm_geoms={a: m.geom(f"{a}_palm_plate").id for a in ARMS},
        robot_bodies=tuple(sorted(bodies)),
        palm_bodies={a: int(m.geom_bodyid[m.geom(f"{a}_palm_plate").id]) for a in ARMS},
        arms=arms,
    )


def set_free_body(data: mujoco.MjData, qpos_adr: int, dof_adr: int, p: Array, R: Array, v: Array, w: Array
                  ) -> None:
    """Place a free body: position p and rotation R in the world, linear velocity v (world) and angular
    velocity w (world; MuJoCo stores it in the body frame)."""
    data.qpos[qpos_adr:qpos_adr + 3] = p
    data.qpos[qpos_adr + 3:qpos_adr + 7] = quat_wxyz_from_rotation(R)
    data.qvel[dof_adr:dof_adr + 3] = v
    data.qvel[dof_adr + 3:dof_adr + 6] = R.T @ w


def set_env(scene: MjScene, data: mujoco.MjData, s: Scenario, t_s: float, *, place_object: bool = True) -> None:
    """Put the platform, the obstacles and (optionally) the riding object where env(t) says."""
    p, R = (a[0] for a in s.platform.motion.pose_at(t_s))
    v, w = (a[0] for a in s.platform.motion.twist_at(t_s))
    set_free_body(data, scene.platform_qpos, scene.platform_dof, p, R, v, w)
    if place_object:
        po, Ro = (a[0] for a in object_pose_riding(s, t_s))
        vo, wo = (a[0] for a in object_twist_riding(s, t_s))
        set_free_body(data, scene.object_qpos, scene.object_dof, po, Ro, vo, wo)
    for o in s.obstacles:
        po, Ro = (a[0] for a in o.motion.pose_at(t_s))
        k = scene.obstacle_mocap[o.name]
        data.mocap_pos[k] = po
        data.mocap_quat[k] = quat_wxyz_from_rotation(Ro)


def set_robot(scene: MjScene, data: mujoco.MjData, q: Array, qd: Array | None = None) -> None:
    """Set the robot's joint angles (nq,) and optionally speeds (nq,), in DualArm's q order."""
    data.qpos[scene.robot_qpos] = q
    if qd is not None:
        data.qvel[scene.robot_dof] = qd


class KinematicPlatform:
    """The platform's pose and velocity from env(t) at the physics steps t0 + i h, i = 0 .. n_steps - 1,
    computed once; `place(data, i)` puts it there (see PLATFORM_MASS_KG)."""

    def __init__(self, scene: MjScene, s: Scenario, t0_s: float, h_s: float, n_steps: int) -> None:
        t = t0_s + np.arange(max(n_steps, 1)) * h_s
        p, R = s.platform.motion.pose_at(t)
        v, w = s.platform.motion.twist_at(t)
        self.qpos = np.column_stack([p, quat_wxyz_from_rotation(R)])
        self.qvel = np.column_stack([v, np.einsum("nji,nj->ni", R, w)])  # angular velocity in the body frame
        self.q_adr = slice(scene.platform_qpos, scene.platform_qpos + 7)
        self.v_adr = slice(scene.platform_dof, scene.platform_dof + 6)

    def place(self, data: mujoco.MjData, i: int) -> None:
        data.qpos[self.q_adr] = self.qpos[i]
        data.qvel[self.v_adr] = self.qvel[i]
