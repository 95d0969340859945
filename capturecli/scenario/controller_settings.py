"""Scenario sections `controller` and `simulation`: the contact-phase controller and the physics."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from capturecli.scenario.base import (
    Model,
    NonNegativeVec6,
    PositiveFloat,
    PositiveVec6,
)

Bool6 = Annotated[list[bool], Field(min_length=6, max_length=6)]


class ImpedanceConfig(Model):
    """Position-based impedance M_d s^2 + B_d s + K_d on the relative force (eq 14), diagonal, expressed in
    the master palm frame (z = the palm normal, the squeeze direction): [3 translational (kg, N s/m, N/m);
    3 rotational (kg m^2, N m s, N m/rad)].

    Defaults: soft-finger contact (the paper's eq 21 remark): the three forces and the torsion about the
    normal are force-controlled, the two tilt moments are not (a palm cannot hold them). Stiffness 0 on
    the force-controlled axes: with K_d > 0 the squeeze would settle short of its target by
    F_d K_d / (K_d + K_env), K_env ~ 15 kN/m here (the servos' compliance), so K_d = 0 makes eq 14 an
    integral force law with no steady error."""

    mass: PositiveVec6 = Field(default_factory=lambda: [10.0, 10.0, 10.0, 0.2, 0.2, 0.2])
    damping: PositiveVec6 = Field(default_factory=lambda: [2000.0, 2000.0, 2000.0, 20.0, 20.0, 20.0])
    stiffness: NonNegativeVec6 = Field(default_factory=lambda: [0.0, 0.0, 0.0, 100.0, 100.0, 0.0])
    force_controlled: Bool6 = Field(
        default_factory=lambda: [True, True, True, False, False, True],
        description="axes whose relative force is controlled; the others hold the desired relative pose",
    )


class ControllerConfig(Model):
    """The dual-arm coordinated compliance controller (paper section III)."""

    period_s: Annotated[float, Field(ge=1e-4, le=1.0)] = Field(
        default=0.01, description="control period (s), 0.1 ms to 1 s")
    impedance: ImpedanceConfig = Field(default_factory=ImpedanceConfig)
    tracking_gain_1_s: PositiveVec6 = Field(
        default_factory=lambda: [10.0] * 6,
        description="master pose-error feedback gain K_p (1/s), on the commanded joint angles",
    )
    relative_gain_1_s: PositiveVec6 = Field(
        default_factory=lambda: [10.0] * 6,
        description="relative pose-error feedback gain K_p (1/s), on the commanded joint angles",
    )
    damping_max: PositiveFloat = Field(default=0.05, description="lambda_max of the damped task inverses")
    singular_value_threshold: PositiveFloat = Field(
        default=0.05, description="eps: damping starts below this smallest singular value"
    )
    null_space_compensation: bool = Field(
        default=True,
        description="compose eq 3 and eq 6 with the compensation term (false: the paper's direct sum, for study)",
    )
    projector_threshold: PositiveFloat = Field(
        default=1e-3, description="singular values below this count as zero in the null-space projector"
    )
    approach_duration_s: PositiveFloat = Field(
        default=2.5, description="time from the pre-contact posture to touching the faces"
    )
    velocity_match_s: PositiveFloat = Field(
        default=0.5, description="at the start of the approach the master palm goes from the plan's final "
        "velocity (at rest) to riding with the box over this time",
    )
    force_ramp_duration_s: PositiveFloat = Field(
        default=1.0, description="fifth-order ramp of the desired squeeze from zero to its target"
    )
    load_transfer_s: PositiveFloat = Field(
        default=0.3,
        description="before post-contact, the palms take the box's weight (the first post-contact wrenches) "
        "from the platform over this time (fifth-order blend of the wrench feedforward)",
    )
    load_transfer_force_feedback: bool = Field(
        default=True,
        description="during the load transfer the master reference rises (along world z) until the palms' "
        "measured net vertical force on the box is the desired one, so the platform is unloaded at the switch "
        "(false: feedforward only; the arms' stiffness then leaves part of the weight on the platform)",
    )
    load_transfer_mass_kg: PositiveFloat = Field(
        default=10.0, description="admittance mass of the load-transfer force loop (kg)"
    )
    load_transfer_damping_n_s_m: PositiveFloat = Field(
        default=1000.0,
        description="admittance damping of the load-transfer force loop (N s/m): the offset moves at "
        "(force error) / damping; against the arms' vertical stiffness (31 kN/m for both, default scenario) a "
        "0.03 s time constant",
    )
    servo_command: Literal["ramp", "hold"] = Field(
        default="ramp",
        description="how each period's joint command reaches the servos: 'ramp' moves the velocity reference "
        "and torque feedforward linearly from the previous command to the new one over the period (a velocity "
        "interface with bounded acceleration, like a UR5's speedj); 'hold' holds each command over the period "
        "(a staircase: the servo damping kicks the palms by kv dv at every control instant)",
    )
    inertia_feedforward: bool = Field(
        default=False,
        description="in the contact and post-contact phases, add the arms' own inverse dynamics along the commanded "
        "motion (M(q) qddot + C(q, qdot) qdot, contact/feedforward.py) to the servos' torque feedforward, so fast "
        "arms do not lag their commands by the torque their own inertia needs (off: the paper's controller, eq "
        "12-13 only; no effect with simulation.joint_drive: imposed, which takes no torques)",
    )


class ObjectContact(Model):
    """The object's contact stiffness and damping in MuJoCo's direct form (solref = [-stiffness, -damping]: the
    constraint's reference acceleration a_ref = -(damping v + stiffness d(r) r) / dmax, per unit of the contact's
    effective mass, d the impedance of solimp), for objects the default time-constant contacts let creep
    (docs/contact.md, Fig 8 on two UR10s). Set on the palms and the object, so MuJoCo uses it for every contact of
    either: the object's with the palms, the platform, the floor and the arms, and the palms' with obstacles."""

    stiffness_1_s2: Annotated[float, Field(ge=1e2, le=1e7)]
    damping_1_s: Annotated[float, Field(ge=1.0, le=1e5)]


class SimulationConfig(Model):
    """MuJoCo physics settings and the thresholds of failure detection."""

    timestep_s: Annotated[float, Field(ge=1e-5, le=0.1)] = Field(
        default=0.001, description="physics step (s), 10 us to 0.1 s")
    joint_drive: Literal["servo", "imposed"] = Field(
        default="servo",
        description="how the arm joints move: 'servo' through the UR5-like joint servos (compliant arms, "
        "controller.servo_command applies); 'imposed' placed on the commanded motion before every physics step "
        "(rigid arms, as a MATLAB + ADAMS co-simulation imposing the joint motions; contact/joint_drive.py)",
    )
    object_contact: ObjectContact | None = Field(
        default=None, description="the object's and the palms' contacts (with each other, the platform, the floor, "
        "the arms, obstacles) with a stiffness and damping of their own, MuJoCo's direct solref form; null: the "
        "project's time-constant form (robot/scene.py CONTACT_SOLREF)")
    servo_stiffness_scale: Annotated[float, Field(gt=0.0, le=1000.0)] = Field(
        default=1.0,
        description="the joint servos' stiffness kp times this (their damping ratio kept): 1 is the UR5-like "
        "drive (a 9 Hz first mode of the arms holding the box); the co-simulation scenario uses 10",
    )
    contact_force_n: PositiveFloat = Field(
        default=2.0, description="a palm touches the box when its normal force exceeds this (N)"
    )
    contact_loss_s: PositiveFloat = Field(
        default=0.05, description="a held palm has lost contact after this long below contact_force_n / 4"
    )
    slip_limit_m: PositiveFloat = Field(
        default=0.01, description="failure: the box moves this far in the master palm's frame while held"
    )
    drop_limit_m: PositiveFloat = Field(
        default=0.05, description="failure: the box falls this far below its desired height while held"
    )
    impact_window_s: PositiveFloat = Field(
        default=0.05, description="the peak impact force is the largest palm force this long after first contact"
    )
