"""No input is ever overwritten and no non-regular file replaced: `-o` naming an input (directly, through
`..`, a symlink or a hard link) or a FIFO / device is refused with exit 2 before any work, and the file is
left exactly as it was."""

from __future__ import annotations

import os
import shutil
import stat
from pathlib import Path

import pytest

from capturecli.errors import BadInput
from capturecli.fileio import atomic_file, check_output_path, guard_inputs
from capturecli.scenario import load_scenario
from tests.helpers import DEFAULT_SCENARIO, run_cli


def _fingerprint(p: Path) -> tuple[int, bytes]:
    return os.lstat(p).st_mode, p.read_bytes() if p.is_file() else b""


@pytest.fixture()
def scenario_copy(tmp_path: Path) -> Path:
    p = tmp_path / "S.yaml"
    shutil.copyfile(DEFAULT_SCENARIO, p)
    return p


@pytest.mark.parametrize("command", ["optimise-postcontact", "plan-precontact", "scene"])
def test_output_equal_to_the_scenario_is_refused(scenario_copy: Path, command: str) -> None:
    before = _fingerprint(scenario_copy)
    r = run_cli(command, str(scenario_copy), "-o", str(scenario_copy))
    assert r.returncode == 2, r.stderr
    assert "is an input of the command" in r.stderr and "Traceback" not in r.stderr
    assert _fingerprint(scenario_copy) == before
    assert sorted(p.name for p in scenario_copy.parent.iterdir()) == ["S.yaml"]  # no temporary left


def test_simulate_contact_output_equal_to_an_input_artifact_by_any_name(scenario_copy: Path) -> None:
    d = scenario_copy.parent
    (d / "x").mkdir()
    pre, post = d / "x" / "pre.mcap", d / "x" / "post.mcap"
    pre.write_bytes(b"the plan")  # identity is checked before the inputs are even read
    post.write_bytes(b"the trajectory")
    os.symlink(post, d / "link.mcap")
    os.link(pre, d / "hard.mcap")
    for out in (pre, d / "x" / ".." / "x" / "post.mcap", d / "link.mcap", d / "hard.mcap", scenario_copy):
        r = run_cli("simulate-contact", str(scenario_copy), "--pre", str(pre), "--post", str(post), "-o", str(out))
        assert r.returncode == 2, (out, r.stderr)
        assert "is an input of the command" in r.stderr, r.stderr
    assert pre.read_bytes() == b"the plan" and post.read_bytes() == b"the trajectory"
    assert (d / "link.mcap").is_symlink()


def test_non_regular_targets_are_refused_and_kept(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    r = run_cli("scene", str(DEFAULT_SCENARIO), "-o", str(fifo))
    assert r.returncode == 2 and "FIFO" in r.stderr, r.stderr
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    with pytest.raises(BadInput, match="character device"):
        check_output_path("/dev/null")
    assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)


def test_inputs_noted_by_the_readers_are_protected_inside_a_guard(tmp_path: Path) -> None:
    p = tmp_path / "S.yaml"
    shutil.copyfile(DEFAULT_SCENARIO, p)
    with guard_inputs():
        load_scenario(tmp_path / "." / "S.yaml")
        with pytest.raises(BadInput, match="is an input"):
            with atomic_file(p) as f:
                f.write(b"x")
    assert p.read_bytes() == DEFAULT_SCENARIO.read_bytes()
    # outside a guard the same write is an ordinary overwrite (library use: the caller decides)
    with atomic_file(p) as f:
        f.write(b"x")
    assert p.read_bytes() == b"x"


def test_target_replaced_by_a_fifo_while_computing_is_not_clobbered(tmp_path: Path) -> None:
    out = tmp_path / "out.bin"
    with pytest.raises(BadInput, match="FIFO"):
        with atomic_file(out) as f:
            f.write(b"data")
            os.mkfifo(out)
    assert stat.S_ISFIFO(os.lstat(out).st_mode)
    assert [p.name for p in tmp_path.iterdir()] == ["out.bin"]
