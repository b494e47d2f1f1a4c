"""Sweep throughput: the same small sweep (the default scenario, 8 seeds of 10 s, no recording)
with 1 and 2 local worker processes and on a local Ray cluster, in one run of this script.
Prints runs per minute, the executor's overhead per run (worker time not spent inside runs:
process start, imports, world building excluded, results' transport) and the start-up (first
result) of each.

    python benchmarks/bench_sweeps.py [--runs 8] [--duration 10]
"""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.sweeps import expand, run_sweep  # noqa: E402
from swarm_sim.sweeps.spec import Sweep  # noqa: E402


def measure(runs: int, duration: float, workers: int, ray: str | None) -> dict:
    sweep = Sweep.model_validate({"name": "bench", "scenario": "default", "duration": duration,
                                  "seeds": runs, "collect": {"checks": False}})
    specs = expand(sweep, Path("."))
    out = Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    try:
        t0 = time.perf_counter()
        result = run_sweep(sweep, Path("."), out, workers=workers, ray_address=ray, progress=False,
                           runs=specs)
        wall = time.perf_counter() - t0
    finally:
        shutil.rmtree(out, ignore_errors=True)
    inside = sum(r["wall_s"] for r in result.rows)
    return {"executor": f"ray ({ray})" if ray else "local", "workers": workers, "runs": len(result.rows),
            "wall_s": wall, "runs_per_minute": 60.0 * len(result.rows) / wall,
            "mean_run_s": inside / len(result.rows),
            "overhead_per_run_s": (wall * workers - inside) / len(result.rows)}


def main(argv=None) -> list[dict]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=8)
    p.add_argument("--duration", type=float, default=10.0)
    args = p.parse_args(argv)
    rows = [measure(args.runs, args.duration, 1, None), measure(args.runs, args.duration, 2, None)]
    try:
        import ray  # noqa: F401

        rows.append(measure(args.runs, args.duration, 2, "local"))
    except ImportError:
        print("(ray not installed: skipped)")
    print("| executor | workers | runs | wall | runs per minute | mean run | overhead per run |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print("\n".join(table_rows(rows)))
    return rows


def table_rows(rows: list[dict]) -> list[str]:
    return [f"| {r['executor']} | {r['workers']} | {r['runs']} | {r['wall_s']:.1f} s | "
            f"{r['runs_per_minute']:.1f} | {r['mean_run_s']:.2f} s | {r['overhead_per_run_s']:.2f} s |"
            for r in rows]


if __name__ == "__main__":
    main()
