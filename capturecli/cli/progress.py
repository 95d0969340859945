"""Progress of long work, on stderr: a live Rich bar on an interactive terminal, plain log lines elsewhere
(CI logs, pipes, files), nothing with --quiet.

Work is a stage (`capture run (paper_va_5kg)`) made of steps (`3/4 simulate-contact`); a step may know how
much it has to do (`total`, e.g. 20 s of simulated time), and then its lines give the percent done and the
estimated time left, e.g.

    simulate-contact: 45%, t = 9.0 / 20 s, 0.4 s elapsed, ETA 0.5 s

A line comes when the stage starts, at every new step, at most every LOG_INTERVAL_S within a step, and when
the stage ends.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager

from rich.progress import BarColumn, Progress, ProgressColumn, Task, TaskID, TextColumn, TimeElapsedColumn
from rich.text import Text

from capturecli.cli.common import err_console

LOG_INTERVAL_S = 5.0


def _seconds(s: float) -> str:
    return f"{s:.1f} s" if s < 120 else f"{s / 60:.1f} min"


def _eta(fraction: float, elapsed_s: float) -> str:
    return f"ETA {_seconds(elapsed_s * (1.0 - fraction) / fraction)}" if 0.0 < fraction < 1.0 else ""


class _PercentEta(ProgressColumn):
    """`45% ETA 0.5 s` for a step that knows its total, nothing otherwise."""

    def render(self, task: Task) -> Text:
        if not task.total:
            return Text("")
        f = min(task.completed / task.total, 1.0)
        return Text(f"{f:4.0%} {_eta(f, task.elapsed or 0.0)}".rstrip())


class StageProgress:
    """How far one stage is: `step(name, total)` starts a step, `update(completed, note)` reports within it."""

    def __init__(self, stage: str, total: float | None = None, *, quiet: bool = False,
                 interactive: bool | None = None) -> None:
        self.stage, self.quiet = stage, quiet
        self.interactive = err_console.is_interactive if interactive is None else interactive
        self._t0 = time.monotonic()
        self._step, self._total, self._completed = "", total, 0.0
        self._step_t0 = self._t0
        self._last_log = -1.0e9
        self._bar: Progress | None = None
        self._task: TaskID | None = None

    def __enter__(self) -> StageProgress:
        if self.quiet:
            return self
        if self.interactive:
            self._bar = Progress(TextColumn("{task.description}"), BarColumn(), _PercentEta(), TimeElapsedColumn(),
                                 console=err_console, transient=True)
            self._bar.start()
            self._task = self._bar.add_task(self.stage, total=self._total)
        else:
            self._log("started")
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        if self._bar is not None:
            self._bar.stop()
        elif not self.quiet:
            self._line("done" if exc_type is None else "stopped", f"after {_seconds(time.monotonic() - self._t0)}")

    def _line(self, *parts: str) -> None:
        err_console.print(f"{self.stage}: " + ", ".join(p for p in parts if p), highlight=False, markup=False,
                          soft_wrap=True)

    def _log(self, note: str = "") -> None:
        now = time.monotonic()
        parts = [self._step]
        if self._total:
            f = min(max(self._completed / self._total, 0.0), 1.0)
            parts.append(f"{f:.0%}")
            parts += [note, f"{_seconds(now - self._t0)} elapsed", _eta(f, now - self._step_t0)]
        else:
            parts += [note, f"{_seconds(now - self._t0)} elapsed"]
        self._line(*parts)
        self._last_log = now

    def _show(self, note: str) -> None:
        if self._bar is not None and self._task is not None:
            desc = ": ".join(p for p in (self.stage, self._step, note) if p)
            self._bar.update(self._task, total=self._total, completed=self._completed, description=desc)

    def step(self, name: str, total: float | None = None) -> None:
        """Start a new step (of `total` units of work, if known)."""
        self._step, self._total, self._completed = name, total, 0.0
        self._step_t0 = time.monotonic()
        if self.quiet:
            return
        if self._bar is not None:
            if self._task is not None:
                self._bar.reset(self._task, total=total)
            self._show("")
        else:
            self._log()

    def update(self, completed: float | None = None, note: str = "") -> None:
        """Record how much of the step (or stage) is done, and what it is doing now."""
        if completed is not None:
            self._completed = completed
        if self.quiet:
            return
        if self._bar is not None:
            self._show(note)
        elif time.monotonic() - self._last_log >= LOG_INTERVAL_S:
            self._log(note)


@contextmanager
def stage_progress(stage: str, total: float | None = None, *, quiet: bool = False) -> Iterator[StageProgress]:
    """`with stage_progress("simulate-contact", 20.0) as p: ... p.update(t, f"t = {t:.1f} s")`."""
    with StageProgress(stage, total, quiet=quiet) as p:
        yield p
