"""How each palm holds its face at every physics step while the arms carry a fast box (issue 11's open case).
Run on demand (about 20 s):

    .venv/bin/python bench/study_palm_vibration.py [--scenario scenarios/paper_fig8_f20_s1_e2e.yaml]
        [--default-contacts] [--from 10.5] [--to 11.5] [--plot vibration.png]

It runs optimise-postcontact and plan-precontact by the CLI, then simulate-contact's loop in this process with
a probe on MuJoCo's step (mujoco.mj_step wrapped for the run: the loop calls it by name), which records after
every step, per palm, the palm-plate/object contacts, their deepest penetration and their summed normal force.
It prints per 0.1 s window the share of steps in which a palm has no contact, the mean and spread of its
force and penetration, and the box's slip in the master palm; --plot draws force and penetration against time.

--default-contacts runs the scenario without its simulation.object_contact (the project's time-constant contacts).

Measured on paper_fig8_f20_s1_e2e (2026-12-22), 10.5-11.5 s. With --default-contacts each palm is out of contact
in 6-16 % of the steps, single steps about every 7 ms, alternating between the palms, while its penetration swings
between 0 and 8-16 um (mean 3-5 um): the palms rock against the faces at 130-160 Hz, and the box creeps 4.3 mm
along them over the capture. As shipped (direct-form contacts): out of contact in 1-7 % of the steps until 10.9 s
and 0-2 % from 11.2 s, the normal force's spread (std) 5-11 N; tracking error 1.9 mm at 11.5 s (4.7 mm with the
default contacts). docs/contact.md lists what
else was tried.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory  # noqa: E402
from capturecli.artifacts.precontact_plan import read_precontact_plan  # noqa: E402
from capturecli.contact.simulate import simulate_capture  # noqa: E402
from capturecli.robot.mjcf import ARMS  # noqa: E402
from capturecli.scenario import load_scenario  # noqa: E402


class ContactProbe:
    """After each physics step in [t0, t1): per palm, (contacts, deepest penetration m, normal force N)."""

    def __init__(self, t0_s: float, t1_s: float) -> None:
        self.t0_s, self.t1_s = t0_s, t1_s
        self.rows: list[list[float]] = []
        self._geoms: tuple[list[int], int] | None = None

    def record(self, m: mujoco.MjModel, d: mujoco.MjData) -> None:
        if not self.t0_s <= d.time < self.t1_s:
            return
        if self._geoms is None:
            gid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n)  # noqa: E731
            self._geoms = ([gid(f"{a}_palm_plate") for a in ARMS], gid("object"))
        plates, obj = self._geoms
        row = [d.time]
        for plate in plates:
            n, depth, force = 0, 0.0, 0.0
            for i in range(d.ncon):
                c = d.contact[i]
                if {int(c.geom1), int(c.geom2)} == {plate, obj}:
                    n += 1
                    depth = max(depth, -float(c.dist))
                    if c.efc_address >= 0:
                        force += float(d.efc_force[c.efc_address])
            row += [n, depth, force]
        self.rows.append(row)


def _artifacts(scenario: Path, out: Path) -> tuple[Path, Path]:
    pre, post = out / "pre.mcap", out / "post.mcap"
    for cmd in (["optimise-postcontact", str(scenario), "-o", str(post), "-q"],
                ["plan-precontact", str(scenario), "-o", str(pre), "-q"]):
        r = subprocess.run([sys.executable, "-m", "capturecli", *cmd], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"{cmd[0]} failed (exit {r.returncode}): {r.stderr.strip()[-400:]}")
    return pre, post


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "paper_fig8_f20_s1_e2e.yaml")
    p.add_argument("--from", dest="t0", type=float, default=10.5)
    p.add_argument("--to", dest="t1", type=float, default=11.5)
    p.add_argument("--plot", type=Path, default=None)
    p.add_argument("--default-contacts", action="store_true",
                   help="without the scenario's simulation.object_contact (the default time-constant contacts)")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scenario = a.scenario
        if a.default_contacts:
            scenario = Path(tmp) / a.scenario.name
            lines = a.scenario.read_text().splitlines(keepends=True)  # the section stays, with a default in it
            scenario.write_text("".join("  timestep_s: 0.001\n" if ln.lstrip().startswith("object_contact:") else ln
                                        for ln in lines))
        run(scenario, a)


def run(scenario: Path, a: argparse.Namespace) -> None:
    """Simulate `scenario` with the probe on and print (and plot) what it recorded."""
    s = load_scenario(scenario)
    probe = ContactProbe(a.t0, a.t1)
    step = mujoco.mj_step

    def probed_step(m: mujoco.MjModel, d: mujoco.MjData, *rest: int) -> None:
        step(m, d, *rest)
        probe.record(m, d)

    with tempfile.TemporaryDirectory() as tmp:
        pre, post = _artifacts(scenario, Path(tmp))
        plan, traj = read_precontact_plan(pre, s), read_postcontact_trajectory(post, s)
        mujoco.mj_step = probed_step
        try:
            log = simulate_capture(s, plan, traj)
        finally:
            mujoco.mj_step = step
    r = np.array(probe.rows)
    t = r[:, 0]
    print(f"{scenario.name}: {len(t)} physics steps from {a.t0} s to {a.t1} s")
    head = " | ".join(f"{arm}: no contact, force mean/std (N), depth mean/min/max (um)" for arm in ARMS)
    print(f"window (s) | {head}")
    for lo in np.arange(a.t0, a.t1 - 1e-9, 0.1):
        sel = (t >= lo) & (t < lo + 0.1)
        cells = []
        for k, _ in enumerate(ARMS):
            n, depth, force = r[sel, 1 + 3 * k], r[sel, 2 + 3 * k] * 1e6, r[sel, 3 + 3 * k]
            cells.append(f"{np.mean(n == 0):5.1%}, {force.mean():5.1f}/{force.std():4.1f}, "
                         f"{depth.mean():4.1f}/{depth.min():4.1f}/{depth.max():4.1f}")
        print(f"{lo:5.2f}-{lo + 0.1:5.2f} | " + " | ".join(cells))
    k = np.searchsorted(log.t_s, a.t1)
    err_mm = np.linalg.norm(log.box_position_m[k] - log.box_position_desired_m[k]) * 1e3
    print(f"box tracking error at {a.t1} s: {err_mm:.2f} mm")
    if a.plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(2, 1, sharex=True, figsize=(9, 5))
        for k, arm in enumerate(ARMS):
            ax[0].plot(t, r[:, 3 + 3 * k], lw=0.6, label=arm)
            ax[1].plot(t, r[:, 2 + 3 * k] * 1e6, lw=0.6, label=arm)
        ax[0].set_ylabel("normal force (N)")
        ax[1].set_ylabel("penetration (um)")
        ax[1].set_xlabel("t (s)")
        ax[0].legend()
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
