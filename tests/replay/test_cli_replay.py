"""The commands as a user runs them: `capture replay`, `capture figures` (exit codes, messages, files)."""

from __future__ import annotations

import subprocess
import sys

from capturecli.replay.rrd import rrd_rows, verify_rrd
from tests.helpers import ROOT

# The lead registers capturecli.cli.replay in capturecli/cli/app.py; until then this registers it here.
_MAIN = """
import sys
from capturecli.cli import app as appmod, replay
if not any(c.callback is replay.replay for c in appmod.app.registered_commands):
    replay.register(appmod.app)
appmod.main(sys.argv[1:])
"""


def capture(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    import os

    return subprocess.run([sys.executable, "-c", _MAIN, *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, "CI": "true", **(env or {})})


def test_replay_writes_a_verified_recording_and_reports_it(va, tmp_path) -> None:
    out = tmp_path / "capture.rrd"
    p = capture("replay", str(va["pre"]), str(va["post"]), str(va["sim"]), "-o", str(out))
    assert p.returncode == 0, p.stderr
    assert "simulation-log" in p.stdout and "arms posed from" in p.stdout and f"rerun {out}" in p.stdout
    assert verify_rrd(out) == 1
    assert "world/left_upper_arm_link" in rrd_rows(out)


def test_spawn_without_a_display_is_a_message_not_a_crash(va, tmp_path) -> None:
    out = tmp_path / "capture.rrd"
    p = capture("replay", str(va["post"]), "-o", str(out), "--spawn", env={"DISPLAY": "", "WAYLAND_DISPLAY": ""})
    assert p.returncode == 0, p.stderr
    assert "no display" in p.stdout and "Traceback" not in p.stderr
    assert verify_rrd(out) == 1


def test_replay_refuses_bad_inputs_with_exit_2(va, paper_run, tmp_path) -> None:
    bad = tmp_path / "bad.mcap"
    bad.write_text("not mcap")
    p = capture("replay", str(bad), "-o", str(tmp_path / "x.rrd"))
    assert p.returncode == 2 and "not an MCAP artifact" in p.stderr and "Traceback" not in p.stderr
    other = next(o.artifact for o in paper_run.fig8 if o.artifact is not None)
    p = capture("replay", str(va["sim"]), str(other), "-o", str(tmp_path / "x.rrd"))
    assert p.returncode == 2 and "different scenarios" in p.stderr
    p = capture("replay", str(tmp_path / "missing.mcap"), "-o", str(tmp_path / "x.rrd"))
    assert p.returncode == 2 and "no such artifact" in p.stderr
    assert not (tmp_path / "x.rrd").exists()


def test_figures_writes_pngs_and_names_them(va, tmp_path) -> None:
    p = capture("figures", str(va["sim"]), str(va["sim_naive"]), "-o", str(tmp_path / "figs"))
    assert p.returncode == 0, p.stderr
    assert sorted(x.name for x in (tmp_path / "figs").iterdir()) == [
        "fig5_capture.png", "fig6a_box_trajectory.png", "fig6b_relative_force.png"]
    assert "optimal vs naive" in p.stdout
