"""The stage's time budget (`--timeout`): one wall-clock deadline that every step of plan-precontact checks
(the posture search, the planner, shortcutting and timing, the re-check), so that the timeout bounds the
whole stage and the message says which step ran out of it."""

from __future__ import annotations

import time

from capturecli.errors import StageFailed

# The default --timeout of plan-precontact (s). It bounds the whole stage (about 1-3 s on a quiet machine here:
# the posture search, planning and the 1 kHz re-check), with room for a shared, loaded machine.
DEFAULT_TIMEOUT_S = 60.0


class TimedOut(StageFailed):
    """The stage's timeout ran out; the message names the step and what it had done."""


class Deadline:
    """A deadline `timeout_s` seconds after construction (time.perf_counter() clock)."""

    def __init__(self, timeout_s: float) -> None:
        self.timeout_s = float(timeout_s)
        self.at = time.perf_counter() + self.timeout_s

    def remaining_s(self) -> float:
        return self.at - time.perf_counter()

    def expired(self) -> bool:
        return time.perf_counter() >= self.at

    def check(self, step: str, done: str = "") -> None:
        """Raise TimedOut naming `step` (and what it had `done`) if the deadline has passed."""
        if self.expired():
            raise self.timed_out(step, done)

    def timed_out(self, step: str, done: str = "") -> TimedOut:
        what = f" ({done})" if done else ""
        return TimedOut(f"the timeout of {self.timeout_s:g} s (--timeout) ran out during {step}{what}; give a "
                        "longer --timeout.")
