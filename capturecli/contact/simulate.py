"""The closed-loop capture in MuJoCo: track the pre-contact plan, approach and squeeze the moving box, carry
it along the post-contact trajectory; log everything the simulation-log artifact holds.

The physics runs the simulated truth (scenario/world.py: the scenario itself unless it has a `world`); the
controller knows only the scenario, its sensors and what it estimates. Each control period the loop
1. reads the sensors (wrist force/torque with their noise, joint encoders; the object's pose sensor takes
   its measurements at its own instants during the physics steps, estimation/tracking.py);
2. decides: before the end of pre-contact it follows the plan, re-targeted onto the estimated object
   (closedloop/retarget.py); afterwards the coordinated controller (controller.py) rides on the box motion
   (box_motion.py): the estimate (or the scenario's prediction without an object sensor) during contact,
   the desired trajectory after it (re-anchored on the estimated box, closedloop/postcontact_replan.py);
3. runs the physics over the period: the joint drive takes the command (joint_drive.py: the servos' inputs
   ramped or held, servo.py, or the motion imposed), the platform placed on env(t) at every physics step
   (robot/scene.py, KinematicPlatform), obstacles at env(t).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import mujoco
import numpy as np
import pinocchio as pin

from capturecli.artifacts.postcontact_trajectory import PostcontactTrajectory
from capturecli.artifacts.precontact_plan import PrecontactPlan
from capturecli.artifacts.simulation_log import EstimateRecord, SimulationRecord
from capturecli.closedloop.postcontact_replan import PalmsNow, PostcontactReplanner
from capturecli.closedloop.precontact_motion import PrecontactMotion
from capturecli.closedloop.receding_horizon import receding_horizon_solver
from capturecli.closedloop.retarget import Retargeter, constant_velocity_prediction
from capturecli.contact.box_motion import BoxState, SensedBoxMotion, estimated_box_state, riding_box_states
from capturecli.contact.collisions import robot_collisions, unwanted_contact_table
from capturecli.contact.controller import CoordinatedController
from capturecli.contact.joint_drive import PeriodInputs, drive_spec_edit, joint_drive
from capturecli.contact.monitor import UNSTABLE_SPEED, Event, MonitorInput, detect_events
from capturecli.contact.references import Grasp, Phase, ReferenceTrack, build_references, grasp_from_posture
from capturecli.contact.sensing import ContactWrenches, PlatformLoad, palm_payload, palm_wrench_from_sensor
from capturecli.errors import BadInput
from capturecli.estimation.kalman import ObjectEstimate
from capturecli.estimation.sensors import WristFtNoise
from capturecli.estimation.tracking import ObjectTracking
from capturecli.robot.model import DualArm, load_dual_arm, palm_jacobian, palm_placement
from capturecli.robot.scene import KinematicPlatform, MjScene, build_scene, set_env, set_robot
from capturecli.scenario import Scenario
from capturecli.scenario.world import TrueWorld, sample_world, true_world, world_rng
from capturecli.spatial import Array, quat_wxyz_from_rotation, rotation_from_quat_wxyz

ARMS = ("left", "right")
SENSING_SEED_STREAM = 0x53_45_4E_53_45  # "SENSE": the sensors' noise, apart from the world's draws


@dataclass
class SimulationLog(SimulationRecord):
    """What `simulate_capture` returns: the logged record (the simulation-log artifact's contents) plus what
    the stage computed along the way. Rows before the end of pre-contact have NaN controller fields."""

    p_master_box_m: Array = field(default_factory=lambda: np.zeros((0, 3)))  # box centroid, master palm frame
    # the joint drive's inputs of each period (joint_drive.PeriodInputs, for replay_physics): the servos'
    # activation at its start, ctrl at its first physics step and the increment per step (imposed motion: the
    # commanded angles, the commanded velocity, zeros), (n, nq) each
    servo_setpoint_rad: Array = field(default_factory=lambda: np.zeros((0, 0)))
    servo_ctrl0: Array = field(default_factory=lambda: np.zeros((0, 0)))
    servo_dctrl: Array = field(default_factory=lambda: np.zeros((0, 0)))
    peak_normal_force_n: dict[str, Array] = field(default_factory=dict)
    # each palm's normal contact impulse over each control period (N s: its touch sensor summed over the
    # physics steps, times the step)
    normal_impulse_n_s: dict[str, Array] = field(default_factory=dict)
    platform_load_n: Array = field(default_factory=lambda: np.zeros(0))  # box-platform normal force (N), NaN before
    lift_offset_m: Array = field(default_factory=lambda: np.zeros(0))  # load-transfer offset (load_transfer.py)
    grasp: Grasp | None = None
    refs: ReferenceTrack | None = None
    world: TrueWorld | None = None
    timing: dict[str, float] = field(default_factory=dict)


def plan_palm_twist(arm_model: DualArm, q_rad: Array, qd_rad_s: Array, arm: str) -> Array:
    """A palm's twist [v; omega] (world axes, at the palm origin) at joint angles q and speeds qd (nq,)."""
    data = arm_model.new_data()
    J = palm_jacobian(arm_model, data, q_rad, arm, "local_world_aligned")
    return J @ qd_rad_s[arm_model.q_slice[arm]]


def check_plan_fits(s: Scenario, plan: PrecontactPlan) -> None:
    """The plan must run from t = 0 to the end of pre-contact, starting at the scenario's initial posture."""
    T = s.phases.precontact_end_s
    if abs(plan.t_s[0]) > 1e-6 or abs(plan.t_s[-1] - T) > 1e-6:
        raise BadInput(f"the pre-contact plan covers t = {plan.t_s[0]:g} .. {plan.t_s[-1]:g} s, but this scenario's "
                       f"pre-contact phase is 0 .. {T:g} s; re-run `capture plan-precontact` for it.")
    q0 = s.robot.q_init_rad
    if plan.q_rad.shape[1] != q0.size:
        raise BadInput(f"the pre-contact plan has {plan.q_rad.shape[1]} joint angles per sample, but this scenario's "
                       f"robot ({s.robot.model}) has {q0.size}; re-run `capture plan-precontact` for this scenario.")
    if np.abs(plan.q_rad[0] - q0).max() > 1e-6:
        raise BadInput("the pre-contact plan does not start at the scenario's initial joint angles "
                       "(robot.left/right.q_init_rad); re-run `capture plan-precontact` for this scenario.")


def plan_rows(plan: PrecontactPlan, t_s: Array) -> Array:
    """Indices of the plan's samples at times t_s (the plan is sampled on the control grid)."""
    rows = np.clip(np.searchsorted(plan.t_s, t_s - 1e-9), 0, plan.t_s.size - 1)
    if np.abs(plan.t_s[rows] - t_s).max() > 1e-6:
        raise BadInput("the pre-contact plan is not sampled at this scenario's control period "
                       "(controller.period_s); re-run `capture plan-precontact` for it.")
    return rows


def run_world(s: Scenario, seed: int, trial: int) -> TrueWorld:
    """The truth of trial `trial` of a study seeded `seed` (the scenario itself when it has no `world`)."""
    return true_world(s, sample_world(s, world_rng(seed, trial)))


def sensing_rng(seed: int, trial: int) -> np.random.Generator:
    """The sensors' noise Generator of a trial (apart from the world's draws)."""
    return np.random.default_rng([SENSING_SEED_STREAM, seed, trial])


class _Retargeting(NamedTuple):
    retargeter: Retargeter | None
    motion: PrecontactMotion


def _retargeting(s: Scenario, arm_model: DualArm, plan: PrecontactPlan, post: PostcontactTrajectory
                 ) -> _Retargeting:
    """The pre-contact motion, and its re-targeter when the object is sensed and re-targeting is on."""
    motion = PrecontactMotion(plan)
    if not (s.senses_object and s.estimation.retarget.enabled):
        return _Retargeting(None, motion)
    from capturecli.precontact.collision import SceneChecker

    grasp = grasp_from_posture(s, arm_model, plan.q_precontact_rad, check=False)
    return _Retargeting(Retargeter(s, arm_model, motion, SceneChecker(s), grasp.T_O_pre, post.trajectory), motion)


def _box_now(sensed: SensedBoxMotion | None, est: ObjectEstimate | None, refs: ReferenceTrack, kr: int) -> BoxState:
    """The box the master rides on at reference row kr: with an object sensor the sensed box during contact
    (it is written into the track so the log shows it), else the track's own."""
    if sensed is not None and est is not None and refs.phase[kr] != Phase.POSTCONTACT:
        b = sensed.state(float(refs.t_s[kr]), est)
        refs.p_world_box_m[kr], refs.R_world_box[kr] = b.p_world_m, b.R_world
        refs.twist_world_box[kr, :3], refs.twist_world_box[kr, 3:] = b.v_world_m_s, b.w_world_rad_s
        return b
    return refs.box(kr)


def _palms_now(arm_model: DualArm, data: pin.Data, q_rad: Array, qd_rad_s: Array, grasp: Grasp, W_master: Array,
               W_slave: Array) -> PalmsNow:
    """The palms as the encoders and wrist sensors tell (for the post-contact re-planner)."""
    T_a = palm_placement(arm_model, data, q_rad, grasp.master)
    T_b = palm_placement(arm_model, data, q_rad, grasp.slave)
    J = palm_jacobian(arm_model, data, q_rad, grasp.master, "local_world_aligned")
    return PalmsNow(T_a, T_b, J @ qd_rad_s[arm_model.q_slice[grasp.master]], W_master, W_slave)


def simulate_capture(
    s: Scenario,
    plan: PrecontactPlan,
    post: PostcontactTrajectory,
    *,
    trial: int = 0,
    study_seed: int | None = None,
    start_s: float = 0.0,
    end_s: float | None = None,
    progress: Callable[[float], None] | None = None,
    edit_spec: Callable[[mujoco.MjSpec], None] | None = None,
) -> SimulationLog:
    """Run the capture from start_s (0, or a later plan instant before the end of pre-contact: the robot
    starts on the plan there, the box riding the platform) to end_s (default: the end of post-contact).

    The truth is drawn for trial `trial` of a study seeded study_seed (default: the scenario's seed), as are
    the sensors' noise. Raises BadInput if the inputs do not fit the scenario. The run stops early only if
    the simulation becomes unstable. edit_spec: changes the MuJoCo scene before it is compiled (physics
    studies, e.g. bench/study_naive_peak.py; see build_scene)."""
    wall0 = time.perf_counter()
    if start_s == 0.0:
        check_plan_fits(s, plan)
    ph, period, h = s.phases, s.controller.period_s, s.simulation.timestep_s
    if not 0.0 <= start_s < ph.precontact_end_s:
        raise BadInput(f"a simulation starts before the end of pre-contact ({ph.precontact_end_s:g} s), not at "
                       f"{start_s:g} s")
    n_sub = int(round(period / h))
    t_end = ph.postcontact_end_s if end_s is None else min(end_s, ph.postcontact_end_s)
    k0 = int(round(start_s / period))
    n = int(round(t_end / period)) - k0 + 1
    t_grid = (k0 + np.arange(n)) * period
    k_ref = k0 + np.arange(n) - int(round(ph.precontact_end_s / period))  # row in refs (< 0: pre-contact)
    seed = s.seed if study_seed is None else study_seed
    world = run_world(s, seed, trial)
    truth = world.scenario
    arm_model = load_dual_arm(s.robot)
    scene = build_scene(truth, edit_spec=drive_spec_edit(s, edit_spec), object_com_m=world.com_offset_m)
    m, d = scene.model, scene.new_data()
    rows = plan_rows(plan, t_grid[k_ref <= 0])  # pre-contact instants and T
    retargeting = _retargeting(s, arm_model, plan, post)
    motion = retargeting.motion
    rng = sensing_rng(seed, trial)
    rh_solver = receding_horizon_solver(s) if s.senses_object and s.estimation.receding_horizon.enabled else None
    tracking = None
    if s.senses_object:
        b0 = riding_box_states(s, np.zeros(1)).at(0)
        tracking = ObjectTracking(s, h, rng, b0.v_world_m_s, b0.w_world_rad_s)
    ft_cfg = s.sensing.wrist_ft if s.sensing is not None else None
    bias_f, bias_t = world.sample.vector("wrist_ft.force_bias_n", 3), world.sample.vector("wrist_ft.torque_bias_nm", 3)
    ft_noise = {a: WristFtNoise(ft_cfg, bias_f, bias_t, rng) for a in ARMS}
    platform = KinematicPlatform(scene, truth, float(t_grid[0]), h, (n - 1) * n_sub + 1)
    obstacles = {o.name: (o.motion.pose_at(t_grid)[0], quat_wxyz_from_rotation(o.motion.pose_at(t_grid)[1]))
                 for o in s.obstacles}
    step0 = int(round(t_grid[0] / h))  # physics steps from t = 0 (the pose sensor's clock)

    cmd0 = motion.at(rows[:1])
    set_env(scene, d, truth, float(t_grid[0]))
    set_robot(scene, d, cmd0.q_rad[0], cmd0.qd_rad_s[0])
    d.time = float(t_grid[0])
    drive = joint_drive(s, scene, d, n_sub)
    drive.reset(cmd0.q_rad[0], cmd0.qd_rad_s[0])
    qadr = scene.robot_qpos
    mujoco.mj_forward(m, d)
    payload = {a: palm_payload(scene, a) for a in ARMS}
    gravity_w = m.opt.gravity.copy()
    ft_site = {a: m.site(f"{a}_ft").id for a in ARMS}
    f_adr, t_adr = scene.ft_force_adr, scene.ft_torque_adr
    oq = scene.object_qpos
    unwanted = unwanted_contact_table(scene)
    contact_wrenches = ContactWrenches(scene)
    platform_load_of = PlatformLoad(scene)
    hold = s.controller.servo_command == "hold"
    controller: CoordinatedController | None = None
    refs: ReferenceTrack | None = None
    grasp: Grasp | None = None
    replanner: PostcontactReplanner | None = None
    palm_data = arm_model.new_data()
    sensed: SensedBoxMotion | None = None

    # Per-instant records (the rest of the log is derived after the loop, vectorised).
    qpos, qvel = np.full((n, m.nq), np.nan), np.full((n, m.nv), np.nan)
    nq = arm_model.nq
    q_cmd, qd_cmd, setpoint = np.full((n, nq), np.nan), np.full((n, nq), np.nan), np.full((n, nq), np.nan)
    ctrl0, dctrl = np.full((n, nq), np.nan), np.full((n, nq), np.nan)
    W_meas = {a: np.full((n, 6), np.nan) for a in ARMS}
    W_true = {a: np.full((n, 6), np.nan) for a in ARMS}
    ctrl_rows = {name: np.full((n, 6), np.nan) for name in ("F_r", "F_rd", "dx_r", "master_error", "relative_error")}
    peak = {a: np.full(n, np.nan) for a in ARMS}
    peak_normal = {a: np.full(n, np.nan) for a in ARMS}
    impulse = {a: np.full(n, np.nan) for a in ARMS}
    platform_load, lift_offset = np.full(n, np.nan), np.full(n, np.nan)
    estimates = EstimateRecord.empty(n) if tracking is not None else None
    touch_adr = {a: int(m.sensor_adr[m.sensor(f"{a}_palm_touch").id]) for a in ARMS}
    collisions: list[tuple[float, str]] = []
    closed_loop_events: list[Event] = []
    unstable: Event | None = None
    sensor_buf = np.empty((n_sub, m.nsensordata))
    wall_ctrl = wall_phys = 0.0
    steps = 0
    i_step = 0  # physics steps since t_grid[0]
    wall1 = time.perf_counter()

    # MjData arrays are fixed buffers: hold the views once (each attribute access builds a new one).
    d_qpos, d_qvel, d_sensor, d_xmat = d.qpos, d.qvel, d.sensordata, d.site_xmat
    step = mujoco.mj_step
    box_p, box_q = d_qpos[oq:oq + 3], d_qpos[oq + 3:oq + 7]
    for k in range(n):
        t = float(t_grid[k])
        qpos[k], qvel[k] = d_qpos, d_qvel
        kr = int(k_ref[k])
        # 1. sense
        R_ft = {a: d_xmat[ft_site[a]].reshape(3, 3).copy() for a in ARMS}
        for a in ARMS:
            f, tq = ft_noise[a].apply(d_sensor[f_adr[a]:f_adr[a] + 3], d_sensor[t_adr[a]:t_adr[a] + 3])
            W_meas[a][k] = palm_wrench_from_sensor(f, tq, R_ft[a], payload[a], gravity_w)
        est = tracking.estimate(t) if tracking is not None else None
        if estimates is not None and est is not None:
            estimates.record(k, est)
        # 2. decide
        if kr < 0:  # pre-contact: follow the (re-targeted) plan
            rt = retargeting.retargeter
            if rt is not None and est is not None and rt.due(t):
                e = rt.step(t, int(rows[k]), constant_velocity_prediction(est.t_s, est.p_world_m, est.R_world,
                                                                         est.v_world_m_s, est.w_world_rad_s),
                            est.position_std_ahead_m(ph.precontact_end_s - t))
                if e is not None:
                    closed_loop_events.append(Event(t, "retarget", "", _retarget_detail(e)))
            now = motion.at(rows[k:k + 2])
            q_c = now.q_rad[0]
            qd_c = (now.q_rad[1] - q_c) / period if now.q_rad.shape[0] > 1 else np.zeros(nq)
            tau_ff = np.zeros(nq)
        else:
            c0 = time.perf_counter()
            if controller is None:  # the end of pre-contact: the grasp from where the palms and the box are
                q_T = motion.at(np.array([plan.t_s.size - 1]))
                box_T = estimated_box_state(est) if est is not None else None
                T_W_O = pin.SE3(box_T.R_world, box_T.p_world_m) if box_T is not None else None
                grasp = grasp_from_posture(s, arm_model, q_T.q_rad[0], T_W_O, check=tracking is None)
                refs = build_references(s, grasp, post, plan_palm_twist(arm_model, q_T.q_rad[0], q_T.qd_rad_s[0],
                                                                        grasp.master), box_T)
                controller = CoordinatedController(s, arm_model, refs, q_T.q_rad[0])
                if tracking is not None:
                    replanner = PostcontactReplanner(s, grasp, refs, rh_solver)
                    sensed = SensedBoxMotion(refs.t_ramp_s[0])
            assert refs is not None and controller is not None
            if replanner is not None and est is not None:
                palms = _palms_now(arm_model, palm_data, qpos[k, qadr], qvel[k, scene.robot_dof], grasp,
                                   W_meas[grasp.master][k], W_meas[grasp.slave][k]) \
                    if refs.phase[kr] == Phase.POSTCONTACT else None
                ev = replanner.step(kr, t, est, palms)
                if ev is not None:
                    closed_loop_events.append(Event(t, ev.kind, "", ev.detail))
            box = _box_now(sensed, est, refs, kr)
            out = controller.step(kr, qpos[k, qadr], W_meas[grasp.master][k], W_meas[grasp.slave][k], box)
            q_c, qd_c, tau_ff = out.q_cmd_rad, out.qd_cmd_rad_s, out.tau_ff_nm
            for name, row in ctrl_rows.items():
                row[k] = getattr(out, name)
            lift_offset[k] = out.lift_offset_m
            wall_ctrl += time.perf_counter() - c0  # the controller's time: estimation and the control law
        q_cmd[k], qd_cmd[k] = q_c, qd_c
        truth_w = contact_wrenches(d)
        W_true["left"][k], W_true["right"][k] = truth_w["left"], truth_w["right"]
        if kr >= 0:
            platform_load[k] = platform_load_of(d)
        collisions.extend((t, pair) for pair in robot_collisions(scene, d, unwanted))
        steps = k + 1
        if progress is not None and k % 50 == 0:
            progress(t)
        speed = float(np.abs(qvel[k]).max())
        if not speed < UNSTABLE_SPEED:
            unstable = Event(t, "unstable", "", f"the simulation diverged (largest speed {speed:.3g})")
            break
        if k + 1 == n:
            break

        # 3. physics over the period: the joint drive takes the command (joint_drive.py: the servos, or the
        # motion imposed), the platform is placed on env(t) before every step, the pose sensor looks at its
        # instants.
        p0 = time.perf_counter()
        for name, (po, quat) in obstacles.items():
            d.mocap_pos[scene.obstacle_mocap[name]], d.mocap_quat[scene.obstacle_mocap[name]] = po[k], quat[k]
        setpoint[k], ctrl0[k], dctrl[k] = drive.command(q_c, qd_c, tau_ff, held=kr < 0 or hold)
        for j in range(n_sub):
            platform.place(d, i_step)
            drive.before_step()
            step(m, d)
            i_step += 1
            if tracking is not None:
                tracking.on_physics_step(step0 + i_step, step0 * h + i_step * h, box_p, box_q)
            sensor_buf[j] = d_sensor
        wall_phys += time.perf_counter() - p0
        for a in ARMS:
            f = sensor_buf[:, f_adr[a]:f_adr[a] + 3] + payload[a].mass_kg * (R_ft[a].T @ gravity_w)
            peak[a][k] = float(np.sqrt(np.einsum("ij,ij->i", f, f).max()))
            peak_normal[a][k] = float(sensor_buf[:, touch_adr[a]].max())
            impulse[a][k] = float(sensor_buf[:, touch_adr[a]].sum()) * h
    if progress is not None:
        progress(float(t_grid[steps - 1]))
    wall2 = time.perf_counter()
    if refs is None or grasp is None:
        raise BadInput(f"the run ended at t = {t_grid[steps - 1]:g} s, before the contact phase "
                       f"({ph.precontact_end_s:g} s); simulate up to the end of pre-contact at least")

    sl = slice(0, steps)
    log = _assemble_log(s, scene, arm_model, grasp, refs, t_grid[sl], k_ref[sl], qpos[sl], qvel[sl], q_cmd[sl],
                        qd_cmd[sl], {a: v[sl] for a, v in W_meas.items()}, {a: v[sl] for a, v in W_true.items()},
                        {name: v[sl] for name, v in ctrl_rows.items()}, {a: v[sl] for a, v in peak.items()})
    log.events = detect_events(s, MonitorInput(
        log.t_s, log.phase, log.q_rad, {a: W[:, 2] for a, W in log.wrench_contact.items()}, log.p_master_box_m,
        np.where(log.phase == Phase.POSTCONTACT, log.box_position_desired_m[:, 2] - log.box_position_m[:, 2], 0.0),
        collisions), refs.t_ramp_s[1], arm_model=arm_model)
    log.events = sorted(log.events + closed_loop_events, key=lambda e: e.t_s)
    if unstable is not None:
        log.events.append(unstable)
    log.estimate = estimates.slice(sl) if estimates is not None else None
    log.servo_setpoint_rad, log.servo_ctrl0, log.servo_dctrl = setpoint[sl], ctrl0[sl], dctrl[sl]
    log.peak_normal_force_n = {a: v[sl] for a, v in peak_normal.items()}
    log.normal_impulse_n_s = {a: v[sl] for a, v in impulse.items()}
    log.platform_load_n, log.lift_offset_m = platform_load[sl], lift_offset[sl]
    log.world = world
    log.timing = {"setup_s": wall1 - wall0, "loop_s": wall2 - wall1, "controller_s": wall_ctrl,
                  "controller_steps": float(np.count_nonzero(k_ref[sl] >= 0)), "physics_s": wall_phys,
                  "assemble_s": time.perf_counter() - wall2, "sim_time_s": float(log.t_s[-1] - log.t_s[0]),
                  "physics_steps": float((steps - 1) * n_sub)}
    if retargeting.retargeter is not None:  # the longest pre-contact decision (its budget: replan_lead_s, in CPU)
        events = retargeting.retargeter.events
        log.timing["retarget_max_s"] = max((e.wall_s for e in events), default=0.0)
        log.timing["retarget_max_cpu_s"] = max((e.cpu_s for e in events), default=0.0)
    return log


def _retarget_detail(e: object) -> str:
    from capturecli.closedloop.retarget import RetargetEvent

    assert isinstance(e, RetargetEvent)
    what = ("re-targeted" if np.isnan(e.replanned_from_s) else f"re-planned from t = {e.replanned_from_s:.2f} s") \
        if e.accepted else f"re-target refused ({e.reason})"
    return (f"{what}: the palm targets moved {e.shift_m * 1e3:.1f} mm ({e.checks} checks, {e.cpu_s * 1e3:.1f} ms "
            f"CPU, {e.wall_s * 1e3:.1f} ms wall)")


class Replay(NamedTuple):
    """Bare physics: the logged drive inputs replayed through mj_step alone."""

    qpos: Array  # (n, nq) at the control instants, as in the log
    physics_s: float  # wall time of the stepping only


def replay_physics(s: Scenario, plan: PrecontactPlan, log: SimulationLog,
                   edit_spec: Callable[[mujoco.MjSpec], None] | None = None) -> Replay:
    """Step the same model (built with the run's edit_spec and joint drive) from the same start with the logged
    drive inputs, the platform as in the run, and nothing else (no sensing, control or
    logging; the same world): the baseline cost of the physics. With the same inputs MuJoCo reproduces the
    run exactly (the object sensor only reads the state)."""
    world = log.world if log.world is not None else run_world(s, s.seed, 0)
    scene = build_scene(world.scenario, edit_spec=drive_spec_edit(s, edit_spec), object_com_m=world.com_offset_m)
    m, d = scene.model, scene.new_data()
    period = s.controller.period_s
    n_sub = int(round(period / s.simulation.timestep_s))
    t = log.t_s
    first = plan_rows(plan, t[:1])[0]
    q0, qd0 = plan.q_rad[first], plan.qd_rad_s[first]
    set_env(scene, d, world.scenario, float(t[0]))
    set_robot(scene, d, q0, qd0)
    d.time = float(t[0])
    drive = joint_drive(s, scene, d, n_sub)
    drive.reset(q0, qd0)
    mujoco.mj_forward(m, d)
    platform = KinematicPlatform(scene, world.scenario, float(t[0]), s.simulation.timestep_s, (t.size - 1) * n_sub + 1)
    obstacles = {o.name: (o.motion.pose_at(t)[0], quat_wxyz_from_rotation(o.motion.pose_at(t)[1]))
                 for o in s.obstacles}
    qpos = np.empty((t.size, m.nq))
    wall = 0.0
    i_step = 0
    for k in range(t.size):
        qpos[k] = d.qpos
        if k + 1 == t.size:
            break
        for name, (po, quat) in obstacles.items():
            d.mocap_pos[scene.obstacle_mocap[name]], d.mocap_quat[scene.obstacle_mocap[name]] = po[k], quat[k]
        drive.start(PeriodInputs(log.servo_setpoint_rad[k], log.servo_ctrl0[k], log.servo_dctrl[k]))
        for _ in range(n_sub):
            platform.place(d, i_step)
            drive.before_step()
            w0 = time.perf_counter()
            mujoco.mj_step(m, d)
            wall += time.perf_counter() - w0
            i_step += 1
    return Replay(qpos, wall)


def _assemble_log(s: Scenario, scene: MjScene, arm_model: DualArm, grasp: Grasp, refs: ReferenceTrack, t: Array,
                  k_ref: Array, qpos: Array, qvel: Array, q_cmd: Array, qd_cmd: Array, W_meas: dict[str, Array],
                  W_true: dict[str, Array], ctrl_rows: dict[str, Array], peak: dict[str, Array]) -> SimulationLog:
    """The log's derived series from the per-instant records (palm poses by forward kinematics of the
    measured joint angles, box pose and twist from its free joint, desired values from the references)."""
    n = t.size
    oq, od = scene.object_qpos, scene.object_dof
    q = qpos[:, scene.robot_qpos]
    data = arm_model.new_data()
    palm_p = {a: np.empty((n, 3)) for a in ARMS}
    palm_R = {a: np.empty((n, 3, 3)) for a in ARMS}
    for i in range(n):
        pin.framesForwardKinematics(arm_model.model, data, q[i])
        for a in ARMS:
            T = data.oMf[arm_model.palm_frame[a]]
            palm_p[a][i], palm_R[a][i] = T.translation, T.rotation
    box_quat = qpos[:, oq + 3:oq + 7]
    R_box = rotation_from_quat_wxyz(box_quat)
    box_twist = np.column_stack([qvel[:, od:od + 3], np.einsum("nij,nj->ni", R_box, qvel[:, od + 3:od + 6])])
    box_p = qpos[:, oq:oq + 3]
    post = k_ref >= 0
    rows = k_ref[post]
    des_p, des_q, des_tw = np.full((n, 3), np.nan), np.full((n, 4), np.nan), np.full((n, 6), np.nan)
    des_p[post], des_tw[post] = refs.p_world_box_m[rows], refs.twist_world_box[rows]
    des_q[post] = quat_wxyz_from_rotation(refs.R_world_box[rows])
    phase = np.full(n, int(Phase.PRECONTACT))
    phase[post] = refs.phase[rows]
    R_a, p_a = palm_R[grasp.master], palm_p[grasp.master]
    pq = scene.platform_qpos
    return SimulationLog(
        platform_position_m=qpos[:, pq:pq + 3], platform_quat_wxyz=qpos[:, pq + 3:pq + 7],
        t_s=t.copy(), phase=phase, q_rad=q, qd_rad_s=qvel[:, scene.robot_dof], q_cmd_rad=q_cmd, qd_cmd_rad_s=qd_cmd,
        palm_position_m=palm_p, palm_quat_wxyz={a: quat_wxyz_from_rotation(palm_R[a]) for a in ARMS},
        box_position_m=box_p, box_quat_wxyz=box_quat, box_twist=box_twist, box_position_desired_m=des_p,
        box_quat_desired_wxyz=des_q, box_twist_desired=des_tw, wrench_measured=W_meas, wrench_contact=W_true,
        F_r=ctrl_rows["F_r"], F_rd=ctrl_rows["F_rd"], dx_r=ctrl_rows["dx_r"], master_error=ctrl_rows["master_error"],
        relative_error=ctrl_rows["relative_error"], peak_force_n=peak,
        p_master_box_m=np.einsum("nji,nj->ni", R_a, box_p - p_a), grasp=grasp, refs=refs,
    )
