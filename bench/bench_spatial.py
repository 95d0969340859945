"""Library or own code for rotations, blends and the matrix exponential: each function capturecli uses
against its alternative, at the sizes the stages call it with (1 rotation in per-step code, 51 knots, a
2,001-sample trajectory; the planner's edge checks blend tens of samples), medians of repeated timings
in the same run, and the largest difference between the two.

The alternatives are the closed forms the project used before (for what now calls scipy) or the library's
call (for what stays closed-form): spatial.py, interpolation.py and contact/impedance.py say which is used
and why (for the blend and the matrix exponential: their last bits move the simulated capture's figures).
"""

from __future__ import annotations

import argparse
import statistics
import timeit
from collections.abc import Callable
from functools import partial

import numpy as np
import pinocchio as pin
from scipy.interpolate import BPoly
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

from capturecli import interpolation, spatial
from capturecli.contact.impedance import _expm

RNG = np.random.default_rng(0)


def median_us(f: Callable[[], object], number: int, repeat: int) -> float:
    return statistics.median(timeit.repeat(f, number=number, repeat=repeat)) / number * 1e6


# --- the alternatives -----------------------------------------------------------------------------------
def scipy_rpy(rpy: np.ndarray) -> np.ndarray:
    return Rotation.from_euler("ZYX", rpy.reshape(-1, 3)[:, ::-1]).as_matrix().reshape(rpy.shape[:-1] + (3, 3))


def scipy_rpy_inverse(R: np.ndarray) -> np.ndarray:
    return Rotation.from_matrix(R.reshape(-1, 3, 3)).as_euler("ZYX")[:, ::-1].reshape(R.shape[:-2] + (3,))


def scipy_log(R: np.ndarray) -> np.ndarray:
    return Rotation.from_matrix(R.reshape(-1, 3, 3)).as_rotvec().reshape(R.shape[:-2] + (3,))


def closed_form_quat_to_matrix(q: np.ndarray) -> np.ndarray:
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                     2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                     2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1).reshape(q.shape[:-1]
                                                                                                     + (3, 3))


def rodrigues(w: np.ndarray) -> np.ndarray:
    angle = np.linalg.norm(w, axis=-1)
    K = spatial.skew(w)
    safe = np.where(angle < 1e-9, 1.0, angle)
    a = np.where(angle < 1e-9, 1.0 - angle**2 / 6.0, np.sin(angle) / safe)
    b = np.where(angle < 1e-9, 0.5 - angle**2 / 24.0, (1.0 - np.cos(angle)) / safe**2)
    return np.eye(3) + a[..., None, None] * K + b[..., None, None] * (K @ K)


_BPOLY_BLEND = BPoly.from_derivatives([0.0, 1.0], [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])


def bpoly_blend(s: np.ndarray) -> np.ndarray:
    return _BPOLY_BLEND(np.clip(s, 0.0, 1.0))


def pinocchio_rate_maps(rpy: np.ndarray) -> np.ndarray:
    return np.array([pin.rpy.computeRpyJacobian(r, pin.ReferenceFrame.WORLD) for r in rpy.reshape(-1, 3)])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    print(f"{'function':24s} {'n':>5s} {'used':>10s} {'other':>10s}  ratio other/used  max |diff|  (used)")
    for n in (1, 20, 51, 2001):
        rpy = RNG.uniform(-1.5, 1.5, (n, 3))
        R = spatial.rotation_from_rpy(rpy)
        q = spatial.quat_wxyz_from_rotation(R)
        w = RNG.normal(size=(n, 3))
        s = RNG.uniform(0.0, 1.0, n)
        rows = [  # name, the one capturecli uses, the alternative, their argument, which is used
            ("rotation_from_rpy", spatial.rotation_from_rpy, scipy_rpy, rpy, "own"),
            ("rpy_from_rotation", spatial.rpy_from_rotation, scipy_rpy_inverse, R, "own"),
            ("rotation_log", spatial.rotation_log, scipy_log, R, "own"),
            ("euler_rate_matrix", spatial.euler_rate_matrix, pinocchio_rate_maps, rpy, "own"),
            ("rotation_from_quat_wxyz", spatial.rotation_from_quat_wxyz, closed_form_quat_to_matrix, q, "scipy"),
            ("rotation_exp", spatial.rotation_exp, rodrigues, w, "scipy"),
            ("quintic_blend", interpolation.quintic_blend, bpoly_blend, s, "own"),
        ]
        number = 2000 if n < 100 else 200
        for name, used, other, arg, which in rows:
            tu = median_us(partial(used, arg), number, args.repeat)
            to = median_us(partial(other, arg), number, args.repeat)
            diff = float(np.abs(np.asarray(used(arg)) - np.asarray(other(arg))).max())
            print(f"{name:24s} {n:5d} {tu:8.1f}us {to:8.1f}us  {to / tu:6.2f}           {diff:.1e}    ({which})")
    A = np.array([[0.0, 1.0, 0.0], [-2000.0 / 2.0, -20.0 / 2.0, 0.5], [0.0, 0.0, 0.0]]) * 0.01
    tu, to = median_us(partial(_expm, A), 2000, args.repeat), median_us(partial(expm, A), 2000, args.repeat)
    print(f"{'expm (impedance, setup)':24s} {1:5d} {tu:8.1f}us {to:8.1f}us  {to / tu:6.2f}           "
          f"{np.abs(expm(A) - _expm(A)).max():.1e}    (own)")


if __name__ == "__main__":
    main()
