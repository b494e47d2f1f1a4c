"""Run metrics as plain functions of sampled time series (numpy; no MuJoCo).

formation error: distance (m) of a follower to its slot; convergence time: the first time after
which the error stays within a tolerance; RMS and max after a time; separation: surface gap
between vehicles (centre distance minus both radii, m); obstacle clearance: distance from a
vehicle's surface to an obstacle's surface (m); control effort: mean square of each command
channel; chattering index: total variation of a command per second of run
(sum |u_k+1 - u_k| / T, in the command's unit per second).
"""

from __future__ import annotations

import numpy as np
from numba import njit


def convergence_time(t: np.ndarray, err: np.ndarray, tol: float) -> float | None:
    """First time (s) after which ``err`` stays <= tol to the end; None if it never settles."""
    err = np.asarray(err, float)
    bad = ~(err <= tol)  # NaN counts as not converged
    if bad.size == 0 or bad[-1]:
        return None
    idx = np.nonzero(bad)[0]
    return float(t[0] if idx.size == 0 else t[idx[-1] + 1])


def statistic(t: np.ndarray, x: np.ndarray, after: float, kind: str,
              before: float | None = None) -> float:
    """max, min, mean, rms or final of x over after <= t <= before (NaN samples ignored)."""
    sel = (t >= after - 1e-9) & np.isfinite(x)
    if before is not None:
        sel &= t <= before + 1e-9
    if not sel.any():
        return float("nan")
    v = x[sel]
    return float({"max": np.max, "min": np.min, "mean": np.mean,
                  "rms": lambda a: np.sqrt(np.mean(a * a)), "final": lambda a: a[-1]}[kind](v))


def settling_time(t: np.ndarray, x: np.ndarray, band: float = 0.02) -> float | None:
    """First time (s) after which x stays within ``band`` of its whole change |x_end - x_0| of
    its final value (the 2 % settling time of control texts); None without finite samples."""
    sel = np.isfinite(x)
    if not sel.any():
        return None
    t, x = t[sel], x[sel]
    tol = band * abs(x[-1] - x[0])
    out = np.nonzero(np.abs(x - x[-1]) > tol)[0]
    return float(t[0] if out.size == 0 else t[min(out[-1] + 1, len(t) - 1)])


def pairwise_gaps(positions: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Surface gaps (T, N, N) between all vehicles (inf on the diagonal)."""
    d = np.linalg.norm(positions[:, :, None, :] - positions[:, None, :, :], axis=-1)
    gap = d - radii[None, :, None] - radii[None, None, :]
    n = positions.shape[1]
    gap[:, np.arange(n), np.arange(n)] = np.inf
    return gap


class CommandStats:
    """Online statistics of one vehicle's command channels at its control ticks: over the whole
    run and over the window t >= ``after`` (the steady phase after a transient). ``rows``: the
    statistics of a group of vehicles at once (:class:`GroupCommandStats`), row ``rows``."""

    def __init__(self, after: float = 0.0):
        self.after = after
        self.whole = _Window()
        self.steady = _Window()

    def add(self, t: float, command: dict) -> None:
        flat = flatten_command(command)
        self.whole.add(t, flat)
        if t >= self.after - 1e-9:
            self.steady.add(t, flat)

    def summary(self, row: int | None = None) -> dict:
        out = {}
        steady = self.steady.summary(row)
        for k, w in self.whole.summary(row).items():
            s = steady.get(k, {})
            out[k] = {"effort_mean_square": w["mean_square"], "chattering_per_s": w["tv_per_s"],
                      "after": self.after, "mean_after": s.get("mean"),
                      "max_abs_after": s.get("max_abs"), "effort_after": s.get("mean_square"),
                      "chattering_after_per_s": s.get("tv_per_s")}
        return out


class GroupCommandStats(CommandStats):
    """:class:`CommandStats` of a control group's vehicles, which tick together: each channel
    a row per vehicle, (N,) arrays added per tick (the same sums, in the same order, as one
    CommandStats per vehicle); ``summary(i)`` is vehicle i's."""

    def add(self, t: float, command: dict) -> None:
        flat = flatten_rows(command)
        self.whole.add(t, flat)
        if t >= self.after - 1e-9:
            self.steady.add(t, flat)

    def add_many(self, times: np.ndarray, command: dict) -> None:
        """:meth:`add` for T ticks at once (the same sums in the same order): times (T,, s),
        keyword -> (T, N) or (T, N, k)."""
        flat = flatten_rows(command, lead=2)
        self.whole.add_many(times, flat)
        steady = np.asarray(times) >= self.after - 1e-9  # the ticks' times increase: a suffix
        if steady.any():
            first = int(np.argmax(steady))
            self.steady.add_many(times[first:], {k: v[first:] for k, v in flat.items()})


class _Window:
    """Sums, sums of squares, largest magnitudes and total variation of each channel's values
    (floats, or (N,) arrays of a group's rows) over the ticks added."""

    def __init__(self):
        self.n, self.t0, self.t1 = 0, None, None
        self.sum, self.sum_sq, self.tv, self.max_abs, self.last = {}, {}, {}, {}, {}

    def add(self, t: float, flat: dict) -> None:
        self.n += 1
        self.t0 = t if self.t0 is None else self.t0
        self.t1 = t
        s, sq, mx, tv, last = self.sum, self.sum_sq, self.max_abs, self.tv, self.last
        for k, v in flat.items():
            if k in last:
                s[k] += v
                sq[k] += v * v
                mx[k] = np.maximum(mx[k], abs(v))
                tv[k] += abs(v - last[k])
            else:  # a channel's first value
                s[k], sq[k], mx[k], tv[k] = 0.0 + v, 0.0 + v * v, np.maximum(0.0, abs(v)), 0.0 * v
            last[k] = v

    def add_many(self, times: np.ndarray, flat: dict[str, np.ndarray]) -> None:
        """:meth:`add` of rows of a group's channels at T ticks (name -> (T, N)), in order."""
        if not len(times):
            return
        self.n += len(times)
        self.t0 = float(times[0]) if self.t0 is None else self.t0
        self.t1 = float(times[-1])
        s, sq, mx, tv, last = self.sum, self.sum_sq, self.max_abs, self.tv, self.last
        for k, values in flat.items():
            start = 0
            if k not in last:  # a channel's first value, as add takes it
                v = values[0].copy()
                s[k], sq[k], mx[k], tv[k] = 0.0 + v, 0.0 + v * v, np.maximum(0.0, abs(v)), 0.0 * v
                last[k], start = v, 1
            last[k] = last[k].copy()
            _accumulate(values, start, s[k], sq[k], mx[k], tv[k], last[k])

    def summary(self, row: int | None = None) -> dict:
        def at(x) -> float:
            return float(x if row is None else x[row])

        T = (self.t1 - self.t0) if self.n > 1 else 0.0
        return {k: {"mean": at(self.sum[k]) / self.n, "mean_square": at(self.sum_sq[k]) / self.n,
                    "max_abs": at(self.max_abs[k]),
                    "tv_per_s": at(self.tv[k]) / T if T > 0 else 0.0} for k in self.sum}


@njit(cache=True)
def _accumulate(values, start, total, total_sq, max_abs, tv, last):
    """:meth:`_Window.add` of rows values[start:] (T, N) in turn, in place, with the same
    operations in the same order (so the same sums bit for bit): sum, sum of squares,
    largest magnitude (NaN propagates, as np.maximum), total variation, the last value."""
    for j in range(start, values.shape[0]):
        for i in range(values.shape[1]):
            v = values[j, i]
            total[i] += v
            total_sq[i] += v * v
            a, m = abs(v), max_abs[i]
            if a != a or m != m:
                max_abs[i] = np.nan
            elif a > m:
                max_abs[i] = a
            tv[i] += abs(v - last[i])
            last[i] = v


def flatten_rows(command: dict, lead: int = 1) -> dict[str, np.ndarray]:
    """A group's command {'thrust': (N,), 'torque': (N, 3)} -> {'thrust': (N,), 'torque_0':
    (N,), ...}, as :func:`flatten_command` names a vehicle's; ``lead``: the axes of rows
    (2 for T ticks of a group: (T, N) and (T, N, k))."""
    out = {}
    for k, v in command.items():
        v = np.asarray(v, float)
        if v.ndim == lead:
            out[k] = v
        else:
            for i in range(v.shape[-1]):
                out[f"{k}_{i}"] = v[..., i].copy()
    return out


def flatten_command(command: dict) -> dict[str, float]:
    """{'thrust': 14.7, 'torque': (a, b, c)} -> {'thrust': 14.7, 'torque_0': a, ...}."""
    out = {}
    for k, v in command.items():
        if isinstance(v, (float, int)) or np.ndim(v) == 0:
            out[k] = float(v)
        elif isinstance(v, tuple):
            for i, x in enumerate(v):
                out[f"{k}_{i}"] = float(x)
        else:
            for i, x in enumerate(np.ravel(v)):
                out[f"{k}_{i}"] = float(x)
    return out
