"""Scenario section `precontact`: pre-contact planning settings (paper section II).

Every field that sets how much work or memory the stage takes has a bound, so that a valid scenario cannot
ask for an unbounded amount. What the bounds allow together is checked against a stated budget when the
scenario is validated: the re-check's samples (phases.precontact_end_s x recheck_rate_hz + 1) with the
scenario's other work in capturecli/scenario/budget.py, and here (`precontact_work_problems`, with the
estimate in the message) the posture search's IK solves: 2 arms x palm_rolls x ik_seeds <= IK_SOLVES_MAX
(each one up to 200 Newton steps).

The planner's own work (motion checks) is bounded by the stage's --timeout; edge_resolution_m and
planner_range bound how finely one motion can be cut (at most the travel of a motion over the resolution).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field, model_validator

from capturecli.scenario.base import Model

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

Fraction = Annotated[float, Field(gt=0.0, le=1.0)]

IK_SOLVES_MAX = 2_048
RIDE_LADDER_S = (0.5, 0.8, 1.2, 1.6, 2.0)  # a moving arrival's rides tried when ride_s is not given
LEAD_LADDER_M = (0.03, 0.1, 0.2)  # and its leads
FRONT_EXTRA_LADDER_M = (0.0, 0.1)  # and the extra leads of a palm the object moves towards


class ArrivalConfig(Model):
    """How the plan arrives at the pre-contact posture at T (precontact/moving_arrival.py)."""

    mode: Literal["rest", "moving"] = Field(
        default="rest", description="rest: the arms stop at T (the paper's plans); moving: the last ride_s takes "
        "both palms from rest to moving with the object, so the plan ends at the standoff pose and velocity")
    ride_s: Annotated[float, Field(ge=0.1, le=5.0)] | None = Field(
        default=None, description="moving: the arrival segment's duration (s, 0.1-5), ending at T; null: the first "
        "of 0.5, 0.8, 1.2, 1.6, 2 s (with each lead) that plans, of those that start after t = 0")
    lead_m: Annotated[float, Field(ge=0.0, le=0.5)] | None = Field(
        default=None, description="moving: how much further out along its face's normal each palm starts the ride "
        "than its placement on the object (m, 0-0.5); null: 0.03, 0.1 or 0.2 m, with 0 or 0.1 m more for a palm the "
        "object moves towards, the first that plans")

    @model_validator(mode="after")
    def _ride_only_when_moving(self) -> ArrivalConfig:
        if self.mode == "rest" and (self.ride_s is not None or self.lead_m is not None):
            raise ValueError("ride_s and lead_m shape a moving arrival only: with mode: rest the arms stop at T; "
                             "leave them out, or set mode: moving")
        return self

    def candidates(self, precontact_end_s: float = float("inf")) -> list[tuple[float, float, float]]:
        """The (ride_s, lead_m, front_extra_m) a moving arrival tries, in order: front_extra_m is more lead for a palm
        the object moves towards (tried only when lead_m is not given, and only if there is such a palm). Rides of
        the ladder (ride_s not given) that would not start after t = 0 are left out."""
        rides = ([r for r in RIDE_LADDER_S if r < precontact_end_s] if self.ride_s is None else [self.ride_s])
        leads = LEAD_LADDER_M if self.lead_m is None else (self.lead_m,)
        extras = FRONT_EXTRA_LADDER_M if self.lead_m is None else (0.0,)
        return [(r, lead, x) for r in rides for lead in leads for x in extras]


class PrecontactConfig(Model):
    """Pre-contact planning settings (paper section II): clearances, the planner and the pre-contact postures."""

    clearance_m: Annotated[float, Field(ge=0.0, le=0.5)] = Field(
        default=0.01, description="smallest allowed distance between the robot and anything else (m, 0-0.5)"
    )
    object_clearance_m: Annotated[float, Field(ge=0.0, le=0.5)] = Field(
        default=0.02, description="safety margin between the robot and the object before contact (m, 0-0.5)"
    )
    edge_resolution_m: Annotated[float, Field(ge=0.001, le=0.1)] = Field(
        default=0.01,
        description="every checked state of a motion keeps each clearance plus half of this (m, 0.001-0.1); "
        "then checks need never be closer than this in the relative motion of any two bodies, so it bounds "
        "how densely a motion is checked",
    )
    speed_scale: Fraction = Field(
        default=1.0, description="fraction of the joint speed and acceleration limits the plan may use"
    )
    planner_range: Annotated[float, Field(ge=0.05, le=50.0)] = Field(
        default=2.0,
        description="RRT-Connect's longest step (OMPL range) in the space-time metric: (1 - time_weight) times "
        "the joint distance (rad) plus time_weight times the time step (s); 0.05-50",
    )
    time_weight: Fraction = Field(default=0.5, description="weight of time in the space-time metric")
    ik_seeds: Annotated[int, Field(ge=1, le=64)] = Field(
        default=12, description="IK starts per arm and palm roll: the start posture, then random ones (seeded); "
        "1-64"
    )
    palm_rolls: Annotated[int, Field(ge=1, le=36)] = Field(
        default=8, description="palm rolls about the contact normal tried per arm, evenly spaced over a turn; the "
        "best is then refined; 1-36"
    )
    shortcut_rounds: Annotated[int, Field(ge=0, le=1_000)] = Field(
        default=100, description="random shortcut attempts after the greedy pass (0-1000)"
    )
    recheck_rate_hz: Annotated[float, Field(ge=10.0, le=10_000.0)] = Field(
        default=1000.0, description="rate of the independent collision and clearance re-check of the result "
        "(Hz, 10-10000)"
    )
    arrival: ArrivalConfig = Field(default_factory=ArrivalConfig)


def precontact_work_problems(s: Scenario) -> list[tuple[tuple[str | int, ...], str]]:
    """The stage's work estimated from the scenario, against the budgets of the module docstring."""
    cfg = s.precontact
    out: list[tuple[tuple[str | int, ...], str]] = []
    solves = 2 * cfg.palm_rolls * cfg.ik_seeds
    if solves > IK_SOLVES_MAX:
        out.append((("precontact", "ik_seeds"),
                    f"the pre-contact posture search would run {solves:,} IK solves (2 arms x {cfg.palm_rolls} palm "
                    f"rolls x {cfg.ik_seeds} seeds), beyond the budget of {IK_SOLVES_MAX:,}; lower ik_seeds or "
                    "palm_rolls"))
    return out
