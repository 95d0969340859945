"""Arms of other joint counts (Valkyrie: 7 + 7, limits per arm): joint limits are found and named by arm and
joint, and the carried-trajectory check names the joint over its limit."""

from __future__ import annotations

import numpy as np
import pytest

from capturecli.contact.arm_feasibility import _limit_violations
from capturecli.contact.monitor import MonitorInput, detect_events
from capturecli.contact.references import Phase
from capturecli.robot.stage_model import dual_arm_of_robot_file

T = np.round(np.arange(0.0, 2.0 + 1e-9, 0.01), 10)


@pytest.fixture(scope="module")
def valkyrie():
    return dual_arm_of_robot_file("valkyrie")


def test_arm_joint_maps_q_indices_to_arm_joints(valkyrie) -> None:
    assert valkyrie.arm_joint(0) == ("left", 0)
    assert valkyrie.arm_joint(6) == ("left", 6)
    assert valkyrie.arm_joint(7) == ("right", 0)
    assert valkyrie.arm_joint(13) == ("right", 6)
    with pytest.raises(IndexError):
        valkyrie.arm_joint(14)


def test_a_joint_limit_of_the_right_arm_is_named_by_its_index_in_that_arm(default_scenario, valkyrie) -> None:
    lim = valkyrie.limits
    q = np.tile(0.5 * (lim.position_min_rad + lim.position_max_rad), (T.size, 1))
    j = valkyrie.q_slice["right"].start + 3  # the right elbow: its range is the mirror of the left one's
    q[T >= 1.0, j] = lim.position_max_rad[j]
    x = MonitorInput(T, np.full(T.size, int(Phase.PRECONTACT)), q, {"left": np.zeros(T.size),
                     "right": np.zeros(T.size)}, np.zeros((T.size, 3)), np.zeros(T.size), [])
    ev = [e for e in detect_events(default_scenario, x, 10.0, arm_model=valkyrie) if e.kind == "joint_limit"]
    assert len(ev) == 1 and ev[0].arm == "right" and ev[0].t_s == pytest.approx(1.0)
    assert ev[0].detail.startswith("right joint 3 reached its limit")
    # the left elbow's range is another one (mirrored): the same angle there is within it
    assert lim.position_max_rad[j] > lim.position_max_rad[3] + 1.0


def test_carried_check_names_the_joint_beyond_its_limit(valkyrie) -> None:
    v_max = valkyrie.limits.velocity_max_rad_s
    qd = np.zeros((3, valkyrie.nq))
    qd[1:, 12] = 2.0 * v_max[12]  # the right wrist roll, twice its speed limit from the second sample
    ratio = np.abs(qd) / v_max
    (v,) = _limit_violations(valkyrie, "speed", ratio, qd, v_max, np.array([0.0, 0.1, 0.2]))
    assert (v.arm, v.joint, v.t_first_s, v.ratio) == ("right", "rightWristRoll", 0.1, pytest.approx(2.0))
