"""The work a scenario asks for, estimated before any stage runs, and the budget it must fit.

Every size-driving field has its own bound in the models (phase times <= 3600 s, control period >= 0.1 ms,
physics step >= 10 us, <= 16 obstacles, <= 1000 waypoints per motion, <= 2001 knots, ...); combinations of
in-range values can still ask for too much (a one-hour capture at a 10 us step), so the products that set
the stages' time and memory are estimated here and a scenario beyond the budget is refused at validation
with the estimate (docs/reliability.md lists the figures).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

MAX_CONTROL_STEPS = 100_000  # samples of the scene timeline, plan, trajectory, simulation log, recording
MAX_PHYSICS_STEPS = 2_000_000  # MuJoCo steps of simulate-contact (~50 us each here)
MAX_RECHECK_SAMPLES = 1_000_000  # states of plan-precontact's independent re-check
MAX_ARTIFACT_BYTES = 1024**3  # estimated size of the largest artifact (the simulation log)
SIM_LOG_BYTES_PER_STEP = 2_300  # measured: 4.47 MB for the default capture's 2,001 control steps
Loc = tuple[str | int, ...]


class WorkEstimate(NamedTuple):
    """What the stages will do for a scenario (counts), from its fields alone."""

    control_steps: int  # postcontact_end_s / controller.period_s + 1
    physics_steps: int  # postcontact_end_s / simulation.timestep_s
    recheck_samples: int  # precontact_end_s * precontact.recheck_rate_hz + 1
    sim_log_bytes: int  # the simulation log's size, about

    def describe(self) -> str:
        return (f"{self.control_steps:,} control steps, {self.physics_steps:,} physics steps, "
                f"{self.recheck_samples:,} re-check samples, a simulation log of about "
                f"{self.sim_log_bytes / 1e6:,.0f} MB")


def work_estimate(s: Scenario) -> WorkEstimate:
    """Estimate the scenario's work (see WorkEstimate)."""
    end = s.phases.postcontact_end_s
    control = int(round(end / s.controller.period_s)) + 1
    return WorkEstimate(
        control_steps=control,
        physics_steps=int(round(end / s.simulation.timestep_s)),
        recheck_samples=int(s.phases.precontact_end_s * s.precontact.recheck_rate_hz) + 1,
        sim_log_bytes=control * SIM_LOG_BYTES_PER_STEP,
    )


def budget_problems(s: Scenario) -> list[tuple[Loc, str]]:
    """(field path, message) for each part of the estimate beyond its budget."""
    w = work_estimate(s)
    ph = s.phases
    out: list[tuple[Loc, str]] = []
    if w.control_steps > MAX_CONTROL_STEPS:
        out.append((("phases", "postcontact_end_s"),
                    f"postcontact_end_s / controller.period_s = {ph.postcontact_end_s:g} s / "
                    f"{s.controller.period_s:g} s makes {w.control_steps:,} control steps; the budget is "
                    f"{MAX_CONTROL_STEPS:,} (estimate: {w.describe()})"))
    if w.physics_steps > MAX_PHYSICS_STEPS:
        out.append((("simulation", "timestep_s"),
                    f"postcontact_end_s / simulation.timestep_s = {ph.postcontact_end_s:g} s / "
                    f"{s.simulation.timestep_s:g} s makes {w.physics_steps:,} physics steps; the budget is "
                    f"{MAX_PHYSICS_STEPS:,} (estimate: {w.describe()})"))
    if w.recheck_samples > MAX_RECHECK_SAMPLES:
        out.append((("precontact", "recheck_rate_hz"),
                    f"precontact_end_s * recheck_rate_hz = {ph.precontact_end_s:g} s * "
                    f"{s.precontact.recheck_rate_hz:g} Hz makes {w.recheck_samples:,} re-check samples; the "
                    f"budget is {MAX_RECHECK_SAMPLES:,} (estimate: {w.describe()})"))
    if w.sim_log_bytes > MAX_ARTIFACT_BYTES and w.control_steps <= MAX_CONTROL_STEPS:
        out.append((("phases", "postcontact_end_s"),
                    f"the simulation log would take about {w.sim_log_bytes / 1e6:,.0f} MB; the budget is "
                    f"{MAX_ARTIFACT_BYTES / 1e6:,.0f} MB"))
    return out
