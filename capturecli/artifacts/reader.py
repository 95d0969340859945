"""Read artifacts: check what a file is before anyone uses it, then give its channels as columns."""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from google.protobuf.message import Message
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from capturecli import __version__
from capturecli.artifacts.kinds import KINDS, PLANNING_KINDS
from capturecli.artifacts.writer import (
    CAPTURE_METADATA,
    CONTENT_METADATA,
    SCENARIO_ATTACHMENT,
    SUMMARY_METADATA,
)
from capturecli.errors import BadInput
from capturecli.scenario import Scenario, planning_hash, scenario_from_text, scenario_hash


@dataclass(frozen=True)
class ChannelInfo:
    topic: str
    schema: str
    message_count: int


@dataclass(frozen=True)
class Artifact:
    """An artifact file whose header, summary and provenance have been read and checked."""

    path: Path
    kind: str
    schema_version: int
    tool_version: str
    scenario_name: str
    scenario_hash: str
    seed: int
    command: str
    params: dict[str, Any]
    summary: dict[str, Any]
    content_sha256: str  # digest of provenance and messages ('' in files without it)
    scenario_yaml: str
    channels: dict[str, ChannelInfo]
    start_s: float
    end_s: float

    def scenario(self) -> Scenario:
        """The scenario the artifact was made from (its embedded copy)."""
        return scenario_from_text(self.scenario_yaml, f"{self.path} (embedded scenario)")

    def messages(self, topic: str) -> Iterator[tuple[float, Message]]:
        """(t_s, decoded protobuf message) for every message on `topic`, in the order written (stages
        write each channel in time order; `table` sorts by time in any case)."""
        if topic not in self.channels:
            raise BadInput(
                f"{self.path}: no channel {topic!r} in this {self.kind} artifact; channels: "
                f"{sorted(self.channels)}"
            )
        try:
            with open(self.path, "rb") as f:
                reader = make_reader(f, decoder_factories=[DecoderFactory()])
                for _, _, msg, decoded in reader.iter_decoded_messages(topics=[topic], log_time_order=False):
                    yield msg.log_time * 1e-9, decoded
        except (McapError, OSError, ValueError, EOFError) as e:
            raise BadInput(f"{self.path}: cannot read channel {topic!r}: the file is damaged ({e}).") from None

    def table(self, topic: str) -> dict[str, np.ndarray]:
        """All messages of a flat-record channel as columns: `t_s` (n,) plus one array per field,
        (n,) for scalar fields and (n, k) for repeated ones. `t_s` is the message's own field if it has
        one (exact), else its log time."""
        rows: dict[str, list[Any]] = {"t_s": []}
        fields: list[tuple[str, bool]] | None = None
        has_time_field = False
        for t, msg in self.messages(topic):
            if fields is None:
                fields = [(f.name, _is_repeated(f)) for f in msg.DESCRIPTOR.fields]
                rows.update({name: [] for name, _ in fields})
                has_time_field = "t_s" in rows and any(name == "t_s" for name, _ in fields)
            if not has_time_field:
                rows["t_s"].append(t)  # the log time, to the nanosecond
            for name, repeated in fields:
                value = getattr(msg, name)
                rows[name].append(list(value) if repeated else value)
        out = {k: np.asarray(v) for k, v in rows.items()}
        if out["t_s"].size > 1 and np.any(np.diff(out["t_s"]) < 0.0):
            order = np.argsort(out["t_s"], kind="stable")
            out = {k: v[order] for k, v in out.items()}
        return out


def _is_repeated(field: Any) -> bool:
    is_rep = getattr(field, "is_repeated", None)
    if is_rep is not None:
        return bool(is_rep)
    return field.label == field.LABEL_REPEATED  # pragma: no cover - older protobuf


def open_artifact(
    path: str | Path, *, kind: str | None = None, scenario: Scenario | None = None
) -> Artifact:
    """Open an artifact and check it: an MCAP file written completely by this tool, of the expected kind
    and schema version, made from the given scenario (by content hash). Raises BadInput (exit 2)."""
    p = Path(path)
    if not p.is_file():
        raise BadInput(f"{p}: no such artifact file.")
    try:
        with open(p, "rb") as f:
            reader = make_reader(f)
            summary = reader.get_summary()
            if summary is None:
                raise McapError("no summary section")
            meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
            attachments = {a.name: a.data for a in reader.iter_attachments()}
    except (McapError, OSError, ValueError, EOFError, KeyError) as e:
        raise BadInput(
            f"{p}: not a complete MCAP artifact (truncated, damaged or another format: {e}). "
            "Re-run the stage that makes it."
        ) from None
    cap = meta.get(CAPTURE_METADATA)
    if cap is None or SCENARIO_ATTACHMENT not in attachments:
        raise BadInput(f"{p}: an MCAP file, but not a capture artifact (no '{CAPTURE_METADATA}' metadata).")
    if SUMMARY_METADATA not in meta:
        raise BadInput(f"{p}: the artifact was not finished (no summary); re-run the stage that makes it.")
    art_kind = cap.get("kind", "?")
    if kind is not None and art_kind != kind:
        raise BadInput(f"{p}: expected a {kind} artifact, but this file is a {art_kind} artifact.")
    try:
        version = int(cap.get("schema_version", "0"))
        seed = int(cap.get("seed", "0"))
        params = json.loads(cap.get("params", "{}"))
        summary_data = json.loads(meta[SUMMARY_METADATA].get("json", "{}"))
    except (ValueError, TypeError) as e:
        raise BadInput(f"{p}: the artifact's metadata is damaged ({e}); re-run the stage that makes it.") from None
    known = KINDS.get(art_kind)
    if known is not None and version != known.version:
        raise BadInput(
            f"{p}: {art_kind} artifact of schema version {version}, but this capture {__version__} reads "
            f"version {known.version}; re-run `{known.produced_by}` to regenerate it."
        )
    if scenario is not None:
        expected = planning_hash(scenario) if art_kind in PLANNING_KINDS else scenario_hash(scenario)
        if cap.get("scenario_hash") != expected:
            raise BadInput(
                f"{p}: made from scenario {cap.get('scenario_name')!r} (hash {cap.get('scenario_hash', '?')[:12]}), "
                f"not from the given scenario {scenario.name!r} (hash {expected[:12]}); re-run the stage "
                "on this scenario."
            )
    stats = summary.statistics
    schemas = summary.schemas
    channels = {
        ch.topic: ChannelInfo(
            ch.topic,
            schemas[ch.schema_id].name if ch.schema_id in schemas else "?",
            int(stats.channel_message_counts.get(cid, 0)) if stats else 0,
        )
        for cid, ch in summary.channels.items()
    }
    return Artifact(
        path=p,
        kind=art_kind,
        schema_version=version,
        tool_version=cap.get("tool_version", "?"),
        scenario_name=cap.get("scenario_name", "?"),
        scenario_hash=cap.get("scenario_hash", "?"),
        seed=seed,
        command=cap.get("command", "?"),
        params=params,
        summary=summary_data,
        content_sha256=meta.get(CONTENT_METADATA, {}).get("sha256", ""),
        scenario_yaml=attachments[SCENARIO_ATTACHMENT].decode(),
        channels=channels,
        start_s=(stats.message_start_time * 1e-9) if stats and stats.message_count else 0.0,
        end_s=(stats.message_end_time * 1e-9) if stats and stats.message_count else 0.0,
    )
