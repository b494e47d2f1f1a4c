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


def convergence_time(t: np.ndarray, err: np.ndarray, tol: float) -> float | None:
    """First time (s) after which ``err`` stays <= tol to the end; None if it never settles."""
    err = np.asarray(err, float)
    bad = ~(err <= tol)  # NaN counts as not converged
    if bad[-1]:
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


def pairwise_gaps(positions: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Surface gaps (T, N, N) between all vehicles (inf on the diagonal)."""
    d = np.linalg.norm(positions[:, :, None, :] - positions[:, None, :, :], axis=-1)
    gap = d - radii[None, :, None] - radii[None, None, :]
    n = positions.shape[1]
    gap[:, np.arange(n), np.arange(n)] = np.inf
    return gap


def total_variation_rate(u: np.ndarray, duration: float) -> float:
    """Chattering index: sum of |u_k+1 - u_k| over the run, per second."""
    u = np.asarray(u, float)
    if u.size < 2 or duration <= 0:
        return 0.0
    return float(np.abs(np.diff(u)).sum() / duration)


class CommandStats:
    """Online effort and chattering of one vehicle's command channels (at its control ticks)."""

    def __init__(self):
        self.sum_sq: dict[str, float] = {}
        self.tv: dict[str, float] = {}
        self.last: dict[str, float] = {}
        self.count = 0
        self.first_t: float | None = None
        self.last_t: float | None = None

    def add(self, t: float, command: dict) -> None:
        flat = flatten_command(command)
        self.count += 1
        self.first_t = t if self.first_t is None else self.first_t
        self.last_t = t
        for k, v in flat.items():
            self.sum_sq[k] = self.sum_sq.get(k, 0.0) + v * v
            if k in self.last:
                self.tv[k] = self.tv.get(k, 0.0) + abs(v - self.last[k])
            self.last[k] = v

    def summary(self) -> dict:
        T = (self.last_t - self.first_t) if self.count > 1 else 0.0
        return {k: {"effort_mean_square": self.sum_sq[k] / max(self.count, 1),
                    "chattering_per_s": (self.tv.get(k, 0.0) / T) if T > 0 else 0.0}
                for k in self.sum_sq}


def flatten_command(command: dict) -> dict[str, float]:
    """{'thrust': 14.7, 'torque': (a, b, c)} -> {'thrust': 14.7, 'torque_0': a, ...}."""
    out = {}
    for k, v in command.items():
        if np.ndim(v) == 0:
            out[k] = float(v)
        else:
            for i, x in enumerate(np.ravel(v)):
                out[f"{k}_{i}"] = float(x)
    return out
