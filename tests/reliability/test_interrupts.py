"""SIGINT/SIGTERM: a command stops with exit 130/143, leaves no temporary or partial file, says what it
kept; an interrupt that casadi/IPOPT swallows still stops the command; sweep workers die with their parent."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from capturecli import interrupts
from capturecli.fileio import atomic_file
from tests.helpers import DEFAULT_SCENARIO, ROOT

WAIT_S = 120.0  # liveness bound for a loaded machine, not a speed requirement


def _start(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, "-m", "capturecli", *args], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _wait_for(cond, what: str) -> None:
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > WAIT_S:
            raise AssertionError(f"gave up waiting for {what}")
        time.sleep(0.05)


def _leftovers(d: Path) -> list[Path]:
    return [p for p in d.rglob("*") if p.name.endswith((".partial", ".tmp"))]


def test_a_signal_recorded_while_native_code_ran_stops_publishing(tmp_path: Path) -> None:
    out = tmp_path / "x.bin"
    with interrupts.handling_signals():
        interrupts._received.append(signal.SIGINT)  # as if casadi had swallowed the exception it raised
        with pytest.raises(interrupts.Interrupted) as e, atomic_file(out) as f:
            f.write(b"finished, but interrupted")
    assert e.value.exit_code == 130 and not out.exists() and list(tmp_path.iterdir()) == []


def test_casadi_swallows_ctrl_c_but_the_signal_is_kept() -> None:
    import casadi as ca

    n = 20000
    x = ca.SX.sym("x", n)
    f = ca.sum1(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2)
    solver = ca.nlpsol("s", "ipopt", {"x": x, "f": f}, {
        "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-300,
        "ipopt.acceptable_iter": 0, "ipopt.max_iter": 100000, "ipopt.hessian_approximation": "limited-memory"})
    with interrupts.handling_signals():
        timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
        timer.start()
        solver(x0=[-1.2] * n)  # returns: casadi turned the KeyboardInterrupt-like error into a solver stop
        timer.join()
        status = solver.stats()["return_status"]
        assert status != "Solve_Succeeded" and solver.stats()["iter_count"] < 100000
        assert interrupts.pending() == signal.SIGINT
        with pytest.raises(interrupts.Interrupted):
            interrupts.check()


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_run_stops_on_a_signal_and_says_what_it_kept(tmp_path: Path, sig: int, code: int) -> None:
    out = tmp_path / "out"
    p = _start("run", str(DEFAULT_SCENARIO), "--out", str(out))
    _wait_for(lambda: (out / "post.mcap").exists() or p.poll() is not None, "post.mcap")
    p.send_signal(sig)
    _, err = p.communicate(timeout=WAIT_S)
    assert p.returncode == code, err
    assert "interrupted" in err and "Kept (complete)" in err and "Traceback" not in err, err
    assert "post.mcap" in err
    assert _leftovers(tmp_path) == []
    assert not (out / "sim.mcap").exists()


SWEEP = """
name: interrupted
base: {base}
parameters:
  - name: force_limit_n
    values: [20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39]
    path: "postcontact.wrench_limits.max[0]"
stages: [optimise-postcontact, plan-precontact]
"""


def _sweep(tmp_path: Path) -> tuple[Path, Path]:
    f = tmp_path / "sweep.yaml"
    f.write_text(SWEEP.format(base=DEFAULT_SCENARIO))
    return f, tmp_path / "out"


def _workers(p: subprocess.Popen[str]) -> list[psutil.Process]:
    try:
        return [c for c in psutil.Process(p.pid).children(recursive=True) if "spawn_main" in " ".join(c.cmdline())]
    except psutil.NoSuchProcess:
        return []


def test_ctrl_c_stops_a_sweep_and_its_workers_quietly(tmp_path: Path) -> None:
    f, out = _sweep(tmp_path)
    p = _start("sweep", str(f), "--out", str(out), "--workers", "2")
    _wait_for(lambda: len(_workers(p)) >= 2 or p.poll() is not None, "two workers")
    workers = _workers(p)
    _wait_for(lambda: any((out / "cases").glob("*/.running")) or p.poll() is not None, "a running case")
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=WAIT_S)
    assert p.returncode == 130, err
    assert "Traceback" not in err and "finished case rows" in err, err
    gone, alive = psutil.wait_procs(workers, timeout=WAIT_S)
    assert alive == []
    assert _leftovers(out) == []


def test_sweep_workers_die_with_their_parent(tmp_path: Path) -> None:
    f, out = _sweep(tmp_path)
    p = _start("sweep", str(f), "--out", str(out), "--workers", "2")
    _wait_for(lambda: len(_workers(p)) >= 2 or p.poll() is not None, "two workers")
    workers = _workers(p)
    assert len(workers) >= 2
    p.kill()  # SIGKILL: no chance to clean up
    p.communicate(timeout=WAIT_S)
    gone, alive = psutil.wait_procs(workers, timeout=WAIT_S)
    assert alive == [], [w.pid for w in alive]


def test_an_error_caused_by_a_signal_exits_as_the_signal(monkeypatch: pytest.MonkeyPatch, capsys) -> None:
    from capturecli.cli import basic
    from capturecli.cli.app import main

    def broken_by_sigterm(path: object) -> None:
        interrupts._received.append(signal.SIGTERM)  # the handler ran inside a native module's import ...
        raise ImportError("initialization failed")  # ... which then failed

    monkeypatch.setattr(basic, "load_scenario", broken_by_sigterm)
    with pytest.raises(SystemExit) as e:
        main(["validate", str(DEFAULT_SCENARIO)])
    assert e.value.code == 143
    err = capsys.readouterr().err
    assert "interrupted" in err and "internal error" not in err


def test_a_signal_during_an_import_is_raised_once_the_import_is_done(tmp_path: Path, monkeypatch) -> None:
    """Raising inside a module's import can cross a native module's initialisation (OMPL aborted the process
    when Ctrl-C met the planner's first import): the signal is delivered again once the import has finished."""
    from capturecli.interrupts import Interrupted, handling_signals

    (tmp_path / "slow_to_import.py").write_text(
        "import os, signal, time\n"
        "os.kill(os.getpid(), signal.SIGINT)\n"
        "time.sleep(0.3)\n"
        "FINISHED = True\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(Interrupted) as e, handling_signals():
        import slow_to_import  # noqa: F401
        time.sleep(1.0)
    assert e.value.exit_code == 130
    assert sys.modules["slow_to_import"].FINISHED  # the import ran to its end before the signal was raised
