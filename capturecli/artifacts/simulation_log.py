"""The simulation-log artifact: the contract between simulate-contact and its readers (replay, sweeps).

Everything is sampled at the control instants t_s (scenario time, s). Frames: positions, quaternions
[w, x, y, z] and twists [v; omega] in the world W; each palm's wrench [f (N); m (N m)] on the box about its
palm origin (site `{arm}_palm`) in its palm frame; the relative force, its target, the impedance offset and
the relative pose error in the master palm frame (the paper's frame a); the master pose error in the master
palm frame. Controller fields have no value before the end of pre-contact (the plan is followed
open-loop): `/sim/box_desired`, `/sim/relative_force` and `/sim/errors` start when they have values (the
reader fills the rows before with NaN). `/sim/joints` holds the robot's nq joints, [left, right], each arm base to
palm (artifacts.joints). `/scene` and `/tf` hold the 3D view (artifacts.scene_view).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from capturecli.artifacts.joints import artifact_layout, check_joint_arrays, check_joint_columns
from capturecli.artifacts.kinds import SIMULATION_LOG
from capturecli.artifacts.messages import BodyState, message_type
from capturecli.artifacts.precontact_plan import PalmPoses
from capturecli.artifacts.reader import Artifact, open_artifact
from capturecli.artifacts.scene_view import BodyTrack, write_scene_view
from capturecli.artifacts.writer import ArtifactWriter
from capturecli.errors import BadInput
from capturecli.scenario import Scenario
from capturecli.spatial import Array, quat_wxyz_from_rotation

ARMS = ("left", "right")
PHASE_NAMES = ("precontact", "approach", "squeeze", "postcontact")  # phase code i is PHASE_NAMES[i]

JOINTS_TOPIC = "/sim/joints"
PALMS_TOPIC = "/sim/palms"
BOX_TOPIC = "/sim/box"
BOX_DESIRED_TOPIC = "/sim/box_desired"
PLATFORM_TOPIC = "/sim/platform"
WRENCHES_TOPIC = "/sim/wrenches"
RELATIVE_FORCE_TOPIC = "/sim/relative_force"
ERRORS_TOPIC = "/sim/errors"
PHASE_TOPIC = "/sim/phase"
EVENTS_TOPIC = "/sim/events"
ESTIMATE_TOPIC = "/sim/object_estimate"

# q_rad, qd_rad_s, q_cmd_rad, qd_cmd_rad_s: the robot's nq joints each, [left, right] (artifacts.joints)
_JOINT_FIELDS = ("q_rad", "qd_rad_s", "q_cmd_rad", "qd_cmd_rad_s")
SimJoints = message_type("capture.SimJoints", [
    ("t_s", "double"), ("phase", "int64"), ("q_rad", "double[]"), ("qd_rad_s", "double[]"),
    ("q_cmd_rad", "double[]"), ("qd_cmd_rad_s", "double[]"),
])
PalmWrenches = message_type("capture.PalmWrenches", [
    ("t_s", "double"), ("left_measured", "double[]"), ("right_measured", "double[]"), ("left_contact", "double[]"),
    ("right_contact", "double[]"), ("left_peak_force_n", "double"), ("right_peak_force_n", "double"),
])
RelativeForce = message_type("capture.RelativeForce", [
    ("t_s", "double"), ("f_r", "double[]"), ("f_rd", "double[]"), ("dx_r", "double[]"),
])
TrackingErrors = message_type("capture.TrackingErrors", [
    ("t_s", "double"), ("master_pose_error", "double[]"), ("relative_pose_error", "double[]"),
    ("box_position_error_m", "double[]"), ("box_position_error_norm_m", "double"),
])
PhaseMarker = message_type("capture.PhaseMarker", [("t_s", "double"), ("phase", "string")])
ObjectEstimateRow = message_type("capture.ObjectEstimate", [
    ("t_s", "double"), ("position_m", "double[]"), ("quat_wxyz", "double[]"), ("linear_velocity_m_s", "double[]"),
    ("angular_velocity_rad_s", "double[]"), ("position_std_m", "double[]"), ("velocity_std_m_s", "double[]"),
    ("orientation_std_rad", "double[]"),
])
SimEvent = message_type("capture.SimEvent", [("t_s", "double"), ("kind", "string"), ("arm", "string"),
                                              ("detail", "string")])


class LoggedEvent(NamedTuple):
    """An event of the capture: kind (see docs/artifacts.md), arm ('' if none), a sentence."""

    t_s: float
    kind: str
    arm: str
    detail: str


@dataclass
class EstimateRecord:
    """The object estimate the controller acted on, at the control instants (W; NaN before the first
    measurement arrived): pose, twist and the standard deviations from the filter's covariance (per axis;
    orientation: of the world rotation-vector error)."""

    position_m: Array  # (n, 3)
    quat_wxyz: Array  # (n, 4)
    twist: Array  # (n, 6) [v; omega]
    position_std_m: Array  # (n, 3)
    velocity_std_m_s: Array  # (n, 3)
    orientation_std_rad: Array  # (n, 3)

    @classmethod
    def empty(cls, n: int) -> EstimateRecord:
        def nan(k: int) -> Array:
            return np.full((n, k), np.nan)

        return cls(nan(3), nan(4), nan(6), nan(3), nan(3), nan(3))

    def record(self, k: int, e: Any) -> None:
        """Row k from an estimation.kalman.ObjectEstimate."""
        self.position_m[k], self.quat_wxyz[k] = e.p_world_m, quat_wxyz_from_rotation(e.R_world)
        self.twist[k, :3], self.twist[k, 3:] = e.v_world_m_s, e.w_world_rad_s
        self.position_std_m[k] = np.sqrt(np.diag(e.P_position)[:3])
        self.velocity_std_m_s[k] = np.sqrt(np.diag(e.P_position)[3:])
        self.orientation_std_rad[k] = np.sqrt(np.diag(e.P_orientation)[:3])

    def slice(self, sl: slice) -> EstimateRecord:
        return EstimateRecord(*(getattr(self, f)[sl] for f in self.__dataclass_fields__))


@dataclass
class SimulationRecord:
    """The logged time series of one closed-loop capture (n rows; see the module docstring for frames).

    peak_force_n: each palm's largest force (from its wrist sensor, palm weight removed) over the physics
    steps from t_s to the next instant; wrench_contact: the same wrench from the physics' contact forces."""

    t_s: Array
    phase: Array  # (n,) int: index into PHASE_NAMES
    q_rad: Array  # (n, nq) left then right, each arm base to palm (the robot's q order)
    qd_rad_s: Array  # (n, nq)
    q_cmd_rad: Array  # (n, nq)
    qd_cmd_rad_s: Array  # (n, nq)
    palm_position_m: dict[str, Array]  # (n, 3) by arm
    palm_quat_wxyz: dict[str, Array]  # (n, 4)
    box_position_m: Array
    box_quat_wxyz: Array
    box_twist: Array  # (n, 6) [v; omega] in W
    box_position_desired_m: Array
    box_quat_desired_wxyz: Array
    box_twist_desired: Array
    platform_position_m: Array
    platform_quat_wxyz: Array
    wrench_measured: dict[str, Array]  # (n, 6)
    wrench_contact: dict[str, Array]
    peak_force_n: dict[str, Array]  # (n,)
    F_r: Array  # (n, 6)
    F_rd: Array
    dx_r: Array
    master_error: Array
    relative_error: Array
    events: list[Any] = field(default_factory=list)  # LoggedEvent-like (t_s, kind, arm, detail)
    estimate: EstimateRecord | None = None  # with an object sensor (sensing.object_pose)

    @property
    def box_position_error_m(self) -> Array:
        """Box centroid minus its desired position (n, 3), W."""
        return self.box_position_m - self.box_position_desired_m


def _has_value(*columns: Array) -> Array:
    """The rows (n,) where any of the columns ((n,) or (n, k)) holds a number."""
    return np.column_stack([~np.isnan(np.asarray(c, dtype=float).reshape(len(c), -1)) for c in columns]).any(axis=1)


def write_simulation_channels(w: ArtifactWriter, r: SimulationRecord) -> None:
    """Write a record's channels (and the 3D view) into an open simulation-log writer. Raises ValueError
    unless the joint arrays are (n, nq) of the scenario's robot."""
    t = r.t_s
    check_joint_arrays(w.joint_layout(), **{name: getattr(r, name) for name in _JOINT_FIELDS})
    w.write_rows(JOINTS_TOPIC, SimJoints, t, phase=r.phase.astype(int), q_rad=r.q_rad, qd_rad_s=r.qd_rad_s,
                 q_cmd_rad=r.q_cmd_rad, qd_cmd_rad_s=r.qd_cmd_rad_s)
    w.write_rows(PALMS_TOPIC, PalmPoses, t, **{f"{a}_position_m": r.palm_position_m[a] for a in ARMS},
                 **{f"{a}_quat_wxyz": r.palm_quat_wxyz[a] for a in ARMS})
    zeros = np.zeros((t.size, 3))
    w.write_rows(BOX_TOPIC, BodyState, t, position_m=r.box_position_m, quat_wxyz=r.box_quat_wxyz,
                 linear_velocity_m_s=r.box_twist[:, :3], angular_velocity_rad_s=r.box_twist[:, 3:])
    k = _has_value(r.box_position_desired_m, r.box_quat_desired_wxyz, r.box_twist_desired)
    w.write_rows(BOX_DESIRED_TOPIC, BodyState, t[k], position_m=r.box_position_desired_m[k],
                 quat_wxyz=r.box_quat_desired_wxyz[k], linear_velocity_m_s=r.box_twist_desired[k, :3],
                 angular_velocity_rad_s=r.box_twist_desired[k, 3:])
    w.write_rows(PLATFORM_TOPIC, BodyState, t, position_m=r.platform_position_m, quat_wxyz=r.platform_quat_wxyz,
                 linear_velocity_m_s=zeros, angular_velocity_rad_s=zeros)
    w.write_rows(WRENCHES_TOPIC, PalmWrenches, t, **{f"{a}_measured": r.wrench_measured[a] for a in ARMS},
                 **{f"{a}_contact": r.wrench_contact[a] for a in ARMS},
                 **{f"{a}_peak_force_n": r.peak_force_n[a] for a in ARMS})
    k = _has_value(r.F_r, r.F_rd, r.dx_r)
    w.write_rows(RELATIVE_FORCE_TOPIC, RelativeForce, t[k], f_r=r.F_r[k], f_rd=r.F_rd[k], dx_r=r.dx_r[k])
    e = r.box_position_error_m
    k = _has_value(r.master_error, r.relative_error, e)
    w.write_rows(ERRORS_TOPIC, TrackingErrors, t[k], master_pose_error=r.master_error[k],
                 relative_pose_error=r.relative_error[k], box_position_error_m=e[k],
                 box_position_error_norm_m=np.linalg.norm(e[k], axis=1))
    if r.estimate is not None:
        est, seen = r.estimate, np.isfinite(r.estimate.position_m[:, 0])
        w.write_rows(ESTIMATE_TOPIC, ObjectEstimateRow, t[seen], position_m=est.position_m[seen],
                     quat_wxyz=est.quat_wxyz[seen], linear_velocity_m_s=est.twist[seen, :3],
                     angular_velocity_rad_s=est.twist[seen, 3:], position_std_m=est.position_std_m[seen],
                     velocity_std_m_s=est.velocity_std_m_s[seen], orientation_std_rad=est.orientation_std_rad[seen])
    starts = np.flatnonzero(np.r_[True, np.diff(r.phase) != 0])
    w.write_rows(PHASE_TOPIC, PhaseMarker, t[starts], phase=[PHASE_NAMES[int(p)] for p in r.phase[starts]])
    ev = sorted(r.events, key=lambda e: e.t_s)
    w.write_rows(EVENTS_TOPIC, SimEvent, np.array([e.t_s for e in ev], dtype=float), kind=[e.kind for e in ev],
                 arm=[e.arm for e in ev], detail=[e.detail for e in ev])
    write_scene_view(w, t, q_rad=r.q_rad, object_track=BodyTrack(r.box_position_m, r.box_quat_wxyz),
                     platform_track=BodyTrack(r.platform_position_m, r.platform_quat_wxyz))


def _body(table: dict[str, Array]) -> tuple[Array, Array, Array]:
    return table["position_m"], table["quat_wxyz"], np.column_stack([table["linear_velocity_m_s"],
                                                                     table["angular_velocity_rad_s"]])


# The channels that start late, with the width of each field (1: a scalar).
_LATE_FIELDS: dict[str, dict[str, int]] = {
    BOX_DESIRED_TOPIC: {"position_m": 3, "quat_wxyz": 4, "linear_velocity_m_s": 3, "angular_velocity_rad_s": 3},
    RELATIVE_FORCE_TOPIC: {"f_r": 6, "f_rd": 6, "dx_r": 6},
    ERRORS_TOPIC: {"master_pose_error": 6, "relative_pose_error": 6, "box_position_error_m": 3,
                   "box_position_error_norm_m": 1},
}


def _on_samples(a: Artifact, topic: str, t_s: Array) -> dict[str, Array]:
    """A channel that starts late (see the module docstring) as full columns at the samples t_s: NaN where
    it has no message. Raises BadInput if its instants are not samples."""
    table = a.table(topic)
    idx = np.searchsorted(t_s, table["t_s"])
    if np.any(idx >= len(t_s)) or not np.array_equal(t_s[np.minimum(idx, len(t_s) - 1)], table["t_s"]):
        raise BadInput(f"{a.path}: damaged artifact: {topic} has messages between the samples of {JOINTS_TOPIC}.")
    out = {"t_s": t_s}
    for name, width in _LATE_FIELDS[topic].items():
        full = np.full((len(t_s), width) if width > 1 else len(t_s), np.nan)
        if len(idx):
            full[idx] = np.asarray(table[name], dtype=float)
        out[name] = full
    return out


def read_simulation_log(path: str | Path, scenario: Scenario | None = None) -> tuple[SimulationRecord, dict[str, Any]]:
    """Read and check a simulation-log artifact (made from `scenario`, if given): (record, summary).
    Raises BadInput."""
    a = open_artifact(path, kind=SIMULATION_LOG.name, scenario=scenario)
    j, p, wr = a.table(JOINTS_TOPIC), a.table(PALMS_TOPIC), a.table(WRENCHES_TOPIC)
    check_joint_columns(a, JOINTS_TOPIC, j, _JOINT_FIELDS, artifact_layout(a, scenario))
    rf, er = _on_samples(a, RELATIVE_FORCE_TOPIC, j["t_s"]), _on_samples(a, ERRORS_TOPIC, j["t_s"])
    box_p, box_q, box_tw = _body(a.table(BOX_TOPIC))
    des_p, des_q, des_tw = _body(_on_samples(a, BOX_DESIRED_TOPIC, j["t_s"]))
    plat_p, plat_q, _ = _body(a.table(PLATFORM_TOPIC))
    ev = a.table(EVENTS_TOPIC) if a.channels[EVENTS_TOPIC].message_count else {"t_s": []}
    events = [LoggedEvent(float(ev["t_s"][i]), str(ev["kind"][i]), str(ev["arm"][i]), str(ev["detail"][i]))
              for i in range(len(ev["t_s"]))]
    estimate = None
    if ESTIMATE_TOPIC in a.channels and a.channels[ESTIMATE_TOPIC].message_count:
        e = a.table(ESTIMATE_TOPIC)
        estimate = EstimateRecord.empty(j["t_s"].size)
        rows = np.searchsorted(j["t_s"], e["t_s"])
        estimate.position_m[rows], estimate.quat_wxyz[rows] = e["position_m"], e["quat_wxyz"]
        estimate.twist[rows] = np.column_stack([e["linear_velocity_m_s"], e["angular_velocity_rad_s"]])
        estimate.position_std_m[rows], estimate.velocity_std_m_s[rows] = e["position_std_m"], e["velocity_std_m_s"]
        estimate.orientation_std_rad[rows] = e["orientation_std_rad"]
    record = SimulationRecord(
        t_s=j["t_s"], phase=j["phase"].astype(int), q_rad=j["q_rad"], qd_rad_s=j["qd_rad_s"], q_cmd_rad=j["q_cmd_rad"],
        qd_cmd_rad_s=j["qd_cmd_rad_s"], palm_position_m={x: p[f"{x}_position_m"] for x in ARMS},
        palm_quat_wxyz={x: p[f"{x}_quat_wxyz"] for x in ARMS}, box_position_m=box_p, box_quat_wxyz=box_q,
        box_twist=box_tw, box_position_desired_m=des_p, box_quat_desired_wxyz=des_q, box_twist_desired=des_tw,
        platform_position_m=plat_p, platform_quat_wxyz=plat_q,
        wrench_measured={x: wr[f"{x}_measured"] for x in ARMS}, wrench_contact={x: wr[f"{x}_contact"] for x in ARMS},
        peak_force_n={x: wr[f"{x}_peak_force_n"] for x in ARMS}, F_r=rf["f_r"], F_rd=rf["f_rd"], dx_r=rf["dx_r"],
        master_error=er["master_pose_error"], relative_error=er["relative_pose_error"], events=events,
        estimate=estimate,
    )
    return record, a.summary
