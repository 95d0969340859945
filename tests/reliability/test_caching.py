"""Caching follows what each stage reads: a stage's artifact has the same content digest for scenarios that
differ only in fields it does not read (checked by running the real stages), so `capture run` may reuse it;
a `description` edit or another `--timeout` reruns nothing; digests do not depend on input paths."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from capturecli.artifacts import POSTCONTACT_TRAJECTORY, PRECONTACT_PLAN, open_artifact
from capturecli.pipeline import run_stages
from capturecli.postcontact import run_optimise_postcontact
from capturecli.precontact.plan import run_plan_precontact
from capturecli.scenario import Scenario
from capturecli.scenario.projection import projection_hash
from tests.helpers import DEFAULT_SCENARIO, run_cli

# Fields outside each stage's `reads` (and presentation fields), changed to values that matter elsewhere.
NOT_READ_BY_POST = dict(name="other", description="edited", seed=7,
                        simulation={"timestep_s": 0.0005, "slip_limit_m": 0.02},
                        precontact={"clearance_m": 0.02, "recheck_rate_hz": 500.0},
                        controller={"relative_gain_1_s": [5.0] * 6, "load_transfer_s": 0.2})
NOT_READ_BY_PRE = dict(name="other", description="edited",
                       simulation={"timestep_s": 0.0005, "contact_force_n": 3.0},
                       postcontact={"gravity": False, "knots": 31, "friction_margin": 1.5},
                       controller={"approach_duration_s": 2.0, "tracking_gain_1_s": [5.0] * 6})


def _set(s: Scenario, changes: dict) -> Scenario:
    plain = {k: v for k, v in changes.items() if not isinstance(v, dict)}
    d = s.model_dump()
    d.update(plain)
    for section, fields in changes.items():
        if isinstance(fields, dict):
            d[section].update(fields)
    return Scenario.model_validate(d)


def test_postcontact_result_does_not_depend_on_fields_it_does_not_read(default_scenario, tmp_path: Path) -> None:
    other = _set(default_scenario, NOT_READ_BY_POST)
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    run_optimise_postcontact(default_scenario, a)
    run_optimise_postcontact(other, b)
    assert projection_hash(other, POSTCONTACT_TRAJECTORY.reads) == projection_hash(default_scenario,
                                                                                   POSTCONTACT_TRAJECTORY.reads)
    assert open_artifact(a).content_sha256 == open_artifact(b).content_sha256
    # ... and the reader accepts the first for the second scenario
    open_artifact(a, kind=POSTCONTACT_TRAJECTORY.name, scenario=other)
    # a field it reads changes the result and is refused
    heavier = _set(default_scenario, {"object": {**default_scenario.object.model_dump(), "mass_kg": 6.0}})
    with pytest.raises(Exception, match="differs from the given scenario"):
        open_artifact(a, kind=POSTCONTACT_TRAJECTORY.name, scenario=heavier)


def test_precontact_result_does_not_depend_on_fields_it_does_not_read(default_scenario, tmp_path: Path) -> None:
    other = _set(default_scenario, NOT_READ_BY_PRE)
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    run_plan_precontact(default_scenario, a, timeout_s=60.0)
    run_plan_precontact(other, b, timeout_s=120.0)  # another time limit, too
    assert projection_hash(other, PRECONTACT_PLAN.reads) == projection_hash(default_scenario, PRECONTACT_PLAN.reads)
    assert open_artifact(a).content_sha256 == open_artifact(b).content_sha256


def test_run_reuses_every_stage_after_a_description_edit_and_another_timeout(tmp_path: Path) -> None:
    scenario = tmp_path / "s.yaml"
    shutil.copyfile(DEFAULT_SCENARIO, scenario)
    out = tmp_path / "out"
    stages = ["optimise-postcontact", "plan-precontact"]
    r = run_cli("run", str(scenario), "--out", str(out), *sum((["--stage", st] for st in stages), []))
    assert r.returncode == 0, r.stderr
    scenario.write_text(scenario.read_text().replace("Paper V-A / Table I.", "An edited description."))
    r = run_cli("run", str(scenario), "--out", str(out), "--timeout", "3",
                *sum((["--stage", st] for st in stages), []))
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("up to date") == 2, r.stdout


def test_simulation_digest_does_not_depend_on_input_paths(default_scenario, tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "elsewhere" / "deeper"
    outcomes = run_stages(default_scenario, a, ["optimise-postcontact", "plan-precontact", "simulate-contact"])
    assert [o.status for o in outcomes] == ["ok"] * 3
    b.mkdir(parents=True)
    for name in ("pre.mcap", "post.mcap"):
        shutil.copyfile(a / name, b / f"copy_{name}")
    from capturecli.contact.stage import run_simulate_contact

    run_simulate_contact(default_scenario, b / "copy_pre.mcap", b / "copy_post.mcap", b / "sim.mcap")
    sa, sb = open_artifact(a / "sim.mcap"), open_artifact(b / "sim.mcap")
    assert sa.params["pre"] != sb.params["pre"]  # the paths are recorded ...
    assert sa.content_sha256 == sb.content_sha256  # ... but are not part of the content digest
