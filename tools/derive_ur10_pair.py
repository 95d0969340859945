"""Write the shipped dual-UR10 model (capturecli/data/robots/ur10_pair/dual_ur10.xml) from the project's own
MJCF generator (capturecli/robot/mjcf.py) with the UR10's data (capturecli/robot/ur10.py).

The layout is the large-momentum one of ur10_pair.yaml: two UR10s on 0.5 m pedestals facing each other across
an object's path, 1.7 m apart (bases at y = -0.4 and y = 1.3 m; the path along x at y = 0.45 m, z = 0.6 m).
As for the dual UR5, the palm sites and plates are left out: the robot file's palm section adds them.
tests/robots/test_shipped.py checks that the file is current.

    python tools/derive_ur10_pair.py
"""

from __future__ import annotations

from pathlib import Path

from capturecli.robot.mjcf import dual_arm_mjcf
from capturecli.robot.ur10 import UR10
from capturecli.scenario.models import RobotConfig

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "capturecli" / "data" / "robots" / "ur10_pair" / "dual_ur10.xml"
HEADER = ("<!-- Written by tools/derive_ur10_pair.py from capturecli/robot/mjcf.py (UR10 data: "
          "capturecli/robot/ur10.py); palm sites and plates come from ur10_pair.yaml. Do not edit. -->\n")
BASES = {"left": {"position_m": [0.0, -0.4, 0.5], "rpy_rad": [0.0, 0.0, 0.0]},
         "right": {"position_m": [0.0, 1.3, 0.5], "rpy_rad": [0.0, 0.0, 3.141592653589793]}}
Q_UP = [0.0, -1.5707963267948966, 0.0, -1.5707963267948966, 0.0, 0.0]


def ur10_pair_mjcf() -> str:
    """The shipped file's text."""
    limits = {k: list(getattr(UR10, k)) for k in ("position_min_rad", "position_max_rad", "velocity_max_rad_s",
                                                   "acceleration_max_rad_s2", "effort_max_nm")}
    robot = RobotConfig.model_validate({"limits": limits, **{
        arm: {"base": BASES[arm], "q_init_rad": Q_UP} for arm in ("left", "right")}})
    return HEADER + dual_arm_mjcf(robot, UR10, "dual_ur10", with_plates=False)


def main() -> None:
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(ur10_pair_mjcf())
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
