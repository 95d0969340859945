"""Infeasible problems are reported infeasible (certified), feasible ones never; the diagnosis' numbers
against closed forms."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from capturecli.postcontact import optimal as optimal_module
from capturecli.postcontact.diagnose import diagnose
from capturecli.postcontact.feasibility import ConicResult, solve_conic
from capturecli.postcontact.optimal import CertifiedInfeasible, optimal_knots
from tests.postcontact.conftest import problem

M, V0, T, MU = 20.0, 1.0, 6.0, 0.375


def stopping_force_n(L_m: float) -> float:
    """V-B with the palms on the +-y faces: the box is stopped by friction on both palms, at most 2 mu F
    along x for a per-component limit F. Stopping within L needs 2 mu F >= m v0^2 / (2 L)."""
    return M * V0**2 / (2 * L_m) / (2 * MU)


def stop_and_return_time_s(F_n: float) -> float:
    """The shortest time to stop and bring the box back to x = 0 at rest under |force| <= 2 mu F
    (bang-bang: decelerate, then reverse): (m v0 / (2 mu F)) (1 + sqrt 2)."""
    return M * V0 / (2 * MU * F_n) * (1 + np.sqrt(2))


@pytest.mark.parametrize("name, feasible", [
    ("paper_fig8_f10_s1", False), ("paper_fig8_f11_s1", False), ("paper_fig8_f15_s1", True),
    ("paper_fig8_f20_s1", True), ("paper_fig8_f30_s1", True), ("paper_fig8_f30_s06", True),
    ("paper_fig8_f30_s04", False), ("paper_va_5kg", True), ("paper_fig7_10kg_004", True),
])
def test_the_verdict_matches_the_conic_certificate(name: str, feasible: bool) -> None:
    pb = problem(name)
    assert (solve_conic(pb).status == "solved") == feasible
    if feasible:
        assert optimal_knots(pb).solver == "clarabel"
    else:
        with pytest.raises(CertifiedInfeasible) as e:
            optimal_knots(pb)
        assert "PrimalInfeasible" in e.value.certificate


def test_the_feasibility_frontier_matches_the_closed_form() -> None:
    """(11 N, 1 m): the smallest force limit is the one that stops the box within 1 m, the smallest position
    limit the stopping distance at 11 N; (10 N, 1 m): no position limit helps, because stopping and coming
    back takes longer than the 6 s horizon (6.44 s)."""
    pb = problem("paper_fig8_f11_s1")
    d = diagnose(pb)
    assert d.numbers["force_limit_factor"] * 11.0 == pytest.approx(stopping_force_n(1.0), rel=2e-3)
    assert d.numbers["position_limit_factor"] * 1.0 == pytest.approx(M * V0**2 / (2 * 2 * MU * 11.0), rel=2e-3)
    assert "13.3 N" in d.details[0]
    assert stop_and_return_time_s(10.0) > T
    d10 = diagnose(problem("paper_fig8_f10_s1"))
    assert d10.numbers["position_limit_factor"] is None
    assert "however wide" in d10.details[1]
    d04 = diagnose(problem("paper_fig8_f30_s04"))
    assert d04.numbers["force_limit_factor"] * 30.0 == pytest.approx(stopping_force_n(0.4), rel=5e-3)


def test_limits_scale_together_in_gravity_free_problems() -> None:
    """Gravity-free, orientation held: (F, L) feasible implies (F / c, c L) feasible for c < 1 (scale the
    motion by c in space and time). So (30 N, 0.4 m) infeasible implies (12 N, 1 m) infeasible."""
    pb = problem("paper_fig8_f30_s1")
    for F, L in ((13.5, 1.0), (13.5 / 0.45, 0.45)):
        w = np.full(6, F)
        changed = replace(pb, wrench_min_object=-w, wrench_max_object=w, u_min=-np.full((2, 4), F),
                          u_max=np.full((2, 4), F), x_max=np.r_[np.full(3, L), pb.x_max[3:]])
        assert solve_conic(changed).status == "solved"


def test_when_clarabel_ends_without_a_verdict_ipopt_solves_the_same_problem(monkeypatch: pytest.MonkeyPatch) -> None:
    """A numerical failure of the conic solver is neither an answer nor a proof: IPOPT then solves the same
    transcription, and its optimum is the conic one."""
    real = optimal_module.solve_conic(problem("paper_fig8_f20_s1"))

    def failing(*args, **kwargs) -> ConicResult:  # noqa: ANN002, ANN003
        return replace(real, status="failed", solver_status="NumericalError", z=None, objective_n2s=None)

    monkeypatch.setattr(optimal_module, "solve_conic", failing)
    sol = optimal_knots(problem("paper_fig8_f20_s1"))
    assert sol.solver == "ipopt" and sol.solver_status == "Solve_Succeeded"
    assert sol.objective_n2s == pytest.approx(real.objective_n2s, rel=1e-6)


def test_limits_a_soft_finger_cannot_meet_are_reported_without_solving() -> None:
    pb = problem("paper_va_5kg")
    w_min = pb.wrench_min_object.copy()
    w_min[4] = 1.0  # a positive moment about y, which a palm on an x face cannot apply
    with pytest.raises(CertifiedInfeasible, match="applies no moment tau_y"):
        optimal_knots(replace(pb, wrench_min_object=w_min))
