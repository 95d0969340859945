"""Reading recordings back, and opening the viewer."""

from __future__ import annotations

import subprocess

import pytest

from capturecli.errors import StageFailed
from capturecli.replay import rrd


def test_a_garbage_file_is_not_taken_for_a_verified_recording(tmp_path) -> None:
    short = tmp_path / "short.rrd"
    short.write_bytes(b"garbage\n")  # (`rerun rrd verify` exits 0 on this one, "0 files verified")
    long = tmp_path / "long.rrd"
    long.write_bytes(b"this is not a recording\n" * 10)
    empty = tmp_path / "empty.rrd"
    empty.write_bytes(b"")
    for bad in (short, long, empty):
        with pytest.raises(StageFailed, match="not a complete Rerun recording"):
            rrd.verify_rrd(bad)


def test_a_truncated_recording_fails_verification(va, tmp_path) -> None:
    data = va["rrd"].read_bytes()
    for keep in (len(data) // 2, len(data) - 10):
        cut = tmp_path / "cut.rrd"
        cut.write_bytes(data[:keep])
        with pytest.raises(StageFailed, match="not a complete Rerun recording"):
            rrd.verify_rrd(cut)


def test_reading_a_recording_writes_no_analytics_config(va, tmp_path, monkeypatch) -> None:
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.delenv("CI", raising=False)
    for var, sub in (("HOME", ""), ("XDG_CONFIG_HOME", ".config"), ("XDG_DATA_HOME", ".local")):
        monkeypatch.setenv(var, str(home / sub))
    assert rrd.verify_rrd(va["rrd"]) == 1
    assert list(home.rglob("*")) == []


def test_spawn_without_a_display_says_what_to_do_and_starts_nothing(va, monkeypatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(rrd.sys, "platform", "linux")
    started: list[object] = []
    monkeypatch.setattr(subprocess, "Popen", lambda *a, **k: started.append(a))
    msg = rrd.spawn_viewer(va["rrd"])
    assert "no display" in msg and f"rerun {va['rrd']}" in msg
    assert started == []


def test_spawn_with_a_display_opens_the_viewer_on_the_file(va, monkeypatch) -> None:
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr(rrd.sys, "platform", "linux")
    started: list[tuple] = []
    monkeypatch.setattr(subprocess, "Popen", lambda args, **k: started.append((args, k)))
    rrd.spawn_viewer(va["rrd"])
    (args, kwargs), = started
    assert args[-1] == str(va["rrd"]) and args[1:3] == ["-m", "rerun"]
    assert kwargs["env"]["CI"] == "true"
