"""The runtime's own cost per vehicle and control instant, beyond the physics.

N USVs (20 unless told otherwise) in a 5 m grid, each with a controller that returns the same
command at every tick (50 Hz), no sensor noise, no communication delay, no recording. The law is
written twice: as a batched law (``BatchController``: one call per tick for the group) and as a
plain per-vehicle ``Controller`` (one call per vehicle); beside them a shipped law whose tick
is compiled (``usv_los_pid``, each vessel on a line of its own: the group ticks inside
MuJoCo's step, :mod:`swarm_sim.runtime.native_groups`). The run is timed three ways in one
process, on the same compiled world, in turns (three rounds unless told: each wall is the best
of its rounds, since a loaded host only ever slows a round):

- *physics*: the world stepped alone between the same instants, commands held (``World.step``);
- *runner*: ``Runner.step`` to the end with no observers (observe, broadcast, deliver, control,
  apply, and the instant's sampling of the snapshot every sample interval);
- *run*: ``execute`` without recording, as ``swarm-sim run --no-record`` (the time series,
  encounters and command statistics observers, the summary; no files written), less the time
  it takes to build the episode's runner and world as ``execute`` does (a new ``Runner`` reset),
  measured alone just before (start-up has its own benchmark, ``bench_startup.py``).

The overhead per vehicle-instant is (wall - physics wall) / (N x control instants), in
microseconds; the issue's target is 5 us. The ratio runner / physics says how much of the run is
the physics.

Run: python benchmarks/bench_overhead.py [--vehicles 20] [--duration 60] [--rate 50]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.api import BatchController, Controller, RowView, register  # noqa: E402
from swarm_sim.runtime import Runner, execute, prepare  # noqa: E402

LAWS = {"compiled": "usv_los_pid", "batched": "bench_constant_batch",
        "per-vehicle": "bench_constant_command"}


# µs per vehicle-instant beyond the physics (the control loop's issue): a compiled shipped law,
# a Python BatchController, a per-vehicle Python Controller
TARGETS = {"compiled": 2.0, "batched": 3.0, "per-vehicle": 10.0}


@register("bench_constant_command")
class ConstantCommand(Controller):
    """The same surge force (N) and yaw moment (N m) at every tick."""

    outputs = ("force_x", "torque_z")
    defaults = {"force_x": 40.0, "torque_z": 0.5}

    def step(self, t, obs, neighbours, target) -> dict:
        return {"force_x": self.p["force_x"], "torque_z": self.p["torque_z"]}


class ConstantCommandBatch(BatchController):
    """:class:`ConstantCommand` for a group: each row's own force and moment."""

    outputs, defaults = ConstantCommand.outputs, ConstantCommand.defaults

    def step(self, t, obs, inbox, targets) -> dict:
        return {"force_x": self.p["force_x"], "torque_z": self.p["torque_z"]}


@register("bench_constant_batch")
class ConstantCommandRow(RowView):
    batched = ConstantCommandBatch


def scenario(vehicles: int, duration: float, rate: float, law: str = "batched") -> dict:
    """The benchmark's scenario as a dict: USVs 5 m apart in rows of 5, heading east."""
    fleet = {}
    for k in range(vehicles):
        fleet[f"usv{k:02d}"] = {
            "model": "usv",
            "initial": {"pos": [5.0 * (k % 5), 5.0 * (k // 5), None], "rpy_deg": [0, 0, 0]},
            "controller": {"type": LAWS[law], "rate": rate},
            "radius": 1.1,
        }
        if law == "compiled":  # a shipped law with a compiled tick, each vessel on its own line
            fleet[f"usv{k:02d}"]["reference"] = {
                "type": "line", "start": [5.0 * (k % 5), 5.0 * (k // 5), 0.0], "heading_deg": 0.0,
                "speed": 1.0}
    return {"name": "bench_overhead", "seed": 0, "duration": duration, "vehicles": fleet}


def _physics_alone(runner: Runner) -> float:
    """Wall (s) of the world stepped between the run's instants, after one command each."""
    p = runner.plan
    runner.reset()
    if runner.native_loop is not None:  # commands held: no compiled ticks either
        runner.native_loop.detach(runner.world)
    for agent in runner.agents.values():
        agent.act(0.0, agent.observe(runner.world.state(agent.id)), {})
    step, world = 0, runner.world
    t0 = time.perf_counter()
    while step < p.total_steps:
        nxt = p.schedule.next_step(step, p.total_steps)
        world.step(nxt - step)
        step = nxt
    return time.perf_counter() - t0


def _runner_alone(runner: Runner) -> float:
    runner.reset()
    t0 = time.perf_counter()
    while not runner.done:
        runner.step()
    return time.perf_counter() - t0


def measure(vehicles: int = 20, duration: float = 60.0, rate: float = 50.0,
            law: str = "batched", rounds: int = 3) -> dict:
    """Walls (s) of the physics alone, the bare runner and the unrecorded run, and the overhead
    per vehicle-instant (us) of the latter two, for the ``law`` (batched or per-vehicle): the
    three timed in turns, ``rounds`` times, each wall the best of its rounds (a loaded host
    slows a round, never speeds it up)."""
    plan = prepare(scenario(vehicles, duration, rate, law))
    runner = Runner(plan)
    runner.reset()
    _runner_alone(runner)  # warm-up: first calls, caches
    physics = bare = run = build = float("inf")
    for _ in range(rounds):
        physics = min(physics, _physics_alone(runner))
        bare = min(bare, _runner_alone(runner))
        t0 = time.perf_counter()
        Runner(plan).reset()  # what execute does first: a runner and its world built anew
        built = time.perf_counter() - t0
        t0 = time.perf_counter()
        result = execute(plan, out_dir=None, record=False)
        if result.status != "ok":
            raise RuntimeError(f"the benchmark's run ended {result.status}")
        took = time.perf_counter() - t0 - built
        if took < run:
            run, build = took, built
    instants = int(round(duration * rate)) + 1
    per = vehicles * instants
    return {"law": law, "vehicles": vehicles, "duration": duration, "rate": rate, "instants": instants,
            "physics_s": physics, "runner_s": bare, "run_s": run, "build_s": build,
            "runner_overhead_us": 1e6 * (bare - physics) / per,
            "run_overhead_us": 1e6 * (run - physics) / per,
            "physics_real_time": duration / physics, "runner_real_time": duration / bare,
            "run_real_time": duration / run}


def table_rows(m: dict) -> list[str]:
    law = m["law"]
    return [f"| {law} | physics alone (commands held) | {m['physics_s']:.2f} s | "
            f"{m['physics_real_time']:.0f}x | |",
            f"| {law} | runner, no observers | {m['runner_s']:.2f} s | {m['runner_real_time']:.0f}x | "
            f"{m['runner_overhead_us']:.1f} µs |",
            f"| {law} | `execute`, no recording | {m['run_s']:.2f} s | {m['run_real_time']:.0f}x | "
            f"{m['run_overhead_us']:.1f} µs |"]


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--vehicles", type=int, default=20)
    p.add_argument("--duration", type=float, default=60.0, help="simulated s")
    p.add_argument("--rate", type=float, default=50.0, help="control rate, Hz")
    p.add_argument("--rounds", type=int, default=3, help="turns of the three timings")
    a = p.parse_args(argv)
    ms = [measure(a.vehicles, a.duration, a.rate, law, a.rounds) for law in LAWS]
    m = ms[0]
    print(f"{m['vehicles']} USVs, constant command at {m['rate']:g} Hz, {m['duration']:g} s "
          f"simulated ({m['instants']} control instants), no noise, no recording")
    print("| law | timed | wall | real time | overhead per vehicle-instant |")
    print("|---|---|---:|---:|---:|")
    for m in ms:
        for row in table_rows(m):
            print(row)
    for m in ms:
        goal = TARGETS[m["law"]]
        print(f"{m['law']}: runner / physics {m['runner_s'] / m['physics_s']:.1f}; target: <= {goal:g} µs "
              f"per vehicle-instant beyond the physics ({m['run_overhead_us'] / goal:.1f}x the target)")


if __name__ == "__main__":
    sys.exit(main())
