"""Where the palms take the object: contact points, normals and palm placements (frame O and world W).

A palm placement puts the palm site (`{arm}_palm`: face centre, z = outward palm normal) on the object's
contact point, its z axis along the face's INWARD normal (the direction the palm pushes), at a gap
`standoff_m` from the face. The rotation about the normal is free for a round palm; `roll_rad` fixes it:
at roll 0 the palm's x axis is the object's z axis projected on the face (its x axis for the +-z faces).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from capturecli.scenario.models import face_outward_normal
from capturecli.spatial import Array

if TYPE_CHECKING:
    from capturecli.scenario.models import Scenario


class ContactFrame(NamedTuple):
    """A palm's contact on the box, in frame O."""

    point_m: Array  # (3,) contact point in O
    normal_in: Array  # (3,) unit inward normal in O: the direction the palm pushes the object


def contact_frame(s: Scenario, arm: str) -> ContactFrame:
    """The contact point (face centre unless the scenario gives one) and inward normal of `arm`'s palm, in O."""
    palm = s.contact.palm(arm)
    n_out = face_outward_normal(palm.face)
    if palm.point_m is not None:
        point = np.asarray(palm.point_m, dtype=float)
    else:
        point = n_out * np.asarray(s.object.size_m) / 2.0
    return ContactFrame(point, -n_out)


def palm_rotation_in_object(normal_in: Array, roll_rad: float) -> Array:
    """R_O_palm: palm z along the inward normal, palm x the reference axis turned by roll_rad about z."""
    z = np.asarray(normal_in, dtype=float)
    ref = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x0 = ref - z * np.dot(ref, z)
    x0 /= np.linalg.norm(x0)
    z_cross = pin.skew(z)  # (pinocchio's, not np.cross: a posture search calls this thousands of times)
    x = np.cos(roll_rad) * x0 + np.sin(roll_rad) * (z_cross @ x0)
    return np.column_stack([x, z_cross @ x, z])


def palm_in_object(s: Scenario, arm: str, standoff_m: float, roll_rad: float = 0.0) -> pin.SE3:
    """T_O_palm: the palm placement relative to the object, `standoff_m` out from the contact point."""
    c = contact_frame(s, arm)
    return pin.SE3(palm_rotation_in_object(c.normal_in, roll_rad), c.point_m - standoff_m * c.normal_in)


def palm_in_world(s: Scenario, arm: str, T_world_object: pin.SE3, standoff_m: float, roll_rad: float = 0.0
                  ) -> pin.SE3:
    """T_W_palm = T_W_O T_O_palm for an object at T_world_object."""
    return T_world_object * palm_in_object(s, arm, standoff_m, roll_rad)
