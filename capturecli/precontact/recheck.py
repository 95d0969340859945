"""The independent re-check of a finished trajectory: dense (1 kHz) distances with pinocchio + coal.

Nothing of the planner's checker is reused: the robot's geometry is read from the MJCF by pinocchio, its
placements come from pinocchio's forward kinematics, the scene's shapes are built as coal primitives and
placed from env(t), and distances are coal's. Only the pair policy (which pairs must stay apart, by how
much) is shared, since it is a decision rather than a computation. The result says how close every pair
came, where and when, and whether anything collided or came closer than allowed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import coal
import numpy as np
import pinocchio as pin

from capturecli.precontact.pairs import PairPolicy
from capturecli.robot.model import load_collision_model
from capturecli.scenario.env import object_pose_riding
from capturecli.scenario.motion import Poses
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.precontact.deadline import Deadline
    from capturecli.precontact.timing import Trajectory
    from capturecli.scenario.models import Scenario
    from capturecli.scenario.shapes import Shape


class Clearance(NamedTuple):
    """The smallest distance (m) found, between which geoms, when (s), where (the midpoint of the two nearest
    points, in the world, m), and the clearance that pair requires (m)."""

    distance_m: float
    t_s: float
    geom_a: str
    geom_b: str
    p_world_m: tuple[float, float, float]
    required_m: float

    def as_dict(self) -> dict[str, object]:
        return {"distance_m": self.distance_m, "t_s": self.t_s, "between": [self.geom_a, self.geom_b],
                "point_world_m": list(self.p_world_m), "required_m": self.required_m}


class RecheckReport(NamedTuple):
    samples: int
    rate_hz: float
    min_clearance: Clearance  # over every checked pair
    min_object_clearance: Clearance  # robot vs the object
    collisions: int  # samples where some pair touches or overlaps (distance <= 0)
    below_clearance: int  # samples where some pair is closer than its required clearance

    @property
    def ok(self) -> bool:
        return self.collisions == 0 and self.below_clearance == 0


def _coal_shape(shape: Shape) -> coal.CollisionGeometry:
    if shape.kind == "box":
        return coal.Box(*shape.size_m)
    if shape.kind == "sphere":
        return coal.Sphere(shape.radius_m)
    return coal.Cylinder(shape.radius_m, shape.length_m)


class CoalScene:
    """The robot (pinocchio, from the MJCF), the scene bodies (coal primitives) and the policy's pairs."""

    def __init__(self, s: Scenario, policy: PairPolicy) -> None:
        self.model, gm = load_collision_model(s.robot)
        self.scenario = s
        shapes = {"platform": coal.Box(*s.platform.size_m), "object": coal.Box(*s.object.size_m),
                  "floor": coal.Halfspace(np.array([0.0, 0.0, 1.0]), 0.0)}
        shapes |= {f"obstacle_{o.name}": _coal_shape(o.shape) for o in s.obstacles}
        self.scene_ids = {name: gm.addGeometryObject(pin.GeometryObject(name, 0, 0, pin.SE3.Identity(), g))
                          for name, g in shapes.items()}
        ids = {go.name: i for i, go in enumerate(gm.geometryObjects)}
        for p in policy.checked:
            gm.addCollisionPair(pin.CollisionPair(ids[p.geom_a], ids[p.geom_b]))
        self.geom_model = gm
        self.pairs = policy.checked
        self.data = self.model.createData()
        self._all_pairs = self.geometry_data()

    def scene_poses(self, t_s: Array) -> dict[str, Poses]:
        """Where env(t) puts every scene body at times t_s (the floor stays at the origin)."""
        s = self.scenario
        n = len(t_s)
        out = {"platform": s.platform.motion.pose_at(t_s), "object": object_pose_riding(s, t_s),
               "floor": Poses(np.zeros((n, 3)), np.tile(np.eye(3), (n, 1, 1)))}
        out |= {f"obstacle_{o.name}": o.motion.pose_at(t_s) for o in s.obstacles}
        return out

    def geometry_data(self, active: list[bool] | None = None) -> pin.GeometryData:
        """A GeometryData with only the pairs flagged in `active` (default: all) active."""
        gd = pin.GeometryData(self.geom_model)
        for k, on in enumerate(active if active is not None else [True] * len(self.pairs)):
            if not on:
                gd.deactivateCollisionPair(k)
        return gd

    def place(self, gd: pin.GeometryData, poses: dict[str, Poses], k: int) -> None:
        """Put the scene bodies at their k-th pose (after the robot's placements are updated)."""
        pin.updateGeometryPlacements(self.model, self.data, self.geom_model, gd)
        for name, i in self.scene_ids.items():
            p, R = poses[name]
            gd.oMg[i] = pin.SE3(R[k], p[k])

    def pair_distances(self, q_rad: Array, t_s: float) -> Array:
        """Distance (m) of every policy pair at configuration q (nq,) and time t (in policy order)."""
        gd = self._all_pairs
        pin.forwardKinematics(self.model, self.data, np.asarray(q_rad, dtype=float))
        self.place(gd, self.scene_poses(np.array([t_s])), 0)
        pin.computeDistances(self.geom_model, gd)
        return np.array([gd.distanceResults[k].min_distance for k in range(len(self.pairs))])




def recheck_times(t0_s: float, t1_s: float, rate_hz: float) -> Array:
    """The re-check's instants: t0 + k / rate_hz before t1, then t1 itself (s)."""
    t = t0_s + np.arange(int(np.ceil((t1_s - t0_s) * rate_hz - 1e-9))) / rate_hz
    return np.append(t[t < t1_s - 1e-9], t1_s)


def recheck(s: Scenario, trajectory: Trajectory, policy: PairPolicy, rate_hz: float,
            deadline: Deadline | None = None) -> RecheckReport:
    """Distances of every policy pair at rate_hz over the trajectory (both ends included); `trajectory` may
    be anything with `t_s` (its time span) and `sample(t).q_rad`. Raises TimedOut if `deadline` passes."""
    t = recheck_times(float(trajectory.t_s[0]), float(trajectory.t_s[-1]), rate_hz)
    cs = CoalScene(s, policy)
    poses = cs.scene_poses(t)
    is_object = [p.kind == "object" for p in policy.checked]
    groups = [cs.geometry_data([o == want for o in is_object]) for want in (False, True)]
    clearances = [{p.clearance_m for p, o in zip(policy.checked, is_object, strict=True) if o == want}
                  for want in (False, True)]
    # Each group is judged by its closest pair, so every pair in a group must share one clearance.
    assert all(len(c) <= 1 for c in clearances), f"mixed clearances within a group: {clearances}"
    need = [min(c, default=0.0) for c in clearances]
    q = trajectory.sample(t).q_rad
    best: list[tuple[float, float, int, Array]] = [(np.inf, 0.0, -1, np.zeros(3))] * 2
    collisions = below = 0
    for k in range(len(t)):
        # the deadline at every sample (a look costs ~0.1 us; a sample of a robot whose collision geometry is meshes
        # took up to 1 s, measured on TIAGo Pro, and looking every 256 overran a 60 s timeout by 3 minutes)
        if deadline is not None:
            deadline.check("the re-check", f"{k} of {len(t)} samples at {rate_hz:g} Hz done")
        pin.forwardKinematics(cs.model, cs.data, q[k])
        hit = low = False
        for gi, gd in enumerate(groups):
            cs.place(gd, poses, k)
            idx = pin.computeDistances(cs.geom_model, gd)
            if idx >= len(policy.checked):
                continue  # no active pair in this group
            res = gd.distanceResults[idx]
            d = res.min_distance
            hit |= d <= 0.0
            low |= d < need[gi] - 1e-9
            if d < best[gi][0]:
                best[gi] = (d, float(t[k]), idx, 0.5 * (res.getNearestPoint1() + res.getNearestPoint2()))
        collisions += hit
        below += low

    def clearance(b: tuple[float, float, int, Array]) -> Clearance:
        if b[2] < 0:
            return Clearance(float("inf"), 0.0, "", "", (0.0, 0.0, 0.0), 0.0)
        p = policy.checked[b[2]]
        return Clearance(float(b[0]), b[1], p.geom_a, p.geom_b, tuple(float(x) for x in b[3]), p.clearance_m)

    overall = min(best, key=lambda b: b[0])
    return RecheckReport(len(t), rate_hz, clearance(overall), clearance(best[1]), collisions, below)
