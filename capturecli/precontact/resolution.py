"""How far a checked pair's distance can change between two states: the bounds that space the checks.

Distance is 1-Lipschitz in the displacement of either body's points, so between two states a pair's
distance changes by at most how far the robot geom's points move plus how far the other body's points move.

- The robot: turning joint j by dq_j moves a point by at most |dq_j| times its distance from j's axis, and
  several joints add up (triangle inequality). `geom_lever_arms_m` bounds, for every robot geom g and joint j,
  the distance of g's points from j's axis in every configuration (0 if j does not move g). For a pair of
  robot geoms on one arm the joints upstream of both move them rigidly together and leave their distance
  alone, so only the joints that move exactly one of them count (`pair_lever_arms_m`); for a pair across the
  arms, every joint of either arm counts.
- The scene: a body moves its points by at most its speed bound over the time between the states
  (scene_speeds.py, local in time).

The checker measures distances (collision.py); their error against exact geometry is measured (MuJoCo's
convex pipeline with multi-contact CCD off: at most 1.3e-6 m, bench/study_distance_errors.py,
tests/precontact/test_collision.py), and every slack is reduced by `DISTANCE_TOLERANCE_M`, 7.7 times that.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.precontact.pairs import PairPolicy
    from capturecli.robot.scene import MjScene

# Measured: |MuJoCo - coal| <= 1.3e-6 m for every pair type of the checking model within the look-ahead, on
# random states and along plans (bench/study_distance_errors.py; tests/precontact/test_collision.py asserts
# < 2e-6 m); the slack of every checked distance gives up 1e-5 m, 7.7 times the largest error measured.
DISTANCE_TOLERANCE_M = 1e-5
SYMMETRY_TOL_M = 1e-9


def check_margin_m(clearance_m: float, resolution_m: float) -> float:
    """The distance every checked state keeps (clearance + resolution / 2 + the checker's tolerance), so that
    motions whose checks are spaced by at most the resolution keep the clearance in between."""
    return clearance_m + 0.5 * resolution_m + DISTANCE_TOLERANCE_M


def _upstream_joints(scene: MjScene) -> tuple[Array, Array]:
    """For every geom g and robot joint i (left then right): whether joint i moves g (ngeom, nq) bool, and the
    chain length from joint i's anchor to g's bounding sphere (ngeom, nq) m (0 where i does not move g)."""
    m = scene.model
    qpos_to_joint = {int(m.jnt_qposadr[j]): j for j in range(m.njnt)}
    moves = np.zeros((m.ngeom, len(scene.robot_qpos)), dtype=bool)
    reach = np.zeros((m.ngeom, len(scene.robot_qpos)))
    for i, adr in enumerate(scene.robot_qpos):
        j = qpos_to_joint[int(adr)]
        body_j = int(m.jnt_bodyid[j])
        for g in scene.robot_geoms:
            b = int(m.geom_bodyid[g])
            chain = 0.0
            while b != body_j and b != 0:
                chain += float(np.linalg.norm(m.body_pos[b]))
                b = int(m.body_parentid[b])
            if b != body_j:
                continue  # the geom does not move with joint j
            moves[g, i] = True
            reach[g, i] = (float(np.linalg.norm(m.jnt_pos[j])) + chain + float(np.linalg.norm(m.geom_pos[g]))
                           + float(m.geom_rbound[g]))
    return moves, reach


def geom_lever_arms_m(scene: MjScene) -> Array:
    """r (ngeom, nq) m: an upper bound, valid in every configuration, on the distance of any point of geom g
    from the axis of robot joint i (left then right); 0 where joint i does not move geom g.

    The distance from the joint's anchor to a geom point is at most the sum of the body offsets along the
    chain from the joint's body down to the geom's body, plus the geom's offset and bounding radius."""
    return _upstream_joints(scene)[1]


def _symmetric_about(m: mujoco.MjModel, d: mujoco.MjData, g: int, anchor: Array, axis: Array) -> bool:
    """Whether geom g (placed in d) is unchanged by rotations about the line (anchor, axis): a plane facing
    along the axis, a sphere centred on it, a cylinder or capsule along it."""
    x, z = d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3)[:, 2]
    on_axis = np.linalg.norm(np.cross(x - anchor, axis)) < SYMMETRY_TOL_M
    along = np.linalg.norm(np.cross(z, axis)) < SYMMETRY_TOL_M
    kind, G = int(m.geom_type[g]), mujoco.mjtGeom
    if kind == int(G.mjGEOM_PLANE):
        return bool(along)
    if kind == int(G.mjGEOM_SPHERE):
        return bool(on_axis)
    if kind in (int(G.mjGEOM_CYLINDER), int(G.mjGEOM_CAPSULE)):
        return bool(on_axis and along)
    return False


def pair_lever_arms_m(scene: MjScene, policy: PairPolicy) -> Array:
    """L (n_pairs, nq) m: for every checked pair, |d distance| <= L @ |dq| + (scene motion) for a joint step dq.

    A robot geom against the scene: its own lever arms. Two robot geoms: the joints that move exactly one
    of them, with that one's lever arm (joints moving both keep their distance; see the module docstring).
    A joint whose axis is fixed in the world (an arm's shoulder pan) does not change the distance to a fixed
    geom that is symmetric about that axis (the floor, the arm's own pedestal and base): 0 there."""
    m = scene.model
    moves, reach = _upstream_joints(scene)
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    qpos_to_joint = {int(m.jnt_qposadr[j]): j for j in range(m.njnt)}
    joints = [qpos_to_joint[int(a)] for a in scene.robot_qpos]
    fixed_axis = [i for i, j in enumerate(joints) if int(m.body_weldid[m.body_parentid[m.jnt_bodyid[j]]]) == 0]
    moved_by_scenario = _scene_geoms(scene)
    symmetric = {(g, i) for g in range(m.ngeom) if not moves[g].any() and g not in moved_by_scenario
                 for i in fixed_axis if _symmetric_about(m, d, g, d.xanchor[joints[i]], d.xaxis[joints[i]])}
    out = np.zeros((len(policy.checked), len(scene.robot_qpos)))
    for k, p in enumerate(policy.checked):
        a, b = m.geom(p.geom_a).id, m.geom(p.geom_b).id
        if b not in scene.robot_geoms:
            out[k] = reach[a]
        else:
            out[k] = np.where(moves[a] & ~moves[b], reach[a], 0.0) + np.where(moves[b] & ~moves[a], reach[b], 0.0)
        for i in fixed_axis:
            if (b, i) in symmetric:
                out[k, i] = 0.0
    return out


def _scene_geoms(scene: MjScene) -> set[int]:
    """Geoms that the scenario moves (the platform, the object, the obstacles): not fixed."""
    m = scene.model
    moved = {scene.platform_body, scene.object_body}
    moved |= {int(b) for b in range(m.nbody) if m.body_mocapid[b] >= 0}
    return {g for g in range(m.ngeom) if int(m.geom_bodyid[g]) in moved}
