"""The `world` and `sensing` sections: strict validation, seeded draws, and the truth they describe."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.errors import BadInput
from capturecli.scenario import Scenario, planning_hash, scenario_from_text, scenario_hash
from capturecli.scenario.env import object_pose_riding
from capturecli.scenario.world import sample_world, true_world, varied_names, world_rng
from tests.helpers import with_sections


def test_a_world_equal_to_the_scenario_is_no_world(default_scenario: Scenario) -> None:
    same = with_sections(default_scenario, world={"platform": {"speed_scale": 1.0}, "object": {"mass_scale": 1.0}})
    assert same.world is None
    assert scenario_hash(same) == scenario_hash(default_scenario)


def test_the_simulation_sections_do_not_change_what_the_planners_read(default_scenario: Scenario) -> None:
    s = with_sections(default_scenario, world={"platform": {"speed_scale": {"uniform": [0.8, 1.2]}}},
                      sensing={"object_pose": {"rate_hz": 30.0}})
    assert scenario_hash(s) != scenario_hash(default_scenario)
    assert planning_hash(s) == planning_hash(default_scenario)


@pytest.mark.parametrize(("sections", "where", "what"), [
    ({"world": {"object": {"mass_scale": {"normal": [1.0, 0.3]}}}}, "world.object", "every draw must lie in"),
    ({"world": {"object": {"mass_scale": -1.0}}}, "world.object", "every draw must lie in"),
    ({"world": {"object": {"start_offset_m": [{"uniform": [-0.5, 0.5]}, 0.0]}}}, "world.object.start_offset_m",
     "off the platform"),
    ({"world": {"platform": {"speed_scale": {"uniform": [1.2, 0.8]}}}}, "world.platform.speed_scale", "low <= high"),
    ({"world": {"platform": {"sped_scale": 1.1}}}, "world.platform.sped_scale", "unknown key"),
    ({"sensing": {"object_pose": {"rate_hz": 1e9}}}, "sensing.object_pose.rate_hz", "less than or equal to 1000"),
    ({"sensing": {"object_pose": {"dropout_probability": 1.0}}}, "sensing.object_pose.dropout_probability", "0.95"),
])
def test_bad_world_and_sensing_values_are_refused(default_scenario: Scenario, sections: dict, where: str,
                                                  what: str) -> None:
    with pytest.raises(BadInput) as e:
        with_sections(default_scenario, **sections)
    text = str(e.value)
    assert where in text and what in text, text


def test_draws_are_seeded_and_the_truth_is_the_scenario_moved(default_scenario: Scenario) -> None:
    s = with_sections(default_scenario, world={
        "platform": {"speed_scale": {"uniform": [0.8, 1.2]}, "direction_rad": 0.1},
        "object": {"mass_scale": 1.3, "friction_scale": {"uniform": [0.7, 1.3]},
                   "start_offset_m": [0.02, {"uniform": [-0.05, 0.05]}]}})
    assert varied_names(s) == ["platform.speed_scale", "platform.direction_rad", "object.mass_scale",
                               "object.friction_scale", "object.start_offset_m[0]", "object.start_offset_m[1]"]
    a, b = sample_world(s, world_rng(7, 3)), sample_world(s, world_rng(7, 3))
    assert a == b and a != sample_world(s, world_rng(7, 4))
    w = true_world(s, a).scenario
    v = a.values
    k = v["platform.speed_scale"]
    v_nom = np.asarray(s.platform.motion.velocity_m_s)
    c, sn = np.cos(0.1), np.sin(0.1)
    np.testing.assert_allclose(w.platform.motion.velocity_m_s, k * np.array([c * v_nom[0], sn * v_nom[0], 0.0]))
    assert w.object.mass_kg == pytest.approx(1.3 * s.object.mass_kg)
    assert w.object.friction.mu == pytest.approx(v["object.friction_scale"] * s.object.friction.mu)
    np.testing.assert_allclose(w.object.inertia_kg_m2, 1.3 * s.object.inertia_diag_kg_m2)
    # the object starts offset and rides the true platform: at t it is where the true platform took it
    offset = np.array([0.02, v["object.start_offset_m[1]"], 0.0])
    t = 7.0
    expected = s.object.pose.p + offset + t * np.asarray(w.platform.motion.velocity_m_s)
    np.testing.assert_allclose(object_pose_riding(w, t).p_world_m[0], expected, atol=1e-12)
    assert w.world is None and planning_hash(w) != planning_hash(s)


def test_waypoint_platforms_are_time_scaled_and_turned(default_scenario: Scenario) -> None:
    data = default_scenario.model_dump(mode="json")
    data["platform"]["motion"] = {"type": "waypoints", "waypoints": [
        {"t_s": 0.0, "position_m": [-0.5, 0.45, 0.3]}, {"t_s": 10.0, "position_m": [-0.1, 0.45, 0.3]},
        {"t_s": 20.0, "position_m": [0.3, 0.45, 0.3]}]}
    data["world"] = {"platform": {"speed_scale": 1.25, "direction_rad": np.pi / 2}}
    s = Scenario.model_validate(data)
    w = true_world(s, sample_world(s, world_rng(0))).scenario
    p = w.platform.motion.pose_at(8.0).p_world_m[0]  # 8 s true = 10 s nominal: 0.4 m along the turned path (+y)
    np.testing.assert_allclose(p, [-0.5, 0.85, 0.3], atol=1e-12)


def test_world_and_sensing_round_trip_through_yaml(default_scenario: Scenario) -> None:
    from capturecli.yamlio import to_yaml

    s = with_sections(default_scenario, world={"object": {"com_offset_m": [{"normal": [0.0, 0.01]}, 0.0, 0.0]}},
                      sensing={"object_pose": {"rate_hz": 30.0, "latency_s": 0.05},
                               "wrist_ft": {"force_bias_n": [{"uniform": [-1, 1]}, 0.0, 0.0]}})
    again = scenario_from_text(to_yaml(s))
    assert again == s and scenario_hash(again) == scenario_hash(s)
