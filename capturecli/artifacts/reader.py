"""Read artifacts: check what a file is before anyone uses it, then give its channels as columns."""

from __future__ import annotations

import io
import json
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from google.protobuf.message import Message
from mcap.records import Attachment as McapAttachment
from mcap.records import Channel as McapChannel
from mcap.records import DataEnd as McapDataEnd
from mcap.records import Message as McapMessage
from mcap.records import Metadata as McapMetadata
from mcap.records import Schema as McapSchema
from mcap.stream_reader import StreamReader
from mcap_protobuf.decoder import DecoderFactory

from capturecli import __version__
from capturecli.artifacts.digest import ContentDigest, text_sha256
from capturecli.artifacts.joints import ROBOT_METADATA, JointLayout, layout_from_metadata
from capturecli.artifacts.kinds import KINDS, ArtifactKind
from capturecli.artifacts.writer import (
    CAPTURE_METADATA,
    CONTENT_METADATA,
    SCENARIO_ATTACHMENT,
    SUMMARY_METADATA,
)
from capturecli.errors import BadInput, DamagedArtifact
from capturecli.fileio import note_input
from capturecli.scenario import Scenario, scenario_from_text, scenario_hash
from capturecli.scenario.projection import projection_hash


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
    inputs_hash: str = ""  # hash of the scenario fields its stage reads ('' in files without it)
    joints: JointLayout | None = None  # the robot's joints as recorded (artifacts.joints; None: none recorded)
    _records: _Scan | None = field(default=None, repr=False, compare=False)

    def fits(self, scenario: Scenario) -> bool:
        """Whether this artifact holds the result for `scenario` (the fields its stage reads agree)."""
        cap = {"scenario_hash": self.scenario_hash, **({"inputs_hash": self.inputs_hash} if self.inputs_hash else {})}
        return _made_from(cap, KINDS.get(self.kind), scenario)

    def scenario(self) -> Scenario:
        """The scenario the artifact was made from (its embedded copy, checked against its recorded hash)."""
        try:
            s = scenario_from_text(self.scenario_yaml, f"{self.path} (embedded scenario)")
        except BadInput as e:
            raise DamagedArtifact(f"{self.path}: its embedded scenario is not valid ({e.message}); re-run the "
                                  "stage that makes it.", details=e.details) from None
        if scenario_hash(s) != self.scenario_hash:
            raise DamagedArtifact(f"{self.path}: its embedded scenario does not match the scenario hash recorded "
                                  "with it; the file was edited or damaged. Re-run the stage that makes it.")
        return s

    def messages(self, topic: str) -> Iterator[tuple[float, Message]]:
        """(t_s, decoded protobuf message) for every message on `topic`, in the order written (stages
        write each channel in time order; `table` sorts by time in any case)."""
        if topic not in self.channels:
            raise BadInput(
                f"{self.path}: no channel {topic!r} in this {self.kind} artifact; channels: "
                f"{sorted(self.channels)}"
            )
        scan = self._records if self._records is not None else _checked_scan(self.path)
        cid = next(c for c, (t, _) in scan.topics.items() if t == topic)
        try:
            decode = DecoderFactory().decoder_for(scan.encodings[cid], scan.schemas[scan.topics[cid][1]])
            if decode is None:
                raise ValueError(f"no protobuf decoder for encoding {scan.encodings[cid]!r}")
            for c, ns, data in scan.messages:
                if c == cid:
                    yield ns * 1e-9, decode(data)
        except Exception as e:  # noqa: BLE001 - a decoder's error: bytes that check out but do not decode
            raise DamagedArtifact(f"{self.path}: cannot read channel {topic!r} ({type(e).__name__}: {e}); the "
                                  "file is damaged. Re-run the stage that makes it.") from None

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


MAX_ARTIFACT_BYTES = 2 * 1024**3  # larger files are not artifacts of a bounded scenario (docs/reliability.md)
_MAGIC = b"\x89MCAP0\r\n"
_FOOTER_BYTES = 1 + 8 + 8 + 8 + 4  # opcode, length, summary_start, summary_offset_start, summary_crc


class _Scan(NamedTuple):
    """What one pass over every record of a file found (each CRC checked on the way): everything the
    reader needs, so nothing is read from the file again (its summary section's indexes are not used)."""

    meta: dict[str, dict[str, str]]
    attachments: dict[str, bytes]
    schemas: dict[int, McapSchema]
    topics: dict[int, tuple[str, int]]  # channel id -> (topic, schema id)
    encodings: dict[int, str]  # channel id -> message encoding
    messages: list[tuple[int, int, bytes]]  # (channel id, log time ns, data) in file order
    channels: dict[str, ChannelInfo]
    start_ns: int
    end_ns: int
    digest: str  # the content digest recomputed from the records


def _damaged(p: Path, what: str) -> DamagedArtifact:
    return DamagedArtifact(f"{p}: {what}. The file is truncated, corrupted or was edited; re-run the stage that "
                           "makes it.")


def _scan(p: Path, data: bytes) -> _Scan:
    """Read every record once: check the chunk, data-section and summary CRCs, count the channels' messages
    and recompute the content digest. Any failure to parse is damage (DamagedArtifact)."""
    if not data:
        raise _damaged(p, "it is empty (0 bytes)")
    if len(data) < 2 * len(_MAGIC) + _FOOTER_BYTES:
        if not data.startswith(_MAGIC[: len(data)]):
            raise BadInput(f"{p}: not an MCAP artifact ({len(data)} bytes, another format); give a .mcap file "
                           "written by capture.")
        raise _damaged(p, f"only {len(data)} bytes, too short for a complete MCAP file")
    if not data.startswith(_MAGIC):
        if data.endswith(_MAGIC):
            raise _damaged(p, "its first bytes are not the MCAP magic, though it ends like an MCAP file")
        raise BadInput(f"{p}: not an MCAP artifact (another format); give a .mcap file written by capture.")
    if not data.endswith(_MAGIC):
        raise _damaged(p, "the file does not end with the MCAP footer (it was cut short)")
    footer = len(data) - len(_MAGIC) - _FOOTER_BYTES
    summary_start, summary_offset_start, summary_crc = struct.unpack_from("<QQI", data, footer + 9)
    if data[footer] != 0x02 or not (summary_start == 0 or len(_MAGIC) < summary_start <= footer) or not (
            summary_offset_start == 0 or summary_start <= summary_offset_start <= footer):
        raise _damaged(p, "its footer is not valid")
    if summary_crc:
        actual = zlib.crc32(data[summary_start or footer: len(data) - len(_MAGIC) - 4])
        if actual != summary_crc:
            raise _damaged(p, f"the summary section's CRC does not match (expected {summary_crc:#010x}, "
                           f"computed {actual:#010x})")
    meta: dict[str, dict[str, str]] = {}
    attachments: dict[str, bytes] = {}
    schemas: dict[int, McapSchema] = {}
    topics: dict[int, tuple[str, int]] = {}
    encodings: dict[int, str] = {}
    data_end = False
    counts: dict[int, int] = {}
    start_ns, end_ns, n = 0, 0, 0
    messages: list[tuple[int, int, bytes]] = []
    try:
        for r in StreamReader(io.BytesIO(data), validate_crcs=True, record_size_limit=len(data)).records:
            if isinstance(r, McapMessage):
                if r.channel_id not in topics:
                    raise ValueError(f"a message on channel {r.channel_id}, which is not declared")
                messages.append((r.channel_id, r.log_time, r.data))
                counts[r.channel_id] = counts.get(r.channel_id, 0) + 1
                start_ns = r.log_time if n == 0 else min(start_ns, r.log_time)
                end_ns = max(end_ns, r.log_time)
                n += 1
            elif isinstance(r, McapChannel):
                topics.setdefault(r.id, (r.topic, r.schema_id))
                encodings.setdefault(r.id, r.message_encoding)
            elif isinstance(r, McapSchema):
                schemas.setdefault(r.id, r)
            elif isinstance(r, McapDataEnd):
                data_end = True  # its CRC of the whole data section was checked by the stream reader
            elif isinstance(r, McapMetadata):
                meta.setdefault(r.name, dict(r.metadata))
            elif isinstance(r, McapAttachment):
                attachments.setdefault(r.name, bytes(r.data))
    except DamagedArtifact:
        raise
    except Exception as e:  # noqa: BLE001 - whatever a parser raises on damaged bytes, the file is damaged
        raise _damaged(p, f"cannot read it as MCAP ({type(e).__name__}: {e})") from None
    if not data_end:
        raise _damaged(p, "it has no data-end record (so its data section cannot be checked)")
    cap = meta.get(CAPTURE_METADATA, {})
    known = KINDS.get(cap.get("kind", ""))
    try:
        digest = ContentDigest(cap, known.run_params if known is not None else ())
    except (ValueError, TypeError, AttributeError) as e:
        raise _damaged(p, f"its parameters cannot be read ({type(e).__name__}: {e})") from None
    for cid, ns, payload in messages:
        digest.message(topics[cid][0], ns, payload)
    channels = {topic: ChannelInfo(topic, schemas[sid].name if sid in schemas else "?", counts.get(cid, 0))
                for cid, (topic, sid) in topics.items()}
    return _Scan(meta, attachments, schemas, topics, encodings, messages, channels, start_ns, end_ns,
                 digest.hexdigest())


def _read_bytes(p: Path) -> bytes:
    note_input(p)
    try:
        size = p.stat().st_size
        if size > MAX_ARTIFACT_BYTES:
            raise BadInput(f"{p}: {size / 1024**3:.1f} GiB, larger than any artifact of a valid scenario "
                           f"({MAX_ARTIFACT_BYTES / 1024**3:.0f} GiB); not a capture artifact.")
        return p.read_bytes()
    except OSError as e:
        raise BadInput(f"{p}: cannot read this artifact ({e.strerror or e}).") from None


# Files already checked in this process, by (path, device, inode, size, mtime): replay and the pipeline open
# the same artifact several times.
_CHECKED: dict[tuple[str, int, int, int, int], _Scan] = {}


def _checked_scan(p: Path) -> _Scan:
    try:
        st = p.stat()
    except OSError as e:
        raise BadInput(f"{p}: cannot read this artifact ({e.strerror or e}).") from None
    key = (str(p.resolve()), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
    found = _CHECKED.get(key)
    if found is not None:
        note_input(p)
        return found
    scan = _scan(p, _read_bytes(p))
    if len(_CHECKED) >= 8:
        _CHECKED.clear()
    _CHECKED[key] = scan
    return scan


def _made_from(cap: dict[str, str], known: ArtifactKind | None, scenario: Scenario) -> bool:
    """Whether an artifact with this provenance holds the result for `scenario`: the fields its stage reads
    agree (files before `inputs_hash`: the whole scenario agrees)."""
    inputs_hash = cap.get("inputs_hash")
    if inputs_hash is not None and known is not None:
        return inputs_hash == projection_hash(scenario, known.reads)
    return cap.get("scenario_hash") == scenario_hash(scenario)


def open_artifact(
    path: str | Path, *, kind: str | None = None, scenario: Scenario | None = None
) -> Artifact:
    """Open an artifact and check it: an MCAP file written completely by this tool, undamaged (every CRC and
    the content digest match), of the expected kind and schema version, made from the given scenario (by
    content hash). Raises BadInput (exit 2; DamagedArtifact for damaged files)."""
    p = Path(path)
    if not p.is_file():
        raise BadInput(f"{p}: no such artifact file." if not p.exists() else f"{p}: not a regular file.")
    scan = _checked_scan(p)
    meta, attachments = scan.meta, scan.attachments
    cap = meta.get(CAPTURE_METADATA)
    if cap is None or SCENARIO_ATTACHMENT not in attachments:
        raise BadInput(f"{p}: an MCAP file, but not a capture artifact (no '{CAPTURE_METADATA}' metadata).")
    if SUMMARY_METADATA not in meta:
        raise BadInput(f"{p}: the artifact was not finished (no summary); re-run the stage that makes it.")
    content = meta.get(CONTENT_METADATA, {})
    recorded = content.get("sha256", "")
    if recorded and recorded != scan.digest:
        raise _damaged(p, f"its content digest does not match its messages (recorded {recorded[:12]}, computed "
                       f"{scan.digest[:12]})")
    summary_json = meta[SUMMARY_METADATA].get("json", "{}")
    if content.get("summary_sha256") not in (None, text_sha256(summary_json)):
        raise _damaged(p, "its summary does not match the digest recorded with it")
    art_kind = cap.get("kind", "?")
    if kind is not None and art_kind != kind:
        raise BadInput(f"{p}: expected a {kind} artifact, but this file is a {art_kind} artifact.")
    try:
        version = int(cap.get("schema_version", "0"))
        seed = int(cap.get("seed", "0"))
        params = json.loads(cap.get("params", "{}"))
        summary_data = json.loads(summary_json)
        scenario_yaml = attachments[SCENARIO_ATTACHMENT].decode("utf-8")
    except (ValueError, TypeError, UnicodeDecodeError, RecursionError) as e:
        raise _damaged(p, f"its metadata cannot be read ({type(e).__name__}: {e})") from None
    if not isinstance(params, dict) or not isinstance(summary_data, dict):
        raise _damaged(p, "its parameters or summary are not JSON objects")
    known = KINDS.get(art_kind)
    if known is not None and version != known.version:
        raise BadInput(
            f"{p}: {art_kind} artifact of schema version {version}, but this capture {__version__} reads "
            f"version {known.version}; re-run `{known.produced_by}` to regenerate it."
        )
    if scenario is not None and not _made_from(cap, known, scenario):
        same_text = cap.get("scenario_hash") == scenario_hash(scenario)
        if same_text and not scenario.robot.is_dual_ur5:  # the scenario is the same: its robot file is not
            raise BadInput(
                f"{p}: made from scenario {scenario.name!r} with another version of its robot file "
                f"{scenario.robot.model} (the robot file or its model file has changed since); re-run the stage.")
        raise BadInput(
            f"{p}: made from scenario {cap.get('scenario_name')!r} (hash {cap.get('scenario_hash', '?')[:12]}), "
            f"which differs from the given scenario {scenario.name!r} (hash {scenario_hash(scenario)[:12]}) in "
            "fields the stage that made it reads; re-run the stage on this scenario."
        )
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
        content_sha256=recorded,
        scenario_yaml=scenario_yaml,
        channels=scan.channels,
        start_s=scan.start_ns * 1e-9,
        end_s=scan.end_ns * 1e-9,
        inputs_hash=cap.get("inputs_hash", ""),
        joints=layout_from_metadata(meta.get(ROBOT_METADATA), str(p)),
        _records=scan,
    )
