"""`capture run`: stages in order, up-to-date artifacts skipped, changed inputs rerun, failures recorded."""

from __future__ import annotations

from pathlib import Path

from capturecli.pipeline import RunOptions, run_stages
from capturecli.precontact.pairs import collision_pairs
from capturecli.robot.scene import build_scene
from capturecli.scenario import load_scenario
from tests.helpers import DEFAULT_SCENARIO, SCENARIOS, run_cli

THREE = ("optimise-postcontact", "plan-precontact", "simulate-contact")


def test_rerun_skips_up_to_date_stages_and_reruns_what_changed(tmp_path: Path, default_scenario) -> None:
    first = run_stages(default_scenario, tmp_path, THREE)
    assert [o.status for o in first] == ["ok", "ok", "ok"], [o.message for o in first]
    assert first[2].summary["success"]
    again = run_stages(default_scenario, tmp_path, THREE)
    assert [o.status for o in again] == ["up to date"] * 3
    assert again[2].summary["max_box_tracking_error_post_mm"] == first[2].summary["max_box_tracking_error_post_mm"]
    # A damaged artifact is not up to date; re-planning gives the same plan (same content digest, only the
    # wall-clock figures differ), so the simulation that read it stays up to date.
    (tmp_path / "pre.mcap").write_bytes(b"junk")
    assert [o.status for o in run_stages(default_scenario, tmp_path, THREE)] == ["up to date", "ok", "up to date"]
    # Another post-contact method: the optimisation reruns, and so does the simulation that reads it (the
    # naive capture's spike at the switch leaves the squeeze just beyond the default success tolerance, 13.2 N
    # against 13.1 N: a failed capture is a result, its log still written).
    naive = run_stages(default_scenario, tmp_path, THREE, options=RunOptions(method="naive"))
    assert [o.status for o in naive[:2]] == ["ok", "up to date"]
    assert naive[2].status in ("ok", "failed"), naive[2].message
    assert naive[0].summary["method"] == "naive"
    assert (tmp_path / "sim.mcap").stat().st_mtime > (tmp_path / "pre.mcap").stat().st_mtime


def test_infeasible_and_unreachable_are_recorded_not_raised(tmp_path: Path) -> None:
    s = load_scenario(SCENARIOS / "paper_fig8_f10_s1.yaml")
    (tmp_path / "sim.mcap").write_bytes(b"stale")
    out = run_stages(s, tmp_path, THREE)
    assert [o.status for o in out] == ["infeasible", "failed", "skipped"]
    assert "force limits of 10 N" in out[0].message and "cannot reach" in out[1].message
    assert not (tmp_path / "post.mcap").exists() and not (tmp_path / "sim.mcap").exists()


def test_replay_is_skipped_when_no_stage_left_an_artifact(tmp_path: Path) -> None:
    """Every stage before it failed: replay has nothing to show and says so; the run exits 1 (a stage failed), not
    2 (bad input, which the user did not give)."""
    out = run_stages(load_scenario(SCENARIOS / "paper_fig8_f10_s1.yaml"), tmp_path)
    assert [o.status for o in out] == ["infeasible", "failed", "skipped", "skipped"]
    assert out[3].message == "no earlier stage left an artifact to replay"
    r = run_cli("run", str(SCENARIOS / "paper_fig8_f10_s1.yaml"), "-o", str(tmp_path / "cli"))
    assert r.returncode == 1 and "bad input" not in r.stderr and "Traceback" not in r.stderr


def test_cli_run_exit_codes_and_table(tmp_path: Path) -> None:
    r = run_cli("run", str(SCENARIOS / "paper_fig8_f10_s1.yaml"), "--out", str(tmp_path / "vb"),
                "--stage", "optimise-postcontact")
    assert r.returncode == 3 and "infeasible" in r.stdout and "Traceback" not in r.stderr
    r = run_cli("run", str(DEFAULT_SCENARIO), "--out", str(tmp_path / "a"), "--stage", "optimise-postcontact")
    assert r.returncode == 0 and "post.mcap" in r.stdout and "squeeze" in r.stdout
    r = run_cli("run", str(DEFAULT_SCENARIO), "--out", str(tmp_path / "a"), "--stage", "bogus")
    assert r.returncode == 2 and "unknown stage" in r.stderr


def test_a_free_floating_box_is_captured_in_zero_gravity(tmp_path: Path) -> None:
    """Issue 11: 20 kg drifting at 0.3 m/s (6 kg m/s) with nothing under it and no gravity: captured, stopped
    and moved; the platform is no body, so the planner checks no pair with it and nothing ever pushes on it."""
    s = load_scenario(SCENARIOS / "zero_g_free_20kg_030.yaml")
    assert not s.platform.solid and not s.postcontact.gravity
    out = run_stages(s, tmp_path, THREE)
    assert [o.status for o in out] == ["ok", "ok", "ok"], [o.message for o in out]
    sim = out[2].summary
    assert sim["success"] and sim["held_at_end"] and s.object.mass_kg * 0.3 == 6.0
    assert sim["max_box_tracking_error_post_mm"] <= 2.5  # the figure (the paper's)
    assert sim["platform_load_at_switch_n"] == 0.0
    assert max(sim["touch_speed_left_m_s"], sim["touch_speed_right_m_s"]) <= s.success.max_touch_speed_m_s
    policy = collision_pairs(build_scene(s), s)
    assert policy.checked and all("platform" not in (p.geom_a, p.geom_b) for p in policy.checked)
    solid = s.model_copy(update={"platform": s.platform.model_copy(update={"solid": True})})
    assert any(p.geom_b == "platform" for p in collision_pairs(build_scene(solid), solid).checked)


def test_a_fast_heavy_box_is_captured_end_to_end_arriving_moving(tmp_path: Path) -> None:
    """Issue 11: 12.5 kg at 0.4 m/s (5 kg m/s) with gravity, the plan arriving at the box's velocity; the
    rest-to-rest arrival of the same scenario cannot be timed (the box sweeps the trailing palm's way)."""
    s = load_scenario(SCENARIOS / "fast_fig7_12kg_040.yaml")
    out = run_stages(s, tmp_path, THREE)
    assert [o.status for o in out] == ["ok", "ok", "ok"], [o.message for o in out]
    sim = out[2].summary
    assert sim["success"] and s.object.mass_kg * 0.4 == 5.0
    assert max(sim["touch_speed_left_m_s"], sim["touch_speed_right_m_s"]) <= s.success.max_touch_speed_m_s
    assert sim["arm_check"]["feasible"]
    assert out[1].summary["arrival"]["mode"] == "moving"
    rest = s.model_copy(update={"precontact": s.precontact.model_copy(
        update={"arrival": s.precontact.arrival.model_copy(update={"mode": "rest"})})})
    again = run_stages(rest, tmp_path / "rest", ("plan-precontact",))
    assert again[0].status == "failed" and "acceleration limits" in again[0].message
