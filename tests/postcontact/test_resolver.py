"""PostcontactSolver: re-solving from new initial states (receding horizon) gives what a fresh solve gives."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bench.cvxpy_postcontact import solve_with_cvxpy
from capturecli.errors import BadInput
from capturecli.postcontact.feasibility import solve_conic
from capturecli.postcontact.resolver import Infeasible, PostcontactSolver, Solved
from tests.postcontact.conftest import problem, scenario


@pytest.fixture(scope="module")
def solver() -> PostcontactSolver:
    return PostcontactSolver.from_scenario(scenario("paper_va_5kg"))


def _perturbed(solver: PostcontactSolver) -> tuple[np.ndarray, np.ndarray]:
    pb = solver.problem
    return pb.x0 + np.r_[0.004, 0.003, 0.002, 0.0, 0.0, 0.0], pb.xdot0 + np.r_[-0.01, 0.02, 0.01, 0.0, 0.0, 0.0]


def test_the_first_solve_is_the_stage_optimum(solver: PostcontactSolver, va_optimal) -> None:  # noqa: ANN001
    r = solver.solve(solver.problem.x0, solver.problem.xdot0)
    assert isinstance(r, Solved)
    assert r.objective_n2s == pytest.approx(va_optimal.summary["objective_n2s"], rel=1e-9)
    np.testing.assert_allclose(r.wrenches_object[:, 0], va_optimal.knots.wrench_left_object, atol=1e-6)
    assert 0 < r.solver_time_s < r.call_time_s


def test_a_re_solve_from_a_perturbed_state_matches_a_fresh_solve_and_an_independent_model(
        solver: PostcontactSolver) -> None:
    x0, xd0 = _perturbed(solver)
    solver.solve(solver.problem.x0, solver.problem.xdot0)  # the solver has solved something else before
    r = solver.solve(x0, xd0, horizon_s=4.6, mass_kg=5.4, inertia_object_kg_m2=[0.04, 0.05, 0.05])
    assert isinstance(r, Solved)
    pb = r.problem
    assert pb.horizon_s == 4.6 and pb.mass_kg == 5.4 and pb.knots == solver.problem.knots
    np.testing.assert_allclose(r.knots.x[0, :3], x0[:3], atol=1e-9)
    np.testing.assert_allclose(r.knots.xdot[0, :3], xd0[:3], atol=1e-9)
    assert r.knots.tau_s[-1] == pytest.approx(4.6)
    fresh = solve_conic(pb)
    assert r.objective_n2s == pytest.approx(fresh.objective_n2s, rel=1e-7)
    assert r.objective_n2s == pytest.approx(solve_with_cvxpy(pb).objective_n2s, rel=1e-6)
    # the heavier box needs a larger squeeze than the scenario's
    assert r.knots.u[0, :, 0].mean() > solver.solve(solver.problem.x0, solver.problem.xdot0).knots.u[0, :, 0].mean()


def test_resampling_gives_the_knots_back(solver: PostcontactSolver) -> None:
    r = solver.solve(*_perturbed(solver))
    assert isinstance(r, Solved)
    m = solver.resample(r, r.knots.tau_s[:5])
    np.testing.assert_allclose(m.u, r.knots.u[:5], atol=1e-12)
    np.testing.assert_allclose(m.x, r.knots.x[:5], atol=1e-12)


def test_an_infeasible_re_solve_is_a_result_not_an_exception(solver: PostcontactSolver) -> None:
    """A 30 kg box cannot be held by friction within the 80 N limits: the typed answer, then feasible again."""
    r = solver.solve(solver.problem.x0, solver.problem.xdot0, mass_kg=30.0)
    assert isinstance(r, Infeasible) and "PrimalInfeasible" in r.certificate
    assert isinstance(solver.solve(solver.problem.x0, solver.problem.xdot0), Solved)


def test_bad_input_is_refused(solver: PostcontactSolver) -> None:
    with pytest.raises(BadInput, match="x0"):
        solver.solve(np.zeros(5), np.zeros(6))
    with pytest.raises(BadInput, match="mass_kg"):
        solver.solve(solver.problem.x0, solver.problem.xdot0, mass_kg=-1.0)


def test_the_free_orientation_re_solve_starts_from_the_previous_solution() -> None:
    pb = replace(problem("paper_va_5kg"), orientation="free", knots=21)
    s = PostcontactSolver(pb)
    first = s.solve(pb.x0, pb.xdot0)
    again = s.solve(pb.x0, pb.xdot0)
    assert isinstance(first, Solved) and isinstance(again, Solved) and again.solver == "ipopt"
    assert again.objective_n2s == pytest.approx(first.objective_n2s, rel=1e-6)
    assert again.iterations < first.iterations
