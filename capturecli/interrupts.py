"""SIGINT (Ctrl-C) and SIGTERM: stop promptly, leave no temporary file, exit 130 / 143, say what was kept.

`handling_signals()` (the CLI wraps every command in it) turns both signals into `Interrupted` raised in
the main thread; `finally` blocks on the way out delete temporary files
(capturecli.fileio). Native code that polls for Ctrl-C and swallows the exception (casadi turns it into a
solver stop and carries on) cannot hide it: the signal is also recorded, and `check()` raises it again
where the tool publishes a result (fileio, before every rename into place) and between pipeline stages, so
an interrupted command never finishes as if nothing happened.

A second signal while the first is being handled only records itself; a third exits at once.

`worker_init()` prepares a sweep worker process: it ignores SIGINT (the parent stops the sweep), turns
SIGTERM into Interrupted (the parent terminates its workers that way), and dies with its parent
(Linux: prctl(PR_SET_PDEATHSIG, SIGKILL), kernel-enforced even while native code holds the GIL; elsewhere a
watchdog thread that notices the parent's death within a second).
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

from capturecli.errors import EXIT_SIGINT, EXIT_SIGTERM

SIGNAL_EXIT = {signal.SIGINT: EXIT_SIGINT, signal.SIGTERM: EXIT_SIGTERM}
_received: list[int] = []  # signals received since the handlers were installed
_raised: list[int] = []  # the signal raised as Interrupted (at most one per scope)
_deferred: list[int] = []  # signals that arrived during an import, to be delivered again


class Interrupted(BaseException):
    """The command was stopped by a signal; `exit_code` is 128 + the signal number. A BaseException like
    KeyboardInterrupt (no `except Exception` catches it), but not one: typer turns a KeyboardInterrupt into a
    silent exit 130, even for SIGTERM."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.kept: list[str] = []  # what the interrupted work kept, beyond the files it published
        self.exit_code = SIGNAL_EXIT.get(signal.Signals(signum), 128 + signum)

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name


IMPORT_RETRY_S = 0.05  # how soon a signal that arrived during an import is delivered again


def _importing(frame: FrameType | None) -> bool:
    """Whether Python is inside an import (a native module's initialisation may be running our handler)."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def _handler(signum: int, frame: FrameType | None) -> None:
    redelivered = signum in _deferred
    if redelivered:
        _deferred.remove(signum)
    else:
        _received.append(signum)
    if _worker and not _case_running:  # an idle sweep worker has nothing to clean up
        os._exit(SIGNAL_EXIT.get(signal.Signals(signum), 128 + signum))
    if len(_received) >= 3:  # the cleanup itself is stuck: leave now
        os._exit(SIGNAL_EXIT.get(signal.Signals(signum), 128 + signum))
    if _raised:
        return
    if _importing(frame):
        # Raising here would cross a native module's initialisation (OMPL's nanobind aborts the process on it,
        # seen as exit -6 when Ctrl-C met the planner's first import): deliver the signal again just after.
        _deferred.append(signum)
        timer = threading.Timer(IMPORT_RETRY_S, os.kill, (os.getpid(), signum))
        timer.daemon = True
        timer.start()
        return
    _raised.append(signum)
    raise Interrupted(signum)


def pending() -> int | None:
    """The first signal received since the handlers were installed, if any."""
    return _received[0] if _received else None


def check() -> None:
    """Raise Interrupted if a signal arrived (even one that native code swallowed)."""
    signum = pending()
    if signum is not None:
        raise Interrupted(signum)


@contextmanager
def handling_signals() -> Iterator[None]:
    """SIGINT and SIGTERM raise Interrupted inside the block (main thread only; elsewhere a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _handler) for s in SIGNAL_EXIT}
    _clear()
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        _clear()  # a signal belongs to the scope it arrived in


def _clear() -> None:
    _received.clear(), _raised.clear(), _deferred.clear()


def _die_with_parent(parent: int) -> None:
    """Ask the kernel to SIGKILL this process when its parent (pid `parent`) dies (Linux); else watch it. A
    parent that died before this ran (while the worker was still importing) is noticed too."""
    if os.getppid() != parent:
        os._exit(EXIT_SIGTERM)
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            pr_set_pdeathsig = 1
            if libc.prctl(pr_set_pdeathsig, signal.SIGKILL, 0, 0, 0) == 0:
                if os.getppid() != parent:  # the parent died before the request took effect
                    os._exit(EXIT_SIGTERM)
                return
        except (OSError, AttributeError):
            pass

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(EXIT_SIGTERM)

    threading.Thread(target=watch, name="capture-parent-watchdog", daemon=True).start()


_worker = False
_case_running = False


def in_worker() -> bool:
    """Whether this process is a sweep worker started with worker_init."""
    return _worker


@contextmanager
def running_case() -> Iterator[None]:
    """Marks a sweep worker busy: a SIGTERM then raises Interrupted (cleanup runs) instead of exiting."""
    global _case_running
    _case_running = True
    try:
        yield
    finally:
        _case_running = False


def worker_init(parent: int) -> None:
    """Initializer of a sweep worker process started by process `parent` (see the module docstring)."""
    global _worker
    _worker = True
    _received.clear()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _handler)
    _die_with_parent(parent)
