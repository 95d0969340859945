"""The robot in pinocchio: the model file's full tree, the palm face frames added, every joint outside the
two arms locked (pin.buildReducedModel), so q holds the arms' joints only (in the tree's order)."""

from __future__ import annotations

import os
import tempfile
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.robot.source import ModelText, SourceProblem, bad_model
from capturecli.spatial import Array


class FullModel(NamedTuple):
    """The model file's kinematic tree in pinocchio, before locking."""

    model: pin.Model
    joints: dict[str, int]  # joint id by name (every joint but the universe)


def load_full(src: ModelText) -> FullModel:
    """pinocchio's model of the whole file (fixed base). Raises BadInput if pinocchio refuses the file."""
    try:
        if src.kind == "urdf":
            model = pin.buildModelFromXML(src.text)
        else:  # pinocchio's MJCF parser reads files only
            fd, tmp = tempfile.mkstemp(suffix=".xml", prefix="robot_")
            try:
                with os.fdopen(fd, "w") as f:
                    f.write(src.text)
                model = pin.buildModelFromMJCF(tmp)
            finally:
                os.unlink(tmp)
    except (RuntimeError, ValueError) as e:
        raise bad_model(src.path, f"pinocchio: {e}") from None
    return FullModel(model, {model.names[i]: i for i in range(1, model.njoints)})


def joint_kind(model: pin.Model, jid: int) -> str:
    """'revolute', 'prismatic', 'unbounded' (a continuous revolute joint) or the joint's pinocchio type."""
    short = model.joints[jid].shortname()
    if short.startswith("JointModelRUB"):
        return "unbounded"
    if short.startswith("JointModelR"):
        return "revolute"
    if short.startswith("JointModelP"):
        return "prismatic"
    return short


def lock_configuration(full: FullModel, values: dict[str, float]) -> Array:
    """The full model's configuration with each locked joint at its value (neutral elsewhere)."""
    model = full.model
    q = pin.neutral(model)
    for name, value in values.items():
        j = model.joints[full.joints[name]]
        if j.nq == 1:
            q[j.idx_q] = value
        else:  # unbounded revolute: (cos, sin)
            q[j.idx_q:j.idx_q + 2] = (np.cos(value), np.sin(value))
    return q


def add_palm_frame(model: pin.Model, frame: str, name: str, face: pin.SE3) -> int:
    """Add frame `name` at `face` in frame `frame` (a body, link or site); returns its id."""
    if not model.existFrame(frame):
        raise SourceProblem((), f"palm frame {frame!r} is not in the model")
    parent = model.getFrameId(frame)
    f = model.frames[parent]
    return model.addFrame(pin.Frame(name, f.parentJoint, parent, f.placement * face, pin.FrameType.OP_FRAME))


def reduce(full: FullModel, locked: dict[str, float]) -> pin.Model:
    """The model with `locked` joints removed (held at their values)."""
    q_ref = lock_configuration(full, locked)
    ids = sorted(full.joints[n] for n in locked)
    return pin.buildReducedModel(full.model, ids, q_ref) if ids else full.model.copy()
