"""A picture of a sweep's results: a feasibility map over the first two varied inputs (coloured by
status, ok cases shaded by a metric), or metrics against the input for one-parameter sweeps."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from capturecli.fileio import atomic_path  # noqa: E402

STATUS_STYLE = {"ok": ("o", "tab:green"), "infeasible": ("x", "tab:red"), "failed": ("s", "black")}


def _numeric(df: pd.DataFrame, names: list[str]) -> list[str]:
    return [n for n in names if n in df.columns and pd.api.types.is_numeric_dtype(df[n])]


def plot_results(df: pd.DataFrame, input_names: list[str], metric: str | None, path: Path, title: str) -> Path:
    """Write a PNG of the results table; `metric` (a column) shades the ok cases."""
    axes_in = _numeric(df, input_names)
    fig, ax = plt.subplots(figsize=(7.5, 5.5), dpi=120)
    if len(axes_in) >= 2:
        x, y = axes_in[:2]
        ok = df[df.status == "ok"]
        if metric and metric in df.columns and len(ok):
            sc = ax.scatter(ok[x], ok[y], c=ok[metric], cmap="viridis", s=70, marker="o", label="ok")
            fig.colorbar(sc, ax=ax, label=metric)
        else:
            ax.scatter(ok[x], ok[y], c="tab:green", s=70, marker="o", label="ok")
        for status in ("infeasible", "failed"):
            sub = df[df.status == status]
            if len(sub):
                m, c = STATUS_STYLE[status]
                ax.scatter(sub[x], sub[y], marker=m, c=c, s=70, label=status)
        ax.set_xlabel(x)
        ax.set_ylabel(y)
    elif len(axes_in) == 1:
        x = axes_in[0]
        if metric and metric in df.columns:
            ok = df[df.status == "ok"].sort_values(x)
            ax.plot(ok[x], ok[metric], "o-", c="tab:green", label=f"{metric} (ok)")
            ax.set_ylabel(metric)
        for status in ("infeasible", "failed"):
            sub = df[df.status == status]
            if len(sub):
                m, c = STATUS_STYLE[status]
                ax.plot(sub[x], [ax.get_ylim()[0]] * len(sub), m, c=c, ms=9, label=status)
        ax.set_xlabel(x)
    else:
        counts = df.status.value_counts()
        ax.bar(counts.index, counts.values, color=[STATUS_STYLE.get(s, ("o", "grey"))[1] for s in counts.index])
        ax.set_ylabel("cases")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, frameon=False)
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png")
    finally:
        plt.close(fig)
    return path
