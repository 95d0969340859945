"""The files shipped with the tool (package data): example scenarios and sweeps, the input files' JSON
Schemas, the Foxglove layout and the robots (robot files and their model files, docs/robots.md). This
package folder is their one copy; the repository's top-level `scenarios/`, `sweeps/`, `schemas/` and
`foxglove/` are links to it.

`resolve_input` lets every command that takes a scenario or sweep file accept a shipped name instead
(`paper_va_5kg`, `paper_fig8.yaml`): an existing file always wins.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path
from typing import Literal, NamedTuple

from capturecli.errors import BadInput

Kind = Literal["scenario", "sweep"]
_FOLDER: dict[Kind, str] = {"scenario": "scenarios", "sweep": "sweeps"}


def data_dir(name: str) -> Path:
    """A shipped folder: `scenarios`, `sweeps`, `schemas`, `foxglove` or `robots` (a real directory on disk: the
    package is installed unzipped, as pip does)."""
    return Path(str(files(__name__).joinpath(name)))


class Example(NamedTuple):
    """A shipped scenario or sweep: its name (the file's stem), kind, path and the start of its
    description."""

    name: str
    kind: Kind
    path: Path
    description: str


SUMMARY_CHARS = 40


def _summary(path: Path) -> str:
    """The start of the file's `description`: its first sentences, at least SUMMARY_CHARS long."""
    from capturecli.yamlio import parse_yaml

    data, _ = parse_yaml(path.read_text(), str(path))
    text = " ".join(str(data.get("description", "")).split()) if isinstance(data, dict) else ""
    out = ""
    for sentence in text.split(". "):
        out = f"{out} {sentence.rstrip('.')}.".strip()
        if len(out) >= SUMMARY_CHARS:
            break
    return out


def examples() -> list[Example]:
    """Every shipped scenario and sweep, scenarios first, by name."""
    out = []
    for kind, folder in _FOLDER.items():
        for p in sorted(data_dir(folder).glob("*.yaml")):
            out.append(Example(p.stem, kind, p, _summary(p)))
    return out


def find_example(name: str, kind: Kind | None = None) -> Example | None:
    """The shipped example called `name` (with or without `.yaml`), of `kind` if given."""
    stem = name[:-5] if name.endswith(".yaml") else name
    return next((e for e in examples() if e.name == stem and (kind is None or e.kind == kind)), None)


def resolve_input(path: Path, kind: Kind) -> Path:
    """`path` if it exists, else the shipped scenario (or sweep) of that name. Raises BadInput naming both
    and the shipped names when neither exists."""
    if path.exists() or path.parent != Path("."):
        return path
    ex = find_example(path.name, kind)
    if ex is not None:
        return ex.path
    names = ", ".join(e.name for e in examples() if e.kind == kind)
    raise BadInput(f"{path}: no such file, and no shipped {kind} of that name (shipped: {names}; "
                   f"`capture examples --list`).")
