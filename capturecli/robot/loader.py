"""Load a robot file (or a shipped robot's name) into its pinocchio and MuJoCo models.

Both come from the one prepared model text (capturecli/robot/source.py): pinocchio's reduced model
(locked joints removed) and MuJoCo's model (locked joints folded away), each with a palm face frame per
arm. Every problem is a BadInput (exit 2) naming the robot file, the field and its line.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import yaml

from capturecli.errors import BadInput
from capturecli.robot import kinematics, physics
from capturecli.robot.description import ArmName, RobotDescription
from capturecli.robot.mjcf import ARMS
from capturecli.robot.source import Loc, ModelText, SourceProblem, SourceProblemList, prepare
from capturecli.spatial import Array
from capturecli.yamlio import load_model_and_node, located_problems

# A model's limit at or beyond this is no limit (pinocchio's default for a joint without one is +-1.8e308).
NO_LIMIT = 1e30
LIMIT_FIELDS = ("position_min_rad", "position_max_rad", "speed_rad_s", "effort_nm")
MAX_LISTED = 12


@dataclass(frozen=True)
class ArmLimits:
    """One arm's limits, in its joint order (rad, rad/s, rad/s^2, N m; m and N for prismatic joints)."""

    position_min: Array
    position_max: Array
    speed_max: Array
    acceleration_max: Array
    effort_max: Array


@dataclass(frozen=True)
class RobotArm:
    """One arm in both models."""

    joints: list[str]
    q_index: Array  # (n,) int: where the arm's joints sit in pinocchio's q (and v)
    palm_frame: int  # pinocchio frame id of `{arm}_palm_face`
    mj_qpos: Array  # (n,) int: MuJoCo qpos addresses
    mj_dof: Array  # (n,) int: MuJoCo dof addresses
    palm_site: int  # MuJoCo site id of `{arm}_palm_face`
    limits: ArmLimits


@dataclass(frozen=True)
class Robot:
    """A loaded robot: its description, the model file, pinocchio's reduced model and MuJoCo's model."""

    description: RobotDescription
    file: Path  # the robot file
    source: Path  # the model file
    kind: str  # "mjcf" or "urdf"
    model: pin.Model
    mj_model: mujoco.MjModel
    mjcf: str  # MuJoCo's model as MJCF text
    arms: dict[ArmName, RobotArm]
    locked: dict[str, float]  # every locked joint and its value
    joints_in_file: int  # joints in the model file (arms' and locked)

    @property
    def name(self) -> str:
        return self.description.name


def robot_path(name_or_file: str | Path) -> Path:
    """A robot file: a bare name (no suffix, no folder) is the shipped robot of that name (`ur5_pair`,
    `valkyrie`), else a file of that name in the working folder; anything else is a path."""
    from capturecli.data import data_dir

    p = Path(name_or_file)
    if p.suffix or p.parent != Path("."):
        return p
    shipped = data_dir("robots") / f"{p.name}.yaml"
    if shipped.is_file():
        return shipped
    if p.is_file():
        return p
    names = ", ".join(sorted(f.stem for f in data_dir("robots").glob("*.yaml")))
    if p.name == "dual_ur5":
        raise BadInput("dual_ur5: the built-in dual UR5 that scenarios default to (robot.model: dual_ur5) is built "
                       "from the scenario's robot section, not a robot file; its robot file twin is ur5_pair "
                       f"(shipped: {names}).")
    raise BadInput(f"{p}: no such file, and no shipped robot of that name (shipped: {names}).")


def _listed(names: list[str]) -> str:
    head = ", ".join(names[:MAX_LISTED])
    return head + (f", ... ({len(names) - MAX_LISTED} more)" if len(names) > MAX_LISTED else "")


def _unknown(name: str, known: list[str]) -> str:
    """An unknown joint's message: the closest names, then the model's joints."""
    close = difflib.get_close_matches(name, known, n=3)
    hint = f" (did you mean {', '.join(map(repr, close))}?)" if close else ""
    return f"unknown joint {name!r}{hint}; the model's {len(known)} joints: {_listed(known)}"


def _check_joints(d: RobotDescription, full: kinematics.FullModel) -> dict[str, float]:
    """Every arm joint and locked joint exists and can be what it is asked to be, and the palm frames exist;
    returns the locked joints with their values."""
    known = list(full.joints)
    problems: list[tuple[Loc, str]] = []
    for arm in ARMS:
        for i, name in enumerate(d.arm(arm).joints):
            if name not in full.joints:
                problems.append((("arms", arm, "joints", i), _unknown(name, known)))
            elif kinematics.joint_kind(full.model, full.joints[name]) not in ("revolute", "prismatic"):
                problems.append((("arms", arm, "joints", i), f"joint {name!r} is "
                                 f"{kinematics.joint_kind(full.model, full.joints[name])}; an arm's joints are "
                                 "revolute or prismatic (one degree of freedom) with limits; lock it"))
    for name in d.locked:
        if name not in full.joints:
            problems.append((("locked", name), _unknown(name, known)))
    in_arms = set(d.arms.left.joints) | set(d.arms.right.joints)
    locked = dict(d.locked)
    unlisted = [n for n in known if n not in in_arms and n not in locked]
    if unlisted and not d.lock_unlisted:
        problems.append((("lock_unlisted",), f"joints {_listed(unlisted)} are in no arm and not locked; lock them "
                         "(`locked`, or lock_unlisted: true)"))
    locked |= {n: 0.0 for n in unlisted}
    m = full.model
    for name, value in locked.items():
        if name not in full.joints:
            continue
        j = m.joints[full.joints[name]]
        kind = kinematics.joint_kind(m, full.joints[name])
        loc = ("locked", name) if name in d.locked else ("lock_unlisted",)
        if kind not in ("revolute", "prismatic", "unbounded"):
            problems.append((loc, f"joint {name!r} is {kind}; only one-axis joints can be locked"))
        elif kind != "unbounded" and not m.lowerPositionLimit[j.idx_q] <= value <= m.upperPositionLimit[j.idx_q]:
            problems.append((loc, f"joint {name!r} locked at {value:g}, outside its range "
                             f"[{m.lowerPositionLimit[j.idx_q]:g}, {m.upperPositionLimit[j.idx_q]:g}]"))
    problems += [(("arms", arm, "palm", "frame"), f"palm frame {d.arm(arm).palm.frame!r} is not in the model (a "
                  "body, link or site)") for arm in ARMS if not full.model.existFrame(d.arm(arm).palm.frame)]
    if problems:
        raise SourceProblemList(problems)
    _check_chains(d, full)
    return locked


def _palm_chain(d: RobotDescription, arm: ArmName, full: kinematics.FullModel) -> list[int]:
    """The joint ids from the model's root to the arm's palm frame, root first."""
    m = full.model
    return list(m.supports[m.frames[m.getFrameId(d.arm(arm).palm.frame)].parentJoint])[1:]


def _check_chains(d: RobotDescription, full: kinematics.FullModel) -> None:
    """Each arm's joints lie on the path from the model's root to its palm, listed base to palm, and none of
    them moves the other arm's palm."""
    if d.arms.left.palm.frame == d.arms.right.palm.frame:
        raise SourceProblem(("arms", "right", "palm", "frame"), f"both palms are frame {d.arms.left.palm.frame!r}; "
                            "each arm has its own palm")
    chains = {arm: _palm_chain(d, arm, full) for arm in ARMS}
    problems: list[tuple[Loc, str]] = []
    for arm, other in (("left", "right"), ("right", "left")):
        a = d.arm(arm)
        on_path = [(i, name) for i, name in enumerate(a.joints) if full.joints[name] in chains[arm]]
        problems += [(("arms", arm, "joints", i), f"joint {name!r} does not move palm frame {a.palm.frame!r} (it "
                      "is not on the path from the model's root to the palm); an arm's joints are its palm's "
                      "ancestors") for i, name in enumerate(a.joints) if full.joints[name] not in chains[arm]]
        order = [chains[arm].index(full.joints[name]) for _, name in on_path]
        for (i, name), (_, before), k, k_before in zip(on_path[1:], on_path, order[1:], order, strict=False):
            if k < k_before:
                problems.append((("arms", arm, "joints", i), f"joint {name!r} is nearer the root than {before!r}, "
                                 "listed before it; list an arm's joints from base to palm"))
        problems += [(("arms", arm, "joints", i), f"joint {name!r} of the {arm} arm also moves the {other} palm "
                      f"({d.arm(other).palm.frame!r}); a joint both palms hang from (a torso's) must be locked")
                     for i, name in on_path if full.joints[name] in chains[other]]
    if problems:
        raise SourceProblemList(problems)


def _is_limit(field: str, value: float) -> bool:
    """Whether a model's value is a limit (pinocchio's stand-in for none is +-1.8e308; a speed or effort of
    0 is none too)."""
    return bool(np.isfinite(value) and abs(value) < NO_LIMIT and (field.startswith("position") or value > 0.0))


def _set_limits(model: pin.Model, arm: RobotArm) -> None:
    """Write an arm's resolved limits into pinocchio's (reduced) model, as MuJoCo's model has them."""
    lim = arm.limits
    for i, name in enumerate(arm.joints):
        j = model.joints[model.getJointId(name)]
        model.lowerPositionLimit[j.idx_q], model.upperPositionLimit[j.idx_q] = lim.position_min[i], lim.position_max[i]
        model.velocityLimit[j.idx_v], model.effortLimit[j.idx_v] = lim.speed_max[i], lim.effort_max[i]


def _limits(d: RobotDescription, arm: ArmName, full: kinematics.FullModel) -> ArmLimits:
    """The arm's limits: the description's overrides, else the model's; a limit neither gives is an error."""
    a, m = d.arm(arm), full.model
    idx_q = [m.joints[full.joints[n]].idx_q for n in a.joints]
    idx_v = [m.joints[full.joints[n]].idx_v for n in a.joints]
    own = {"position_min_rad": m.lowerPositionLimit[idx_q], "position_max_rad": m.upperPositionLimit[idx_q],
           "speed_rad_s": m.velocityLimit[idx_v], "effort_nm": m.effortLimit[idx_v]}
    out: dict[str, Array] = {}
    problems = []
    for f in LIMIT_FIELDS:
        given = getattr(a.limits, f)
        vals = np.array([(given[i] if given is not None and given[i] is not None else own[f][i])
                         for i in range(len(a.joints))], dtype=float)
        sign = -1.0 if f == "position_min_rad" else 1.0
        problems += [(("arms", arm, "limits", f, i), f"{vals[i]:g} is beyond the model's own {own[f][i]:g} "
                      f"({a.joints[i]}); a robot file narrows a model's limits, it cannot widen them (edit the "
                      "model file)") for i in range(len(vals)) if given is not None and given[i] is not None
                     and _is_limit(f, own[f][i]) and sign * vals[i] > sign * own[f][i]]
        missing = [a.joints[i] for i in range(len(vals)) if not _is_limit(f, vals[i])]
        if missing:
            problems.append((("arms", arm, "limits", f), f"the model gives no {f} for {_listed(missing)}; give "
                             "them here (one per joint)"))
        out[f] = vals
    lo, hi = out["position_min_rad"], out["position_max_rad"]
    problems += [(("arms", arm, "limits", "position_min_rad", i), f"{lo[i]:g} must be below position_max_rad "
                  f"{hi[i]:g} ({a.joints[i]})") for i in range(len(lo)) if not lo[i] < hi[i]]
    if problems:
        raise SourceProblemList(problems)
    return ArmLimits(lo, hi, out["speed_rad_s"], np.asarray(a.limits.acceleration_rad_s2, dtype=float),
                     out["effort_nm"])


def _face(d: RobotDescription, arm: ArmName) -> pin.SE3:
    face = d.arm(arm).palm.plate.face
    return pin.SE3(face.R, face.p)


def build(d: RobotDescription, file: Path) -> Robot:
    """Both models of a validated description (`file`: the robot file, for relative paths and messages).
    Raises SourceProblem / SourceProblemList with the field they belong to."""
    source = (file.parent / d.source.file) if not Path(d.source.file).is_absolute() else Path(d.source.file)
    arm_bases = {arm: (d.arm(arm).base.body, d.arm(arm).base.pose) if d.arm(arm).base else None for arm in ARMS}
    src: ModelText = prepare(source, d.base, arm_bases)
    full = kinematics.load_full(src)
    locked = _check_joints(d, full)
    limits = {arm: _limits(d, arm, full) for arm in ARMS}
    for arm in ARMS:
        kinematics.add_palm_frame(full.model, d.arm(arm).palm.frame, f"{arm}_palm_face", _face(d, arm))
    model = kinematics.reduce(full, locked)
    spec = physics.load_spec(src)
    physics.lock_joints(src, spec, locked)
    for arm in ARMS:
        plate, face = d.arm(arm).palm.plate, _face(d, arm)
        physics.add_palm(src, spec, arm, d.arm(arm).palm.frame, face.translation, face.rotation, plate.radius_m,
                         plate.thickness_m)
    physics.drive_arms(spec, {arm: physics.ArmDrive(
        d.arm(arm).joints, limits[arm].position_min, limits[arm].position_max, limits[arm].speed_max,
        limits[arm].effort_max, np.asarray(d.arm(arm).servo.kp, dtype=float), d.arm(arm).servo.damping_ratio)
        for arm in ARMS})
    if d.collision == "primitives":
        physics.mesh_geoms_to_capsules(spec)
    mj = physics.compile_spec(src, spec, " (after locking joints and adding palms)")
    arms = {}
    for arm in ARMS:
        names = d.arm(arm).joints
        jid = [mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, n) for n in names]
        arms[arm] = RobotArm(
            joints=list(names),
            q_index=np.array([model.joints[model.getJointId(n)].idx_q for n in names], dtype=int),
            palm_frame=model.getFrameId(f"{arm}_palm_face"),
            mj_qpos=np.array([mj.jnt_qposadr[j] for j in jid], dtype=int),
            mj_dof=np.array([mj.jnt_dofadr[j] for j in jid], dtype=int),
            palm_site=mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_SITE, f"{arm}_palm_face"),
            limits=limits[arm],
        )
        _set_limits(model, arms[arm])
    return Robot(d, file, source, src.kind, model, mj, spec.to_xml(), arms, locked, len(full.joints))


def read_description(file: Path) -> tuple[RobotDescription, yaml.Node | None]:
    """The robot file's validated description and its YAML node tree (for line numbers)."""
    return load_model_and_node(file, RobotDescription, what="robot file")


def load_robot(name_or_file: str | Path) -> Robot:
    """The robot of a robot file, or of a shipped robot's name: both models built afresh (~0.1 s).
    Raises BadInput (exit 2) naming the robot file, the field and its line."""
    file = robot_path(name_or_file)
    try:
        file = file.resolve(strict=True)
    except FileNotFoundError:
        raise BadInput(f"{file}: no such file.") from None
    except RuntimeError:  # Python < 3.13
        raise BadInput(f"{file}: a loop of symbolic links; cannot read this robot file.") from None
    except OSError as e:
        raise BadInput(f"{file}: cannot read this robot file ({e}).") from None
    d, node = read_description(file)
    try:
        return build(d, file)
    except SourceProblem as e:
        raise located_problems(str(file), node, [(e.loc, e.message)], what="robot file") from None
    except SourceProblemList as e:
        raise located_problems(str(file), node, e.problems, what="robot file") from None
