"""The robot in pinocchio: the model file's full tree, the palm face frames added, every joint outside the
two arms locked (pin.buildReducedModel), so q holds the arms' joints only (in the tree's order)."""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import NamedTuple, TypeVar

import numpy as np
import pinocchio as pin

from capturecli.robot.source import ModelText, bad_model
from capturecli.spatial import Array

T = TypeVar("T")
MAX_PARSER_LINES = 4  # of the URDF parser's own complaints, quoted in the error


class FullModel(NamedTuple):
    """The model file's kinematic tree in pinocchio, before locking."""

    model: pin.Model
    joints: dict[str, int]  # joint id by name (every joint but the universe)


def parse_mjcf_text(xml: str, parse: Callable[[str], T]) -> T:
    """`parse(path)` of MJCF text written to a temporary file (pinocchio's MJCF parser reads files only)."""
    fd, path = tempfile.mkstemp(suffix=".xml", prefix="robot_")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(xml)
        return parse(path)
    finally:
        os.unlink(path)


@contextmanager
def _stderr_captured() -> Iterator[list[str]]:
    """Capture what C++ code writes to fd 2 (urdfdom's `Error: ...` lines); the lines land in the list
    yielded once the block ends."""
    lines: list[str] = []
    with tempfile.TemporaryFile() as tmp:
        saved = os.dup(2)
        os.dup2(tmp.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            said = tmp.read().decode("utf-8", "replace").splitlines()
            lines += [ln.strip() for ln in said if ln.strip() and not ln.strip().startswith("at line ")]


def load_full(src: ModelText) -> FullModel:
    """pinocchio's model of the whole file (fixed base). Raises SourceProblem (at `source.file`) if pinocchio
    refuses the file, with the URDF parser's own complaints (which it writes to stderr)."""
    try:
        with _stderr_captured() as said:
            if src.kind == "urdf":
                model = pin.buildModelFromXML(src.text)
            else:
                model = parse_mjcf_text(src.text, pin.buildModelFromMJCF)
    except (RuntimeError, ValueError) as e:
        why = "; ".join(re.sub(r"\[([^\]]*)\]", r"'\1'", re.sub(r"\s+", " ", ln)) for ln in said[:MAX_PARSER_LINES])
        raise bad_model(src.path, f"pinocchio: {e}" + (f" ({why})" if why else "")) from None
    return FullModel(model, {model.names[i]: i for i in range(1, model.njoints)})


_KINDS = (("revolute", r"R[XYZ]|RevoluteUnaligned", 1), ("unbounded", r"RUB[XYZ]|RevoluteUnboundedUnaligned", 2),
          ("prismatic", r"P[XYZ]|PrismaticUnaligned", 1))


def joint_kind(model: pin.Model, jid: int) -> str:
    """'revolute', 'prismatic' (one dof, nq = nv = 1), 'unbounded' (a continuous revolute joint: nq 2, nv 1)
    or the joint's pinocchio type (planar, spherical, free, ...)."""
    j = model.joints[jid]
    short = j.shortname().removeprefix("JointModel")
    for kind, pattern, nq in _KINDS:
        if re.fullmatch(pattern, short) and j.nq == nq and j.nv == 1:
            return kind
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
    """Add frame `name` at `face` in frame `frame` (a body, link or site, known to exist); returns its id."""
    parent = model.getFrameId(frame)
    f = model.frames[parent]
    return model.addFrame(pin.Frame(name, f.parentJoint, parent, f.placement * face, pin.FrameType.OP_FRAME))


def reduce(full: FullModel, locked: dict[str, float]) -> pin.Model:
    """The model with `locked` joints removed (held at their values)."""
    q_ref = lock_configuration(full, locked)
    ids = sorted(full.joints[n] for n in locked)
    return pin.buildReducedModel(full.model, ids, q_ref) if ids else full.model.copy()
