"""Matplotlib helpers the figures share: headless backend, saving, phase spans, case labels."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from capturecli.fileio import atomic_path  # noqa: E402
from capturecli.scenario import Scenario  # noqa: E402
from capturecli.scenario.env import object_state_at_contact_end  # noqa: E402

DPI = 130
PHASE_COLOURS = {"pre-contact": "#eeeeee", "approach": "#e3f0fb", "squeeze": "#fdf1dc", "post-contact": "#e6f5e6"}


def save(fig: plt.Figure, path: Path) -> Path:
    """Write a PNG (atomically) and close the figure."""
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=DPI, bbox_inches="tight", format="png")
    finally:
        plt.close(fig)
    return path


def phase_spans(s: Scenario) -> list[tuple[str, float, float]]:
    """The scenario's phases (name, start s, end s): pre-contact, approach (palms close in), squeeze (force
    ramp and hold), post-contact."""
    ph, c = s.phases, s.controller
    t_sq = ph.precontact_end_s + c.approach_duration_s
    return [("pre-contact", 0.0, ph.precontact_end_s), ("approach", ph.precontact_end_s, t_sq),
            ("squeeze", t_sq, ph.contact_end_s), ("post-contact", ph.contact_end_s, ph.postcontact_end_s)]


def shade_phases(ax: plt.Axes, s: Scenario, label: bool = True) -> None:
    """Shade each phase and draw its boundaries as vertical lines (names along the top if `label`)."""
    lo, hi = ax.get_xlim()
    for name, a, b in phase_spans(s):
        if b <= lo or a >= hi:
            continue
        ax.axvspan(max(a, lo), min(b, hi), color=PHASE_COLOURS[name], zorder=0, lw=0)
        if a > lo:
            ax.axvline(a, color="0.45", lw=0.8, ls=":", zorder=1)
        if label and (min(b, hi) - max(a, lo)) > 0.08 * (hi - lo):
            ax.text((max(a, lo) + min(b, hi)) / 2, 0.98, name, transform=ax.get_xaxis_transform(), ha="center",
                    va="top", fontsize=7, color="0.35")
    ax.set_xlim(lo, hi)


def force_limit_n(s: Scenario) -> float:
    """The largest force-component limit of eq 22 (N)."""
    w = s.postcontact.wrench_limits
    return float(max(abs(v) for v in list(w.min[:3]) + list(w.max[:3])))


def state_limit_m(s: Scenario) -> float:
    """The largest position limit of eq 23 (m, frame P)."""
    return float(max(v for v in s.postcontact.state_limits.x_max[:3] if v is not None))


def case_label(s: Scenario) -> str:
    """How the paper names a case: (force limit, state limit) for the gravity-free V-B cases, else (mass,
    speed at the end of contact)."""
    if not s.postcontact.gravity:
        return f"({force_limit_n(s):g} N, {state_limit_m(s):g} m)"
    v0 = float(np.linalg.norm(object_state_at_contact_end(s)[1][:3]))
    return f"({s.object.mass_kg:g} kg, {v0:g} m/s)"
