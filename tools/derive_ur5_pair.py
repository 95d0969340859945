"""Write the shipped dual-UR5 model (capturecli/data/robots/ur5_pair/dual_ur5.xml) from the project's own
MJCF generator (capturecli/robot/mjcf.py), with the paper's bases (scenario paper_va_5kg) and UR5 limits.

The file is that generator's text without each arm's palm site and palm plate: the robot loader adds
them from the robot file's palm section (ur5_pair.yaml), so the contact plate is described in one place.
tests/robots/test_shipped.py checks that the file is current.

    python tools/derive_ur5_pair.py
"""

from __future__ import annotations

from pathlib import Path

from capturecli.robot.mjcf import dual_arm_mjcf
from capturecli.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "capturecli" / "data" / "robots" / "ur5_pair" / "dual_ur5.xml"
SCENARIO = ROOT / "capturecli" / "data" / "scenarios" / "paper_va_5kg.yaml"
HEADER = ("<!-- Written by tools/derive_ur5_pair.py from capturecli/robot/mjcf.py (UR5 data: capturecli/robot/ur5.py),"
          " bases of scenario paper_va_5kg; palm sites and plates come from ur5_pair.yaml. Do not edit. -->\n")


def ur5_pair_mjcf() -> str:
    """The shipped file's text."""
    return HEADER + dual_arm_mjcf(load_scenario(SCENARIO).robot, with_plates=False)


def main() -> None:
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(ur5_pair_mjcf())
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
