"""Fixtures of the pre-contact tests: the obstacle scenario and planned results (each planned once per
session: a plan takes about a second)."""

from __future__ import annotations

import pytest

from capturecli.precontact.plan import PrecontactResult, plan_precontact
from capturecli.scenario import Scenario, load_scenario
from tests.helpers import SCENARIOS

PLAN_TIMEOUT_S = 120.0  # the whole stage; generous so that a loaded machine does not fail the tests


@pytest.fixture(scope="session")
def obstacle_scenario() -> Scenario:
    return load_scenario(SCENARIOS / "obstacles_crossing.yaml")


@pytest.fixture(scope="session")
def planned_default(default_scenario: Scenario) -> PrecontactResult:
    return plan_precontact(default_scenario, timeout_s=PLAN_TIMEOUT_S)


@pytest.fixture(scope="session")
def planned_obstacles(obstacle_scenario: Scenario) -> PrecontactResult:
    return plan_precontact(obstacle_scenario, timeout_s=PLAN_TIMEOUT_S)
