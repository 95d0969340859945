"""Write artifacts: MCAP files of protobuf messages, with the provenance every artifact carries.

Every file holds a metadata record `capture` (kind, schema_version, tool_version, scenario_name,
scenario_hash, seed, params as JSON, command), the full scenario as the attachment `scenario.yaml`, and,
written at the end, a metadata record `content` (`sha256` over the provenance and every message: two runs
that computed the same thing have the same digest, whatever their wall-clock figures; `summary_sha256` of
the summary's JSON) and a metadata record `summary` (the stage's results as JSON, wall-clock timings
included). Every byte is covered by a CRC (chunks, the data section, the summary section), so the reader
can refuse damaged files (artifacts/reader.py). The file is written under a temporary name in the same
directory and renamed into place only when complete, so a crash never leaves a half-written artifact
under the final name.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from contextlib import ExitStack
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
from google.protobuf.message import Message
from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType
from mcap.writer import Writer as McapWriter
from mcap_protobuf.schema import build_file_descriptor_set

from capturecli import __version__
from capturecli.artifacts.digest import DIGEST_VERSION, ContentDigest, text_sha256
from capturecli.artifacts.joints import ROBOT_METADATA, JointLayout, robot_layout, robot_metadata
from capturecli.artifacts.kinds import ArtifactKind
from capturecli.fileio import atomic_file
from capturecli.jsonio import to_json
from capturecli.scenario import Scenario, scenario_hash
from capturecli.scenario.projection import projection_hash
from capturecli.yamlio import to_yaml

CAPTURE_METADATA = "capture"
SUMMARY_METADATA = "summary"
CONTENT_METADATA = "content"  # sha256 over provenance and every message: equal for equal results
SCENARIO_ATTACHMENT = "scenario.yaml"


def seconds_to_ns(t_s: float) -> int:
    """Scenario time (s) to MCAP log time (integer ns)."""
    return int(round(t_s * 1e9))


class ArtifactWriter:
    """Context manager that writes one artifact atomically.

    Chunks are uncompressed by default: zstd shrinks float64 data by ~4% here and costs a third of
    the write time (bench/bench_artifacts.py).

        with ArtifactWriter(path, PRECONTACT_PLAN, scenario, params={...}) as w:
            w.write("/plan/joints", t_s, msg)
            w.summary["min_clearance_m"] = 0.031
    """

    def __init__(
        self,
        path: str | Path,
        kind: ArtifactKind,
        scenario: Scenario,
        *,
        params: Mapping[str, Any] | None = None,
        command: str | None = None,
        compression: CompressionType = CompressionType.NONE,
    ) -> None:
        self.path = Path(path)
        self.kind = kind
        self.scenario = scenario
        self.params = dict(params or {})
        self.command = command or kind.produced_by
        self.summary: dict[str, Any] = {}
        self._compression = compression
        self._channels: dict[str, tuple[int, type[Message]]] = {}
        self._schemas: dict[str, int] = {}
        self._stack = ExitStack()
        self._file: Any = None
        self._mcap: McapWriter | None = None
        self._content: ContentDigest | None = None
        self._joints: JointLayout | None = None

    # ------------------------------------------------------------------ lifecycle
    def __enter__(self) -> ArtifactWriter:
        self._stack = ExitStack()
        self._file = self._stack.enter_context(atomic_file(self.path, "wb"))
        try:
            self._start()
        except BaseException:
            self._stack.__exit__(*sys.exc_info())
            raise
        return self

    def _start(self) -> None:
        self._mcap = McapWriter(self._file, compression=self._compression, chunk_size=4 * 1024 * 1024,
                                enable_crcs=True, enable_data_crcs=True)
        self._mcap.start(profile="", library=f"capture {__version__}")
        s = self.scenario
        provenance = {
            "kind": self.kind.name,
            "schema_version": str(self.kind.version),
            "tool_version": __version__,
            "scenario_name": s.name,
            "scenario_hash": scenario_hash(s),
            "seed": str(s.seed),
            "params": to_json(self.params),
            "command": self.command,
            "inputs_hash": projection_hash(s, self.kind.reads),
            "digest": DIGEST_VERSION,
        }
        self._mcap.add_metadata(CAPTURE_METADATA, provenance)
        self._content = ContentDigest(provenance, self.kind.run_params)
        # Creation time 0: the same inputs give the same bytes.
        self._mcap.add_attachment(0, 0, SCENARIO_ATTACHMENT, "application/yaml", to_yaml(s).encode())

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        assert self._mcap is not None
        try:
            if exc_type is None:
                assert self._content is not None
                summary_json = to_json(self.summary)
                self._mcap.add_metadata(CONTENT_METADATA, {"sha256": self._content.hexdigest(),
                                                           "summary_sha256": text_sha256(summary_json)})
                self._mcap.add_metadata(SUMMARY_METADATA, {"json": summary_json})
                self._mcap.finish()
        except BaseException:
            self._stack.__exit__(*sys.exc_info())
            raise
        self._stack.__exit__(exc_type, exc, tb)

    # ------------------------------------------------------------------ writing
    def _channel(self, topic: str, cls: type[Message]) -> int:
        assert self._mcap is not None, "use ArtifactWriter as a context manager"
        found = self._channels.get(topic)
        if found is not None:
            if found[1] is not cls:
                raise TypeError(f"channel {topic!r} carries {found[1].DESCRIPTOR.full_name}, not {cls}")
            return found[0]
        name = cls.DESCRIPTOR.full_name
        schema_id = self._schemas.get(name)
        if schema_id is None:
            schema_id = self._mcap.register_schema(
                name=name,
                encoding=SchemaEncoding.Protobuf,
                data=build_file_descriptor_set(cls).SerializeToString(),
            )
            self._schemas[name] = schema_id
        channel_id = self._mcap.register_channel(
            topic=topic, message_encoding=MessageEncoding.Protobuf, schema_id=schema_id
        )
        self._channels[topic] = (channel_id, cls)
        return channel_id

    def write(self, topic: str, t_s: float, message: Message) -> None:
        """Write one message at scenario time t_s (s) on `topic`."""
        channel_id = self._channel(topic, type(message))
        ns = seconds_to_ns(t_s)
        assert self._mcap is not None
        data = message.SerializeToString()
        self._digest(topic, ns, data)
        self._mcap.add_message(channel_id, log_time=ns, data=data, publish_time=ns)

    def _digest(self, topic: str, ns: int, data: bytes) -> None:
        assert self._content is not None
        self._content.message(topic, ns, data)

    def write_rows(self, topic: str, cls: type[Message], t_s: np.ndarray, **columns: Any) -> None:
        """Write one message per row: column arrays of shape (n,) fill scalar fields, (n, k) repeated ones.

        The field `t_s`, if the type has one, is filled from the times.
        """
        t = np.asarray(t_s, dtype=float).reshape(-1)
        n = t.size
        names = set(cls.DESCRIPTOR.fields_by_name)
        unknown = set(columns) - names
        if unknown:
            raise TypeError(f"{cls.DESCRIPTOR.full_name} has no fields {sorted(unknown)}")
        cols: dict[str, list[Any]] = {}
        for k, v in columns.items():
            arr = np.asarray(v)
            if arr.shape[0] != n:
                raise ValueError(f"column {k!r} has {arr.shape[0]} rows, expected {n}")
            cols[k] = arr.tolist()
        if "t_s" in names and "t_s" not in cols:
            cols["t_s"] = t.tolist()
        channel_id = self._channel(topic, cls)
        assert self._mcap is not None
        add = self._mcap.add_message
        keys = list(cols)
        digest = self._digest
        for i in range(n):
            data = cls(**{k: cols[k][i] for k in keys}).SerializeToString()
            ns = seconds_to_ns(float(t[i]))
            digest(topic, ns, data)
            add(channel_id, log_time=ns, data=data, publish_time=ns)

    def joint_layout(self) -> JointLayout:
        """The joints of this artifact's joint vectors: the scenario's robot's. The first call records them in an
        artifact of a robot file (the `robot` metadata record, artifacts.joints; the dual UR5's record none)."""
        if self._joints is None:
            layout = robot_layout(self.scenario.robot)
            record = robot_metadata(self.scenario.robot, layout)
            if record is not None:
                self._add_metadata(ROBOT_METADATA, record)
            self._joints = layout
        return self._joints

    def add_metadata(self, name: str, values: Mapping[str, Any]) -> None:
        """An extra metadata record; non-string values are stored as JSON."""
        if name in (CAPTURE_METADATA, SUMMARY_METADATA, CONTENT_METADATA, ROBOT_METADATA):
            raise ValueError(f"metadata name {name!r} is reserved")
        self._add_metadata(name, values)

    def _add_metadata(self, name: str, values: Mapping[str, Any]) -> None:
        assert self._mcap is not None
        self._mcap.add_metadata(name, {k: v if isinstance(v, str) else to_json(v) for k, v in values.items()})
