"""Whole scenarios: simulated time / wall time, and their cost against MuJoCo's floor.

Per scenario, over its whole duration (or ``--duration`` s): the wall time of a run with
recording (as ``swarm-sim run`` does, outputs written), without recording, and of the physics
alone (the same world stepped with its initial commands held), as real-time factors; and the
recorded run's wall time over (physics steps x the floor's step time), the floor being the same
bodies and collision geoms stepped by bare ``mj_step`` (``common.floor_model``). Each scenario is
warmed up first (a 1 s run), so start-up is not counted here (``bench_startup.py``).

Run: python benchmarks/bench_scenarios.py [--duration S] [scenario ...]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mujoco  # noqa: E402
from common import floor_model, no_callback, per_step, wall  # noqa: E402

from swarm_sim.runtime import Runner, execute, prepare  # noqa: E402
from swarm_sim.scenarios import shipped  # noqa: E402

HEADLINE = ("default", "seed000_uav_usv_line", "seed002_remus_school_seamount", "swarm100")


def measure(scenario: str, duration: float | None = None) -> dict:
    """Real-time factors of one scenario and its recorded run against the floor."""
    sc = prepare(scenario).scenario
    T = sc.duration if duration is None else min(duration, sc.duration)
    with tempfile.TemporaryDirectory() as tmp:  # warm up, recorder included
        execute(prepare(scenario, duration=min(1.0, T)), tmp, record=True)
    plan = prepare(scenario, duration=T)
    with tempfile.TemporaryDirectory() as tmp:
        recorded = wall(execute, plan, tmp, record=True)
    unrecorded = wall(execute, plan, None, record=False)
    runner = Runner(plan)
    runner.reset()
    physics = wall(runner.world.step, plan.total_steps)
    floor_m, floor_d = floor_model(runner.world)
    with no_callback():
        floor_step = per_step(lambda k: mujoco.mj_step(floor_m, floor_d, k), 1000)
    return {"scenario": sc.name, "vehicles": len(sc.vehicles), "sim_s": T,
            "steps": plan.total_steps, "recorded": T / recorded, "no_record": T / unrecorded,
            "physics_only": T / physics, "floor_us": floor_step * 1e6,
            "over_floor": recorded / (plan.total_steps * floor_step),
            "physics_over_floor": physics / (plan.total_steps * floor_step)}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenarios", nargs="*", default=list(HEADLINE),
                   help="scenario files or shipped names (default: the four headline scenarios; "
                        "'all' for every shipped one)")
    p.add_argument("--duration", type=float, default=None, help="at most this many simulated s")
    args = p.parse_args(argv)
    names = list(shipped()) if args.scenarios == ["all"] else args.scenarios
    print(f"{'scenario':40s} {'veh':>4} {'sim s':>6} {'recorded':>9} {'no rec':>8} {'physics':>8} "
          f"{'floor step':>11} {'wall/floor':>10}")
    for name in names:
        r = measure(name, args.duration)
        print(f"{r['scenario']:40s} {r['vehicles']:>4} {r['sim_s']:>6.0f} {r['recorded']:>8.1f}x "
              f"{r['no_record']:>7.1f}x {r['physics_only']:>7.1f}x {r['floor_us']:>8.1f} us "
              f"{r['over_floor']:>10.1f}")


if __name__ == "__main__":
    main()
