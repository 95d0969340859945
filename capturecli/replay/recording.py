"""`capture replay`: artifacts -> one Rerun recording (.rrd), offline, written atomically.

The scenario embedded in the artifacts rebuilds the MuJoCo scene (capturecli.robot.scene.build_scene), whose
kinematics pose the arms' collision geometry from the logged joint angles. Everything time-varying is sent
column-wise (one rr.send_columns call per entity) on the timeline `time` (scenario time, s).
"""

from __future__ import annotations

import hashlib
import time
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import rerun as rr

from capturecli.errors import BadInput
from capturecli.fileio import atomic_path, check_output_path, ensure_output_dir, write_failure
from capturecli.replay.blueprint import blueprint
from capturecli.replay.columns import ColumnSender
from capturecli.replay.inputs import ReplayInputs, load_inputs
from capturecli.replay.scene3d import log_3d
from capturecli.replay.series import log_series
from capturecli.robot.scene import build_scene

APPLICATION_ID = "capture"


def recording_id(inp: ReplayInputs) -> str:
    """A recording id fixed by the scenario and the artifacts' provenance (same inputs, same id, so a viewer
    replaces an older copy instead of mixing them)."""
    key = inp.scenario_hash + "".join(sorted(f"|{a.kind}:{a.params}:{a.summary.get('method', '')}"
                                             for a in inp.artifacts))
    return str(uuid.UUID(hashlib.sha256(key.encode()).hexdigest()[:32]))


def _time_range(inp: ReplayInputs) -> list[float]:
    """The scenario-time span the artifacts' messages cover (s)."""
    starts = [a.start_s for a in inp.artifacts if a.channels]
    ends = [a.end_s for a in inp.artifacts if a.channels]
    return [min(starts), max(ends)] if starts else [0.0, 0.0]


def write_recording(artifacts: Sequence[str | Path], out_rrd: str | Path) -> dict[str, Any]:
    """Write one .rrd of the given artifacts (any subset of one scenario's) and return a JSON-able summary:
    `rrd`, `size_bytes`, `entities` (count), `entity_rows` (time-indexed rows per entity), `rows`, `artifacts`
    [{path, kind}], `poses_from` {arms, box}, `time_range_s`, `write_time_s`. Raises BadInput (exit 2)."""
    t0 = time.perf_counter()
    out = Path(out_rrd)
    if out.suffix != ".rrd":
        raise BadInput(f"{out}: a Rerun recording must be named *.rrd.")
    ensure_output_dir(out.parent)
    check_output_path(out, inputs=artifacts)
    inp = load_inputs(list(artifacts))
    scene = build_scene(inp.scenario)
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id(inp))
    with atomic_path(out) as tmp:
        try:
            rec.save(tmp)
            rec.send_recording_name(f"{inp.scenario.name}: {', '.join(a.kind for a in inp.artifacts)}")
            sender = ColumnSender(rec)
            sources = log_3d(sender, inp, scene)
            log_series(sender, inp)
            rec.send_blueprint(blueprint(sender.rows), make_active=True, make_default=True)
            rec.flush()
            rec.disconnect()
        except RuntimeError as e:  # Rerun's file writer stopped: the disk, most likely
            raise write_failure(out, str(e)) from None
    rows = dict(sorted(sender.rows.items()))
    return {
        "rrd": str(out),
        "size_bytes": out.stat().st_size,
        "entities": len(rows),
        "rows": sum(rows.values()),
        "entity_rows": rows,
        "artifacts": [{"path": str(a.path), "kind": a.kind} for a in inp.artifacts],
        "scenario": inp.scenario.name,
        "poses_from": sources,
        "time_range_s": _time_range(inp),
        "write_time_s": time.perf_counter() - t0,
    }
