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


def _mark_on_floor(ax: plt.Axes, df: pd.DataFrame, x: str, **style: float) -> None:
    """The infeasible and failed cases along the panel's floor, at their x (cases with no value to plot)."""
    floor = ax.get_ylim()[0]
    for status in ("infeasible", "failed"):
        sub = df[df.status == status]
        if len(sub):
            m, c = STATUS_STYLE[status]
            ax.plot(sub[x], [floor] * len(sub), m, c=c, label=status, **style)


def _save_png(fig: plt.Figure, path: Path) -> Path:
    """Write the figure atomically as PNG and close it."""
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png")
    finally:
        plt.close(fig)
    return path


def plot_panels(df: pd.DataFrame, x: str, metrics: list[str], path: Path, title: str) -> Path:
    """One panel per metric (a column, or a metric name matched as `{stage}.{name}`) against input x, the cases
    marked by status (ok: green dots joined; infeasible: red crosses; failed: black squares, with the value
    where the stage reported one)."""
    columns = [next((c for c in df.columns if c == m or c.split(".", 1)[-1] == m), m) for m in metrics]
    fig, axes = plt.subplots(len(columns), 1, figsize=(7.5, 2.4 * len(columns) + 0.8), dpi=120, sharex=True,
                             squeeze=False)
    d = df.sort_values(x)
    for ax, col in zip(axes[:, 0], columns, strict=True):
        if col in d.columns:
            y = pd.to_numeric(d[col], errors="coerce")
            ok = d.status == "ok"
            ax.plot(d[x][ok], y[ok], "o-", c="tab:green", label="ok")
            for status in ("infeasible", "failed"):
                sel = (d.status == status) & y.notna()
                if sel.any():
                    m, c = STATUS_STYLE[status]
                    ax.plot(d[x][sel], y[sel], m, c=c, ms=8, label=status)
        ax.set_ylabel(col.split(".", 1)[-1], fontsize=8)
        ax.grid(alpha=0.3)
        if y.notna().any() and set(y.dropna().unique()) <= {0.0, 1.0}:  # a yes/no metric (success)
            ax.set_ylim(-0.15, 1.15)
    for ax in axes[:, 0]:  # cases with no value (a stage before failed): marked along each panel's floor
        _mark_on_floor(ax, d, x, ms=8, alpha=0.6)
    xs = pd.to_numeric(d[x], errors="coerce")
    if xs.min() > 0 and xs.max() > 20 * xs.min():  # decades of the input: a log axis
        axes[-1, 0].set_xscale("log")
    axes[-1, 0].set_xlabel(x)
    axes[0, 0].set_title(title)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    by_label = dict(zip(labels, handles, strict=True))
    axes[0, 0].legend(by_label.values(), by_label.keys(), fontsize=8, loc="best")
    return _save_png(fig, path)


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
        _mark_on_floor(ax, df, x, ms=9)
        ax.set_xlabel(x)
    else:
        counts = df.status.value_counts()
        ax.bar(counts.index, counts.values, color=[STATUS_STYLE.get(s, ("o", "grey"))[1] for s in counts.index])
        ax.set_ylabel("cases")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, frameon=False)
    return _save_png(fig, path)
