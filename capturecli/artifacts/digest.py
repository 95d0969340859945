"""The `content` digest of an artifact: sha256 over what the stage computed, shared by writer and reader.

It covers the provenance that determines the result and every message (topic, log time, size, bytes) in
the order written. Version 2 (provenance `digest: "2"`) covers the kind, its schema version, the hash of the
scenario fields the stage reads (`inputs_hash`) and the parameters that determine the result (not input
paths or time limits: the kind's `run_params`), so equal results have equal digests wherever their inputs
lay and whatever the time limit; version 1 (files without the key) covered the whole scenario's hash and
every parameter. Wall-clock figures (the summary) are outside it. The reader recomputes it from the file
and refuses a file whose digest does not match (a damaged or edited artifact).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence

from capturecli.jsonio import to_json

DIGEST_VERSION = "2"


def result_params(params: Mapping[str, object], run_params: Sequence[str]) -> dict[str, object]:
    """The parameters that determine a result: all but the kind's run parameters."""
    return {k: v for k, v in params.items() if k not in run_params}


class ContentDigest:
    """sha256 fed with the provenance first, then each message as it is written (or read back)."""

    def __init__(self, provenance: Mapping[str, str], run_params: Sequence[str] = ()) -> None:
        self._h = hashlib.sha256()
        if provenance.get("digest") == DIGEST_VERSION:
            params = to_json(result_params(json.loads(provenance.get("params", "{}")), run_params))
            fields = {"kind": provenance.get("kind", ""), "schema_version": provenance.get("schema_version", ""),
                      "inputs_hash": provenance.get("inputs_hash", ""), "params": params}
        else:
            fields = {k: provenance.get(k, "") for k in ("kind", "schema_version", "scenario_hash", "params")}
        for key, value in fields.items():
            self._h.update(f"{key}={value}\n".encode())

    def message(self, topic: str, log_time_ns: int, data: bytes | memoryview) -> None:
        self._h.update(f"{topic}@{log_time_ns}:{len(data)}\n".encode())
        self._h.update(data)

    def hexdigest(self) -> str:
        return self._h.hexdigest()


def text_sha256(text: str) -> str:
    """sha256 (hex) of a text's UTF-8 bytes (the summary's JSON, kept beside the content digest)."""
    return hashlib.sha256(text.encode()).hexdigest()
