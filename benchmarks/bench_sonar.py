"""Cost of the sonar and the occupancy grid next to the physics they ride on.

On the seed 002 CI scenario's world (three REMUS, a USV, the seamount height field): the wall
time of one ping (all beams in one ``mj_multiRay``), of one grid update from it, and of one
``occupied_near`` query, and these as a share of a simulated second of physics (one ping per
vehicle per second, one query per control tick), printed as ratios.

Run: python benchmarks/bench_sonar.py [--pings 200]
"""

from __future__ import annotations

import argparse
import os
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


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pings", type=int, default=200)
    r = measure(p.parse_args(argv).pings)
    print(f"beams per ping            {r['beams']}")
    print(f"ping (mj_multiRay)        {r['ping_s'] * 1e6:8.1f} us")
    print(f"grid update               {r['update_s'] * 1e6:8.1f} us  ({r['occupied']} occupied cells, "
          f"{r['cells'] / 1e6:.1f} M cells)")
    print(f"occupied_near query       {r['query_s'] * 1e6:8.1f} us")
    print(f"physics, 1 s simulated    {r['physics_s'] * 1e3:8.1f} ms")
    print(f"sonar + grid + queries of {r['vehicles']} AUVs per simulated second: "
          f"{r['per_second_s'] * 1e3:.2f} ms = {r['share']:.3f} x the physics")


if __name__ == "__main__":
    main()
