"""One reduced `capture paper` run per test session: real artifacts of every kind (V-A end to end with the
optimised and the naive trajectory in both Fig 6 settings, Fig 7/8 optimisations incl. an infeasible case), their
figures and report; plus scene timelines. The replay, figure, report and layout tests all read these."""

from __future__ import annotations

from pathlib import Path

import pytest

from capturecli.replay.paper import PaperRun, reproduce_paper
from capturecli.scenario import load_scenario
from capturecli.timeline import write_scene_timeline
from tests.helpers import DEFAULT_SCENARIO, SCENARIOS

FIG8_SUBSET = ("paper_fig8_f10_s1", "paper_fig8_f20_s1", "paper_fig8_f30_s1")
FIG6_RUNS = 2  # the capture runs and one perturbed run per setting and method (`make paper` runs 5)


@pytest.fixture(scope="session")
def paper_run(tmp_path_factory: pytest.TempPathFactory) -> PaperRun:
    out = tmp_path_factory.mktemp("paper")
    return reproduce_paper(out, SCENARIOS, fig7=("paper_va_5kg",), fig8=FIG8_SUBSET, fig6_runs=FIG6_RUNS)


@pytest.fixture(scope="session")
def va(paper_run: PaperRun) -> dict[str, Path]:
    """The optimised V-A run's artifacts: pre, post, sim (and the naive run's as pre_naive, ...)."""
    d, n = paper_run.va_dir("optimal"), paper_run.va_dir("naive")
    return {"pre": d / "pre.mcap", "post": d / "post.mcap", "sim": d / "sim.mcap", "rrd": d / "capture.rrd",
            "post_naive": n / "post.mcap", "sim_naive": n / "sim.mcap"}


@pytest.fixture(scope="session")
def scenes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Scene timelines of the default scenario and of the one with moving obstacles."""
    d = tmp_path_factory.mktemp("scenes")
    out = {}
    for name, path in (("default", DEFAULT_SCENARIO), ("obstacles", SCENARIOS / "obstacles_crossing.yaml")):
        out[name] = d / f"{name}.mcap"
        write_scene_timeline(load_scenario(path), out[name])
    return out
