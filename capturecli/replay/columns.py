"""Column-wise sending to Rerun on the scenario-time timeline, counting the rows each entity gets."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import rerun as rr

from capturecli.spatial import Array

TIMELINE = "time"  # scenario time t (s), as a duration


class ColumnSender:
    """Wraps a RecordingStream: `send` one rr.send_columns call per entity and component set (never one log
    call per sample); `static` for what does not change. `rows[entity]` counts the time-indexed rows sent."""

    def __init__(self, rec: rr.RecordingStream) -> None:
        self.rec = rec
        self.rows: dict[str, int] = {}

    def send(self, entity: str, t_s: Array, columns: rr.ComponentColumnList | Sequence[rr.ComponentColumn]) -> None:
        t = np.asarray(t_s, dtype=float)
        if t.size == 0:
            return
        self.rec.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, duration=t)], columns=columns)
        self.rows[entity] = self.rows.get(entity, 0) + int(t.size)

    def static(self, entity: str, archetype: rr.AsComponents) -> None:
        self.rec.log(entity, archetype, static=True)

    def scalars(self, entity: str, t_s: Array, values: Array, names: Sequence[str],
                colors: Sequence[Sequence[int]] | None = None) -> None:
        """A time series: values (n,) or (n, k) with one name per column. Rows without any value (all NaN,
        e.g. the controller's quantities before contact) are left out, as in the MCAP artifacts."""
        v = np.asarray(values, dtype=float)
        v2 = v.reshape(v.shape[0], -1)
        has_value = ~np.isnan(v2).all(axis=1)
        v2, t_s = v2[has_value], np.asarray(t_s, dtype=float)[has_value]
        k = v2.shape[1]
        if len(names) != k:
            raise ValueError(f"{entity}: {k} series but {len(names)} names")
        cols = rr.Scalars.columns(scalars=v2.ravel())
        if k > 1:
            cols = cols.partition(np.full(v2.shape[0], k))
        self.static(entity, rr.SeriesLines(names=list(names), colors=colors, widths=[1.5] * k))
        self.send(entity, t_s, cols)

    def text_log(self, entity: str, t_s: Array, texts: Sequence[str], levels: Sequence[str]) -> None:
        """Text entries at their instants (phases, events, verdicts)."""
        if len(texts):
            self.send(entity, t_s, rr.TextLog.columns(text=list(texts), level=list(levels)))
