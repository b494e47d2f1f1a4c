"""Soak test: a long run's resident memory over simulated time, and its slope.

Runs a scenario (the default one, recorded, checkpointed every 300 s, 1800 s of simulated time
unless told otherwise) in this process and samples the resident set size (``VmRSS`` of
``/proc/self/status``) every ``--every`` simulated seconds from an observer; prints the samples,
the RSS after the first minute and at the end, the least-squares slope after the first minute
in MB per simulated hour and as a share of the RSS after the first minute, the run's speed
(simulated over wall time) and what a checkpoint costs (wall time to write, size on disk).

Run: python benchmarks/bench_soak.py [--scenario default] [--duration 1800] [--every 30]
         [--no-record] [--checkpoint-every 300 | --checkpoint-every 0 (none)]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

import numpy as np  # noqa: E402

from swarm_sim.runtime import Runner, checkpoint, execute, prepare  # noqa: E402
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


class TimedCheckpoints:
    """Wraps :func:`checkpoint.save` for the length of a run: the wall time of each write and
    the size of the file written (a run that ends removes its checkpoint)."""

    def __init__(self):
        self.seconds: list[float] = []
        self.megabytes: list[float] = []

    def __enter__(self):
        self.save = checkpoint.save

        def timed(runner, path, *args, **kw):
            t0 = time.perf_counter()
            self.save(runner, path, *args, **kw)
            self.seconds.append(time.perf_counter() - t0)
            self.megabytes.append(Path(path).stat().st_size / 1e6)

        checkpoint.save = timed
        return self

    def __exit__(self, *exc):
        checkpoint.save = self.save


class TimedFinish:
    """Wraps :func:`swarm_sim.rrd.finish` for the length of a run: the wall time of rewriting the
    recording with its footer, the RSS before and after it, and the chunks before and after."""

    def __init__(self):
        self.result: dict = {}

    def __enter__(self):
        import swarm_sim.rrd as rrd

        self.module, self.finish = rrd, rrd.finish

        def timed(path, *args, **kw):
            before, t0 = rss_mb(), time.perf_counter()
            counts = self.finish(path, *args, **kw)
            self.result = {"finish_s": time.perf_counter() - t0, "finish_rss_before_mb": before,
                           "finish_rss_after_mb": rss_mb(), "rrd_mb": Path(path).stat().st_size / 1e6,
                           **counts}
            return counts

        rrd.finish = timed
        return self

    def __exit__(self, *exc):
        self.module.finish = self.finish


def soak(scenario: str, duration: float, every: float, record: bool = True,
         checkpoint_every: float | None = 300.0) -> dict:
    probe = MemoryProbe(every)
    plan = prepare(scenario, duration=duration)
    runner = Runner(plan, observers=[probe])
    with tempfile.TemporaryDirectory() as out, TimedCheckpoints() as ck, TimedFinish() as fin:
        result = execute(plan, Path(out) / "run", record=record, runner=runner,
                         checkpoint_every=checkpoint_every or None)
    t, m = np.array(probe.samples).T
    after = t >= 60.0
    slope = np.polyfit(t[after], m[after], 1)[0] * 3600.0 if after.sum() >= 2 else float("nan")
    start = float(m[after][0]) if after.any() else float(m[-1])
    return {"samples": probe.samples, "rss_after_first_minute_mb": start, "rss_end_mb": float(m[-1]),
            "rss_max_after_first_minute_mb": float(m[after].max()) if after.any() else float(m.max()),
            "slope_mb_per_sim_hour": float(slope), "slope_share_per_sim_hour": float(slope / start),
            "real_time_factor": result.summary["real_time_factor"], "checkpoints": len(ck.seconds),
            "checkpoint_s": float(np.mean(ck.seconds)) if ck.seconds else None,
            "checkpoint_mb": float(np.max(ck.megabytes)) if ck.megabytes else None, **fin.result}


def measure_in_subprocess(duration: float = 1800.0) -> dict:
    """:func:`soak` of the default scenario (recorded, checkpointed) in a fresh process, so the
    memory measured is a run's own (for benchmarks/report.py)."""
    out = subprocess.run([sys.executable, __file__, "--duration", str(duration), "--json"],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def table_rows(r: dict) -> list[str]:
    """The rows of docs/benchmarks.md's long-run table."""
    ck = (f"{r['checkpoints']} x {1000 * r['checkpoint_s']:.0f} ms, {r['checkpoint_mb']:.2f} MB"
          if r["checkpoints"] else "none")
    return [f"| {r['rss_after_first_minute_mb']:.1f} MB | {r['rss_max_after_first_minute_mb']:.1f} MB | "
            f"{r['rss_end_mb']:.1f} MB | {r['slope_mb_per_sim_hour']:.1f} MB "
            f"({100 * r['slope_share_per_sim_hour']:.2f} %) | {r['real_time_factor']:.1f}x | {ck} |"]


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="default")
    p.add_argument("--duration", type=float, default=1800.0)
    p.add_argument("--every", type=float, default=30.0)
    p.add_argument("--no-record", action="store_true")
    p.add_argument("--checkpoint-every", type=float, default=300.0, help="0: no checkpoints")
    p.add_argument("--json", action="store_true", help="end with the results as one line of JSON")
    args = p.parse_args(argv)
    r = soak(args.scenario, args.duration, args.every, not args.no_record, args.checkpoint_every)
    for t, m in r["samples"]:
        print(f"{t:8.0f} s  {m:8.1f} MB")
    print(f"RSS after the first minute {r['rss_after_first_minute_mb']:.1f} MB, at most "
          f"{r['rss_max_after_first_minute_mb']:.1f} MB after it, at the end {r['rss_end_mb']:.1f} MB; "
          f"slope {r['slope_mb_per_sim_hour']:.1f} MB per simulated hour "
          f"({100 * r['slope_share_per_sim_hour']:.2f} % of the RSS after the first minute)")
    print(f"speed {r['real_time_factor']:.1f}x real time (simulated s per wall s)")
    if r["checkpoints"]:
        print(f"{r['checkpoints']} checkpoints, {1000 * r['checkpoint_s']:.0f} ms each on average, "
              f"{r['checkpoint_mb']:.2f} MB at most")
    if "finish_s" in r:
        print(f"recording finished (footer, chunks merged {r['chunks_in']} -> {r['chunks_out']}, "
              f"{r['rrd_mb']:.1f} MB) in {r['finish_s']:.1f} s; RSS {r['finish_rss_before_mb']:.1f} -> "
              f"{r['finish_rss_after_mb']:.1f} MB")
    if args.json:
        print(json.dumps(r))
    return r


if __name__ == "__main__":
    main(sys.argv[1:])
