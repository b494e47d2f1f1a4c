"""A scenario file's smoke check: it validates (everything ``swarm-sim run`` checks, the world
compiled), its checks' windows lie inside its duration, it runs N seconds without diverging or
failing, and a second run of the same seed gives the same time series bit for bit."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

DURATION = 2.0  # simulated seconds a scenario runs (s)
_OK_STATUSES = ("ok", "checks_failed")  # checks judged on N seconds of a longer run say nothing


def window_problems(checks, duration: float) -> list[str]:
    """``checks.K (name): ...`` for every check whose window is not inside [0, duration] s: it
    starts at or after the end (never evaluated) or ends after it (judged on less than it says)."""
    from swarm_sim.evaluation.checks import check_name, unreachable

    late = [f"checks.{k} ({check_name(c)}): its window ends at {c.before:g} s, after the run's end "
            f"at {duration:g} s" for k, c in enumerate(checks)
            if c.before is not None and c.before > duration + 1e-9]
    return unreachable(checks, duration) + late


def implausible(series: dict) -> list[str]:
    """Vehicles whose sampled speed or body rate passed the bounds no vehicle of this field
    reaches (:data:`swarm_sim.smoke.model_checks.MAX_SPEED`, ``MAX_RATE``): physics feeding
    energy in, which stays finite and is not a divergence to the run."""
    from swarm_sim.smoke.model_checks import MAX_RATE, MAX_SPEED

    t, out = np.asarray(series["t"]), []
    for key in series:
        for suffix, bound, unit, what in (("/vel_world", MAX_SPEED, "m/s", "speed"),
                                          ("/omega_body", MAX_RATE, "rad/s", "body rate")):
            if not key.endswith(suffix):
                continue
            x = np.asarray(series[key], float)
            size = np.linalg.norm(x, axis=1) if what == "speed" else np.abs(x).max(axis=1)
            over = np.flatnonzero(~(size <= bound))
            if over.size:
                out.append(f"{key[:-len(suffix)]}: its {what} reached {np.nanmax(size):.3g} {unit} "
                           f"(bound {bound:g}), first at t = {t[over[0]]:g} s")
    return out


def first_difference(a: dict, b: dict) -> str | None:
    """Where two runs' time series first differ (a series and a sample time), or None if they are
    equal bit for bit (NaN equal to NaN)."""
    if set(a) != set(b):
        return f"the series differ: {sorted(set(a) ^ set(b))[:3]}"
    t = np.asarray(a["t"])
    for key in a:
        x, y = np.asarray(a[key]), np.asarray(b[key])
        if x.shape != y.shape:
            return f"{key}: shapes {x.shape} and {y.shape}"
        same = (x == y) | ((x != x) & (y != y)) if x.dtype.kind in "fc" else (x == y)
        if not np.all(same):
            row = int(np.argmax(~same.reshape(len(x), -1).all(axis=1))) if x.ndim else 0
            when = f" at t = {t[row]:g} s" if x.ndim and row < len(t) else ""
            return f"{key} differs{when}"
    return None


def run_for(path: str | Path, duration: float, seed: int | None = None):
    """The :class:`RunResult` of the scenario run for ``duration`` s in memory (no run folder),
    and the Python warnings it raised about numbers (category: message). An interrupt during
    the run (which the runner ends as status ``interrupted``) is raised again: the user stopped
    the smoke checks, the scenario did not fail."""
    from swarm_sim.runtime import execute, prepare
    from swarm_sim.smoke.model_checks import numerical_warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = execute(prepare(path, seed=seed, duration=duration), None, record=False)
    if result.status == "interrupted":
        raise KeyboardInterrupt(result.summary["message"])
    said = numerical_warnings(caught)
    return result, said


def check_scenario(path: str | Path, duration: float = DURATION, rerun: bool = True) -> tuple[bool, str]:
    """(passed, what was seen) for one scenario file run ``duration`` s (at most its own)."""
    from swarm_sim.runtime import prepare, validate
    from swarm_sim.scenario import ScenarioError

    try:
        full = validate(prepare(path))
    except ScenarioError as exc:
        return False, f"invalid: {exc}"
    problems = window_problems(full.scenario.checks, full.duration)
    if problems:
        return False, f"{path}: " + "; ".join(problems)
    seconds = min(duration, full.duration)
    first, said = run_for(path, seconds)
    s = first.summary
    if first.status not in _OK_STATUSES:
        return False, f"{first.status} after {s['sim_time']:.3g} s of {seconds:g}: {s['message']}"
    if said:
        return False, f"warnings while running: {'; '.join(said[:3])}"
    wild = implausible(first.timeseries)
    if wild:
        return False, "; ".join(wild)
    rtf = s["real_time_factor"]
    what = f"valid; ran {s['sim_time']:g} s of {full.duration:g} ({f'{rtf:.1f}' if rtf else '-'}x real time)"
    if not rerun:
        return True, what
    second, _ = run_for(path, seconds)
    diff = first_difference(first.timeseries, second.timeseries)
    if diff:
        return False, f"a second run of seed {s['seed']} is not the same: {diff}"
    return True, f"{what}, the same bit for bit when run again"
