"""The picture of a robustness study: success against each drawn value (one panel per value)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

BINS = 6


def plot_robustness(df: pd.DataFrame, names: list[str], path: Path, title: str) -> Path:
    """Each panel: every trial as a dot at its drawn value (success up, failure down, jittered) and the success
    rate in equal-width bins of that value (line)."""
    names = [n for n in names if n in df.columns and df[n].nunique() > 1] or ["trial"]
    cols = min(3, len(names))
    rows = int(np.ceil(len(names) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), dpi=110, squeeze=False)
    ok = df["success"].fillna(False).astype(bool).to_numpy() if "success" in df else np.zeros(len(df), bool)
    jitter = np.random.default_rng(0).uniform(-0.06, 0.06, len(df))
    for ax, name in zip(axes.flat, names, strict=False):
        x = df[name].to_numpy(dtype=float)
        ax.scatter(x[ok], 1.0 + jitter[ok], s=10, c="tab:green", alpha=0.6, label="success")
        ax.scatter(x[~ok], 0.0 + jitter[~ok], s=14, c="tab:red", marker="x", label="failure")
        edges = np.linspace(np.nanmin(x), np.nanmax(x), BINS + 1)
        idx = np.clip(np.digitize(x, edges) - 1, 0, BINS - 1)
        centres = 0.5 * (edges[:-1] + edges[1:])
        rate = np.array([ok[idx == b].mean() if np.any(idx == b) else np.nan for b in range(BINS)])
        ax.plot(centres, rate, "k-o", ms=3, lw=1.2, label="success rate")
        ax.set_xlabel(name)
        ax.set_ylim(-0.15, 1.15)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    axes.flat[0].set_ylabel("success")
    axes.flat[0].legend(loc="lower left", fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
