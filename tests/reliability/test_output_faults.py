"""Output-path faults are bad input naming the path (exit 2), a full disk is "no space left on PATH" (exit
4), a locked output folder is refused, and temporary files left by killed writers are removed by the next
write of the same output."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import pytest

from capturecli.cli.app import main
from capturecli.errors import EXIT_NO_SPACE, BadInput, NoSpace
from capturecli.fileio import atomic_file, check_output_path, ensure_output_dir, locked_dir, write_text_atomic
from capturecli.pipeline import run_stages
from tests.helpers import DEFAULT_SCENARIO, run_cli


def test_bad_output_paths_name_the_path(tmp_path: Path) -> None:
    a_file = tmp_path / "file"
    a_file.write_text("x")
    for bad, why in ((tmp_path / ("n" * 300), "too long"), (tmp_path, "directory"),
                     (a_file / "under.mcap", "not a directory"), (tmp_path / "missing" / "x.mcap", "does not exist")):
        with pytest.raises(BadInput, match=why) as e:
            check_output_path(bad)
        assert str(bad) in str(e.value)
    with pytest.raises(BadInput, match="is a file"):
        ensure_output_dir(a_file)
    with pytest.raises(BadInput, match="is a file"):
        ensure_output_dir(a_file / "sub")


@pytest.mark.parametrize("args", [
    ("replay", "{sim}", "-o", "{dir}"),
    ("replay", "{sim}", "-o", "{file}/x.rrd"),
    ("figures", "{sim}", "-o", "{file}"),
    ("sweep", "sweeps/paper_fig8.yaml", "--out", "{file}"),
    ("scene", "{scenario}", "-o", "{long}"),
])
def test_cli_output_path_faults_exit_2(tmp_path: Path, args: tuple[str, ...]) -> None:
    f = tmp_path / "file"
    f.write_text("keep")
    names = {"sim": str(tmp_path / "sim.mcap"), "dir": str(tmp_path), "file": str(f),
             "scenario": str(DEFAULT_SCENARIO), "long": str(tmp_path / ("n" * 300 + ".mcap"))}
    (tmp_path / "sim.mcap").write_bytes(b"")
    r = run_cli(*(a.format(**names) for a in args))
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and "internal error" not in r.stderr
    assert f.read_text() == "keep"


def test_run_where_an_artifact_name_is_a_directory(default_scenario, tmp_path: Path) -> None:
    (tmp_path / "post.mcap").mkdir()
    [o] = run_stages(default_scenario, tmp_path, ["optimise-postcontact"])
    assert o.status == "failed" and o.exit_code == 2 and "post.mcap" in o.message and "directory" in o.message


def test_full_disk_is_reported_as_no_space(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def full(fd: int) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", full)
    out = tmp_path / "scene.mcap"
    with pytest.raises(NoSpace, match=f"no space left on {out}"):
        write_text_atomic(out, "x")
    with pytest.raises(SystemExit) as e:
        main(["scene", str(DEFAULT_SCENARIO), "-o", str(out)])
    assert e.value.code == EXIT_NO_SPACE
    assert list(tmp_path.iterdir()) == []  # no partial file
    with pytest.raises(SystemExit) as e:  # a stage of `capture run` meeting a full disk
        main(["run", str(DEFAULT_SCENARIO), "--out", str(tmp_path / "run"), "--stage", "optimise-postcontact"])
    assert e.value.code == EXIT_NO_SPACE
    assert [p.name for p in (tmp_path / "run").iterdir() if p.name.endswith(".partial")] == []


def test_read_only_file_system_is_bad_input(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import tempfile

    def read_only(*a: object, **k: object) -> None:
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    with pytest.raises(BadInput, match="read-only"):
        write_text_atomic(tmp_path / "x.json", "{}")


def test_a_second_run_into_a_locked_folder_is_refused(tmp_path: Path) -> None:
    with locked_dir(tmp_path, "capture run"):
        r = run_cli("run", str(DEFAULT_SCENARIO), "--out", str(tmp_path))
    assert r.returncode == 2 and "another capture run is writing into this directory" in r.stderr, r.stderr
    assert f"process {os.getpid()}" in r.stderr


def test_stale_temporary_files_of_dead_writers_are_removed(tmp_path: Path) -> None:
    out = tmp_path / "post.mcap"
    dead = 2**22 + 12345  # above the default pid_max range: no such process
    stale = [tmp_path / f".post.mcap.{dead}-abc123.partial", tmp_path / ".post.mcap.k2j4h5.partial",
             tmp_path / f".post.mcap.{dead}.tmp"]
    live = tmp_path / f".post.mcap.{os.getppid()}-zzz.partial"  # a writer that is still running
    other = tmp_path / f".pre.mcap.{dead}-abc.partial"  # another output's: not ours to touch
    for p in [*stale, live, other]:
        p.write_bytes(b"half")
    with atomic_file(out) as f:
        f.write(b"done")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([out.name, live.name, other.name])
