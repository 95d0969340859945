"""Palm wrenches from the wrist force/torque sensors (the palm's own weight removed), and the same
wrench from MuJoCo's contact solution (the ground truth the sensing is checked against).

MuJoCo's `{arm}_ft_force` / `{arm}_ft_torque` give the wrench of the wrist on the palm body at site
`{arm}_ft`, in that site's frame; at rest they read the palm's weight. The palm body (sensor housing +
plate) is in static balance between the wrist, gravity and the object, so the palm's wrench on the object
is the sensor reading plus the palm's weight, moved to the palm site (its inertial force is neglected:
0.6 kg at the palm accelerations of a capture, < 0.1 N).
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from capturecli.robot.scene import MjScene
from capturecli.spatial import Array, skew


class PalmPayload(NamedTuple):
    """What hangs below a wrist sensor, in the sensor frame: mass (kg), centre of mass (m), and the palm
    site's placement (position (m), rotation) in the sensor frame; skew_palm = skew(p_ft_palm_m) and
    skew_com = skew(com_m - p_ft_palm_m), the moment arms about the palm site, precomputed."""

    mass_kg: float
    com_m: Array
    p_ft_palm_m: Array
    R_ft_palm: Array
    skew_palm: Array
    skew_com: Array


def _site_in_body(m: mujoco.MjModel, site: int) -> tuple[Array, Array]:
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, m.site_quat[site])
    return m.site_pos[site].copy(), R.reshape(3, 3)


def _subtree_com_in_body(m: mujoco.MjModel, body: int) -> Array:
    """The centre of mass of `body` and every body below it, in `body`'s frame (m). A palm's subtree hangs on
    it rigidly (a hand's fingers are locked joints folded into fixed bodies), so any configuration gives it."""
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    return d.xmat[body].reshape(3, 3).T @ (d.subtree_com[body] - d.xpos[body])


def palm_payload(scene: MjScene, arm: str) -> PalmPayload:
    """What hangs below `arm`'s wrist sensor (the palm body and every body fixed below it), from the compiled
    MuJoCo model."""
    m = scene.model
    body = scene.palm_bodies[arm]
    p_ft, R_ft = _site_in_body(m, m.site(f"{arm}_ft").id)
    p_palm, R_palm = _site_in_body(m, scene.palm_site[arm])
    com, p = R_ft.T @ (_subtree_com_in_body(m, body) - p_ft), R_ft.T @ (p_palm - p_ft)
    return PalmPayload(float(m.body_subtreemass[body]), com, p, R_ft.T @ R_palm, skew(p), skew(com - p))


def palm_wrench_from_sensor(force_n: Array, torque_nm: Array, R_world_ft: Array, payload: PalmPayload,
                            gravity_world_m_s2: Array) -> Array:
    """The palm's wrench on the object [f; m] (6,), about the palm site, in the palm frame, from one
    force/torque reading (wrist on palm, sensor frame) with the palm's weight compensated."""
    f_grav = payload.mass_kg * (R_world_ft.T @ gravity_world_m_s2)
    out = np.empty(6)
    out[:3] = force_n + f_grav  # the wrist carries the palm's weight and pushes the object
    out[3:] = torque_nm - payload.skew_palm @ force_n + payload.skew_com @ f_grav  # moments about the palm site
    R = payload.R_ft_palm
    out[:3], out[3:] = R.T @ out[:3], R.T @ out[3:]
    return out


class ContactWrenches:
    """Ground truth: each palm plate's wrench on the object from MuJoCo's contact forces, about the palm
    site, in the palm frame (6,), by arm (zero when they do not touch). Built once per scene; reads the
    contact forces straight from efc_force (elliptic cones: rows normal, 2 tangential, torsion, rolling in
    the contact frame), or through mj_contactForce for pyramidal cones."""

    def __init__(self, scene: MjScene) -> None:
        m = scene.model
        self.scene = scene
        self.elliptic = m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
        obj = int(m.body_geomadr[scene.object_body])
        self.arms = list(scene.palm_geoms)
        self.sites = [scene.palm_site[a] for a in self.arms]
        # table[g1, g2] = +-(1 + arm index) for a plate-object pair: + when the plate is geom1, since a
        # contact's force is geom1's push on geom2
        self.table = np.zeros((m.ngeom, m.ngeom), dtype=int)
        for i, plate in enumerate(scene.palm_geoms.values()):
            self.table[plate, obj] = i + 1
            self.table[obj, plate] = -(i + 1)

    def _forces(self, data: mujoco.MjData, rows: Array) -> Array:
        """(k, 6) contact-frame forces of contacts `rows` (geom1's push on geom2)."""
        c = data.contact
        out = np.zeros((rows.size, 6))
        if self.elliptic:
            dim, adr = c.dim[rows], c.efc_address[rows]
            d0 = int(dim[0])
            if np.all(dim == d0):
                out[:, :d0] = data.efc_force[adr[:, None] + np.arange(d0)]
            else:
                for i in range(rows.size):
                    out[i, :dim[i]] = data.efc_force[adr[i]:adr[i] + dim[i]]
        else:
            for i, r in enumerate(rows):
                mujoco.mj_contactForce(self.scene.model, data, int(r), out[i])
        return out

    def __call__(self, data: mujoco.MjData) -> dict[str, Array]:
        out = {arm: np.zeros(6) for arm in self.arms}
        n = data.ncon
        if n == 0:
            return out
        c = data.contact
        # A contact within its geoms' margin but not yet active (distance > margin - gap) has no force row
        # (efc_address -1): it pushes nothing.
        code = self.table[c.geom1[:n], c.geom2[:n]] * (c.efc_address[:n] >= 0)
        rows = np.flatnonzero(code)
        if rows.size == 0:
            return out
        code = code[rows]
        c6 = self._forces(data, rows) * np.sign(code)[:, None]
        frames = c.frame[rows].reshape(-1, 3, 3)  # rows: normal (geom1 -> geom2), tangents
        f = np.matmul(c6[:, None, :3], frames)[:, 0]  # world
        tau = np.matmul(c6[:, None, 3:], frames)[:, 0]
        pos = c.pos[rows]
        which = np.abs(code) - 1
        for i, arm in enumerate(self.arms):
            sel = which == i
            if not sel.any():
                continue
            site = self.sites[i]
            r, fs = pos[sel] - data.site_xpos[site], f[sel]
            m_site = tau[sel].sum(axis=0) + np.array([
                np.dot(r[:, 1], fs[:, 2]) - np.dot(r[:, 2], fs[:, 1]),
                np.dot(r[:, 2], fs[:, 0]) - np.dot(r[:, 0], fs[:, 2]),
                np.dot(r[:, 0], fs[:, 1]) - np.dot(r[:, 1], fs[:, 0])])
            R_s = data.site_xmat[site].reshape(3, 3)
            out[arm] = np.concatenate([R_s.T @ fs.sum(axis=0), R_s.T @ m_site])
        return out


class PlatformLoad:
    """Ground truth: the total normal force (N) between the object and the platform now (0 when the object
    is clear of it): how much of the object's weight the platform still carries."""

    def __init__(self, scene: MjScene) -> None:
        m = scene.model
        self.model = m
        self.elliptic = m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
        self.obj = int(m.body_geomadr[scene.object_body])
        self.platform = int(m.body_geomadr[scene.platform_body])

    def __call__(self, data: mujoco.MjData) -> float:
        n = data.ncon
        if n == 0:
            return 0.0
        c = data.contact
        g1, g2 = c.geom1[:n], c.geom2[:n]
        rows = np.flatnonzero((((g1 == self.obj) & (g2 == self.platform)) | ((g1 == self.platform) & (g2 == self.obj)))
                              & (c.efc_address[:n] >= 0))
        if rows.size == 0:
            return 0.0
        if self.elliptic:  # the first row of an elliptic contact is its normal force
            return float(data.efc_force[c.efc_address[rows]].sum())
        f = np.zeros(6)
        total = 0.0
        for r in rows:
            mujoco.mj_contactForce(self.model, data, int(r), f)
            total += f[0]
        return float(total)
