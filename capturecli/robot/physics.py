"""The robot in MuJoCo (MjSpec), from the same prepared text pinocchio loads.

Locked joints are folded into their bodies (the body placed where the joint's value puts it, the joint
deleted), so the arms' joints are the model's only degrees of freedom. Per arm the spec gains a site
`{arm}_palm_face` (the contact face, z its outward normal), a massless plate geom `{arm}_palm_plate`
(the bodies' inertia is the model's), and one integrated-velocity servo `{joint}_servo` per joint (as the
dual-UR5 model's, capturecli/robot/mjcf.py); the source's actuators and keyframes are dropped (they name
joints that may be gone), and with them every sensor of an actuator or of a locked joint (a tendon or joint
equality of a locked joint is refused). With collision "primitives", each mesh geom becomes a capsule MuJoCo fits to it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import mujoco
import numpy as np

from capturecli.robot.mjcf import ENV_BIT, OBJECT_BIT, ROBOT_BIT
from capturecli.robot.source import Loc, ModelText, SourceProblem, bad_model, mujoco_urdf_text
from capturecli.spatial import Array, quat_wxyz_from_rotation, rotation_exp, rotation_from_quat_wxyz


@dataclass(frozen=True)
class ArmDrive:
    """What the physics needs of one arm: joints, limits (resolved) and servo gains."""

    joints: list[str]
    position_min: Array
    position_max: Array
    speed_max: Array
    effort_max: Array
    kp: Array
    damping_ratio: float


def _refused(src: ModelText, stage: str, e: Exception) -> SourceProblem:
    """MuJoCo's message without its line numbers (they count lines of the prepared text, not the file's)."""
    message = re.sub(r",? line \d+(, column \d+)?", "", str(e)).replace("\n", " ").strip()
    return bad_model(src.path, f"MuJoCo{stage}: {message}")


def compile_spec(src: ModelText, spec: mujoco.MjSpec, stage: str = "") -> mujoco.MjModel:
    """The compiled model; raises SourceProblem at `source.file` if MuJoCo refuses it."""
    try:
        return spec.compile()
    except ValueError as e:
        raise _refused(src, stage, e) from None


def load_spec(src: ModelText) -> mujoco.MjSpec:
    """MuJoCo's spec of the prepared text (a URDF through MuJoCo's own importer)."""
    text = mujoco_urdf_text(src.text) if src.kind == "urdf" else src.text
    try:
        spec = mujoco.MjSpec.from_string(text)
    except ValueError as e:
        raise _refused(src, "", e) from None
    spec.compiler.fusestatic = False
    compile_spec(src, spec)
    return spec


def _drop_sensors(spec: mujoco.MjSpec, objtype: mujoco.mjtObj, names: set[str] | None) -> None:
    """Delete the sensors of objects of `objtype` named in `names` (None: any name): objects about to go."""
    def gone(t: mujoco.mjtObj, name: str) -> bool:
        return t == objtype and (names is None or name in names)
    for sensor in list(spec.sensors):
        if gone(sensor.objtype, sensor.objname) or gone(sensor.reftype, sensor.refname):
            spec.delete(sensor)


def _drop_locked_couplings(spec: mujoco.MjSpec, m: mujoco.MjModel, locked: dict[str, float]) -> None:
    """Delete each joint equality (a URDF mimic joint, as MuJoCo imports it) whose joints are all locked at values
    that satisfy it (q1 = c0 + c1 q2 + ... + c4 q2^4): it can no longer act (a gripper locked shut or open)."""
    doomed = []
    for e in range(m.neq):
        if m.eq_type[e] != mujoco.mjtEq.mjEQ_JOINT:
            continue
        ids = [int(i) for i in (m.eq_obj1id[e], m.eq_obj2id[e])]
        names = [m.joint(i).name if i >= 0 else None for i in ids]
        if not all(n is None or n in locked for n in names) or names[0] is None:
            continue
        q1, q2 = locked[names[0]], (locked[names[1]] if names[1] is not None else 0.0)
        c = m.eq_data[e][:5]
        if abs(q1 - sum(float(c[k]) * q2**k for k in range(5))) < 1e-9:
            doomed.append(e)
    equalities = list(spec.equalities)
    for e in doomed:
        spec.delete(equalities[e])


def _refuse_couplings(m: mujoco.MjModel, locked: dict[str, float]) -> None:
    """A locked joint must not be coupled to others (by a tendon or a joint equality): folding it away would
    change what the coupling does."""
    for t in range(m.ntendon):
        for w in range(m.tendon_adr[t], m.tendon_adr[t] + m.tendon_num[t]):
            name = m.joint(int(m.wrap_objid[w])).name if m.wrap_type[w] == mujoco.mjtWrap.mjWRAP_JOINT else ""
            if name in locked:
                raise SourceProblem(("locked", name), f"joint {name!r} is locked, but tendon "
                                    f"{m.tendon(t).name or t!r} of the model couples it; lock no joint a tendon uses")
    for e in range(m.neq):
        if m.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT:
            names = [m.joint(int(i)).name for i in (m.eq_obj1id[e], m.eq_obj2id[e]) if i >= 0]
            for name in set(names) & set(locked):
                raise SourceProblem(("locked", name), f"joint {name!r} is locked, but joint equality "
                                    f"{m.equality(e).name or e!r} of the model couples it; lock no coupled joint")


def _fold(spec: mujoco.MjSpec, m: mujoco.MjModel, name: str, value: float) -> None:
    """Delete joint `name`, placing its body where the joint's `value` puts it (in the compiled model's
    numbers: body pose in its parent, joint anchor and axis in the body)."""
    j = m.joint(name)
    b = int(j.bodyid[0])
    if m.body_jntnum[b] != 1:
        raise SourceProblem(("locked", name), f"joint {name!r} shares body {m.body(b).name!r} with other joints; "
                            "only a body's single joint can be locked")
    if abs(float(m.qpos0[j.qposadr[0]])) > 0.0 and j.type[0] in (mujoco.mjtJoint.mjJNT_HINGE,
                                                                mujoco.mjtJoint.mjJNT_SLIDE):
        raise SourceProblem(("locked", name), f"joint {name!r} has a reference position (ref); not supported")
    axis, anchor = m.jnt_axis[j.id], m.jnt_pos[j.id]
    R_b, p_b = rotation_from_quat_wxyz(m.body_quat[b]), m.body_pos[b]
    if j.type[0] == mujoco.mjtJoint.mjJNT_HINGE:
        R = rotation_exp(axis * value)
        p_new, R_new = p_b + R_b @ (anchor - R @ anchor), R_b @ R
    elif j.type[0] == mujoco.mjtJoint.mjJNT_SLIDE:
        p_new, R_new = p_b + R_b @ (axis * value), R_b
    else:
        raise SourceProblem(("locked", name), f"joint {name!r} is a ball or free joint; only hinge and slide "
                            "joints can be locked")
    body = spec.body(m.body(b).name)
    if body.frame is not None:
        raise SourceProblem(("locked", name), f"joint {name!r}: its body {body.name!r} sits in an MJCF <frame>; "
                            "locking it is not supported")
    body.pos, body.quat = p_new, quat_wxyz_from_rotation(R_new)
    body.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    spec.delete(spec.joint(name))


def lock_joints(src: ModelText, spec: mujoco.MjSpec, locked: dict[str, float]) -> None:
    """Fold every locked joint into its body (values in rad, or m for a slide joint); the sensors of locked
    joints go with them; a joint equality between locked joints that their values satisfy goes too; any other
    tendon or joint equality of a locked joint is refused."""
    m = compile_spec(src, spec)
    _drop_locked_couplings(spec, m, locked)
    m = compile_spec(src, spec)
    _refuse_couplings(m, locked)
    _drop_sensors(spec, mujoco.mjtObj.mjOBJ_JOINT, set(locked))
    for name, value in locked.items():
        _fold(spec, m, name, value)


def _site_in_body(m: mujoco.MjModel, frame: str, loc: Loc) -> tuple[str, Array, Array]:
    """(body name, position, rotation) of a palm frame given as a body or a site, in that body."""
    if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, frame) >= 0:
        return frame, np.zeros(3), np.eye(3)
    sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, frame)
    if sid < 0:
        raise SourceProblem(loc, f"palm frame {frame!r} is not in MuJoCo's model (a body or site)")
    return m.body(int(m.site_bodyid[sid])).name, m.site_pos[sid].copy(), rotation_from_quat_wxyz(m.site_quat[sid])


def add_palm(src: ModelText, spec: mujoco.MjSpec, arm: str, frame: str, face_p: Array, face_R: Array,
             radius: float, thickness: float) -> None:
    """Site `{arm}_palm_face` at the face (in `frame`) and the plate behind it."""
    m = compile_spec(src, spec, " (after locking joints)")
    body_name, p, R = _site_in_body(m, frame, ("arms", arm, "palm", "frame"))
    body = spec.body(body_name)
    p_face, R_face = p + R @ face_p, R @ face_R
    body.add_site(name=f"{arm}_palm_face", pos=p_face, quat=quat_wxyz_from_rotation(R_face), size=[0.005] * 3)
    mask = ROBOT_BIT | ENV_BIT | OBJECT_BIT
    body.add_geom(name=f"{arm}_palm_plate", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius, thickness / 2, 0],
                  pos=p_face - R_face[:, 2] * thickness / 2, quat=quat_wxyz_from_rotation(R_face), mass=0.0,
                  contype=ROBOT_BIT, conaffinity=mask, condim=4, group=3, rgba=[0.2, 0.2, 0.25, 1])


def drive_arms(spec: mujoco.MjSpec, arms: dict[str, ArmDrive]) -> None:
    """Replace the source's actuators by one servo per arm joint; joint ranges and force ranges from the
    resolved limits (rad; a hinge's spec range is in the model's unit, degrees unless the MJCF says radian,
    while MuJoCo reads an actuator's actrange as given)."""
    _drop_sensors(spec, mujoco.mjtObj.mjOBJ_ACTUATOR, None)
    for act in list(spec.actuators):
        spec.delete(act)
    for key in list(spec.keys):
        spec.delete(key)
    for drive in arms.values():
        for i, name in enumerate(drive.joints):
            joint = spec.joint(name)
            unit = 180.0 / np.pi if spec.compiler.degree and joint.type == mujoco.mjtJoint.mjJNT_HINGE else 1.0
            joint.range = [drive.position_min[i] * unit, drive.position_max[i] * unit]
            joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            joint.actfrcrange = [-drive.effort_max[i], drive.effort_max[i]]
            joint.actfrclimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act = spec.add_actuator(name=f"{name}_servo", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_intvelocity(kp=float(drive.kp[i]), dampratio=drive.damping_ratio)
            act.forcerange = [-drive.effort_max[i], drive.effort_max[i]]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [-drive.speed_max[i], drive.speed_max[i]]
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.actrange = [drive.position_min[i], drive.position_max[i]]
            act.actlimited = mujoco.mjtLimited.mjLIMITED_TRUE


def mesh_geoms_to_capsules(spec: mujoco.MjSpec) -> None:
    """Every mesh geom that collides becomes a capsule fitted to its mesh (MuJoCo's own fit)."""
    for g in spec.geoms:
        if g.type == mujoco.mjtGeom.mjGEOM_MESH and (g.contype or g.conaffinity):
            g.type = mujoco.mjtGeom.mjGEOM_CAPSULE

