"""Checks of a scenario against its robot file: the robot loads, and each arm's start angles fit its joints.

The dual UR5 (`robot.model: dual_ur5`) is checked by the scenario model itself (its joints and limits are the
section's own); a robot file's joints and limits are the file's, so the file is loaded (cached) to check them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from capturecli.errors import BadInput

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario

Problems = list[tuple[tuple[str | int, ...], str]]


def robot_file_problems(s: Scenario) -> Problems:
    """Problems of scenario `s` with its robot file (none for the dual UR5), each at its field."""
    if s.robot.is_dual_ur5:
        return []
    from capturecli.robot.model import load_dual_arm

    try:
        arms = load_dual_arm(s.robot)
    except BadInput as e:
        return [(("robot", "model"), f"the robot {s.robot.model!r} does not load: {e}")]
    out: Problems = []
    for arm in ("left", "right"):
        q = s.robot.arm(arm).q_init_rad
        names, lim = arms.joint_names[arm], arms.arm_limits(arm)
        if len(q) != len(names):
            out.append((("robot", arm, "q_init_rad"), f"{len(q)} angles for the {len(names)} joints of "
                        f"{arms.name}'s {arm} arm ({', '.join(names)})"))
            continue
        for i, qi in enumerate(q):
            lo, hi = float(lim.position_min_rad[i]), float(lim.position_max_rad[i])
            if not lo <= qi <= hi:
                out.append((("robot", arm, "q_init_rad", i), f"{qi} is outside joint {names[i]}'s limits "
                            f"[{lo:g}, {hi:g}] rad"))
    return out
