"""Soak test: a long run's resident memory over simulated time, and its slope.

Runs a scenario (the default one, recorded, 1800 s of simulated time unless told otherwise) in
this process and samples the resident set size (``VmRSS`` of ``/proc/self/status``) every
``--every`` simulated seconds from an observer; prints the samples, the RSS after the first
minute and at the end, and the least-squares slope after the first minute in MB per simulated
hour and as a share of the RSS after the first minute.

Run: python benchmarks/bench_soak.py [--scenario default] [--duration 1800] [--every 30]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

import numpy as np  # noqa: E402

from swarm_sim.runtime import Runner, execute, prepare  # noqa: E402
from swarm_sim.runtime.observers import Observer  # noqa: E402


def rss_mb() -> float:
    """This process's resident set size (MB), from /proc (Linux)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS in /proc/self/status (not Linux?)")


class MemoryProbe(Observer):
    """(simulated s, RSS MB) every ``every`` simulated seconds."""

    def __init__(self, every: float):
        self.every, self.samples, self._next = every, [], 0.0

    def sample(self, runner, snap) -> None:
        if snap.t >= self._next:
            self.samples.append((snap.t, rss_mb()))
            self._next = snap.t + self.every


def soak(scenario: str, duration: float, every: float, record: bool = True) -> dict:
    probe = MemoryProbe(every)
    plan = prepare(scenario, duration=duration)
    runner = Runner(plan, observers=[probe])
    with tempfile.TemporaryDirectory() as out:
        execute(plan, Path(out) / "run", record=record, runner=runner)
    t, m = np.array(probe.samples).T
    after = t >= 60.0
    slope = np.polyfit(t[after], m[after], 1)[0] * 3600.0 if after.sum() >= 2 else float("nan")
    start = float(m[after][0]) if after.any() else float(m[-1])
    return {"samples": probe.samples, "rss_after_first_minute_mb": start, "rss_end_mb": float(m[-1]),
            "slope_mb_per_sim_hour": float(slope), "slope_share_per_sim_hour": float(slope / start)}


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="default")
    p.add_argument("--duration", type=float, default=1800.0)
    p.add_argument("--every", type=float, default=30.0)
    p.add_argument("--no-record", action="store_true")
    args = p.parse_args(argv)
    r = soak(args.scenario, args.duration, args.every, not args.no_record)
    for t, m in r["samples"]:
        print(f"{t:8.0f} s  {m:8.1f} MB")
    print(f"RSS after the first minute {r['rss_after_first_minute_mb']:.1f} MB, at the end "
          f"{r['rss_end_mb']:.1f} MB; slope {r['slope_mb_per_sim_hour']:.1f} MB per simulated hour "
          f"({100 * r['slope_share_per_sim_hour']:.1f} % of the RSS after the first minute)")
    return r


if __name__ == "__main__":
    main(sys.argv[1:])
