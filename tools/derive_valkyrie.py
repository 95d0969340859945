"""Derive the shipped Valkyrie model (capturecli/data/robots/valkyrie/) from NASA JSC's source data.

Reads the URDF and COLLADA meshes in ../shared/robots/valkyrie (val_description as republished in
gkjohnson/nasa-urdf-robots; see that folder's README on licence) and writes a self-contained URDF:
every link's inertial and every joint (origin, axis, limits) as the source has them, visuals, Gazebo and
transmission elements dropped, and each mesh collision replaced by one box fitted to the mesh's
vertices (the smaller of the box along the link's axes and the box along the vertices' principal axes).
The source's own primitive collisions (boxes, cylinders) are kept. No mesh is copied.

    python tools/derive_valkyrie.py [--source ../shared/robots/valkyrie] [--out capturecli/data/robots/valkyrie]
"""

from __future__ import annotations

import argparse
import hashlib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
# ../shared/robots/valkyrie beside the repository (or beside a folder above it, for a git worktree).
_SHARED = Path("shared") / "robots" / "valkyrie"
DEFAULT_SOURCE = next((p / _SHARED for p in ROOT.parents if (p / _SHARED).is_dir()), ROOT.parent / _SHARED)
DEFAULT_OUT = ROOT / "capturecli" / "data" / "robots" / "valkyrie"
URDF_NAME = "valkyrie_sim.urdf"
PACKAGE_PREFIX = "package://val_description/model/"
# Five sensor frames (IMU, cameras, force/torque) carry placeholder inertials of 1e-7 kg and 3e-22 kg m^2,
# which MuJoCo refuses (eigenvalues below its 1e-15 floor); they are dropped (0.5 mg in all).
PLACEHOLDER_MASS_KG = 1e-6
_C = "{http://www.collada.org/2005/11/COLLADASchema}"


def _floats(text: str | None) -> np.ndarray:
    return np.array([float(x) for x in (text or "").split()], dtype=float)


def _node_matrix(node: ET.Element) -> np.ndarray:
    """The 4x4 transform of one COLLADA <node> (its matrix/translate/rotate/scale elements, in order)."""
    T = np.eye(4)
    for child in node:
        tag = child.tag.removeprefix(_C)
        v = _floats(child.text)
        if tag == "matrix":
            T = T @ v.reshape(4, 4)
        elif tag == "translate":
            M = np.eye(4)
            M[:3, 3] = v
            T = T @ M
        elif tag == "scale":
            T = T @ np.diag([*v, 1.0])
        elif tag == "rotate":
            axis, angle = v[:3] / np.linalg.norm(v[:3]), np.radians(v[3])
            K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            M = np.eye(4)
            M[:3, :3] = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
            T = T @ M
    return T


def collada_vertices(path: Path) -> np.ndarray:
    """Every vertex (n, 3) of a COLLADA file in metres, in the file's root frame (node transforms and the
    asset's unit applied; Z_UP assumed, as every Valkyrie mesh declares)."""
    root = ET.parse(path).getroot()
    unit = root.find(f"{_C}asset/{_C}unit")
    scale = float(unit.get("meter", "1")) if unit is not None else 1.0
    up = root.find(f"{_C}asset/{_C}up_axis")
    if up is not None and (up.text or "").strip() != "Z_UP":
        raise SystemExit(f"{path}: up axis {up.text!r}; only Z_UP is handled")
    positions: dict[str, np.ndarray] = {}
    for geom in root.iter(f"{_C}geometry"):
        mesh = geom.find(f"{_C}mesh")
        if mesh is None:
            continue
        sources = {s.get("id"): _floats(s.findtext(f"{_C}float_array")) for s in mesh.findall(f"{_C}source")}
        verts = mesh.find(f"{_C}vertices")
        src = next(i.get("source", "")[1:] for i in verts.findall(f"{_C}input") if i.get("semantic") == "POSITION")
        positions[geom.get("id", "")] = sources[src].reshape(-1, 3)
    out: list[np.ndarray] = []

    def walk(node: ET.Element, T: np.ndarray) -> None:
        T = T @ _node_matrix(node)
        for inst in node.findall(f"{_C}instance_geometry"):
            p = positions[inst.get("url", "")[1:]]
            out.append(p @ T[:3, :3].T + T[:3, 3])
        for child in node.findall(f"{_C}node"):
            walk(child, T)

    for scene in root.iter(f"{_C}visual_scene"):
        for node in scene.findall(f"{_C}node"):
            walk(node, np.eye(4))
    if not out:
        raise SystemExit(f"{path}: no geometry instanced in its scene")
    return np.vstack(out) * scale


def _rpy_from_rotation(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    pitch = float(np.arcsin(-np.clip(R[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(R[2, 1], R[2, 2]))
    yaw = float(np.arctan2(R[1, 0], R[0, 0]))
    return roll, pitch, yaw


def _rotation_from_rpy(rpy: np.ndarray) -> np.ndarray:
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def fit_box(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The smaller of two boxes holding every point: along the frame's axes, and along the points'
    principal axes. Returns (centre (3,), rotation (3, 3) of the box in the points' frame, full sizes (3,))."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    best = ((lo + hi) / 2, np.eye(3), hi - lo)
    centred = points - points.mean(axis=0)
    _, vecs = np.linalg.eigh(centred.T @ centred)
    if np.linalg.det(vecs) < 0:
        vecs[:, 0] = -vecs[:, 0]
    local = points @ vecs
    plo, phi = local.min(axis=0), local.max(axis=0)
    if np.prod(phi - plo) < 0.95 * np.prod(hi - lo):  # principal axes only when clearly tighter
        best = (vecs @ ((plo + phi) / 2), vecs, phi - plo)
    return best


def _f(values: object) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.atleast_1d(np.asarray(values, dtype=float)))


def _box_collision(origin: ET.Element | None, mesh: ET.Element, meshes: Path) -> ET.Element:
    """A <collision> box fitted to a mesh collision (its origin and scale applied)."""
    filename = mesh.get("filename", "")
    if not filename.startswith(PACKAGE_PREFIX):
        raise SystemExit(f"unexpected mesh path {filename!r}")
    pts = collada_vertices(meshes / filename[len(PACKAGE_PREFIX):])
    pts = pts * _floats(mesh.get("scale", "1 1 1"))
    xyz = _floats(origin.get("xyz", "0 0 0")) if origin is not None else np.zeros(3)
    rpy = _floats(origin.get("rpy", "0 0 0")) if origin is not None else np.zeros(3)
    R0 = _rotation_from_rpy(rpy)
    pts = pts @ R0.T + xyz  # in the link frame
    centre, R, size = fit_box(pts)
    col = ET.Element("collision")
    ET.SubElement(col, "origin", xyz=_f(centre), rpy=_f(_rpy_from_rotation(R)))
    geometry = ET.SubElement(col, "geometry")
    ET.SubElement(geometry, "box", size=_f(np.maximum(size, 1e-4)))
    return col


def derive(source: Path) -> tuple[str, int]:
    """The derived URDF text and the number of mesh collisions replaced by boxes."""
    root = ET.parse(source / "robots" / URDF_NAME).getroot()
    out = ET.Element("robot", name=root.get("name", "valkyrie"))
    fitted = 0
    for el in root:
        if el.tag == "link":
            link = ET.SubElement(out, "link", name=el.get("name", ""))
            inertial = el.find("inertial")
            if inertial is not None and float(inertial.find("mass").get("value", "0")) >= PLACEHOLDER_MASS_KG:
                link.append(inertial)
            for col in el.findall("collision"):
                mesh = col.find("geometry/mesh")
                if mesh is None:
                    link.append(col)
                else:
                    link.append(_box_collision(col.find("origin"), mesh, source))
                    fitted += 1
        elif el.tag == "joint":
            joint = ET.SubElement(out, "joint", name=el.get("name", ""), type=el.get("type", ""))
            for tag in ("origin", "parent", "child", "axis", "limit"):
                sub = el.find(tag)
                if sub is not None:
                    joint.append(sub)
    ET.indent(out, space="  ")
    digest = hashlib.sha256((source / "robots" / URDF_NAME).read_bytes()).hexdigest()
    header = (
        '<?xml version="1.0"?>\n'
        "<!-- Derived by tools/derive_valkyrie.py from NASA JSC's val_description (valkyrie_sim.urdf as\n"
        "     republished in github.com/gkjohnson/nasa-urdf-robots, sha256 " + digest[:16] + "...): inertials,\n"
        "     joints and limits as the source has them; mesh collisions replaced by fitted boxes; no meshes.\n"
        "     Third-party data: see SOURCE.md beside this file. Do not edit: regenerate with the tool. -->\n"
    )
    return header + ET.tostring(out, encoding="unicode") + "\n", fitted


SOURCE_MD = """# Valkyrie: where this data comes from

`valkyrie.urdf` is derived by `tools/derive_valkyrie.py` from NASA Johnson Space Center's
`val_description` (the Valkyrie humanoid's simulation model, `valkyrie_sim.urdf`, generated by xacro and
republished pre-built in the public repository github.com/gkjohnson/nasa-urdf-robots, which states that
its derived files keep the licence of their original source). No licence file came with the source data:
treat this as third-party data from NASA JSC, and name that source with anything made from it.

What was kept: every link's inertial (mass, centre of mass, inertia; but five sensor frames' 1e-7 kg
placeholders, which MuJoCo refuses) and every joint (origin, axis, limits: position, velocity, effort)
exactly as the source has them. What was changed: visual elements,
Gazebo and transmission elements dropped; each of the {fitted} mesh collisions replaced by one box fitted to
the mesh's vertices (the smaller of the box along the link's axes and the box along the vertices'
principal axes), the source's primitive collisions kept. No mesh is copied.
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=DEFAULT_SOURCE)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = parser.parse_args()
    text, fitted = derive(args.source)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "valkyrie.urdf").write_text(text)
    (args.out / "SOURCE.md").write_text(SOURCE_MD.replace("{fitted}", str(fitted)))
    print(f"wrote {args.out / 'valkyrie.urdf'} ({fitted} mesh collisions as boxes) and SOURCE.md")


if __name__ == "__main__":
    main()
