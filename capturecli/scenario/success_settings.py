"""Scenario section `success`: when a simulated capture counts as a success (contact/metrics.py).

A capture succeeds when it runs to the end of post-contact with no failure event (contact lost, slip beyond
`simulation.slip_limit_m`, drop, joint limit, unwanted contact, instability), both palms still hold the
box, and every figure below is within its tolerance. The summary names the first criterion that failed.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from capturecli.scenario.base import Model


class SuccessCriteria(Model):
    """Tolerances of a successful capture."""

    final_position_m: Annotated[float, Field(gt=0.0, le=1.0)] = Field(
        default=0.01, description="the box's centroid within this distance of its goal at the end (m)")
    final_orientation_rad: Annotated[float, Field(gt=0.0, le=3.2)] = Field(
        default=0.0524, description="the box's orientation within this angle of its goal at the end (rad)")
    max_tracking_error_m: Annotated[float, Field(gt=0.0, le=1.0)] = Field(
        default=0.005, description="the box's largest distance from its desired trajectory during post-contact "
        "(m; the paper's figure is 2.48 mm)")
    max_squeeze_error_fraction: Annotated[float, Field(gt=0.0, le=10.0)] = Field(
        default=0.2, description="the largest error of the relative force's normal component (the squeeze) from "
        "the end of the force ramp to the end of post-contact, as a fraction of the target squeeze")
    max_touch_speed_m_s: Annotated[float, Field(gt=0.0, le=10.0)] = Field(
        default=0.05, description="each palm closes on its face at most this fast relative to the box when it "
        "touches (m/s, along the palm's normal, just before the touch: contact/impact.py)")
