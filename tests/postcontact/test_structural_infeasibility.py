"""Infeasibility that no limit fixes: contact points that do not face each other make the squeeze a moment
that friction must cancel. Each is proven (exit 3, a certificate) and diagnosed (what to change), with the
friction it needs against a closed form."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from bench.postcontact_cases import off_centre_vb_text, sideways_va_text
from capturecli.artifacts import open_artifact
from capturecli.postcontact import PostcontactInfeasible, optimise_postcontact, report_path
from capturecli.postcontact.diagnose import diagnose
from capturecli.postcontact.problem import problem_from_scenario
from capturecli.scenario import Scenario, scenario_from_text
from tests.helpers import run_cli

BOX_Y_HALF_M, BOX_X_HALF_M = 0.1, 0.125


def off_centre_vb() -> Scenario:
    return scenario_from_text(off_centre_vb_text())


@pytest.mark.parametrize("text", [off_centre_vb_text, sideways_va_text])
def test_misaligned_contacts_are_proven_infeasible_and_diagnosed(text, tmp_path: Path) -> None:  # noqa: ANN001
    s = scenario_from_text(text())
    path = tmp_path / "s.yaml"
    path.write_text(text())
    out = tmp_path / "post.mcap"
    r = run_cli("optimise-postcontact", str(path), "-o", str(out))
    assert r.returncode == 3, r.stderr
    assert "Traceback" not in r.stderr and not out.exists()
    text = " ".join(r.stderr.split())
    assert "raising the force limits alone cannot make it feasible" in text
    assert "widening the position limits alone cannot" in text
    assert "contact points facing each other" in text and "it is feasible" in text
    rep = open_artifact(report_path(out), kind="postcontact-report").summary
    assert rep["status"] == "infeasible" and "PrimalInfeasible" in rep["certificate"]
    assert rep["force_limit_factor"] is None and rep["aligned_contacts_feasible"] == 1.0
    assert rep["friction_factor"] * problem_from_scenario(s).mu > problem_from_scenario(s).mu


def test_the_friction_an_off_centre_squeeze_needs_at_rest_is_the_closed_form() -> None:
    """The off-centre V-B box at rest (nothing to stop, no gravity): the squeeze f through points 0.056 m apart
    along z is a moment f * 0.056 about x, which only the tangential forces along z can cancel, at most
    mu f each at a lever of 0.1 m on either side: mu >= 0.056 / (2 * 0.1) = 0.28."""
    pb = problem_from_scenario(off_centre_vb())
    at_rest = replace(pb, xdot0=np.zeros(6), xf=pb.x0.copy())
    d = diagnose(at_rest)
    assert d.numbers["friction_factor"] * pb.mu == pytest.approx(0.056 / (2 * BOX_Y_HALF_M), rel=2e-3)


def test_the_sideways_squeeze_needs_at_least_the_static_friction() -> None:
    """Holding 5 kg still: each palm's friction carries m g / 2 up and, at the 80 N normal limit, the
    tangential force f dy / (2 a) that cancels the squeeze's moment about z, so mu >= sqrt((m g / 2 / 80)^2
    + (dy / 2 a)^2) = 0.504; the lift needs a little more (it also accelerates the box)."""
    pb = problem_from_scenario(scenario_from_text(sideways_va_text()))
    static = np.hypot(5.0 * 9.81 / 2 / 80.0, 0.1 / (2 * BOX_X_HALF_M))
    needed = diagnose(pb).numbers["friction_factor"] * pb.mu
    assert static <= needed <= static * 1.01


def test_the_naive_path_on_off_centre_contacts_is_a_verdict_too() -> None:
    """The naive path's wrenches cannot be split between the palms either: proven by the allocation's
    certificate, an infeasible verdict (exit 3), not a failure."""
    with pytest.raises(PostcontactInfeasible) as e:
        optimise_postcontact(off_centre_vb(), "naive")
    assert "wrench allocation" in e.value.report["certificate"]
    assert e.value.report["instants_without_split"] > 0
