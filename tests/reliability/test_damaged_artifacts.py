"""Damaged artifacts are never trusted: every flipped bit, every truncation (down to 1-7 bytes) and every
in-place edit of a value is refused as a damaged artifact (exit 2), whatever part of the file it hits."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.writer import Writer as McapWriter

from capturecli.artifacts import PRECONTACT_PLAN, ArtifactWriter, message_type, open_artifact
from capturecli.artifacts.writer import CONTENT_METADATA, SUMMARY_METADATA
from capturecli.errors import BadInput, DamagedArtifact
from tests.helpers import run_cli

Sample = message_type("capture.test.Damage", [("t_s", "double"), ("q_rad", "double[]"), ("label", "string")])


@pytest.fixture()
def artifact(tmp_path: Path, default_scenario) -> Path:
    p = tmp_path / "a.mcap"
    with ArtifactWriter(p, PRECONTACT_PLAN, default_scenario, params={"timeout_s": 1.0}) as w:
        w.write_rows("/sample", Sample, np.arange(5) * 0.01, q_rad=np.ones((5, 3)) * 0.5, label=["é"] * 5)
        w.summary["peak_force_n"] = 12.5
    return p


def test_an_intact_artifact_opens(artifact: Path) -> None:
    a = open_artifact(artifact)
    assert a.channels["/sample"].message_count == 5 and a.summary == {"peak_force_n": 12.5}
    assert a.scenario().name == a.scenario_name


def test_every_single_bit_flip_is_refused(artifact: Path, tmp_path: Path) -> None:
    data = artifact.read_bytes()
    flipped = tmp_path / "flip.mcap"
    accepted = []
    for k in range(len(data)):  # every byte of the file, one bit each (bit k mod 8)
        b = bytearray(data)
        b[k] ^= 1 << (k % 8)
        flipped.write_bytes(bytes(b))
        try:
            a = open_artifact(flipped)
            a.scenario()
            accepted.append(k)
        except BadInput:
            pass
    assert accepted == [], f"bit flips accepted at byte offsets {accepted[:20]} of {len(data)}"


def test_truncations_are_refused(artifact: Path, tmp_path: Path) -> None:
    data = artifact.read_bytes()
    cut = tmp_path / "cut.mcap"
    for n in [*range(0, 9), 20, 100, len(data) // 2, len(data) - 1]:
        cut.write_bytes(data[:n])
        with pytest.raises(BadInput):
            open_artifact(cut)
    r = run_cli("inspect", str(cut))
    assert r.returncode == 2 and "damaged artifact:" in r.stderr and "Traceback" not in r.stderr


def _rewrite(src: Path, dst: Path, edit_message=None, edit_meta=None) -> None:
    """Copy an artifact record by record with valid CRCs (as an MCAP tool would), editing on the way."""
    with open(src, "rb") as f, open(dst, "wb") as g:
        r = make_reader(f)
        summary = r.get_summary()
        w = McapWriter(g)
        w.start()
        schemas = {sid: w.register_schema(s.name, s.encoding, s.data) for sid, s in summary.schemas.items()}
        chans = {cid: w.register_channel(c.topic, c.message_encoding, schemas[c.schema_id])
                 for cid, c in summary.channels.items()}
        for m in r.iter_metadata():
            data = dict(m.metadata)
            if edit_meta is not None:
                data = edit_meta(m.name, data)
            w.add_metadata(m.name, data)
        for a in r.iter_attachments():
            w.add_attachment(a.log_time, a.create_time, a.name, a.media_type, a.data)
        for i, (_, ch, msg) in enumerate(r.iter_messages(log_time_order=False)):
            data = edit_message(i, msg.data) if edit_message is not None else msg.data
            w.add_message(chans[ch.id], msg.log_time, data, msg.publish_time)
        w.finish()


def test_values_edited_with_valid_checksums_are_refused(artifact: Path, tmp_path: Path) -> None:
    out = tmp_path / "edited.mcap"
    _rewrite(artifact, out)  # an unchanged copy is fine
    assert open_artifact(out).content_sha256 == open_artifact(artifact).content_sha256

    def one_value(i: int, data: bytes) -> bytes:
        return data.replace(np.float64(0.5).tobytes(), np.float64(0.75).tobytes(), 1) if i == 2 else data

    _rewrite(artifact, out, edit_message=one_value)
    with pytest.raises(DamagedArtifact, match="content digest does not match"):
        open_artifact(out)

    def summary_edit(name: str, data: dict[str, str]) -> dict[str, str]:
        if name == SUMMARY_METADATA:
            data["json"] = json.dumps({"peak_force_n": 1.5})
        return data

    _rewrite(artifact, out, edit_meta=summary_edit)
    with pytest.raises(DamagedArtifact, match="summary"):
        open_artifact(out)

    def digest_edit(name: str, data: dict[str, str]) -> dict[str, str]:
        if name == CONTENT_METADATA:
            data["sha256"] = "0" * 64
        return data

    _rewrite(artifact, out, edit_meta=digest_edit)
    with pytest.raises(DamagedArtifact):
        open_artifact(out)
    r = run_cli("inspect", str(out))
    assert r.returncode == 2 and "damaged artifact:" in r.stderr


def test_in_place_edit_of_a_summary_value_is_refused(artifact: Path, tmp_path: Path) -> None:
    data = artifact.read_bytes()
    k = data.index(b"12.5")
    out = tmp_path / "edit.mcap"
    out.write_bytes(data[:k] + b"92.5" + data[k + 4:])  # same length: only a checksum can tell
    with pytest.raises(DamagedArtifact, match="CRC"):
        open_artifact(out)
