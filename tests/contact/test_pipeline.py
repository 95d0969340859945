"""The real pipeline on the default scenario: plan-precontact and optimise-postcontact (optimal and naive)
write the artifacts, simulate-contact reads them. The issue's acceptance figures, as far as they hold."""

from __future__ import annotations

from pathlib import Path

import pytest

from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory
from capturecli.artifacts.simulation_log import read_simulation_log
from tests.helpers import DEFAULT_SCENARIO, run_cli


@pytest.fixture(scope="module")
def pipeline(tmp_path_factory) -> dict[str, dict]:
    d = tmp_path_factory.mktemp("pipeline")
    sc = str(DEFAULT_SCENARIO)
    p = run_cli("plan-precontact", sc, "-o", str(d / "pre.mcap"))
    assert p.returncode == 0, p.stderr
    out = {}
    for method in ("optimal", "naive"):
        post, sim = d / f"post_{method}.mcap", d / f"sim_{method}.mcap"
        p = run_cli("optimise-postcontact", sc, "--method", method, "-o", str(post))
        assert p.returncode == 0, p.stderr
        p = run_cli("simulate-contact", sc, "--pre", str(d / "pre.mcap"), "--post", str(post), "-o", str(sim))
        # the naive capture holds the box to its goal, but its spike at the switch leaves the squeeze 13.2 N off
        # target, just beyond the default tolerance (20 % of 65.4 N): a failed capture (exit 1), log written
        ok = p.returncode == 0 or (method == "naive" and p.returncode == 1 and "the squeeze is off" in p.stderr)
        assert ok, p.stdout + p.stderr
        out[method] = read_simulation_log(Path(sim))[1]
        out[f"{method}_plan"] = read_postcontact_trajectory(post).summary
    return out


def test_the_optimised_capture_meets_the_acceptance_figures(pipeline) -> None:
    m = pipeline["optimal"]
    assert m["success"] and m["held_at_end"]
    assert m["max_box_tracking_error_post_mm"] <= 2.5  # the paper: 2.48 mm
    assert m["final_box_position_error_mm"] < 2.0  # 0.2 m above where the box was taken
    assert m["relative_force_max_error_n"] < 0.05 * m["relative_force_target_n"]  # the squeeze settles
    assert m["box_slip_mm"] < 1.0
    # the palms took the whole weight before the switch (load_transfer.py), so the platform no longer drags
    # the braked box: the palms see about what the optimisation asked for (73.5 N; 79 N with the feedforward
    # alone, which left 4 N of the weight on the platform)
    assert m["platform_load_at_switch_n"] < 1.0
    assert m["peak_palm_force_n"] < 1.05 * pipeline["optimal_plan"]["peak_force_n"]


def test_the_naive_trajectory_loads_the_palms_more_at_the_switch(pipeline) -> None:
    """Fig 6: ignoring the box's momentum shows as a force peak when post-contact starts. (The paper's ratio,
    144 N vs 65 N, is not reached here: see docs/contact.md.)"""
    opt, naive = pipeline["optimal"], pipeline["naive"]
    assert naive["held_at_end"] and naive["final_box_position_error_mm"] < 2.0
    assert naive["failure_kind"] in ("", "squeeze")  # the spike itself, when beyond the squeeze tolerance
    assert naive["peak_palm_force_switch_n"] > 1.2 * opt["peak_palm_force_switch_n"]
    assert naive["relative_force_rms_error_post_n"] > 2 * opt["relative_force_rms_error_post_n"]
