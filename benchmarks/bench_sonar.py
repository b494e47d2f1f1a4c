"""Cost of the sonar and the occupancy grid, per call and as a share of a whole run.

On the seed 002 CI scenario's world (three REMUS, a USV, the seamount height field): the wall
time of one ping (``mj_multiRay`` against group 0 plus the height-field traversal), of one grid
update from it, and of one ``occupied_near`` query, and these as a share of a simulated second
of physics. Then the share that matters: the time spent in pings, grid updates and grid queries
during a whole run of seed 002 (``--share-duration`` simulated seconds, recorded), over that
run's wall time.

Run: python benchmarks/bench_sonar.py [--pings 200] [--share-duration 1300]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.runtime import execute, prepare  # noqa: E402

SCENARIO = "seed002_remus_school_seamount_ci"


def per_call(fn, n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n


def measure(pings: int = 200) -> dict:
    """Per-call costs (s) of a ping, a grid update and a query, and their share of the physics."""
    plan = prepare(SCENARIO, duration=80.0)
    sc = plan.scenario
    runner = execute(plan, record=False).runner  # 80 s in: auv1 has the seamount in sonar range
    world = runner.world
    vid = "auv1"
    sonars = [a.sonar for a in runner.agents.values() if a.sonar is not None]
    sonar, grid = runner.agents[vid].sonar, runner.agents[vid].grid
    ping = sonar.ping(world.time)
    t_ping = per_call(lambda: sonar.ping(world.time), pings)
    t_update = per_call(lambda: grid.update(ping), pings)
    pos = world.state(vid).position
    t_query = per_call(lambda: grid.occupied_near(pos, sc.vehicles[vid].occupancy.query_radius),
                       pings)
    n = int(round(1.0 / world.timestep))
    t_phys = per_call(lambda: world.step(n), 5)  # one simulated second
    ctrl_rate = sc.vehicles[vid].controller.rate
    per_second = len(sonars) * (sc.vehicles[vid].sonar.rate * (t_ping + t_update)
                                     + ctrl_rate * t_query)
    return {"beams": sonar.beams, "ping_s": t_ping, "update_s": t_update, "query_s": t_query,
            "occupied": len(grid.occupied()), "cells": grid.log_odds.size, "physics_s": t_phys,
            "vehicles": len(sonars), "per_second_s": per_second, "share": per_second / t_phys}


def share_of_run(duration: float | None = None,
                 scenario: str = "seed002_remus_school_seamount") -> dict:
    """Wall time (s) of a recorded run and the part of it spent in the sonars and grids."""
    from swarm_sim.runtime import Runner
    from swarm_sim.runtime.agent import Agent

    spent = [0.0]

    def timed(fn):
        def wrapper(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[0] += time.perf_counter() - t0
        return wrapper

    plan = prepare(scenario, duration=duration)
    execute(prepare(scenario, duration=1.0), record=False)  # warm up
    runner = Runner(plan)
    originals = Agent.ping, Agent.cells_near
    Agent.ping, Agent.cells_near = timed(Agent.ping), timed(Agent.cells_near)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            execute(plan, tmp, record=True, runner=runner)
            total = time.perf_counter() - t0
    finally:
        Agent.ping, Agent.cells_near = originals
    return {"scenario": scenario, "sim_s": plan.scenario.duration, "wall_s": total,
            "sonar_s": spent[0], "share": spent[0] / total}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pings", type=int, default=200)
    p.add_argument("--share-duration", type=float, default=None)
    args = p.parse_args(argv)
    r = measure(args.pings)
    print(f"beams per ping            {r['beams']}")
    print(f"ping (rays)               {r['ping_s'] * 1e6:8.1f} us")
    print(f"grid update               {r['update_s'] * 1e6:8.1f} us  ({r['occupied']} occupied cells, "
          f"{r['cells'] / 1e6:.1f} M cells)")
    print(f"occupied_near query       {r['query_s'] * 1e6:8.1f} us")
    print(f"physics, 1 s simulated    {r['physics_s'] * 1e3:8.1f} ms")
    print(f"sonar + grid + queries of {r['vehicles']} AUVs per simulated second: "
          f"{r['per_second_s'] * 1e3:.2f} ms = {r['share']:.3f} x the physics")
    s = share_of_run(args.share_duration)
    print(f"{s['scenario']}, {s['sim_s']:.0f} s recorded: {s['wall_s']:.1f} s wall, "
          f"{s['sonar_s']:.2f} s in sonars and grids = {100 * s['share']:.1f} % of the run")


if __name__ == "__main__":
    main()
