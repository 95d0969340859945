"""Reading a .rrd back through the rerun-sdk's own reader (`rerun.chunk.RrdReader`), and opening the viewer.

The viewer runs with CI=true, so the rerun CLI writes no analytics configuration.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from collections import defaultdict
from pathlib import Path

from capturecli.errors import StageFailed


def _chunks(path: str | Path, *, with_blueprint: bool = True) -> list[object]:
    """Every chunk of the file's recording (and blueprint); StageFailed unless it is one complete recording
    (a truncated file has no footer: the reader cannot open its store)."""
    from rerun.chunk import RrdReader

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the reader warns before it fails on a file without a footer
            reader = RrdReader(path)
            recordings = reader.recordings()
            if len(recordings) != 1:
                raise StageFailed(f"{path}: not one Rerun recording ({len(recordings)} recordings in it).")
            reader.store(store=recordings[0])  # needs the footer and manifest that end a complete file
            stores = recordings + (reader.blueprints() if with_blueprint else [])
            return [c for st in stores for c in reader.stream(store=st)]
    except (RuntimeError, ValueError, OSError) as e:
        raise StageFailed(f"{path}: not a complete Rerun recording ({e}).") from None


def verify_rrd(path: str | Path) -> int:
    """The number of recordings the file holds, after reading every chunk of it (1, or StageFailed)."""
    _chunks(path)
    return 1


def rrd_rows(path: str | Path) -> dict[str, dict[str, int]]:
    """Rows per entity path (without the leading '/') and component ('Archetype:field'), summed over the
    file's chunks (static chunks count one row each; blueprint entities are included)."""
    out: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
    for chunk in _chunks(path):
        entity = chunk.entity_path.lstrip("/")  # type: ignore[attr-defined]
        for field in chunk.to_record_batch().schema:  # type: ignore[attr-defined]
            meta = field.metadata or {}
            if meta.get(b"rerun:kind") == b"data":
                component = meta.get(b"rerun:component", field.name.encode()).decode()
                out[entity][component] += chunk.num_rows  # type: ignore[attr-defined]
    return {e: dict(c) for e, c in out.items()}


def has_display() -> bool:
    """Whether a viewer window can open here (Linux/BSD need an X11 or Wayland display)."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def spawn_viewer(path: str | Path) -> str:
    """Open the Rerun viewer on a recording, detached, where a display exists. Returns what happened, for
    the user: the viewer opened, or why not and what to do instead (no display, e.g. over ssh or in CI)."""
    if not has_display():
        return (f"no display here (DISPLAY and WAYLAND_DISPLAY are unset), so the viewer was not opened; the "
                f"recording is complete: open it on a machine with a display with `rerun {path}` "
                "(rerun-sdk 0.41, `pip install rerun-sdk==0.41.*`).")
    subprocess.Popen([sys.executable, "-m", "rerun", str(path)], env={**os.environ, "CI": "true"},
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    return f"opened the Rerun viewer on {path}"
