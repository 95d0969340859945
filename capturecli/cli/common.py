"""What every command shares: the consoles, the argument and option types, and how results are reported.

Conventions (every command): `-o/--output` names what a command writes; `--json` prints the command's
summary as one JSON document on stdout instead of the table (the same figures); `--quiet` prints neither
table nor progress (errors still go to stderr, the exit code says how it went). Progress goes to stderr:
a live bar on a terminal, plain log lines elsewhere (see cli.progress).
"""

from __future__ import annotations

import os
import shlex
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console, RenderableType
from rich.table import Table

from capturecli.data import Kind, examples, resolve_input
from capturecli.jsonio import to_json

# Off a terminal (CI logs, pipes) Rich would cut tables at 80 columns; print whole lines there instead
# (COLUMNS, if set, still wins).
LOG_WIDTH = 1000


def _console(stderr: bool) -> Console:
    c = Console(stderr=stderr)
    if not c.is_terminal and "COLUMNS" not in os.environ:
        c = Console(stderr=stderr, width=LOG_WIDTH)
    return c


console = _console(stderr=False)  # results, on stdout
err_console = _console(stderr=True)  # errors and progress, on stderr


def _scenario(value: Path) -> Path:
    return resolve_input(value, "scenario")


def _scenarios(values: list[Path]) -> list[Path]:
    return [resolve_input(v, "scenario") for v in values]


def _sweep(value: Path) -> Path:
    return resolve_input(value, "sweep")


def _shipped_names(kind: Kind) -> Callable[[str], list[str]]:
    """Shell completion of shipped names (the shell completes file names too)."""
    return lambda incomplete: [e.name for e in examples() if e.kind == kind and e.name.startswith(incomplete)]


_SHIPPED = "or the name of a shipped one (`capture examples --list`)"
ScenarioArg = Annotated[Path, typer.Argument(help=f"Scenario YAML file, {_SHIPPED}.", metavar="SCENARIO",
                                             show_default=False, callback=_scenario,
                                             autocompletion=_shipped_names("scenario"))]
ScenariosArg = Annotated[list[Path], typer.Argument(help=f"Scenario YAML files, {_SHIPPED}.",
                                                    metavar="SCENARIO", show_default=False, callback=_scenarios,
                                                    autocompletion=_shipped_names("scenario"))]
SweepArg = Annotated[Path, typer.Argument(help=f"Sweep YAML file, {_SHIPPED}.", metavar="SWEEP",
                                          show_default=False, callback=_sweep, autocompletion=_shipped_names("sweep"))]
OutputOpt = Annotated[Path, typer.Option("--output", "-o", metavar="FILE", help="Artifact (.mcap) to write.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON on stdout "
                                       "instead of the table (the same figures).")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="Print no summary and no progress "
                                        "(errors still go to stderr; the exit code says how it went).")]


def command_line() -> str:
    """The command as the user typed it, for an artifact's provenance."""
    return "capture " + shlex.join(sys.argv[1:])


def fmt_vec(v: object, digits: int = 3) -> str:
    """A short text of a vector, e.g. [0.04, 0, 0]."""
    import numpy as np

    arr = np.atleast_1d(np.asarray(v, dtype=float))
    return "[" + ", ".join(f"{x:.{digits}g}" for x in arr) + "]"


def key_value_table(title: str | None = None) -> Table:
    """The two-column "name: value" table every command prints its summary in."""
    t = Table(title=title, show_header=False, title_justify="left", box=None, pad_edge=False)
    t.add_column(style="bold cyan", no_wrap=True)
    t.add_column()
    return t


def report(data: Any, *renderables: RenderableType | str, json_out: bool = False, quiet: bool = False) -> None:
    """A command's result: `data` as JSON on stdout (--json), else the renderables (tables, lines), else
    nothing (--quiet). Strings are printed as they are (no markup, no highlighting, no wrapping)."""
    if json_out:
        sys.stdout.write(to_json(data, indent=1) + "\n")
        sys.stdout.flush()
        return
    if quiet:
        return
    for r in renderables:
        if isinstance(r, str):
            console.print(r, highlight=False, markup=False, soft_wrap=True)
        else:
            console.print(r)
