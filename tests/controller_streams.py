"""Observation/command streams of the shipped control laws, recorded from the per-vehicle
controllers as they were before the laws were batched, so that any reimplementation of a law
must give the same commands on the same inputs (``tests/test_controller_streams.py``).

Each case is a shipped scenario run for a few seconds of simulated time; every controller call
of that run is kept in order, with what the controller was given and what it returned:
``(vehicle, t, observation, neighbours, target) -> (command, signals)`` and, at the same instant,
``broadcast(t) -> payload``. The controller's registered name, checked parameters and period
come with it, so a replay builds the controller anew and feeds it the stream. The inputs are those of
the closed loop: replaying them into a law that differs makes the commands differ, which is what
the test measures (relative to 1e-12), without the trajectories drifting apart.

Write anew (only when a law is meant to change, and say so in the commit):
``python -m tests.controller_streams --write``.
"""

from __future__ import annotations

import argparse
import copy
import lzma
import pickle
from pathlib import Path

STREAMS = Path(__file__).parent / "data" / "controller_streams.pickle.xz"

# scenario -> simulated seconds recorded; together they cover every shipped law and the
# variants that switch a law's parts off (observer, adaptive disturbance observer, avoidance)
CASES = {
    "seed000_uav_usv_line": 8.0,                  # adaptive_fixed_time, quadrotor_pid
    "seed000_uav_usv_line_baseline": 5.0,         # usv_los_pid
    "seed001_cs2_formation": 5.0,                 # ado_fismc with formation_observer
    "seed001_cs2_formation_scaled_no_ado": 3.0,   # ado_fismc, adaptive observer off
    "seed001_cs2_formation_smc": 4.0,             # conventional_smc
    "seed002_remus_school_seamount_ci": 40.0,     # remus_virtual_school, usv_los_pid
    "seed003_remus_line": 12.0,                   # cascade_backstepping with formation_observer
    "seed003_remus_circle_no_observer": 8.0,      # cascade_backstepping alone
    "seed004_quadrotor_swarm_ci": 3.0,            # pigeon_swarm (250 Hz)
    "seed004_quadrotor_swarm_baseline": 2.0,      # quadrotor_pid_potential
    "remus_pair_seamount": 12.0,                  # auv_los_pid
}


class _Recording:
    """Wraps one controller: each ``step`` and ``broadcast`` call is copied as it happens (the
    inputs are frozen before the law can change them)."""

    def __init__(self, vehicle_id: str, controller, calls: list):
        self.vehicle_id, self.controller, self.calls = vehicle_id, controller, calls
        self._step, self._broadcast = controller.step, controller.broadcast
        controller.step, controller.broadcast = self.step, self.broadcast

    def step(self, t, obs, neighbours, target):
        given = copy.deepcopy((obs, neighbours, target))
        command = self._step(t, obs, neighbours, target)
        out = copy.deepcopy((command, dict(self.controller.signals)))
        self.calls.append(("step", self.vehicle_id, t, given, out))
        return command

    def broadcast(self, t):
        payload = self._broadcast(t)
        self.calls.append(("broadcast", self.vehicle_id, t, None, copy.deepcopy(payload)))
        return payload


def record(scenario: str, duration: float) -> dict:
    """The calls of every controller of ``scenario`` over ``duration`` s, and how each was built
    (class, parameters, period)."""
    from swarm_sim.runtime import Runner, prepare

    plan = prepare(scenario, duration=duration)
    runner = Runner(plan, batch=False)  # the per-vehicle laws, as recorded
    runner.reset()
    calls: list = []
    built = {}
    for vid, agent in runner.agents.items():
        if agent.controller is not None:
            c = agent.controller
            built[vid] = (type(c).type_name, c.p, c.dt)
            _Recording(vid, c, calls)
    while not runner.done:
        runner.step()
    return {"controllers": built, "calls": calls}


def load() -> dict:
    with lzma.open(STREAMS, "rb") as f:
        return pickle.load(f)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", action="store_true", help=f"write {STREAMS.name}")
    args = p.parse_args(argv)
    streams = {}
    for name, duration in CASES.items():
        streams[name] = record(name, duration)
        n = sum(1 for c in streams[name]["calls"] if c[0] == "step")
        size = len(lzma.compress(pickle.dumps(streams[name], protocol=5)))
        print(f"{name}: {len(streams[name]['controllers'])} controllers, {n} steps, "
              f"{size / 1e6:.2f} MB")
    if args.write:
        with lzma.open(STREAMS, "wb", preset=9) as f:
            pickle.dump(streams, f, protocol=5)
        print(f"wrote {STREAMS} ({STREAMS.stat().st_size / 1e6:.2f} MB)")


if __name__ == "__main__":
    main()
