"""PNG plots of a sweep: each collected value against each numeric axis, the mean with its 95 %
confidence band per variant; and box plots of each value per variant over all runs."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt, fig, ax, value: str, title: str, path: Path) -> Path:
    """Label, lay out, write and close a figure."""
    ax.set_ylabel(value)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _file(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_")[:80]


def plot_against_axes(statistics: list[dict], axes: list[str], out: Path) -> list[Path]:
    """value against axis (the other axes at each of their values: one line each)."""
    plt = _plt()
    files = []
    numeric = [a for a in axes if all(isinstance(s.get(a), (int, float)) for s in statistics)]
    for axis in numeric:
        for value in dict.fromkeys(s["value"] for s in statistics):
            fig, ax = plt.subplots(figsize=(6.4, 4.0))
            lines: dict[tuple, list[dict]] = {}
            for s in statistics:
                if s["value"] == value:
                    rest = tuple((a, s.get(a)) for a in axes if a != axis)
                    lines.setdefault((s["variant"], rest), []).append(s)
            for (variant, rest), pts in lines.items():
                pts.sort(key=lambda s: s[axis])
                x = np.array([s[axis] for s in pts], float)
                m = np.array([s["mean"] for s in pts], float)
                lo = np.array([s["ci_low"] for s in pts], float)
                hi = np.array([s["ci_high"] for s in pts], float)
                label = variant + "".join(f", {a.split('.')[-1]}={v:g}" if isinstance(v, float)
                                          else f", {a.split('.')[-1]}={v}" for a, v in rest)
                ax.plot(x, m, "o-", label=label)
                ax.fill_between(x, lo, hi, alpha=0.25)
            ax.set_xlabel(axis)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
            files.append(_save(plt, fig, ax, value, f"{value}: mean and 95 % CI over seeds",
                               out / f"{_file(value)}_vs_{_file(axis)}.png"))
    return files


def box_plots(rows: list[dict], values: list[str], variants: list[str], out: Path) -> list[Path]:
    """One figure per value: a box per variant over all its runs' finite values."""
    plt = _plt()
    files = []
    for value in values:
        data = [[r[value] for r in rows if r["variant"] == v and isinstance(r.get(value), (int, float))
                 and np.isfinite(r[value])] for v in variants]
        if not any(data):
            continue
        fig, ax = plt.subplots(figsize=(1.6 + 1.4 * len(variants), 4.0))
        ax.boxplot(data, tick_labels=variants)
        ax.grid(alpha=0.3, axis="y")
        files.append(_save(plt, fig, ax, value, f"{value} per variant (all runs)",
                           out / f"box_{_file(value)}.png"))
    return files
