"""Paper-style figures of one or more run folders (``swarm-sim plot``), from their
``timeseries.npz`` and ``resolved.yaml`` (for the obstacles): top-view and 3-D trajectories with
obstacles and formation slots, formation and tracking errors over time, the actuator commands,
the controller signals, separation and clearance. Several runs overlay (one line style each).
matplotlib, written as PNG and PDF."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

STYLES = ["-", "--", ":", "-."]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


class Run:
    """One run folder's time series, vehicle ids and obstacles."""

    def __init__(self, folder: str | Path):
        from swarm_sim.runtime.series_store import read_series

        self.folder = Path(folder)
        self.ts = read_series(self.folder)  # a run still going (or killed): what it has written
        self.t = self.ts["t"]
        self.ids = [k.split("/")[0] for k in self.ts if k.endswith("/position")]
        self.name = self.folder.name
        self.obstacles = _obstacles(self.folder / "resolved.yaml")

    def series(self, vid: str, key: str):
        return self.ts.get(f"{vid}/{key}")

    def signals(self, vid: str) -> list[str]:
        prefix = f"{vid}/signal/"
        return [k[len(prefix):] for k in self.ts if k.startswith(prefix)]


def _obstacles(resolved: Path) -> list:
    """The run's obstacles (objects with ``mesh()``, ``height_at`` for a seamount), if known."""
    if not resolved.exists():
        return []
    from swarm_sim.obstacles import make_obstacle
    from swarm_sim.scenario import parse_scenario

    data = yaml.safe_load(resolved.read_text())
    try:
        sc = parse_scenario(data, str(resolved))
    except Exception:  # a folder of an older layout: plot without obstacles
        return []
    return [make_obstacle(o, resolved.parent) for o in sc.obstacles]


def _colors(ids: list[str]) -> dict[str, tuple]:
    plt = _plt()
    cmap = plt.get_cmap("tab10")
    return {vid: cmap(i % 10) for i, vid in enumerate(ids)}


def _draw_obstacles_top(ax, obstacles) -> None:
    from scipy.spatial import ConvexHull

    for o in obstacles:
        if hasattr(o, "height_at"):  # terrain: height contours
            m = o.mesh()
            lo, hi = m.bounds[0], m.bounds[1]
            x, y = np.meshgrid(np.linspace(lo[0], hi[0], 120), np.linspace(lo[1], hi[1], 120))
            ax.contour(x, y, o.height_at(x, y), levels=8, colors="0.55", linewidths=0.6)
            continue
        xy = np.asarray(o.mesh().vertices)[:, :2]
        hull = xy[ConvexHull(xy).vertices]
        ax.fill(hull[:, 0], hull[:, 1], color="0.6", alpha=0.6, lw=0)
        c = xy.mean(0)
        ax.annotate(o.name, c, fontsize=7, ha="center", va="center")


def trajectories_top(runs: list[Run]):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.0, 6.0))
    _draw_obstacles_top(ax, runs[0].obstacles)
    for k, run in enumerate(runs):
        colors = _colors(run.ids)
        for vid in run.ids:
            p = run.series(vid, "position")
            label = vid if len(runs) == 1 else f"{vid} ({run.name})"
            ax.plot(p[:, 0], p[:, 1], STYLES[k % 4], color=colors[vid], lw=1.2, label=label)
            ax.plot(p[0, 0], p[0, 1], "o", color=colors[vid], ms=4)
            slot = run.series(vid, "slot")
            if k == 0 and slot is not None and np.isfinite(slot).any():
                ax.plot(slot[:, 0], slot[:, 1], ":", color=colors[vid], lw=0.8, alpha=0.7)
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title("trajectories, top view (o: start; dotted: formation slots)", fontsize=9)
    return fig


def trajectories_3d(runs: list[Run]):
    plt = _plt()
    fig = plt.figure(figsize=(7.0, 6.0))
    ax = fig.add_subplot(projection="3d")
    for k, run in enumerate(runs):
        colors = _colors(run.ids)
        for vid in run.ids:
            p = run.series(vid, "position")
            ax.plot(p[:, 0], p[:, 1], p[:, 2], STYLES[k % 4], color=colors[vid], lw=1.0,
                    label=vid if len(runs) == 1 else f"{vid} ({run.name})")
    for o in runs[0].obstacles:
        v = np.asarray(o.mesh().vertices)
        step = max(1, len(v) // 2000)
        ax.scatter(v[::step, 0], v[::step, 1], v[::step, 2], s=1, color="0.5", alpha=0.3)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z up (m)")
    ax.legend(fontsize=7)
    ax.set_title("trajectories, 3-D", fontsize=9)
    return fig


def errors(runs: list[Run]):
    """Formation errors of the followers and tracking errors of vehicles on their own paths."""
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
    for k, run in enumerate(runs):
        colors = _colors(run.ids)
        for ax, key in zip(axes, ("formation_error", "tracking_error")):
            for vid in run.ids:
                e = run.series(vid, key)
                if e is not None and np.isfinite(e).any():
                    ax.plot(run.t, e, STYLES[k % 4], color=colors[vid], lw=1.0,
                            label=vid if len(runs) == 1 else f"{vid} ({run.name})")
    for ax, label in zip(axes, ("formation error (m)", "tracking error (m)")):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if ax.lines:
            ax.legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel("t (s)")
    return fig


def commands(runs: list[Run]):
    """Each vehicle's actuator setpoints (the model's actuator order), one axis per vehicle."""
    plt = _plt()
    ids = runs[0].ids
    fig, axes = plt.subplots(len(ids), 1, figsize=(7.5, 1.8 * len(ids) + 0.6), sharex=True, squeeze=False)
    for ax, vid in zip(axes[:, 0], ids):
        for k, run in enumerate(runs):
            u = run.series(vid, "ctrl")
            if u is None:
                continue
            for j in range(u.shape[1]):
                ax.plot(run.t, u[:, j], STYLES[k % 4], lw=0.9, label=f"{j}" if k == 0 else None)
        ax.set_ylabel(f"{vid}\nsetpoints", fontsize=8)
        ax.grid(alpha=0.3)
        if ax.lines:
            ax.legend(fontsize=6, ncol=4, title="actuator", title_fontsize=6)
    axes[-1, 0].set_xlabel("t (s)")
    return fig


def signals(runs: list[Run], vid: str, most: int = 12):
    """A vehicle's controller signals, each on its own axis (adaptive gains, observer estimates)."""
    plt = _plt()
    names = runs[0].signals(vid)[:most]
    if not names:
        return None
    cols = 2 if len(names) > 4 else 1
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(7.5 if cols == 1 else 11.0, 1.6 * rows + 0.6),
                             sharex=True, squeeze=False)
    for ax, name in zip(axes.flat, names):
        for k, run in enumerate(runs):
            x = run.series(vid, f"signal/{name}")
            if x is not None:
                ax.plot(run.t, x, STYLES[k % 4], lw=0.9, label=run.name)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(f"{vid}: controller signals", fontsize=9)
    return fig


def separation_clearance(runs: list[Run]):
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.0), sharex=True)
    for k, run in enumerate(runs):
        gaps = run.ts.get("separation")
        if gaps is not None and gaps.shape[1] > 1:
            n = gaps.shape[1]
            masked = np.where(np.eye(n, dtype=bool)[None], np.inf, gaps)
            axes[0].plot(run.t, masked.reshape(len(run.t), -1).min(1), STYLES[k % 4], lw=1.0,
                         label=f"closest pair ({run.name})" if len(runs) > 1 else "closest pair")
        for key in (k2 for k2 in run.ts if k2.startswith("clearance/")):
            axes[1].plot(run.t, np.nanmin(run.ts[key], axis=1), STYLES[k % 4], lw=1.0,
                         label=key.split("/", 1)[1] + (f" ({run.name})" if len(runs) > 1 else ""))
    axes[0].set_ylabel("separation (m)\nsurface to surface")
    axes[1].set_ylabel("clearance (m)\nnearest vehicle")
    for ax in axes:
        ax.axhline(0.0, color="k", lw=0.6)
        ax.grid(alpha=0.3)
        if ax.lines[1:]:
            ax.legend(fontsize=7)
    axes[-1].set_xlabel("t (s)")
    return fig


def figures(runs: list[Run]) -> dict[str, object]:
    """Every figure of these runs, by file stem (None where a run has nothing to show)."""
    out = {"trajectories_top": trajectories_top(runs), "trajectories_3d": trajectories_3d(runs),
           "errors": errors(runs), "commands": commands(runs),
           "separation_clearance": separation_clearance(runs)}
    for vid in runs[0].ids:
        out[f"signals_{vid}"] = signals(runs, vid)
    from swarm_sim.evaluation import mission_figures

    out["mission_coverage"] = mission_figures.coverage_maps(runs[0])
    out["mission_progress"] = mission_figures.progress(runs)
    return {k: v for k, v in out.items() if v is not None}


def write(folders: list[str | Path], out: str | Path, formats=("png", "pdf")) -> list[Path]:
    """Build and write the figures of the run folders into ``out``; returns the files."""
    plt = _plt()
    runs = [Run(f) for f in folders]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for stem, fig in figures(runs).items():
        fig.tight_layout()
        for ext in formats:
            path = out / f"{stem}.{ext}"
            fig.savefig(path, dpi=120)
            files.append(path)
        plt.close(fig)
    return files
