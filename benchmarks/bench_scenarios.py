"""Real-time factor (simulated time / wall time) of the shipped scenarios, and where the time goes.

For each scenario: the wall time of a run of ``--duration`` s with recording (as `swarm-sim run`
does), without recording, and of the physics alone (the same world stepped with its commands
held), printed as ratios of simulated to wall time.

Run: python benchmarks/bench_scenarios.py [--duration 30] [scenario.yaml ...]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.runtime import Runner, execute, prepare  # noqa: E402
from swarm_sim.scenarios import shipped  # noqa: E402


def wall(fn, *args, **kwargs) -> float:
    """Wall time (s) of one call."""
    t0 = time.perf_counter()
    fn(*args, **kwargs)
    return time.perf_counter() - t0


def measure(scenario: str, duration: float) -> dict:
    """Real-time factors of one scenario over min(duration, its own) simulated seconds."""
    sc = prepare(scenario).scenario
    T = min(duration, sc.duration)
    plan = prepare(scenario, duration=T)
    with tempfile.TemporaryDirectory() as tmp:
        rec = wall(execute, plan, tmp, record=True)
    norec = wall(execute, plan, None, record=False)
    runner = Runner(plan)
    runner.reset()
    phys = wall(runner.world.step, plan.total_steps)
    return {"scenario": sc.name, "vehicles": len(sc.vehicles), "sim_s": T, "recorded": T / rec,
            "no_record": T / norec, "physics_only": T / phys}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenarios", nargs="*", default=list(shipped()),
                   help="scenario files or shipped names (default: every shipped scenario)")
    p.add_argument("--duration", type=float, default=30.0)
    args = p.parse_args(argv)
    print(f"{'scenario':40s} {'vehicles':>8} {'recorded':>9} {'no record':>10} {'physics only':>13}")
    for path in args.scenarios:
        r = measure(path, args.duration)
        print(f"{r['scenario']:40s} {r['vehicles']:>8} {r['recorded']:>8.1f}x {r['no_record']:>9.1f}x "
              f"{r['physics_only']:>12.1f}x")


if __name__ == "__main__":
    main()
