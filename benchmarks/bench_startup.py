"""Start-up: importing swarm-sim, loading (or compiling) the native step, the first world and
its first ten instants (to the plan's tenth, whether the runner wakes at each or, with its laws
inside the step, sleeps through them), with a cold and a warm numba cache.

Each measurement is a fresh Python process. Cold: ``NUMBA_CACHE_DIR`` points at an empty
folder, so every compiled function is built (as on a fresh install); warm: the same folder
again, now filled (what every later run sees).

Run: python benchmarks/bench_startup.py [scenario]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

PROBE = """
import json, time
t0 = time.perf_counter()
import swarm_sim.world
from swarm_sim.runtime import Runner, prepare
t1 = time.perf_counter()
from swarm_sim.native import step
step.callback()
t2 = time.perf_counter()
plan = prepare({scenario!r})
ta = time.perf_counter()
runner = Runner(plan)
runner.reset()
tb = time.perf_counter()
tenth = 0  # the plan's tenth instant: the same simulated span however far the runner sleeps
for _ in range(10):
    tenth = plan.schedule.next_step(tenth, plan.total_steps)
until = tenth * plan.scenario.physics.timestep
runner.wake_every(until)
while runner.time < until - 1e-9:
    runner.step()
t3 = time.perf_counter()
print(json.dumps({{"import_s": t1 - t0, "native_s": t2 - t1, "first_world_s": t3 - t2,
                  "total_s": t3 - t0, "plan_s": ta - t2, "world_s": tb - ta,
                  "ten_instants_s": t3 - tb}}))
"""


def measure(scenario: str = "default") -> dict:
    """{'cold': {...}, 'warm': {...}} with import, native-step and first-world times (s)."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache, "MUJOCO_GL": "disable"}
        for label in ("cold", "warm"):
            done = subprocess.run([sys.executable, "-c", PROBE.format(scenario=scenario)], env=env,
                                  capture_output=True, text=True, check=True)
            out[label] = json.loads(done.stdout.strip().splitlines()[-1])
    return out


def measure_warm(scenario: str) -> dict:
    """One fresh process with the machine's own numba cache (warm once any run has filled it)."""
    env = {**os.environ, "MUJOCO_GL": "disable"}
    subprocess.run([sys.executable, "-c", PROBE.format(scenario=scenario)], env=env,
                   capture_output=True, text=True, check=True)  # fills the cache if it was empty
    done = subprocess.run([sys.executable, "-c", PROBE.format(scenario=scenario)], env=env,
                          capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", default="default")
    args = p.parse_args(argv)
    r = measure(args.scenario)
    print(f"{'cache':6s} {'import':>8} {'native step':>12} {'first world':>12} {'total':>8}")
    for label, v in r.items():
        print(f"{label:6s} {v['import_s']:>7.2f}s {v['native_s']:>11.2f}s {v['first_world_s']:>11.2f}s "
              f"{v['total_s']:>7.2f}s")


if __name__ == "__main__":
    main()
