"""Load YAML into strict pydantic models with errors that point at the file, line and field.

Used for every YAML the tool reads (scenarios, sweeps), so all of them report problems the same way.
"""

from __future__ import annotations

import hashlib
import json
import re
import typing
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from capturecli.errors import BadInput

M = TypeVar("M", bound=BaseModel)
Loc = tuple[str | int, ...]


class FieldProblems(ValueError):
    """Raised by model validators for cross-field problems, each with the field path it belongs to
    (relative to the model that raised it), so the loader can point at the YAML line."""

    def __init__(self, problems: list[tuple[Loc, str]]) -> None:
        super().__init__("; ".join(f"{'.'.join(map(str, loc))}: {msg}" for loc, msg in problems))
        self.problems = problems


class _Problem(typing.NamedTuple):
    path: str
    line: int | None
    column: int | None
    message: str

    def render(self) -> str:
        where = f" (line {self.line}, column {self.column})" if self.line is not None else ""
        return f"{self.path or '<top level>'}{where}: {self.message}"


def _check_duplicate_keys(node: yaml.Node, source: str) -> None:
    if isinstance(node, yaml.MappingNode):
        seen: dict[str, yaml.Node] = {}
        for key, value in node.value:
            k = key.value if isinstance(key, yaml.ScalarNode) else None
            if k is not None and k in seen:
                m = key.start_mark
                raise BadInput(
                    f"{source}: line {m.line + 1}, column {m.column + 1}: duplicate key {k!r} "
                    f"(first at line {seen[k].start_mark.line + 1}); each key may appear once."
                )
            if k is not None:
                seen[k] = key
            _check_duplicate_keys(value, source)
    elif isinstance(node, yaml.SequenceNode):
        for item in node.value:
            _check_duplicate_keys(item, source)


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2's floats: `5e0`, `1e-3` and `.5` are numbers, not strings."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                 |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                 |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                 |[-+]?\.(?:inf|Inf|INF)
                 |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def parse_yaml(text: str, source: str) -> tuple[Any, yaml.Node | None]:
    """Parse YAML text into plain data and its node tree (for line numbers). Raises BadInput."""
    try:
        loader = _Loader(text)
        try:
            node = loader.get_single_node()
            if node is not None:
                _check_duplicate_keys(node, source)
            data = loader.construct_document(node) if node is not None else None
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        what = " ".join(str(x) for x in (e.context, e.problem) if x)
        raise BadInput(f"{source}: {where}this is not valid YAML ({what}).") from None
    except yaml.YAMLError as e:
        raise BadInput(f"{source}: this is not valid YAML ({e}).") from None
    return data, node


def _locate(node: yaml.Node | None, loc: Loc) -> tuple[list[str | int], yaml.Node | None, bool]:
    """Follow a pydantic error location through the YAML node tree.

    Returns the path actually present in the file (union tags dropped), the deepest node reached, and
    whether the whole location was found."""
    path: list[str | int] = []
    parts = list(loc)
    i = 0
    while i < len(parts):
        part = parts[i]
        child = None
        if isinstance(node, yaml.MappingNode) and isinstance(part, str):
            for k, v in node.value:
                if isinstance(k, yaml.ScalarNode) and k.value == part:
                    child = v
                    break
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int) and 0 <= part < len(node.value):
            child = node.value[part]
        if child is None:
            # A union tag such as 'constant_velocity' sits in the error path but not in the file.
            if i + 1 < len(parts) and isinstance(node, yaml.MappingNode):
                i += 1
                continue
            path.append(part)
            return path, node, False
        path.append(part)
        node = child
        i += 1
    return path, node, True


def _dotted(path: list[str | int]) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 70 else text[:67] + "..."


def _message(err: dict[str, Any], found: bool) -> str:
    kind = err["type"]
    if kind == "missing":
        return "this field is required but missing"
    if kind == "extra_forbidden":
        return "unknown key (check its spelling; unknown keys are errors)"
    msg = err["msg"]
    for prefix in ("Value error, ", "Assertion failed, "):
        if msg.startswith(prefix):
            msg = msg[len(prefix):]
    msg = msg.replace("Input should be", "must be").replace("Input tag", "tag")
    if kind.startswith("value_error") or kind.startswith("union_tag"):
        return msg
    return f"{msg}; got {_short(err.get('input'))}" if found or "input" in err else msg


def _problems(exc: ValidationError, node: yaml.Node | None) -> list[_Problem]:
    out: list[_Problem] = []
    for err in exc.errors():
        cause = err.get("ctx", {}).get("error")
        if isinstance(cause, FieldProblems):
            for loc, msg in cause.problems:
                path, n, _ = _locate(node, tuple(err["loc"]) + tuple(loc))
                m = n.start_mark if n is not None else None
                out.append(_Problem(_dotted(path), m and m.line + 1, m and m.column + 1, msg))
            continue
        path, n, found = _locate(node, tuple(err["loc"]))
        m = n.start_mark if n is not None else None
        out.append(_Problem(_dotted(path), m and m.line + 1, m and m.column + 1, _message(err, found)))
    return out


def validate_data(data: Any, cls: type[M], source: str, node: yaml.Node | None = None, what: str = "file") -> M:
    """Validate plain data into `cls`, raising BadInput with one line per problem."""
    if not isinstance(data, dict):
        raise BadInput(
            f"{source}: expected a YAML mapping of {what} fields at the top level, got "
            f"{type(data).__name__ if data is not None else 'an empty file'}."
        )
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        problems = _problems(exc, node)
        n = len(problems)
        raise BadInput(
            f"{source}: this {what} is not valid ({n} problem{'s' if n != 1 else ''}):",
            details=[p.render() for p in problems],
        ) from None


def load_model(path: str | Path, cls: type[M], what: str = "file") -> M:
    """Read a YAML file into a strict model. Raises BadInput (exit 2) for any problem."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise BadInput(f"{p}: no such file.") from None
    except (OSError, UnicodeDecodeError) as e:
        raise BadInput(f"{p}: cannot read this {what} ({e}).") from None
    data, node = parse_yaml(text, str(p))
    return validate_data(data, cls, str(p), node, what)


def canonical_json(model: BaseModel, exclude: set[str] | None = None) -> str:
    """The model's full content (defaults included; top-level fields in `exclude` left out) as canonical JSON:
    the basis of content hashes."""
    data = model.model_dump(mode="json", exclude=exclude)
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=True)


def content_hash(model: BaseModel, exclude: set[str] | None = None) -> str:
    """sha256 (hex) of the canonical JSON: equal for equal content, whatever the YAML's layout."""
    return hashlib.sha256(canonical_json(model, exclude).encode()).hexdigest()


def to_yaml(model: BaseModel) -> str:
    """The model's full content as YAML (defaults written out)."""
    return yaml.safe_dump(model.model_dump(mode="json"), sort_keys=False, allow_unicode=True)
