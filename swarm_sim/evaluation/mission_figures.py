"""Figures of a search mission's run (``swarm-sim plot``): per domain the coverage map (when each
cell was first seen) with the tracks, the targets (found or not) and the contacts; and the
mission's progress (coverage and targets found over time). From ``timeseries.npz`` (the
``mission/...`` keys) and ``summary.json`` (targets and contacts)."""

from __future__ import annotations

import json

import numpy as np

from swarm_sim.evaluation.figures import STYLES, Run, _colors, _draw_obstacles_top, _plt


def _mission(run: Run) -> dict | None:
    path = run.folder / "summary.json"
    if not path.exists() or not any(k.startswith("mission/map/") for k in run.ts):
        return None
    return json.loads(path.read_text()).get("mission")


def coverage_maps(run: Run):
    """One panel per domain: first-seen time of each cell, tracks, targets and contacts."""
    m = _mission(run)
    if m is None:
        return None
    plt = _plt()
    domains = [d for d in ("surface", "seabed") if f"mission/map/{d}" in run.ts]
    fig, axes = plt.subplots(1, len(domains), figsize=(6.2 * len(domains), 5.6), squeeze=False)
    (x0, y0), (x1, y1) = m["area"]
    colors = _colors(run.ids)
    for ax, dom in zip(axes[0], domains):
        first = run.ts[f"mission/map/{dom}"]
        ny, nx = first.shape
        ext = [x0, x0 + nx * m["cell"], y0, y0 + ny * m["cell"]]
        img = ax.imshow(np.ma.masked_invalid(first), origin="lower", extent=ext, cmap="viridis",
                        interpolation="nearest")
        ax.set_facecolor("0.35")
        fig.colorbar(img, ax=ax, shrink=0.8, label="first seen (s)")
        _draw_obstacles_top(ax, run.obstacles)
        for vid in run.ids:
            p = run.series(vid, "position")
            ax.plot(p[:, 0], p[:, 1], color=colors[vid], lw=0.6, alpha=0.8)
        for tg in (t for t in m["targets"] if t["kind"] == dom):
            found = tg["found"] is not None
            ax.plot(*tg["position"][:2], "o", ms=9, mfc="none", mew=2, color="lime" if found else "red")
            ax.annotate(f"{tg['name']}" + (f"\n{tg['found']['time']:.0f} s" if found else "\nmissed"),
                        tg["position"][:2], fontsize=7, color="white", xytext=(6, 4),
                        textcoords="offset points")
        for c in (c for c in m["contacts"] if c["domain"] == dom):
            ax.plot(*c["position"][:2], "x", ms=5, color="white" if c["target"] else "red")
        cov = m["coverage"][dom]
        ax.set_title(f"{dom}: {100 * cov:.1f} % covered (o target: green found, red missed; "
                     "x contact: red false)", fontsize=8)
        ax.set_xlim(ext[0] - 150, ext[1] + 150)
        ax.set_ylim(ext[2] - 150, ext[3] + 150)
        ax.set_aspect("equal")
        ax.set_xlabel("x east (m)")
        ax.set_ylabel("y north (m)")
    return fig


def progress(runs: list[Run]):
    """Coverage per domain and the fraction of targets found at the hub, over time."""
    runs = [r for r in runs if _mission(r) is not None]
    if not runs:
        return None
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.0, 3.8))
    for k, run in enumerate(runs):
        suffix = "" if len(runs) == 1 else f" ({run.name})"
        for key, color in (("coverage_surface", "tab:blue"), ("coverage_seabed", "tab:brown"),
                           ("targets_found_fraction", "tab:green")):
            x = run.ts.get(f"mission/{key}")
            if x is not None and np.isfinite(x).any():
                ax.plot(run.t, x, STYLES[k % 4], color=color, lw=1.3, label=key.replace("_", " ") + suffix,
                        drawstyle="steps-post" if key.startswith("targets") else "default")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("fraction")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("mission progress: area covered, targets reported to the hub", fontsize=9)
    return fig
