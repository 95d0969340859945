"""Scenario sections `sensing` (what the robot measures) and `estimation` (what it does with it).

`sensing.object_pose` is a pose sensor on the object (a camera or motion capture): measurements of the
object's pose at `rate_hz`, each `latency_s` old when it arrives, with Gaussian noise (per axis: position in
W, orientation as a rotation vector in W), lost with `dropout_probability`. With it, the controller acts on
the estimated object (estimation.*); without it, it acts on the scenario's prediction (env(t)), as the
paper's controller does. `sensing.wrist_ft` adds noise (every reading) and a bias (drawn once per run) to
the wrist force/torque sensors. Absent: ideal sensors.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from capturecli.scenario.base import Model
from capturecli.scenario.world_settings import Quantity3


class ObjectPoseSensing(Model):
    """A pose sensor on the object (see the module docstring)."""

    rate_hz: Annotated[float, Field(gt=0.0, le=1000.0)] = 30.0
    latency_s: Annotated[float, Field(ge=0.0, le=1.0)] = 0.0
    position_noise_m: Annotated[float, Field(ge=0.0, le=0.5)] = Field(
        default=0.0, description="standard deviation per world axis (m)")
    orientation_noise_rad: Annotated[float, Field(ge=0.0, le=1.0)] = Field(
        default=0.0, description="standard deviation per component of the rotation-vector error (rad)")
    dropout_probability: Annotated[float, Field(ge=0.0, le=0.95)] = 0.0


class WristFtSensing(Model):
    """Noise and bias of both wrist force/torque sensors (in the sensor frame)."""

    force_noise_n: Annotated[float, Field(ge=0.0, le=1000.0)] = Field(
        default=0.0, description="standard deviation per axis of every reading (N)")
    torque_noise_nm: Annotated[float, Field(ge=0.0, le=100.0)] = Field(
        default=0.0, description="standard deviation per axis of every reading (N m)")
    force_bias_n: Quantity3 = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                    description="constant offset of each sensor's force (N), drawn once per run")
    torque_bias_nm: Quantity3 = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                      description="constant offset of each sensor's torque (N m)")


class SensingConfig(Model):
    """The robot's sensors (module docstring)."""

    object_pose: ObjectPoseSensing | None = None
    wrist_ft: WristFtSensing | None = None


class FilterConfig(Model):
    """The object state estimator: a constant-velocity Kalman filter on position and orientation
    (estimation/kalman.py). Process noise: white acceleration of these spectral densities."""

    acceleration_psd_m2_s3: Annotated[float, Field(gt=0.0, le=1e3)] = Field(
        default=1e-8, description="linear white-acceleration spectral density q (m^2/s^3): how much the object's "
        "velocity may wander (1e-8: 0.1 mm/s in 1 s; a platform keeps its speed)")
    angular_acceleration_psd_rad2_s3: Annotated[float, Field(gt=0.0, le=1e3)] = Field(
        default=1e-8, description="angular white-acceleration spectral density (rad^2/s^3)")
    initial_velocity_std_m_s: Annotated[float, Field(gt=0.0, le=100.0)] = Field(
        default=0.2, description="prior standard deviation of the velocity (m/s, per axis)")
    initial_angular_velocity_std_rad_s: Annotated[float, Field(gt=0.0, le=100.0)] = 0.2
    measurement_floor_m: Annotated[float, Field(gt=0.0, le=0.1)] = Field(
        default=1e-4, description="the smallest position noise the filter assumes (ideal sensors have none)")
    measurement_floor_rad: Annotated[float, Field(gt=0.0, le=0.1)] = 1e-4


class RetargetConfig(Model):
    """Pre-contact re-targeting (closedloop/retarget.py): while the arms approach, the pre-contact posture is
    recomputed from the estimated object whenever its predicted palm targets move by more than
    `tolerance_m`, and the rest of the motion is bent onto it (or re-planned when that collides)."""

    enabled: bool = True
    tolerance_m: Annotated[float, Field(gt=0.0, le=0.5)] = Field(
        default=0.003, description="re-target when a palm target has moved this far (m)")
    max_prediction_std_m: Annotated[float, Field(gt=0.0, le=1.0)] = Field(
        default=0.01, description="re-target only once the estimate predicts the object at the end of "
        "pre-contact within this standard deviation (m; a younger estimate would chase its own noise)")
    rate_hz: Annotated[float, Field(gt=0.0, le=100.0)] = Field(
        default=2.0, description="how often the prediction is compared with the current target")
    max_checks: Annotated[int, Field(ge=1, le=100_000)] = Field(
        default=4000, description="work budget of one re-target: collision checks of the bent motion (a count, "
        "not a time, so runs are deterministic; bench/bench_closedloop.py measures the time it takes)")
    settle_s: Annotated[float, Field(ge=0.0, le=10.0)] = Field(
        default=1.0, description="no re-target later than this before the end of pre-contact (the arms "
        "need time within their acceleration limits)")
    min_gap_s: Annotated[float, Field(gt=0.0, le=60.0)] = Field(
        default=0.5, description="a correction takes at least this long (s)")
    replan: bool = Field(default=True, description="re-plan the rest of the motion (OMPL, as plan-precontact) "
                         "when bending it onto the new posture collides or breaks a joint limit")
    replan_lead_s: Annotated[float, Field(gt=0.0, le=5.0)] = Field(
        default=0.5, description="a re-target's new motion (bent or re-planned) takes over this long after its "
        "decision (s): the time the decision may take (bench/bench_closedloop.py measures what it takes)")
    replan_max_checks: Annotated[int, Field(ge=100, le=1_000_000)] = Field(
        default=20_000, description="work budget of a re-plan's RRT-Connect: collision checks (a count, not a "
        "time, so runs are deterministic)")
    replan_max_motions: Annotated[int, Field(ge=10, le=1_000_000)] = Field(
        default=2_000, description="work budget of a re-plan's RRT-Connect: motions checked (those the joint "
        "limits refuse cost no collision check; near the end of pre-contact most are refused so)")


class RecedingHorizonConfig(Model):
    """Post-contact receding-horizon re-optimisation (closedloop/receding_horizon.py): the carried trajectory
    re-optimised from the estimated object state every 1 / rate_hz over the remaining time."""

    enabled: bool = True
    rate_hz: Annotated[float, Field(gt=0.0, le=100.0)] = 5.0
    # 21 knots: one Clarabel solve of V-A takes 0.35x the time of 51 knots (76 against 220 ms, both measured
    # on the same loaded machine), to keep a re-solve within the 50 ms budget of issue 10; over the
    # shrinking horizon (at most postcontact's length) the knots are at most 0.25 s apart on V-A.
    knots: Annotated[int, Field(ge=5, le=201)] | None = Field(
        default=21, description="collocation knots of each re-solve (null: postcontact.knots)")


class EstimationConfig(Model):
    """What the controller does with `sensing.object_pose` (module docstring); used only when that sensor
    is present. `enabled: false` ignores the sensor (the controller acts on the prediction)."""

    enabled: bool = True
    filter: FilterConfig = Field(default_factory=FilterConfig)
    retarget: RetargetConfig = Field(default_factory=RetargetConfig)
    receding_horizon: RecedingHorizonConfig = Field(default_factory=RecedingHorizonConfig)

