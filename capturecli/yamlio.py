"""Load YAML into strict pydantic models with errors that point at the file, line and field.

Used for every YAML the tool reads (scenarios, sweeps), so all of them report problems the same way.
"""

from __future__ import annotations

import hashlib
import json
import re
import stat
import typing
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from capturecli.errors import BadInput
from capturecli.fileio import note_input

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


# Bounds on what a YAML file may make the loader build (a scenario is ~100 nodes, 3 levels deep): an alias
# bomb or a deeply nested file is refused in milliseconds instead of exhausting memory (docs/reliability.md).
MAX_YAML_BYTES = 1024 * 1024
MAX_DEPTH = 32
MAX_NODES = 100_000  # nodes after expanding every alias
_FLOW_RUN = re.compile(r"[\[{](?:\s*[\[{]){" + str(MAX_DEPTH) + "}")

_YAML11_NUMBER = (
    (re.compile(r"^[-+]?0[0-9]+$"), "an integer with a leading zero, which YAML 1.1 reads as octal and YAML 1.2 as "
     "decimal; write it without the leading zero (or 0o17 for octal)"),
    (re.compile(r"^[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?$"), "a base-60 number, which YAML 1.1 reads as "
     "a number (1:30 = 90) and YAML 1.2 as text; write the number itself"),
    (re.compile(r"^[-+]?(?=[0-9_.]*[0-9])[0-9.]*_[0-9_.]*(?:[eE][-+]?[0-9]+)?$"), "a number with "
     "underscores, which YAML 1.1 reads as a number and YAML 1.2 as text; write it without underscores"),
    (re.compile(r"^[-+]?0b[01_]+$"), "a YAML 1.1 binary integer, which YAML 1.2 reads as text; write it in decimal"),
)


def _mark(node: yaml.Node | yaml.Event) -> str:
    m = node.start_mark
    return f"line {m.line + 1}, column {m.column + 1}"


def _check_tree(root: yaml.Node, source: str, kind: str) -> None:
    """One pass over the node graph (iterative, aliases shared): refuse cycles (a self-referencing alias),
    nesting deeper than MAX_DEPTH, more than MAX_NODES nodes once aliases are expanded, duplicate keys, and
    plain scalars that YAML 1.1 and YAML 1.2 read differently."""
    size: dict[int, int] = {}  # expanded node count of each finished node
    depth: dict[int, int] = {}  # expanded depth below each finished node
    on_path: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        nid = id(node)
        if isinstance(node, yaml.ScalarNode):
            if nid not in size:
                if node.style is None and node.tag in ("tag:yaml.org,2002:str", "tag:yaml.org,2002:int"):
                    for pattern, what in _YAML11_NUMBER:
                        if pattern.match(node.value):
                            raise BadInput(f"{source}: {_mark(node)}: {node.value!r} is {what}.")
                size[nid], depth[nid] = 1, 0
            continue
        children = [c for kv in node.value for c in kv] if isinstance(node, yaml.MappingNode) else list(node.value)
        if children_done:
            on_path.discard(nid)
            size[nid] = 1 + sum(size[id(c)] for c in children)
            depth[nid] = 1 + max((depth[id(c)] for c in children), default=0)
            if size[nid] > MAX_NODES:
                raise BadInput(f"{source}: {_mark(node)}: this expands to more than {MAX_NODES:,} values once its "
                               f"aliases are expanded (an alias bomb?); no {kind} needs that many.")
            if depth[nid] > MAX_DEPTH:
                raise BadInput(f"{source}: {_mark(node)}: nested more than {MAX_DEPTH} levels deep; no {kind} "
                               "needs that.")
            continue
        if nid in size:
            continue
        if nid in on_path:
            raise BadInput(f"{source}: {_mark(node)}: an alias refers to a collection that contains it (a "
                           "self-referencing alias); such a value has no end.")
        if len(on_path) >= MAX_DEPTH:
            raise BadInput(f"{source}: {_mark(node)}: nested more than {MAX_DEPTH} levels deep; no {kind} "
                           "needs that.")
        if isinstance(node, yaml.MappingNode):
            seen: dict[str, yaml.Node] = {}
            for key, _ in node.value:
                k = key.value if isinstance(key, yaml.ScalarNode) else None
                if k is not None and k in seen:
                    raise BadInput(
                        f"{source}: {_mark(key)}: duplicate key {k!r} (first at line "
                        f"{seen[k].start_mark.line + 1}); each key may appear once."
                    )
                if k is not None:
                    seen[k] = key
        on_path.add(nid)
        stack.append((node, True))
        stack.extend((c, False) for c in reversed(children))


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader with the YAML 1.2 core schema's implicit types: `5e0`, `1e-3` and `.5` are
    floats; integers are decimal (`0o17` octal, `0x1f` hex); only true/false are booleans and only null/~ is
    null; everything else (`yes`, `on`, `1:30`, `010` when quoted) is text. Forms YAML 1.1 reads as numbers
    are refused by _check_tree rather than read silently one way or the other."""


_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (
        "tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool", "tag:yaml.org,2002:null")]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))
_Loader.add_implicit_resolver("tag:yaml.org,2002:null", re.compile(r"^(?:~|null|Null|NULL|)$"), ["~", "n", "N", ""])
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:int", re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$"), list("-+0123456789"))
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?
                 |[-+]?\.(?:inf|Inf|INF)
                 |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def _construct_int(loader: yaml.SafeLoader, node: yaml.Node) -> int:
    """YAML 1.2 core integers: decimal (leading zeros refused before this), 0o octal, 0x hexadecimal."""
    text = str(loader.construct_scalar(node))  # type: ignore[arg-type]
    if text.startswith("0o"):
        return int(text[2:], 8)
    if text.startswith("0x"):
        return int(text[2:], 16)
    return int(text, 10)


_Loader.add_constructor("tag:yaml.org,2002:int", _construct_int)


def _check_nesting(text: str, source: str, kind: str) -> None:
    """Refuse nesting deeper than MAX_DEPTH from the event stream (PyYAML's parser keeps a stack, its
    composer recurses: a file 5,000 levels deep would take seconds to fail there)."""
    opened = _FLOW_RUN.search(text)  # the parser looks ahead over a run of flow openers quadratically
    if opened is not None:
        line = text.count("\n", 0, opened.start()) + 1
        raise BadInput(f"{source}: line {line}: nested more than {MAX_DEPTH} levels deep; no {kind} "
                       "needs that.")
    depth = 0
    for event in yaml.parse(text, Loader=_Loader):
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_DEPTH:
                raise BadInput(f"{source}: {_mark(event)}: nested more than {MAX_DEPTH} levels deep; no {kind} "
                               "needs that.")
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1


def parse_yaml(text: str, source: str, kind: str = "scenario or sweep file") -> tuple[Any, yaml.Node | None]:
    """Parse YAML text into plain data and its node tree (for line numbers). Raises BadInput, also for files
    beyond the loader's bounds (size, depth, expanded aliases) and YAML 1.1-only number forms."""
    if len(text) > MAX_YAML_BYTES:
        raise BadInput(f"{source}: {len(text):,} characters; a {kind} is at most "
                       f"{MAX_YAML_BYTES:,} (they are a few kB).")
    try:
        _check_nesting(text, source, kind)
        loader = _Loader(text)
        try:
            node = loader.get_single_node()
            if node is not None:
                _check_tree(node, source, kind)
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
    except (ValueError, OverflowError) as e:  # a constructor on an out-of-range value (e.g. a timestamp)
        raise BadInput(f"{source}: a value cannot be read ({e}).") from None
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
        if i + 1 < len(parts) and parts[i + 1] == part and isinstance(part, str):
            i += 1  # a union tag named like its field (motion type `waypoints` holding `waypoints`)
            continue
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


def located_problems(source: str, node: yaml.Node | None, problems: list[tuple[Loc, str]],
                     what: str = "file") -> BadInput:
    """A BadInput naming each problem's field path and YAML line, as validation errors do: for problems found
    after validation (e.g. a name the file gives that a model file it points at does not have)."""
    out = []
    for loc, msg in problems:
        path, n, _ = _locate(node, loc)
        m = n.start_mark if n is not None else None
        out.append(_Problem(_dotted(path), m and m.line + 1, m and m.column + 1, msg).render())
    k = len(out)
    return BadInput(f"{source}: this {what} is not valid ({k} problem{'s' if k != 1 else ''}):", details=out)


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


def read_text_file(path: Path, what: str = "file") -> str:
    """A small text file's content (UTF-8): refused before reading if it is not a regular file (a FIFO or a
    device would block or never end) or larger than MAX_YAML_BYTES. Raises BadInput (exit 2)."""
    note_input(path)
    try:
        st = path.stat()
    except FileNotFoundError:
        raise BadInput(f"{path}: no such file.") from None
    except (OSError, RuntimeError) as e:  # RuntimeError: a loop of symbolic links (Python < 3.13)
        raise BadInput(f"{path}: cannot read this {what} ({e}).") from None
    if not stat.S_ISREG(st.st_mode):
        raise BadInput(f"{path}: not a regular file (a folder, FIFO or device); a {what} is a YAML file.")
    if st.st_size > MAX_YAML_BYTES:
        raise BadInput(f"{path}: {st.st_size:,} bytes; a {what} is at most {MAX_YAML_BYTES:,} (they are a few kB).")
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: cannot read this {what} ({e}).") from None


def load_model_and_node(path: str | Path, cls: type[M], what: str = "file") -> tuple[M, yaml.Node | None]:
    """Read a YAML file into a strict model, with its node tree (for line numbers of later problems).
    Raises BadInput (exit 2) for any problem."""
    p = Path(path)
    data, node = parse_yaml(read_text_file(p, what), str(p), what)
    return validate_data(data, cls, str(p), node, what), node


def load_model(path: str | Path, cls: type[M], what: str = "file") -> M:
    """Read a YAML file into a strict model. Raises BadInput (exit 2) for any problem."""
    return load_model_and_node(path, cls, what)[0]


def canonical_json(model: BaseModel) -> str:
    """The model's full content (defaults included) as canonical JSON: the basis of content hashes."""
    return _canonical(model.model_dump(mode="json"))


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=True)


def canonical_hash(data: Any) -> str:
    """sha256 (hex) of plain data's canonical JSON."""
    return hashlib.sha256(_canonical(data).encode()).hexdigest()


def content_hash(model: BaseModel, exclude: set[str] | None = None) -> str:
    """sha256 (hex) of the canonical JSON: equal for equal content, whatever the YAML's layout."""
    return canonical_hash(model.model_dump(mode="json"))


def to_yaml(model: BaseModel) -> str:
    """The model's full content as YAML (defaults written out)."""
    return yaml.safe_dump(model.model_dump(mode="json"), sort_keys=False, allow_unicode=True)
