"""Pass criteria of a scenario (``checks:``): a statistic of a metric's time series per vehicle,
compared with bounds.

A check whose window the run never reached (it ended, or was stopped, before ``after``) is not
evaluated: its entry says so (``evaluated: false``, ``passed: null``) and it counts neither as
passed nor as failed. :func:`unreachable` names the checks a scenario's duration leaves out.

Each check metric is a function registered by name (``@check_metric("speed")``) that returns the
vehicle's series from the run's time series; the scenario schema lists the same names. A check
passes when every selected vehicle's statistic exists and is inside its bounds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from swarm_sim.evaluation.metrics import statistic


@dataclass
class CheckContext:
    """What a check metric reads: the time series, the vehicle ids in order, the obstacles'
    names and the formation's followers and leader."""

    ts: dict
    ids: list[str]
    obstacles: list[str]
    followers: list[str]
    leader: str | None


CHECK_METRICS: dict[str, Callable] = {}


def check_metric(name: str):
    """Decorator: ``fn(ctx, vehicle_id, check) -> (series, problem or None)``."""

    def deco(fn):
        CHECK_METRICS[name] = fn
        return fn

    return deco


@check_metric("formation_error")
def _formation(ctx, vid, c):
    return ctx.ts[f"{vid}/formation_error"], None


@check_metric("heading_error")
def _heading(ctx, vid, c):
    """rad, the vehicle's yaw less its slot's heading (formations in the world frame)."""
    return ctx.ts[f"{vid}/heading_error"], None


@check_metric("hull_contacts")
def _contacts(ctx, vid, c):
    """MuJoCo contacts of the vehicle's geoms with another vehicle's at each sample."""
    return ctx.ts[f"{vid}/contacts"], None


@check_metric("tracking_error")
def _tracking(ctx, vid, c):
    return ctx.ts[f"{vid}/tracking_error"], None


@check_metric("separation")
def _separation(ctx, vid, c):
    i = ctx.ids.index(vid)
    return np.nanmin(ctx.ts["separation"][:, i, :], axis=1), None


@check_metric("obstacle_clearance")
def _clearance(ctx, vid, c):
    i = ctx.ids.index(vid)
    names = [c.obstacle] if c.obstacle else ctx.obstacles
    if not names:
        return np.full(ctx.ts["t"].shape, np.inf), None
    return np.min([ctx.ts[f"clearance/{n}"][:, i] for n in names], axis=0), None


@check_metric("speed")
def _speed(ctx, vid, c):
    return np.linalg.norm(ctx.ts[f"{vid}/vel_world"], axis=1), None


@check_metric("depth")
def _depth(ctx, vid, c):
    return -ctx.ts[f"{vid}/position"][:, 2], None


@check_metric("altitude")
def _altitude(ctx, vid, c):
    return ctx.ts[f"{vid}/position"][:, 2], None


@check_metric("crashed")
def _crashed(ctx, vid, c):
    """1 from the sample at which the vehicle has ditched (an aerial vehicle in the water), else 0."""
    return ctx.ts[f"{vid}/crashed"], None


@check_metric("signal")
def _signal(ctx, vid, c):
    key = f"{vid}/signal/{c.signal}"
    if key in ctx.ts:
        return ctx.ts[key], None
    have = sorted(s.split("/")[-1] for s in ctx.ts if s.startswith(f"{vid}/signal/"))
    return np.full(ctx.ts["t"].shape, np.nan), (f"{vid} recorded no signal {c.signal!r} "
                                                f"(it has: {', '.join(have) or 'none'})")


@check_metric("mission")
def _mission(ctx, vid, c):
    """A series of the mission as a whole (``mission/<signal>``: targets_found,
    targets_found_fraction, false_contacts, coverage_surface, coverage_seabed, ...)."""
    key = f"mission/{c.signal}"
    if key in ctx.ts:
        return ctx.ts[key], None
    have = sorted(k[len("mission/"):] for k in ctx.ts if k.startswith("mission/") and "/map/" not in k)
    problem = f"the mission has no series {c.signal!r} (it has: {', '.join(have)})"
    return np.full(ctx.ts["t"].shape, np.nan), problem


def _vehicles(ctx, c) -> list[str]:
    if c.metric == "mission":
        return ["mission"]
    if c.vehicles == "all":
        return ctx.followers if c.metric in ("formation_error", "heading_error") else ctx.ids
    if c.vehicles == "followers":
        return ctx.followers
    if c.vehicles == "leader":
        return [ctx.leader] if ctx.leader else []
    return list(c.vehicles)


def check_name(c) -> str:
    """The check's own name, or one made of its statistic, metric, window and bounds."""
    window = f"after {c.after:g} s" + (f" before {c.before:g} s" if c.before else "")
    bounds = (f" < {c.below:g}" if c.below is not None else "") + \
        (f" > {c.above:g}" if c.above is not None else "")
    what = c.signal if c.metric == "signal" else c.metric
    return c.name or f"{c.statistic} {'|' + what + '|' if c.absolute else what} {window}{bounds}"


def unreachable(checks, duration: float) -> list[str]:
    """``checks.K (name): ...`` for every check whose window starts at or after ``duration`` (s)."""
    return [f"checks.{k} ({check_name(c)}): its window starts at {c.after:g} s, not before the run's "
            f"end at {duration:g} s; it will not be evaluated"
            for k, c in enumerate(checks) if c.after >= duration - 1e-9 and c.after > 0]


def evaluate(k: int, c, ctx: CheckContext) -> dict:
    """The result of check number k (a :class:`CheckConfig`) as a summary entry."""
    t = ctx.ts["t"]
    head = {"name": check_name(c), "metric": c.metric, "statistic": c.statistic, "after": c.after,
            "before": c.before, "below": c.below, "above": c.above}
    end = float(t[-1]) if t.size else None
    if end is None or (c.after > 0 and end < c.after - 1e-9):
        ended = "no sample was taken" if end is None else f"the run ended at {end:g} s"
        return {**head, "values": {}, "value": None, "worst_vehicle": None, "passed": None,
                "evaluated": False, "reason": f"not evaluated: {ended}, before its window "
                                              f"(after {c.after:g} s)"}
    per, problems = {}, []
    for vid in _vehicles(ctx, c):
        x, problem = CHECK_METRICS[c.metric](ctx, vid, c)
        if problem:
            problems.append(f"checks.{k}.signal: {problem}")
        if c.absolute:
            x = np.abs(x)
        per[vid] = statistic(t, x, c.after, c.statistic, c.before)
    passed = bool(per) and all(np.isfinite(v) and (c.below is None or v < c.below)
                               and (c.above is None or v > c.above) for v in per.values())
    worst = None
    if per:
        worst = max(per, key=per.get) if c.below is not None else min(per, key=per.get)
    return {**head, "values": per, "value": per.get(worst) if worst else None, "worst_vehicle": worst,
            "passed": passed, "evaluated": True, **({"problems": problems} if problems else {})}


def tally(checks: list[dict]) -> str:
    """``passed/evaluated`` of a summary's checks, with how many were not evaluated."""
    done = [c for c in checks if c.get("evaluated", True)]
    skipped = len(checks) - len(done)
    return f"{sum(bool(c['passed']) for c in done)}/{len(done)}" + \
        (f" ({skipped} not evaluated)" if skipped else "")
