"""The optimise-postcontact stage: scenario in, postcontact-trajectory artifact (or infeasibility report) out."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Literal

import numpy as np

from capturecli.artifacts import POSTCONTACT_REPORT, POSTCONTACT_TRAJECTORY, ArtifactWriter
from capturecli.artifacts.postcontact_trajectory import PostcontactTrajectory, write_trajectory_channels
from capturecli.errors import BadInput, Infeasible
from capturecli.fileio import check_output_path
from capturecli.postcontact.constraints import (
    STATE_COMPONENTS,
    WRENCH_COMPONENTS,
    check_constraints,
    palm_wrenches_O,
)
from capturecli.postcontact.motion import Motion, resample
from capturecli.postcontact.naive import impulse_n_s, naive_motion
from capturecli.postcontact.optimal import optimal_knots
from capturecli.postcontact.problem import PostcontactProblem, problem_from_scenario
from capturecli.postcontact.result import (
    control_period_times,
    effort,
    object_trajectory,
    squeeze_force_n,
    squeeze_ramp,
)
from capturecli.postcontact.verdict import CertifiedInfeasible
from capturecli.scenario import Scenario
from capturecli.scenario.env import frame_P_origin_world_m

Method = Literal["optimal", "naive"]


class PostcontactInfeasible(Infeasible):
    """Infeasible (exit 3) with the report's summary attached."""

    def __init__(self, message: str, details: list[str], report: dict[str, Any]) -> None:
        super().__init__(message, details=details)
        self.report = report


def _problem_summary(s: Scenario, pb: PostcontactProblem) -> dict[str, Any]:
    return {
        "frame_P_origin_world_m": frame_P_origin_world_m(s),
        "orientation": pb.orientation,
        "collocation": pb.scheme,
        "knots": pb.knots,
        "horizon_s": pb.horizon_s,
        "mu_design": pb.mu,
        "mu_torsion_design_m": pb.mu_torsion_m,
    }


def optimise_postcontact(s: Scenario, method: Method = "optimal") -> PostcontactTrajectory:
    """The post-contact trajectory of scenario `s` by `method` (paper section IV or its naive baseline).
    Raises PostcontactInfeasible (exit 3) when no solution exists (proven), StageFailed (exit 1) otherwise."""
    if method not in ("optimal", "naive"):
        raise BadInput(f"unknown post-contact method {method!r}; expected 'optimal' or 'naive'.")
    t_stage = time.perf_counter()
    pb = problem_from_scenario(s)
    tau = control_period_times(s, pb)
    summary: dict[str, Any] = {"method": method, **_problem_summary(s, pb)}
    try:
        if method == "optimal":
            sol = optimal_knots(pb)
        else:
            period = s.controller.period_s
            t0 = time.perf_counter()
            knots = naive_motion(pb, np.linspace(0.0, pb.horizon_s, pb.knots), impulse_duration_s=period)
            traj = naive_motion(pb, tau, impulse_duration_s=period)
            u_first = naive_motion(pb, np.zeros(1), impulse_duration_s=None).u[0]  # the path's own start
            solve_s = time.perf_counter() - t0
    except CertifiedInfeasible as e:
        report = {**summary, "status": "infeasible", "certificate": e.certificate,
                  "diagnosis": e.diagnosis.message, "details": e.diagnosis.details, **e.diagnosis.numbers,
                  "stage_time_s": time.perf_counter() - t_stage}
        raise PostcontactInfeasible(e.diagnosis.message, e.diagnosis.details, report) from None
    if method == "optimal":
        knots = sol.knots
        traj = resample(pb, knots, tau)
        u_first = knots.u[0]
        cost = sol.objective_n2s  # eq 18 as minimised (the collocation's exact quadrature)
        summary.update(status="solved", solver=sol.solver, solver_status=sol.solver_status,
                       iterations=sol.iterations, solve_time_s=sol.solve_time_s, build_time_s=sol.build_time_s,
                       objective_n2s=sol.objective_n2s, variables=sol.variables, constraints=sol.constraints)
    else:
        cost = None
        summary.update(status="computed", solver="inverse dynamics", iterations=0, solve_time_s=solve_s,
                       impulse_n_s=impulse_n_s(pb), impulse_duration_s=period)
    check = check_constraints(pb, knots)
    eff = effort(pb, traj)
    # the wrench the contact phase hands over; for naive, the path's own (the start impulse follows it)
    first = palm_wrenches_O(pb, u_first[None])[0]
    squeeze = squeeze_force_n(u_first)
    summary.update(
        cost_n2s=eff.cost_n2s if cost is None else cost, peak_force_n=eff.peak_force_n,
        peak_component_n=eff.peak_component_n,
        first_wrench_left_object=first[0], first_wrench_right_object=first[1], squeeze_force_n=squeeze,
        max_violation=check.max_violation, active_constraints=check.active,
    )
    if method == "naive":
        summary["limits_exceeded"] = limits_exceeded(pb, traj)
    t_ramp, f_ramp = squeeze_ramp(s, squeeze)
    result = PostcontactTrajectory(object_trajectory(pb, knots), object_trajectory(pb, traj), t_ramp, f_ramp,
                                   summary)
    summary["stage_time_s"] = time.perf_counter() - t_stage  # the whole call: problem, solve, post-processing
    return result


def limits_exceeded(pb: PostcontactProblem, m: Motion) -> list[dict[str, Any]]:
    """Where a motion (the naive one) breaks the force or position limits, per component."""
    out: list[dict[str, Any]] = []
    W = palm_wrenches_O(pb, m.u)
    t = pb.t0_s + m.tau_s
    for a, arm in enumerate(("left", "right")):
        for j, comp in enumerate(WRENCH_COMPONENTS):
            over = np.maximum(W[:, a, j] - pb.wrench_max_object[j], pb.wrench_min_object[j] - W[:, a, j])
            if (mask := over > 1e-9).any():
                out.append({"limit": "force", "palm": arm, "component": comp, "worst_excess": float(over.max()),
                            "t_s": [float(t[mask].min()), float(t[mask].max())]})
    for i, comp in enumerate(STATE_COMPONENTS):
        over = np.maximum(m.x[:, i] - pb.x_max[i], pb.x_min[i] - m.x[:, i])
        if (mask := over > 1e-9).any():
            out.append({"limit": "position", "component": comp, "worst_excess": float(over.max()),
                        "t_s": [float(t[mask].min()), float(t[mask].max())]})
    return out


def report_path(output: str | Path) -> Path:
    """Where the infeasibility report goes: beside the output, `<stem>.infeasible.mcap`."""
    p = Path(output)
    return p.with_name(p.stem + ".infeasible.mcap")


def run_optimise_postcontact(s: Scenario, output: str | Path, method: Method = "optimal",
                             command: str | None = None) -> PostcontactTrajectory:
    """Compute and write the artifact to `output`. When the problem is infeasible, write the report (kind
    postcontact-report, summary only) to report_path(output), leave `output` untouched, and raise."""
    params = {"method": method}
    check_output_path(output)
    try:
        result = optimise_postcontact(s, method)
    except PostcontactInfeasible as e:
        rp = report_path(output)
        with ArtifactWriter(rp, POSTCONTACT_REPORT, s, params=params, command=command) as w:
            w.summary.update(e.report)
        e.details.append(f"report written to {rp}; {output} was not written")
        raise
    with ArtifactWriter(output, POSTCONTACT_TRAJECTORY, s, params=params, command=command) as w:
        write_trajectory_channels(w, result)
        w.summary.update(result.summary)
    return result
