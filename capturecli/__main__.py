"""`python -m capturecli` and the `capture` console script.

Signals are handled from the first instruction: a Ctrl-C or SIGTERM while the CLI's libraries are still
being imported exits quietly with 130 / 143 (nothing has been written yet), then the CLI installs its
own handlers (capturecli.interrupts).
"""

from __future__ import annotations

import signal
import sys
from types import FrameType


def _exit_now(signum: int, frame: FrameType | None) -> None:
    sys.stderr.write(f"interrupted by {signal.Signals(signum).name} while starting; nothing was written\n")
    sys.exit(128 + signum)


def main() -> None:
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, _exit_now)
    from capturecli.cli.app import main as cli_main

    cli_main()


if __name__ == "__main__":
    main()
