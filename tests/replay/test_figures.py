"""`write_figures`: which figures the artifacts allow, and that the PNGs are real pictures (not blank)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from capturecli.errors import BadInput
from capturecli.replay.figures import write_figures
from capturecli.replay.plotting import case_label, phase_spans
from capturecli.scenario import load_scenario
from tests.helpers import DEFAULT_SCENARIO, SCENARIOS


def assert_real_png(path: Path, min_size: tuple[int, int] = (700, 400)) -> None:
    """A PNG of a reasonable size with drawn content: many distinct colours, not mostly blank."""
    assert path.is_file() and path.stat().st_size > 15_000, path
    im = np.asarray(Image.open(path).convert("RGB"))
    h, w, _ = im.shape
    assert w >= min_size[0] and h >= min_size[1], (path, im.shape)
    ink = (im < 235).any(axis=2).mean()  # share of pixels that are not (near) white
    assert ink > 0.05, (path, ink)
    assert len(np.unique(im.reshape(-1, 3)[::7], axis=0)) > 200, path


def test_the_paper_run_wrote_every_figure(paper_run) -> None:
    names = sorted(str(f.path.relative_to(paper_run.out / "figures")) for f in paper_run.figures)
    assert names == ["cosim/fig5_capture.png", "cosim/fig6a_box_trajectory.png", "cosim/fig6b_relative_force.png",
                     "fig5_capture.png", "fig6a_box_trajectory.png", "fig6b_relative_force.png",
                     "fig7a_trajectories.png", "fig7b_forces.png", "fig7c_peak_forces.png",
                     "fig8a_trajectories.png", "fig8b_forces.png", "fig8c_peak_forces.png"]
    for f in paper_run.figures:
        assert_real_png(f.path)
        assert f.caption.startswith("Fig ")


def test_the_figures_follow_the_artifacts_given(va, scenes, tmp_path) -> None:
    """(Simulation logs alone: tests/replay/test_cli_replay.py.)"""
    plan = write_figures([va["pre"]], tmp_path / "plan")
    assert [f.path.name for f in plan] == ["fig5_capture.png"]
    assert "pre-contact plan" in plan[0].caption
    assert_real_png(plan[0].path)
    posts = write_figures([va["post"], va["post_naive"]], tmp_path / "posts")
    assert [f.path.name for f in posts] == ["fig7a_trajectories.png", "fig7b_forces.png", "fig7c_peak_forces.png"]
    assert write_figures([scenes["default"]], tmp_path / "scene") == []  # env(t) alone: nothing to plot


def test_bad_inputs_are_refused(tmp_path) -> None:
    with pytest.raises(BadInput, match="no artifacts"):
        write_figures([], tmp_path)
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"x" * 100)
    with pytest.raises(BadInput):
        write_figures([bad], tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_cases_are_labelled_the_way_the_paper_names_them() -> None:
    assert case_label(load_scenario(DEFAULT_SCENARIO)) == "(5 kg, 0.04 m/s)"
    assert case_label(load_scenario(SCENARIOS / "paper_fig7_10kg_010.yaml")) == "(10 kg, 0.1 m/s)"
    assert case_label(load_scenario(SCENARIOS / "paper_fig8_f30_s06.yaml")) == "(30 N, 0.6 m)"


def test_the_phases_tile_the_scenario_time() -> None:
    s = load_scenario(DEFAULT_SCENARIO)
    spans = phase_spans(s)
    assert spans[0][1] == 0.0 and spans[-1][2] == s.phases.postcontact_end_s
    assert all(a[2] == b[1] for a, b in zip(spans, spans[1:], strict=False))
    assert [n for n, _, _ in spans] == ["pre-contact", "approach", "squeeze", "post-contact"]
