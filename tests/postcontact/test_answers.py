"""The answers did not change when the held problem moved from IPOPT to Clarabel: every shipped case against
the values recorded from main before the change (commit 4935c54, IPOPT then), IPOPT and Clarabel on the
same transcription, an independent cvxpy model, and the reported cost against the objective."""

from __future__ import annotations

import numpy as np
import pytest

from bench.cvxpy_postcontact import solve_with_cvxpy
from capturecli.postcontact import PostcontactInfeasible, optimise_postcontact
from capturecli.postcontact.collocation import guess_vector, nlp_data, solve_ipopt
from capturecli.postcontact.feasibility import solve_conic
from capturecli.postcontact.initial_guess import boundary_cubic_motion
from tests.helpers import DEFAULT_SCENARIO, run_cli
from tests.postcontact.conftest import problem, scenario

# main at 4935c54: (objective N^2 s as IPOPT minimised it, peak component N, squeeze N)
SOLVED_BEFORE = {
    "obstacles_crossing": (48813.8156, 69.2636, 67.2502),
    "paper_fig7_10kg_004": (195255.2624, 138.527, 134.5),
    "paper_fig7_10kg_010": (195422.6947, 141.43, 136.163),
    "paper_fig8_f15_s1": (1090.804487, 15.0, 15.0),
    "paper_fig8_f20_s1": (1085.345974, 17.7984, 17.7984),
    "paper_fig8_f30_s06": (1290.127574, 29.0948, 29.0948),
    "paper_fig8_f30_s1": (1085.345921, 17.7984, 17.7984),
    "paper_va_5kg": (48813.8156, 69.2636, 67.2502),
}
# (force limit factor, position limit factor, friction factor) of the diagnosis
INFEASIBLE_BEFORE = {
    "paper_fig8_f10_s1": (1.3328207164, None, 1.3330003719),
    "paper_fig8_f11_s1": (1.2116551957, 1.2120000004, 1.2120982234),
    "paper_fig8_f30_s04": (1.1085915857, 1.1077500001, 1.1086295057),
}
# naive: (integral of squared force over the control samples N^2 s, peak force N, squeeze N)
NAIVE_BEFORE = {"paper_va_5kg": (48817.0725555, 88.851762, 65.4),
                "paper_fig7_10kg_010": (195509.249776, 235.95453, 130.8),
                "paper_fig8_f30_s1": (162234.837151, 2848.0012, 1.0)}
SOLVER_REL = 1e-6  # IPOPT (tol 1e-8) and Clarabel (gap 1e-8) optima agree to ~5e-8 here


@pytest.mark.parametrize("name", sorted(SOLVED_BEFORE))
def test_costs_are_unchanged_on_every_shipped_case(name: str) -> None:
    objective, peak, squeeze = SOLVED_BEFORE[name]
    sm = optimise_postcontact(scenario(name)).summary
    assert sm["status"] == "solved" and sm["solver"] == "clarabel"
    assert sm["objective_n2s"] == pytest.approx(objective, rel=SOLVER_REL)
    assert sm["peak_component_n"] == pytest.approx(peak, abs=2e-3)
    assert sm["squeeze_force_n"] == pytest.approx(squeeze, abs=2e-3)


@pytest.mark.parametrize("name", sorted(INFEASIBLE_BEFORE))
def test_infeasible_verdicts_and_diagnoses_are_unchanged(name: str) -> None:
    with pytest.raises(PostcontactInfeasible) as e:
        optimise_postcontact(scenario(name))
    rep = e.value.report
    assert "PrimalInfeasible" in rep["certificate"]
    for key, before in zip(("force_limit_factor", "position_limit_factor", "friction_factor"), INFEASIBLE_BEFORE[name],
                           strict=True):
        assert (rep[key] is None) == (before is None), key
        if before is not None:
            assert rep[key] == pytest.approx(before, rel=2e-4), key  # bisection / solver tolerance


@pytest.mark.parametrize("name", sorted(NAIVE_BEFORE))
def test_the_naive_baseline_is_unchanged(name: str) -> None:
    cost, peak, squeeze = NAIVE_BEFORE[name]
    sm = optimise_postcontact(scenario(name), "naive").summary
    assert sm["cost_n2s"] == pytest.approx(cost, rel=1e-9)
    assert sm["peak_force_n"] == pytest.approx(peak, rel=1e-7)
    assert sm["squeeze_force_n"] == pytest.approx(squeeze, rel=1e-7)


@pytest.mark.parametrize("name", ["paper_va_5kg", "paper_fig7_10kg_004", "paper_fig7_10kg_010", "paper_fig8_f15_s1",
                                  "paper_fig8_f20_s1", "paper_fig8_f30_s1", "paper_fig8_f30_s06"])
def test_ipopt_and_clarabel_agree_on_the_same_transcription(name: str) -> None:
    """Two solvers, two cone formulations (IPOPT's smooth concave rows, Clarabel's second-order cones), one
    collocated problem: the same optimum to 1e-6."""
    pb = problem(name)
    data = nlp_data(pb)
    guess = boundary_cubic_motion(pb, np.linspace(0.0, pb.horizon_s, pb.knots))
    ipopt = solve_ipopt(pb, data, guess_vector(pb, data, np.c_[guess.x[:, :3], guess.xdot[:, :3]], guess.u))
    conic = solve_conic(pb)
    assert ipopt.success and conic.status == "solved"
    assert conic.objective_n2s == pytest.approx(ipopt.objective_n2s, rel=SOLVER_REL)
    X, _ = data.layout.unpack(conic.z)
    np.testing.assert_allclose(X[:, :3], ipopt.X[:, :3], atol=1e-3)  # degenerate bounds: docs/postcontact.md


@pytest.mark.parametrize("name", ["paper_va_5kg", "paper_fig8_f30_s06", "paper_fig8_f10_s1"])
def test_an_independent_cvxpy_model_gives_the_same_answer(name: str) -> None:
    pb = problem(name)
    ours, theirs = solve_conic(pb), solve_with_cvxpy(pb)
    assert (ours.status == "solved") == (theirs.status == "optimal")
    assert ours.status in ("solved", "infeasible") and theirs.status in ("optimal", "infeasible")
    if theirs.objective_n2s is not None:
        assert ours.objective_n2s == pytest.approx(theirs.objective_n2s, rel=SOLVER_REL)


def test_the_reported_cost_is_the_optimised_objective(va_optimal) -> None:  # noqa: ANN001
    """cost_n2s is eq 18 as minimised: Simpson's rule on the knots' wrenches (exact for forces linear between
    knots), recomputed here from the artifact's records, not a sum over control samples."""
    sm, k = va_optimal.summary, va_optimal.knots
    assert sm["cost_n2s"] == sm["objective_n2s"]
    W = np.concatenate([k.wrench_left_object, k.wrench_right_object], axis=1)  # (N, 12)
    h = np.diff(k.t_s)
    mid = (W[:-1] + W[1:]) / 2
    simpson = float(np.sum(h / 6 * ((W[:-1] ** 2).sum(1) + 4 * (mid**2).sum(1) + (W[1:] ** 2).sum(1))))
    assert sm["cost_n2s"] == pytest.approx(simpson, rel=1e-9)
    assert sm["solve_time_s"] < sm["stage_time_s"]


def test_the_cli_shows_the_optimised_objective_and_both_times(tmp_path) -> None:  # noqa: ANN001
    r = run_cli("optimise-postcontact", str(DEFAULT_SCENARIO), "-o", str(tmp_path / "post.mcap"))
    assert r.returncode == 0, r.stderr
    text = " ".join(r.stdout.split())
    assert f"{SOLVED_BEFORE['paper_va_5kg'][0]:.1f} N^2 s" in text  # 48813.8, not the old 48816.8
    assert "solver" in text and "stage" in text
