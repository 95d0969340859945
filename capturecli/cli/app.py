"""The `capture` command line: parse, call library code, report, map errors to exit codes."""

from __future__ import annotations

import sys
import traceback
from pathlib import Path

import typer

from capturecli import __version__
from capturecli.cli import basic, contact, postcontact, precontact, replay, robot, robustness, run, sweep
from capturecli.cli.common import err_console
from capturecli.errors import EXIT_FAILED, EXIT_SIGINT, CaptureError
from capturecli.fileio import guard_inputs, written_files
from capturecli.interrupts import Interrupted, handling_signals, pending

EXIT_CODES_HELP = (
    "Exit codes: 0 ok; 1 the computation failed (no path, simulation failure, failed sweep cases, internal "
    "error); 2 bad input (a scenario, sweep or artifact file is malformed, damaged or does not fit, a bad option "
    "or output path, an output folder locked by another run); 3 infeasible (the problem as posed has no "
    "solution, or the arms cannot carry the planned post-contact trajectory); 4 no space left on the device; "
    "130 interrupted (Ctrl-C, SIGINT); 143 stopped (SIGTERM)."
)

app = typer.Typer(
    name="capture",
    help="Plan, optimise and simulate a dual-arm robot capturing a heavy moving object.\n\n" + EXIT_CODES_HELP,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode="markdown",
    add_completion=True,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _readable_help() -> None:
    """--help names arguments by their metavars (SCENARIO, ARTIFACT) and options by theirs (FILE, SECONDS);
    typer would add Python types beside them (`<path>`, `<list[path]>`, `<bool>` for a flag)."""
    core = typer.core
    if not hasattr(core.TyperOption, "display_type_rich"):
        return  # another typer: its own help
    option_type = core.TyperOption.display_type_rich
    core.TyperArgument.display_type_rich = lambda self, ctx: None  # type: ignore[method-assign]
    core.TyperOption.display_type_rich = (  # type: ignore[method-assign]
        lambda self, ctx: None if self.is_flag and not self.metavar else option_type(self, ctx))


_readable_help()


def _version(value: bool) -> None:
    if value:
        typer.echo(f"capture {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show a traceback when something goes wrong."),
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                 help="Print the version and exit."),
) -> None:
    """Plan, optimise and simulate a dual-arm robot capturing a heavy moving object."""


for _module in (basic, postcontact, precontact, contact, replay, run, sweep, robustness, robot):
    _module.register(app)


def _report(e: CaptureError) -> None:
    err_console.print(f"[bold red]{e.label}:[/bold red] {e.message}", highlight=False, soft_wrap=True)
    for d in e.details:
        err_console.print(f"  - {d}", highlight=False, soft_wrap=True)


def _report_interrupt(e: Interrupted, written: list[Path]) -> None:
    kept = ", ".join([*map(str, dict.fromkeys(written)), *e.kept]) or "nothing"
    err_console.print(f"[bold red]interrupted[/bold red] by {e.name}: stopped; no temporary or partial file was left. "
                      f"Kept (complete): {kept}.", highlight=False, soft_wrap=True)


def main(argv: list[str] | None = None) -> None:
    """Entry point of the `capture` console script."""
    args = sys.argv[1:] if argv is None else argv
    debug = "--debug" in args
    try:
        # Standalone mode: usage errors print their own message and exit 2 (bad input).
        with guard_inputs(), handling_signals():  # no output may overwrite a file the command reads
            try:
                app(args=args, prog_name="capture")
            except Interrupted as e:
                _report_interrupt(e, written_files())
                sys.exit(e.exit_code)
            except Exception:  # noqa: BLE001 - raised because of a signal (e.g. an import it broke): the signal's
                signum = pending()
                if signum is None:
                    raise
                _report_interrupt(Interrupted(signum), written_files())
                sys.exit(Interrupted(signum).exit_code)
    except CaptureError as e:
        if debug:
            traceback.print_exc()
        _report(e)
        sys.exit(e.exit_code)
    except KeyboardInterrupt:  # outside the handlers' scope (cannot normally happen)
        err_console.print("interrupted; no partial file was left")
        sys.exit(EXIT_SIGINT)
    except Exception as e:  # noqa: BLE001 - the last line of defence: never a bare traceback
        if debug:
            traceback.print_exc()
        err_console.print(
            f"[bold red]internal error:[/bold red] {type(e).__name__}: {e}. This is a bug in capture "
            f"{__version__}; run again with --debug for a traceback and report it.",
            highlight=False, soft_wrap=True,
        )
        sys.exit(EXIT_FAILED)
