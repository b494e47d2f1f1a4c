"""One run of a sweep, in whichever process runs it: build the world, run it (within its wall
time limit), and reduce it to one row of numbers. Nothing here raises: a run that cannot be
built, diverges, times out or fails inside is a row with its status and message."""

from __future__ import annotations

import fnmatch
import math
import time
import traceback

import numpy as np

from swarm_sim.evaluation.metrics import statistic
from swarm_sim.runtime import execute, prepare
from swarm_sim.runtime.loop import Runner
from swarm_sim.scenario import ScenarioError
from swarm_sim.sweeps.expand import RunSpec
from swarm_sim.sweeps.spec import Collect, SeriesReduction

TIMEOUT = "time limit"


def run_one(spec: RunSpec, collect: Collect) -> dict:
    """The row of one run: id, variant, seed, the point's values, status, message, wall time
    (s), and every collected value (NaN where the run has none)."""
    row = {"id": spec.id, "variant": spec.variant, "seed": spec.seed, **spec.point}
    t0 = time.perf_counter()
    try:
        plan = prepare(spec.resolved)
        runner = Runner(plan)
        result = execute(plan, record=False, runner=runner, progress=_limit(runner, spec.time_limit, t0))
        status = result.status
        message = result.summary.get("message", "")
        if status == "interrupted" and message.startswith(TIMEOUT):
            status = "timeout"
        row.update(status=status, message=message)
        row.update(collected(result.summary, result.timeseries, collect))
    except ScenarioError as exc:
        row.update(status="invalid", message=str(exc))
    except Exception as exc:  # a bug: keep the sweep going, say what happened
        row.update(status="error", message=f"{type(exc).__name__}: {exc}",
                   traceback=traceback.format_exc())
    row["wall_s"] = time.perf_counter() - t0
    return row


def _limit(runner: Runner, limit: float | None, t0: float):
    """A progress callback that stops the run once its wall time passes ``limit`` s."""
    if limit is None:
        return None

    def progress(_dt):
        if time.perf_counter() - t0 > limit:
            runner.request_stop(f"{TIMEOUT} of {limit:g} s wall time reached")

    return progress


def collected(summary: dict, ts: dict, collect: Collect) -> dict:
    """The values a sweep collects from one run's summary and time series."""
    out = {}
    if collect.checks:
        for c in summary.get("checks", []):
            out[f"check:{c['name']}"] = _number(c.get("value"))
            passed = c.get("passed")  # None: not evaluated (the run ended before its window)
            out[f"passed:{c['name']}"] = float("nan") if passed is None else float(bool(passed))
    for name, path in collect.metrics.items():
        out[name] = _number(_lookup(summary, path))
    for name, red in collect.series.items():
        out[name] = reduce_series(ts, red)
    return out


def _lookup(tree, path: str):
    node = tree
    for part in path.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return None
    return node


def _number(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


_ACROSS = {"max": np.max, "min": np.min, "mean": np.mean}


def _finite_fraction(t: np.ndarray, x: np.ndarray, after: float, before: float | None) -> float:
    """The fraction of the samples in [after, before] (s) that are finite; NaN if none lie there."""
    inside = (t >= after) & (t <= (math.inf if before is None else before))
    return float(np.isfinite(x[inside]).mean()) if inside.any() else math.nan


def reduce_series(ts: dict, red: SeriesReduction) -> float:
    """One number from the arrays matching ``red.series`` (``*`` for a vehicle id): each series
    (a per-vehicle array's columns count as series) reduced over [after, before] by
    :func:`swarm_sim.evaluation.metrics.statistic` (NaNs ignored; ``final``: the last finite
    sample; ``finite``: the fraction of samples that are not NaN), optionally of |x|, then across
    them all."""
    t = ts.get("t")
    keys = [k for k in ts if k != "t" and fnmatch.fnmatchcase(k, red.series)]
    if t is None:
        return math.nan
    values = []
    for k in keys:
        x = np.asarray(ts[k], float)
        if x.shape[:1] != t.shape:
            continue
        x = np.abs(x) if red.absolute else x
        for column in x.reshape(len(t), -1).T:
            v = (_finite_fraction(t, column, red.after, red.before) if red.reduce == "finite"
                 else statistic(t, column, red.after, red.reduce, red.before))
            if math.isfinite(v):
                values.append(v)
    return float(_ACROSS[red.across](np.array(values))) if values else math.nan
