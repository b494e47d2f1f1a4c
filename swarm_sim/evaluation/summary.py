"""The run's ``summary.json``: status, metrics, events, checks and provenance.

Metrics per follower: formation error final, max, RMS and max after ``evaluate_after``, and the
convergence time to ``tolerance``; tracking error (RMS, final) of vehicles with a path; the
smallest surface gap between vehicles; the smallest clearance to each obstacle (with vehicle and
time); per command channel the effort and chattering (:class:`~swarm_sim.evaluation.metrics.
CommandStats`); messages sent and dropped; sonar pings and mapped cells. Provenance says what
produced the run, so it can be reproduced (``resolved.yaml`` beside it, with the same seed).
"""

from __future__ import annotations

import functools
import hashlib
import platform
import subprocess
from pathlib import Path

import numpy as np

from swarm_sim.evaluation import metrics as M
from swarm_sim.evaluation.checks import CheckContext, evaluate

SUMMARY_SCHEMA_VERSION = 2


def formation_metrics(ts: dict, formation_cfg, followers: list[str]) -> dict:
    t, out = ts["t"], {}
    for vid in followers:
        e = ts[f"{vid}/formation_error"]
        after = formation_cfg.evaluate_after
        out[vid] = {"final": M.statistic(t, e, 0, "final"), "max": M.statistic(t, e, 0, "max"),
                    "after": after, "rms_after": M.statistic(t, e, after, "rms"),
                    "max_after": M.statistic(t, e, after, "max"),
                    "tolerance": formation_cfg.tolerance,
                    "convergence_time": M.convergence_time(t, e, formation_cfg.tolerance)}
        h = np.abs(ts.get(f"{vid}/heading_error", np.full(t.shape, np.nan)))
        if np.isfinite(h).any():
            out[vid].update(heading_rms_after=M.statistic(t, h, after, "rms"),
                            heading_max_after=M.statistic(t, h, after, "max"))
    return out


def signal_metrics(ts: dict, ids: list[str]) -> dict:
    t, out = ts["t"], {}
    for vid in ids:
        prefix = f"{vid}/signal/"
        for key in (k for k in ts if k.startswith(prefix)):
            x = ts[key]
            finite = x[np.isfinite(x)]
            out.setdefault(vid, {})[key[len(prefix):]] = {
                "initial": float(finite[0]) if finite.size else None,
                "final": float(finite[-1]) if finite.size else None,
                "settling_time": M.settling_time(t, x)}
    return out


def clearance_metrics(ts: dict, obstacles: list[str], ids: list[str]) -> dict:
    out = {}
    for name in obstacles:
        d = ts[f"clearance/{name}"]
        if d.size == 0 or not np.isfinite(d).any():
            out[name] = {}
            continue
        k = np.unravel_index(np.nanargmin(d), d.shape)
        out[name] = {"min": float(d[k]), "vehicle": ids[k[1]], "time": float(ts["t"][k[0]])}
    return out


def build_summary(runner, ts: dict, command_stats: dict, status: str, message: str,
                  wall: float) -> dict:
    """The summary of a finished (or stopped) run; status becomes ``checks_failed`` if it ran
    to its end and a check failed."""
    p = runner.plan
    sc = p.scenario
    sim_time = runner.time
    obstacles = [o.name for o in p.obstacles]
    ctx = CheckContext(ts, p.ids, obstacles, p.followers, sc.formation.leader if sc.formation else None)
    checks = [evaluate(k, c, ctx) for k, c in enumerate(sc.checks)]
    if status == "ok" and any(c["passed"] is False for c in checks):
        status = "checks_failed"
    gaps = ts["separation"]
    t = ts["t"]
    sonar = {vid: {"pings": a.sonar.pings,
                   "occupied_cells": len(a.grid.occupied()) if a.grid is not None else None}
             for vid, a in runner.agents.items() if a.sonar is not None}
    return {
        "scenario": sc.name, "source": p.source, "seed": runner.seed, "status": status,
        "controllers": {vid: v.controller.type for vid, v in sc.vehicles.items() if v.controller},
        "message": message, "steps": runner.steps_done, "sim_time": sim_time, "wall_time": wall,
        "real_time_factor": sim_time / wall if wall > 0 else None,
        "metrics": {
            "formation_error": formation_metrics(ts, sc.formation, p.followers) if sc.formation else {},
            "tracking_error": {vid: {"rms": M.statistic(t, ts[f"{vid}/tracking_error"], 0, "rms"),
                                     "final": M.statistic(t, ts[f"{vid}/tracking_error"], 0, "final")}
                               for vid in p.paths},
            "min_separation": {"min": float(np.nanmin(gaps)) if gaps.size else None},
            # every recorded signal: its first and last value and its 2 % settling time (s)
            "signals": signal_metrics(ts, p.ids),
            # samples at which a vehicle's hull touched another's (MuJoCo contacts)
            "hull_contacts": {vid: int(np.count_nonzero(ts[f"{vid}/contacts"] > 0)) for vid in p.ids},
            "obstacle_clearance": clearance_metrics(ts, obstacles, p.ids),
            "commands": command_stats,
            "messages": runner.comms.statistics(runner.time),
            "sonar": sonar,
            "crashes": runner.crashes},
        **({"mission": runner.mission.summary()} if runner.mission is not None else {}),
        **({"faults": runner.faults.summary()} if runner.faults is not None else {}),
        "vehicle_status": {vid: _status(runner, vid) for vid in p.ids},
        "events": [{"t": et, "text": txt} for et, txt in runner.events],
        "checks": checks,
        "provenance": provenance(p.source, runner.seed),
    }


def _status(runner, vid: str) -> str:
    """crashed (it hit the water), lost (a fault took it), else ok."""
    if vid in runner.crashes:
        return "crashed"
    faults = runner.faults
    if faults is not None and any(f.onset is not None and f.cfg.type == "lost"
                                  and f.cfg.vehicle == vid for f in faults.items):
        return "lost"
    return "ok"


def provenance(source: str, seed: int) -> dict:
    """What produced a run: versions, the git commit of swarm-sim if it runs from a checkout, the
    scenario file's SHA-256 and the seed."""
    import mujoco

    import swarm_sim

    return {"summary_schema": SUMMARY_SCHEMA_VERSION, "swarm_sim": swarm_sim.__version__,
            "git_commit": _git_commit(), "mujoco": mujoco.__version__, "numpy": np.__version__,
            "python": platform.python_version(), "scenario_sha256": file_digest(source), "seed": seed}


def file_digest(source: str) -> str | None:
    """SHA-256 of a scenario file (None if the scenario was not a file)."""
    path = Path(source)
    return hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else None


@functools.lru_cache(maxsize=1)
def _git_commit() -> str | None:
    """The commit of the checkout swarm-sim runs from ("-dirty" with changes to tracked files),
    looked up once per process: the code running is what was imported, whatever changes later."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True,
                             timeout=5)
    except (OSError, subprocess.SubprocessError):
        return None
    if out.returncode != 0:
        return None
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                           capture_output=True, text=True, timeout=5).stdout.strip()
    return out.stdout.strip() + ("-dirty" if dirty else "")


def finite(o):
    """NaN and infinities become None, so summary.json is strict JSON."""
    if isinstance(o, dict):
        return {k: finite(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [finite(v) for v in o]
    if isinstance(o, (float, np.floating)) and not np.isfinite(o):
        return None
    return o


def json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(type(o))
