"""Synthetic plans and simulation logs of any robot (joint vectors of its nq joints), and a Valkyrie scenario:
what the artifact and replay tests of robots other than the dual UR5 write and read back."""

from __future__ import annotations

from functools import cache

import numpy as np

from capturecli.artifacts.precontact_plan import PalmTrack, PrecontactPlan
from capturecli.artifacts.simulation_log import LoggedEvent, SimulationRecord
from capturecli.robot.model import load_dual_arm, palm_placement
from capturecli.scenario import Scenario, load_scenario
from capturecli.scenario.env import object_pose_riding
from capturecli.scenario.models import ArmConfig, RobotConfig
from capturecli.scenario.motion import Poses
from capturecli.spatial import quat_wxyz_from_rotation
from tests.helpers import DEFAULT_SCENARIO

ARMS = ("left", "right")


@cache
def valkyrie_scenario() -> Scenario:
    """The V-A scenario with NASA Valkyrie (7 + 7 arm joints) as its robot, both arms at 0."""
    s = load_scenario(DEFAULT_SCENARIO)
    return s.model_copy(update={"robot": RobotConfig(model="valkyrie", master="left", left=ArmConfig(
        q_init_rad=[0.0] * 7), right=ArmConfig(q_init_rad=[0.0] * 7))})


def _q0(s: Scenario, nq: int) -> np.ndarray:
    """The scenario's start posture, or zeros for another joint count (to write the wrong width on purpose)."""
    q0 = np.asarray(s.robot.q_init_rad, dtype=float)
    return q0 if q0.size == nq else np.zeros(nq)


def sample_plan(s: Scenario, nq: int, n: int = 40, seed: int = 3) -> PrecontactPlan:
    """A plan of n samples from 0 to the end of pre-contact: small joint motions about q_init."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, s.phases.precontact_end_s, n)
    q = _q0(s, nq) + 0.05 * np.sin(np.outer(t, rng.uniform(0.2, 1.0, nq)))
    return PrecontactPlan(t, q, np.gradient(q, t, axis=0), np.zeros((n, nq)), {"min_clearance_m": 0.04})


def sample_palms(s: Scenario, plan: PrecontactPlan) -> PalmTrack:
    """The palm sites' world poses along a plan (the robot's kinematics)."""
    arms = load_dual_arm(s.robot)
    data = arms.new_data()
    poses = {a: [palm_placement(arms, data, q, a) for q in plan.q_rad] for a in ARMS}
    return PalmTrack(plan.t_s, *(Poses(np.array([T.translation for T in poses[a]]),
                                       np.array([T.rotation for T in poses[a]])) for a in ARMS))


def sample_record(s: Scenario, nq: int, n: int = 60, seed: int = 4) -> SimulationRecord:
    """A simulation record of n control instants over the scenario (the box riding the platform; controller
    fields from the end of pre-contact)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, s.phases.postcontact_end_s, n)
    poses = object_pose_riding(s, t)
    box_q = quat_wxyz_from_rotation(poses.R_world)
    plat_p, plat_R = s.platform.motion.pose_at(t)
    phase = np.searchsorted([s.phases.precontact_end_s, s.phases.precontact_end_s + 1.0, s.phases.contact_end_s],
                            t, side="right")
    late = t < s.phases.precontact_end_s

    def controller(k: int) -> np.ndarray:
        v = rng.normal(size=(n, k))
        v[late] = np.nan
        return v

    q = _q0(s, nq) + 0.01 * rng.normal(size=(n, nq))
    unit = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    return SimulationRecord(
        t_s=t, phase=phase, q_rad=q, qd_rad_s=rng.normal(size=(n, nq)), q_cmd_rad=q + 1e-3,
        qd_cmd_rad_s=rng.normal(size=(n, nq)),
        palm_position_m={a: poses.p_world_m + (0.2 if a == "right" else -0.2) * np.array([1.0, 0, 0]) for a in ARMS},
        palm_quat_wxyz={a: unit for a in ARMS}, box_position_m=poses.p_world_m, box_quat_wxyz=box_q,
        box_twist=rng.normal(size=(n, 6)), box_position_desired_m=np.where(late[:, None], np.nan, poses.p_world_m),
        box_quat_desired_wxyz=np.where(late[:, None], np.nan, box_q), box_twist_desired=controller(6),
        platform_position_m=np.asarray(plat_p, dtype=float), platform_quat_wxyz=quat_wxyz_from_rotation(plat_R),
        wrench_measured={a: rng.normal(size=(n, 6)) for a in ARMS},
        wrench_contact={a: rng.normal(size=(n, 6)) for a in ARMS},
        peak_force_n={a: np.abs(rng.normal(size=n)) for a in ARMS}, F_r=controller(6), F_rd=controller(6),
        dx_r=controller(6), master_error=controller(6), relative_error=controller(6),
        events=[LoggedEvent(float(t[n // 2]), "contact", "left", "first contact")],
    )
