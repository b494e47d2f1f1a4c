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
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.scenario import load_scenario  # noqa: E402
from swarm_sim.sim import Simulation  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def wall(fn, *args, **kwargs) -> float:
    """Wall time (s) of one call."""
    t0 = time.perf_counter()
    fn(*args, **kwargs)
    return time.perf_counter() - t0


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    shipped = sorted(str(s) for s in (ROOT / "scenarios").glob("*.yaml"))
    p.add_argument("scenarios", nargs="*", default=shipped)
    p.add_argument("--duration", type=float, default=30.0)
    args = p.parse_args(argv)
    print(f"{'scenario':40s} {'vehicles':>8} {'recorded':>9} {'no record':>10} {'physics only':>13}")
    for path in args.scenarios:
        sc = load_scenario(path)
        T = min(args.duration, sc.duration)
        base = Path(path).parent
        with tempfile.TemporaryDirectory() as tmp:
            rec = wall(Simulation(sc, base, duration=T).run, tmp, record=True)
        norec = wall(Simulation(sc, base, duration=T).run, None, record=False)
        world = Simulation(sc, base, duration=T).world
        phys = wall(world.step, int(round(T / world.timestep)))
        print(f"{sc.name:40s} {len(sc.vehicles):>8} {T / rec:>8.1f}x {T / norec:>9.1f}x "
              f"{T / phys:>12.1f}x")


if __name__ == "__main__":
    main()
