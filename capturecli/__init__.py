"""capture: plan, optimise and simulate a dual-arm robot capturing a heavy moving object."""

from __future__ import annotations

from functools import cache


@cache
def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("capturecli")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
        return "0.0.0+unknown"


def __getattr__(name: str) -> str:
    # `__version__` is read lazily, so that importing the package (the first thing `capture` does, before
    # it can handle Ctrl-C) costs nothing
    if name == "__version__":
        return _version()
    raise AttributeError(f"module 'capturecli' has no attribute {name!r}")
