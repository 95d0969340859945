"""The exception hierarchy; each class maps to one documented exit code of the `capture` CLI.

    0  ok
    1  the computation failed (StageFailed, or an internal error)
    2  bad input: a scenario, sweep or artifact file is malformed or does not fit (BadInput)
    3  the problem is infeasible: a valid answer that no solution exists (Infeasible)
    4  no space left on the device (or the quota) while writing an output (NoSpace)
  130  interrupted by SIGINT (Ctrl-C)        143  stopped by SIGTERM      (128 + the signal number)
"""

from __future__ import annotations

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INFEASIBLE = 3
EXIT_NO_SPACE = 4
EXIT_SIGINT = 130
EXIT_SIGTERM = 143


class CaptureError(Exception):
    """Base class: an error with a message written for the user and an exit code."""

    exit_code: int = EXIT_FAILED
    label: str = "error"

    def __init__(self, message: str, *, details: list[str] | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.details = list(details or [])

    def __str__(self) -> str:
        if not self.details:
            return self.message
        return self.message + "\n" + "\n".join(f"  {d}" for d in self.details)


class BadInput(CaptureError):
    """The input (scenario, sweep file, artifact, option) is malformed or inconsistent."""

    exit_code = EXIT_BAD_INPUT
    label = "bad input"


class StageFailed(CaptureError):
    """A stage ran but could not produce its result (no path in time, IK unreachable, ...)."""

    exit_code = EXIT_FAILED
    label = "failed"


class Infeasible(CaptureError):
    """The problem as posed has no solution (confirmed, not merely a solver's guess)."""

    exit_code = EXIT_INFEASIBLE
    label = "infeasible"


class DamagedArtifact(BadInput):
    """An artifact file that is truncated, corrupted or edited: its checksums or content digest do not match."""

    label = "damaged artifact"


class NoSpace(CaptureError):
    """The disk (or the quota) is full: an environment fault, not bad input and not a bug."""

    exit_code = EXIT_NO_SPACE
    label = "disk full"
