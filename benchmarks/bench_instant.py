"""Where a whole scenario's wall time goes, per control instant: the due vehicles observing
themselves and broadcasting with the comms delivering (*observe*), the laws acting with their
targets and the commands applied (*act*), the samples of the time series (*sample*), and the
physics between instants (*physics*: `World.step`, MuJoCo and our compiled forces), each as a
share of the run's wall time and per call, measured in one run (no recording, after a
1-s warm-up). What the shares say: a scenario whose physics share is small is bound by the
per-instant Python of the runtime, not by its physics.

Run: python benchmarks/bench_instant.py [--duration S] [scenario ...]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.runtime import Runner, prepare  # noqa: E402
from swarm_sim.runtime.observers import TimeSeries  # noqa: E402

SCENARIOS = ("default", "seed000_uav_usv_line", "seed001_cs2_formation_scaled",
             "seed002_remus_school_seamount_ci", "seed003_remus_line", "seed004_quadrotor_swarm",
             "mission_search_ci")
PHASES = (("observe", "_observe"), ("act", "_act"), ("sample", "_sample"))


def _timed(fn, totals: dict, name: str):
    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            totals[name][0] += time.perf_counter() - t0
            totals[name][1] += 1
    return wrapper


def measure(scenario: str, duration: float = 20.0) -> dict:
    """Wall time (s) and calls of each phase over ``duration`` simulated s, and the run's wall."""
    warm = Runner(prepare(scenario, duration=1.0), observers=[TimeSeries()])
    warm.run()
    runner = Runner(prepare(scenario, duration=duration), observers=[TimeSeries()])
    runner.reset()
    totals = {name: [0.0, 0] for name in ("observe", "act", "sample", "physics")}
    for name, method in PHASES:  # the instance's own methods, wrapped
        setattr(runner, method, _timed(getattr(runner, method), totals, name))
    runner.world.step = _timed(runner.world.step, totals, "physics")
    t0 = time.perf_counter()
    while not runner.done:
        runner.step()
    wall = time.perf_counter() - t0
    return {"scenario": scenario, "sim_s": runner.time, "wall_s": wall,
            "vehicles": len(runner.plan.ids), "phases": totals}


def table_rows(results: list[dict]) -> list[str]:
    rows = ["| scenario | vehicles | real time | observe | act | sample | physics | other |",
            "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        cells = []
        for name in ("observe", "act", "sample", "physics"):
            total, calls = r["phases"][name]
            cells.append(f"{100 * total / r['wall_s']:.0f} % ({1e6 * total / max(calls, 1):.0f} µs)")
        other = r["wall_s"] - sum(v[0] for v in r["phases"].values())
        rows.append(f"| {r['scenario']} | {r['vehicles']} | {r['sim_s'] / r['wall_s']:.1f}x | "
                    + " | ".join(cells) + f" | {100 * other / r['wall_s']:.0f} % |")
    return rows


def main(argv=None) -> list[dict]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenarios", nargs="*", default=list(SCENARIOS))
    p.add_argument("--duration", type=float, default=20.0, help="simulated s per scenario")
    args = p.parse_args(argv)
    results = [measure(name, args.duration) for name in args.scenarios]
    print("\n".join(table_rows(results)))
    return results


if __name__ == "__main__":
    main()
