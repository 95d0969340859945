"""A robot's model file, read once and prepared for both libraries.

The file (MJCF or URDF) is parsed as XML; every file it names (meshes, textures) is checked to exist and
rewritten as an absolute path, so the text can be handed to pinocchio and MuJoCo from anywhere; the bases
the robot file gives are written into it (a fixed body's placement; the root's, by a new root body). Both
libraries then load the same text: kinematics and physics come from one source.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from capturecli.scenario.base import Pose
from capturecli.spatial import quat_wxyz_from_rotation

Loc = tuple[str | int, ...]
Kind = Literal["mjcf", "urdf"]
MAX_MODEL_BYTES = 64 * 1024 * 1024
MUJOCO_MESH_SUFFIXES = (".stl", ".obj", ".msh")
ROOT_BODY = "capture_base"  # the body (link) that places the model's root in the world


class SourceProblem(Exception):
    """A problem of the model file that belongs to one field of the robot file."""

    def __init__(self, loc: Loc, message: str) -> None:
        super().__init__(message)
        self.loc, self.message = loc, message


class SourceProblemList(Exception):
    """Several problems, each at its field of the robot file."""

    def __init__(self, problems: list[tuple[Loc, str]]) -> None:
        super().__init__("; ".join(m for _, m in problems))
        self.problems = problems


@dataclass(frozen=True)
class ModelText:
    """The prepared model: its kind, the file it came from and the XML text both libraries load."""

    kind: Kind
    path: Path
    text: str


def _kind(path: Path, root: ET.Element) -> Kind:
    if root.tag == "mujoco":
        return "mjcf"
    if root.tag == "robot":
        return "urdf"
    raise SourceProblem(("source", "file"), f"{path}: the root element is <{root.tag}>; a model file is MJCF "
                        "(<mujoco>) or URDF (<robot>)")


def read_model(path: Path) -> tuple[Kind, ET.Element]:
    """Parse a model file. Raises SourceProblem at `source.file` if it is missing or not MJCF/URDF XML."""
    if not path.exists():
        raise SourceProblem(("source", "file"), f"model file {path} not found")
    if not path.is_file():
        raise SourceProblem(("source", "file"), f"model file {path} is not a regular file (a directory, device or "
                            "pipe); give an MJCF or URDF file")
    if path.stat().st_size > MAX_MODEL_BYTES:
        raise SourceProblem(("source", "file"), f"{path}: larger than {MAX_MODEL_BYTES // 2**20} MB")
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise SourceProblem(("source", "file"), f"{path}: not readable XML ({e})") from None
    return _kind(path, root), root


def _resolve_urdf_mesh(filename: str, base: Path) -> Path:
    """A URDF mesh filename as a path: relative to the URDF's folder; `package://PKG/rest` as `rest` under
    the URDF's folder or one of its parents (the layout of a ROS description package)."""
    if filename.startswith("file://"):
        return Path(filename[len("file://"):])
    if filename.startswith("package://"):
        rest = Path(filename[len("package://"):].split("/", 1)[-1])
        for folder in (base, *base.parents[:3]):
            if (folder / rest).is_file():
                return folder / rest
        return base / rest
    return base / filename


def _check_mesh(path: Path, named: str) -> None:
    if not path.is_file():
        raise SourceProblem(("source", "file"), f"mesh {named!r} not found (looked for {path})")
    if path.suffix.lower() not in MUJOCO_MESH_SUFFIXES:
        raise SourceProblem(("source", "file"), f"mesh {named!r}: MuJoCo reads {', '.join(MUJOCO_MESH_SUFFIXES)} "
                            f"meshes, not {path.suffix}; convert it, or replace it by primitives (as "
                            "tools/derive_valkyrie.py does)")


def _absolute_urdf_files(root: ET.Element, base: Path) -> None:
    for mesh in root.iter("mesh"):
        named = mesh.get("filename", "")
        p = _resolve_urdf_mesh(named, base)
        _check_mesh(p, named)
        mesh.set("filename", str(p.resolve()))


def _absolute_mjcf_files(root: ET.Element, base: Path) -> None:
    compiler = root.find("compiler")
    if compiler is None:
        compiler = ET.Element("compiler")
        root.insert(0, compiler)
    asset_dir = base / compiler.get("assetdir", "")
    mesh_dir = base / compiler.get("meshdir", compiler.get("assetdir", ""))
    tex_dir = base / compiler.get("texturedir", compiler.get("assetdir", ""))
    for tag, folder in (("mesh", mesh_dir), ("skin", asset_dir), ("hfield", asset_dir), ("texture", tex_dir)):
        for el in root.iter(tag):
            named = el.get("file")
            if named is None:
                continue
            p = folder / named
            if tag == "mesh":
                _check_mesh(p, named)
            elif not p.is_file():
                raise SourceProblem(("source", "file"), f"{tag} file {named!r} not found (looked for {p})")
            el.set("file", str(p.resolve()))
    if root.find(".//include") is not None:
        raise SourceProblem(("source", "file"), "the MJCF has <include> elements; give one self-contained file")


def _xyz_rpy(pose: Pose) -> tuple[str, str]:
    return " ".join(f"{x:.17g}" for x in pose.position_m), " ".join(f"{x:.17g}" for x in pose.rpy_rad)


def _place_mjcf_body(root: ET.Element, name: str, pose: Pose, loc: Loc) -> None:
    parents = {c: p for p in root.iter() for c in p}
    body = next((b for b in root.iter("body") if b.get("name") == name), None)
    if body is None:
        raise SourceProblem(loc, f"body {name!r} is not in the model")
    el: ET.Element | None = body
    while el is not None and el.tag == "body":
        moving = el.find("joint") if el.find("joint") is not None else el.find("freejoint")
        if moving is not None:
            raise SourceProblem(loc, f"body {name!r} moves with joint {moving.get('name', '(unnamed)')!r}; a base "
                                "is fixed to the model's root")
        el = parents.get(el)
    for attr in ("euler", "axisangle", "xyaxes", "zaxis"):
        body.attrib.pop(attr, None)
    body.set("pos", _xyz_rpy(pose)[0])
    body.set("quat", " ".join(f"{x:.17g}" for x in quat_wxyz_from_rotation(pose.R)))


def _place_urdf_link(root: ET.Element, name: str, pose: Pose, loc: Loc) -> None:
    by_child = {j.find("child").get("link"): j for j in root.iter("joint") if j.find("child") is not None}
    if name not in {link.get("name") for link in root.iter("link")}:
        raise SourceProblem(loc, f"link {name!r} is not in the model")
    joint, link = by_child.get(name), name
    if joint is None:
        raise SourceProblem(loc, f"link {name!r} is the model's root; place it with the top-level `base`")
    while joint is not None:
        if joint.get("type") != "fixed":
            raise SourceProblem(loc, f"link {name!r} moves with joint {joint.get('name')!r}; a base is fixed to "
                                "the model's root")
        link = joint.find("parent").get("link")
        joint = by_child.get(link)
    own = by_child[name]
    origin = own.find("origin")
    if origin is None:
        origin = ET.SubElement(own, "origin")
    origin.set("xyz", _xyz_rpy(pose)[0])
    origin.set("rpy", _xyz_rpy(pose)[1])


def _wrap_mjcf(root: ET.Element, pose: Pose) -> None:
    """Hang the MJCF's world content under body `capture_base` at `pose`, itself under an identity root body
    `capture_root`: pinocchio's MJCF parser reads one body tree and ignores its root body's own placement,
    so the model's own root bodies must not be that root."""
    world = root.find("worldbody")
    if world is None:
        return
    xyz, _ = _xyz_rpy(pose)
    quat = " ".join(f"{x:.17g}" for x in quat_wxyz_from_rotation(pose.R))
    outer = ET.Element("body", name=ROOT_BODY.replace("base", "root"))
    inner = ET.SubElement(outer, "body", name=ROOT_BODY, pos=xyz, quat=quat)
    for child in list(world):
        if child.tag in ("body", "geom", "site", "frame", "camera"):
            world.remove(child)
            inner.append(child)
    world.insert(0, outer)


def _place_urdf_root(root: ET.Element, pose: Pose) -> None:
    """Move the whole URDF model: a new root link `capture_base` holding the old root at `pose`."""
    xyz, rpy = _xyz_rpy(pose)
    children = {j.find("child").get("link") for j in root.iter("joint") if j.find("child") is not None}
    roots = [link.get("name") for link in root.iter("link") if link.get("name") not in children]
    if len(roots) != 1:
        raise SourceProblem(("source", "file"), f"the URDF has {len(roots)} root links {roots}; it needs one")
    root.append(ET.Element("link", name=ROOT_BODY))
    joint = ET.SubElement(root, "joint", name=f"{ROOT_BODY}_joint", type="fixed")
    ET.SubElement(joint, "origin", xyz=xyz, rpy=rpy)
    ET.SubElement(joint, "parent", link=ROOT_BODY)
    ET.SubElement(joint, "child", link=roots[0])


def prepare(path: Path, base: Pose, arm_bases: dict[str, tuple[str, Pose] | None]) -> ModelText:
    """The model file's text with absolute file names and the robot file's bases. `arm_bases` maps an arm
    to (body, pose) or None. Raises SourceProblem at the field the problem belongs to."""
    kind, root = read_model(path)
    folder = path.parent.resolve()
    (_absolute_mjcf_files if kind == "mjcf" else _absolute_urdf_files)(root, folder)
    for arm, placed in arm_bases.items():
        if placed is not None:
            place = _place_mjcf_body if kind == "mjcf" else _place_urdf_link
            place(root, placed[0], placed[1], ("arms", arm, "base", "body"))
    if kind == "mjcf":
        _wrap_mjcf(root, base)
    elif any(base.position_m) or any(base.rpy_rad):
        _place_urdf_root(root, base)
    return ModelText(kind, path, ET.tostring(root, encoding="unicode"))


def mujoco_urdf_text(text: str) -> str:
    """URDF text with MuJoCo's extension: keep fixed links as bodies (palm frames, bases), keep full paths,
    drop visuals (MuJoCo reads URDF's collision and visual geometry alike)."""
    root = ET.fromstring(text)
    ext = ET.SubElement(root, "mujoco")
    ET.SubElement(ext, "compiler", fusestatic="false", strippath="false", discardvisual="true")
    return ET.tostring(root, encoding="unicode")


def bad_model(path: Path, message: str) -> SourceProblem:
    """The problem of a model file a library refuses, at the robot file's `source.file`."""
    return SourceProblem(("source", "file"), f"{path}: the model file cannot be loaded: {message}")
