"""What a user scripting the tool relies on: shipped examples and names from any folder, `-o` everywhere,
`--json` with the table's figures, `--quiet`, plain progress lines and whole tables in logs, readable
--help, shell completion, sweep exit codes and validation of sweep files."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from rich.console import Console
from typer.testing import CliRunner

from capturecli.cli import progress
from capturecli.cli.app import app
from capturecli.data import data_dir, examples
from capturecli.scenario import load_scenario
from tests.helpers import DEFAULT_SCENARIO, ROOT
from tests.sweep.test_sweep_run import SWEEP

COMMANDS = ("validate", "examples", "schema", "inspect", "scene", "model", "optimise-postcontact",
            "postcontact-table", "plan-precontact", "simulate-contact", "replay", "figures", "paper", "run", "sweep")


def cli(*args: str, cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """`capture ARGS` from `cwd`, importing this checkout (as an installed package would be) and not on a
    terminal, without COLUMNS (as in a CI log)."""
    base = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
    base["PYTHONPATH"] = str(ROOT)
    return subprocess.run([sys.executable, "-m", "capturecli", *args], capture_output=True, text=True, cwd=cwd,
                          env={**base, **(env or {})})


def test_the_repository_folders_are_the_shipped_ones() -> None:
    for name in ("scenarios", "sweeps", "schemas", "foxglove"):
        assert (ROOT / name).resolve() == data_dir(name).resolve(), f"{name}/ must link to capturecli/data/{name}"
    names = {e.name for e in examples()}
    assert {p.stem for p in (ROOT / "scenarios").glob("*.yaml")} | {p.stem for p in (ROOT / "sweeps").glob("*.yaml")} \
        == names


def test_examples_list_and_write_from_an_empty_folder(tmp_path: Path) -> None:
    r = cli("examples", "--list", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    listed = {e["name"]: e["kind"] for e in json.loads(r.stdout)}
    assert listed["paper_va_5kg"] == "scenario" and listed["paper_fig8"] == "sweep"
    r = cli("examples", "paper_va_5kg", "-o", "my.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert load_scenario(tmp_path / "my.yaml") == load_scenario(DEFAULT_SCENARIO)
    again = cli("examples", "paper_va_5kg", "-o", "my.yaml", cwd=tmp_path)
    assert again.returncode == 2 and "--force" in again.stderr  # never clobbered silently
    # A sweep is written with its base named; the shipped scenario is used unless one sits beside it.
    r = cli("examples", "paper_fig8", cwd=tmp_path)
    assert r.returncode == 0 and (tmp_path / "paper_fig8.yaml").is_file()
    r = cli("validate", "paper_fig8.yaml", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    (plan,) = json.loads(r.stdout)
    assert plan["kind"] == "sweep" and plan["base_scenario"] == "paper_fig8_f30_s1" and plan["cases"] == 7


def test_shipped_names_work_wherever_a_scenario_or_sweep_is_taken(tmp_path: Path) -> None:
    r = cli("validate", "paper_va_5kg", "obstacles_crossing.yaml", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert [d["name"] for d in json.loads(r.stdout)] == ["paper_va_5kg", "obstacles_crossing"]
    r = cli("sweep", "paper_fig8", "-o", "out", "--dry-run", "--json", cwd=tmp_path)
    assert r.returncode == 0 and json.loads(r.stdout)["cases"] == 7
    assert not (tmp_path / "out").exists(), "a dry run runs nothing"
    r = cli("validate", "no_such_thing", cwd=tmp_path)
    assert r.returncode == 2 and "paper_va_5kg" in r.stderr and "Traceback" not in r.stderr


def test_schema_check_and_paper_scenarios_work_from_any_folder(tmp_path: Path) -> None:
    r = cli("schema", "--check", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["up_to_date"] is True
    r = cli("schema", "-o", "s", cwd=tmp_path)
    assert r.returncode == 0 and {p.name for p in (tmp_path / "s").iterdir()} == {"scenario.schema.json",
                                                                                 "sweep.schema.json",
                                                                                 "robot.schema.json"}
    (tmp_path / "s" / "sweep.schema.json").write_text("{}")
    r = cli("schema", "--check", "-o", "s", cwd=tmp_path)
    assert r.returncode == 1 and "stale" in r.stderr


def test_json_has_the_figures_of_the_table(tmp_path: Path) -> None:
    table = cli("optimise-postcontact", "paper_va_5kg", "-o", "post.mcap", cwd=tmp_path)
    as_json = cli("optimise-postcontact", "paper_va_5kg", "-o", "post2.mcap", "--json", cwd=tmp_path)
    assert table.returncode == 0 and as_json.returncode == 0, as_json.stderr
    data = json.loads(as_json.stdout)  # stdout holds the JSON alone
    for key, shown in (("peak_force_n", ".2f"), ("squeeze_force_n", ".2f"), ("cost_n2s", ".1f")):
        assert format(data[key], shown) in table.stdout, key
    assert data["output"] == "post2.mcap"
    r = cli("inspect", "post.mcap", "--json", cwd=tmp_path)
    info = json.loads(r.stdout)
    assert info["kind"] == "postcontact-trajectory" and info["summary"]["peak_force_n"] == data["peak_force_n"]
    assert info["channels"]["/post/trajectory"]["messages"] > 0


def test_run_json_quiet_and_progress_lines(tmp_path: Path) -> None:
    r = cli("run", "paper_va_5kg", "-o", "out", "--stage", "optimise-postcontact", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    (stage,) = json.loads(r.stdout)["stages"]
    assert stage["stage"] == "optimise-postcontact" and stage["status"] == "ok"
    assert f"peak {stage['summary']['peak_force_n']:.1f} N" in stage["key_figures"]
    # Not on a terminal: progress as plain log lines on stderr, naming the stage and its steps.
    assert "capture run (paper_va_5kg): started" in r.stderr and "1/1 optimise-postcontact" in r.stderr
    assert "done, after" in r.stderr
    quiet = cli("run", "paper_va_5kg", "--out", "out", "--stage", "optimise-postcontact", "-q", cwd=tmp_path)
    assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == ""


def test_progress_lines_give_stage_percent_and_eta(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(progress, "LOG_INTERVAL_S", 0.0)
    console = Console(width=200, force_terminal=False)
    monkeypatch.setattr(progress, "err_console", console)
    with console.capture() as cap:
        with progress.StageProgress("simulate-contact", 20.0, interactive=False) as p:
            p.update(5.0, "t = 5.0 / 20 s")
    lines = cap.get().splitlines()
    assert lines[0] == "simulate-contact: 0%, started, 0.0 s elapsed"
    assert re.fullmatch(r"simulate-contact: 25%, t = 5\.0 / 20 s, \d+\.\d s elapsed, ETA \d+\.\d s", lines[1])
    assert lines[-1].startswith("simulate-contact: done, after")


def test_tables_are_not_cut_in_logs(tmp_path: Path) -> None:
    r = cli("validate", "obstacles_crossing", cwd=tmp_path)
    description = " ".join(load_scenario(data_dir("scenarios") / "obstacles_crossing.yaml").description.split())
    assert r.returncode == 0 and "…" not in r.stdout
    assert any(len(line) > 120 for line in r.stdout.splitlines())
    assert description in " ".join(r.stdout.split())


def test_help_shows_metavars_not_python_types() -> None:
    runner = CliRunner()
    for command in COMMANDS:
        r = runner.invoke(app, [command, "--help"], prog_name="capture", env={"COLUMNS": "200"})
        assert r.exit_code == 0, command
        assert not re.search(r"<(path|bool|float|int|str|list)", r.stdout), (command, r.stdout)
        if command not in ("validate", "inspect"):  # the commands that write take -o/--output
            assert "-o" in r.stdout and "--output" in r.stdout, command
    assert "SECONDS" in runner.invoke(app, ["run", "--help"], prog_name="capture").stdout
    assert "SCENARIO" in runner.invoke(app, ["plan-precontact", "--help"], prog_name="capture").stdout


def test_shell_completion_installs_and_completes(tmp_path: Path) -> None:
    r = cli("--install-completion", cwd=tmp_path, env={"HOME": str(tmp_path), "SHELL": "/bin/bash"})
    assert r.returncode == 0, r.stderr
    script = tmp_path / ".bash_completions" / "capture.sh"
    assert script.is_file() and "_CAPTURE_COMPLETE" in script.read_text()
    assert str(script) in (tmp_path / ".bashrc").read_text()
    runner = CliRunner()
    for words, cword, expected in (("capture ru", "1", ["run"]),
                                   ("capture run paper_v", "2", ["paper_va_5kg", "paper_va_5kg_cosim"]),
                                   ("capture sweep paper_fig", "2", ["paper_fig7", "paper_fig8", "paper_fig8_e2e"])):
        r = runner.invoke(app, [], prog_name="capture", env={"_CAPTURE_COMPLETE": "complete_bash",
                                                             "COMP_WORDS": words, "COMP_CWORD": cword})
        assert r.stdout.split() == expected, words


def _sweep(forces: list[float], limits: list[float]) -> str:
    """A small optimisation sweep on a shipped base scenario, named as `capture examples` writes it."""
    return SWEEP.format(base="paper_fig8_f30_s1.yaml", forces=forces, limits=limits)


def test_sweep_exit_codes_and_validation(tmp_path: Path) -> None:
    (tmp_path / "answers.yaml").write_text(_sweep([20, 10], [1.0, 1.0]))  # ok, infeasible
    (tmp_path / "broken.yaml").write_text(_sweep([20, 30], [1.0, 0.1]))  # ok, invalid case
    r = cli("validate", "broken.yaml", cwd=tmp_path)
    assert r.returncode == 0 and "1 valid, 1 invalid" in r.stdout and "invalid: " in r.stdout
    r = cli("sweep", "answers.yaml", "-o", "a", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr  # infeasible is an answer, not a failure
    assert json.loads(r.stdout)["counts"] == {"ok": 1, "infeasible": 1, "failed": 0}
    r = cli("sweep", "broken.yaml", "-o", "b", cwd=tmp_path)
    assert r.returncode == 1 and "1 of 2 cases failed" in r.stderr
    assert (tmp_path / "b" / "results.csv").is_file()  # the results are written either way
    r = cli("sweep", "broken.yaml", "--out", "b", "--allow-failures", cwd=tmp_path)
    assert r.returncode == 0
    r = cli("sweep", "broken.yaml", "-o", "b", "--dry-run", "--json", cwd=tmp_path)
    plan = json.loads(r.stdout)
    assert [c["finished"] for c in plan["case_list"]] == ["ok", "failed"]
    (tmp_path / "bad.yaml").write_text(_sweep([20], [1.0, 2.0]))  # zip of unequal lists
    r = cli("validate", "bad.yaml", cwd=tmp_path)
    assert r.returncode == 2 and "equally long" in r.stderr and "Traceback" not in r.stderr
