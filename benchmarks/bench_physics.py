"""Sandbox physics step vs bare mj_step of the same compiled model, for 1, 5, 20, 100 marine vehicles.

Prints, per fleet size: bare mj_step (us), sandbox step (us), their ratio, the cost of our
physics per vehicle, and the real-time factor (simulated time / wall time) of the sandbox.
The fleet alternates USVs and REMUS AUVs on a grid, all under way. Best of several repeats.

Run: python benchmarks/bench_physics.py [--steps N] [--sizes 1 5 20 100]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "disable")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from swarm_sim import VehicleSpec, World  # noqa: E402


def fleet(n: int) -> list[VehicleSpec]:
    specs = []
    for i in range(n):
        x, y = 10.0 * (i % 10), 10.0 * (i // 10)
        if i % 2 == 0:
            specs.append(VehicleSpec(f"usv{i}", "usv", pos=(x, y, None), vel_body=(1.0, 0, 0)))
        else:
            specs.append(VehicleSpec(f"auv{i}", "remus100", pos=(x, y, -20.0), vel_body=(1.5, 0, 0)))
    return specs


def best_time(fn, steps: int, repeats: int) -> float:
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(steps)
        best = min(best, time.perf_counter() - t0)
    return best / steps


def measure(n: int, steps: int, repeats: int) -> dict:
    world = World(fleet(n))
    for vid, v in world.vehicles.items():
        if vid.startswith("usv"):
            v.command(propeller_speeds=[60.0, 60.0])
        else:
            v.command(rpm=1500)
    m = world.model
    bare = mujoco.MjData(m)
    bare.qpos[:], bare.qvel[:], bare.act[:], bare.ctrl[:] = (world.data.qpos, world.data.qvel,
                                                           world.data.act, world.data.ctrl)

    def bare_steps(k):
        for _ in range(k):
            mujoco.mj_step(m, bare)

    world.step(10)  # warm up
    t_bare = best_time(bare_steps, steps, repeats)
    t_sim = best_time(world.step, steps, repeats)
    return {"n": n, "bare_us": t_bare * 1e6, "sim_us": t_sim * 1e6, "ratio": t_sim / t_bare,
            "per_vehicle_us": (t_sim - t_bare) * 1e6 / n, "rtf": world.timestep / t_sim}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--sizes", type=int, nargs="+", default=[1, 5, 20, 100])
    args = p.parse_args(argv)
    print(f"mujoco {mujoco.__version__}, numpy {np.__version__}, timestep 2 ms, implicitfast")
    print(f"{'vehicles':>8} {'bare mj_step':>13} {'sandbox step':>13} {'ratio':>7} "
          f"{'ours/vehicle':>13} {'real-time x':>12}")
    for n in args.sizes:
        r = measure(n, args.steps if n <= 20 else max(200, args.steps // 4), args.repeats)
        print(f"{r['n']:>8} {r['bare_us']:>10.1f} us {r['sim_us']:>10.1f} us {r['ratio']:>7.1f} "
              f"{r['per_vehicle_us']:>10.1f} us {r['rtf']:>12.1f}")


if __name__ == "__main__":
    main()
