"""Golden trajectories: one world with every vehicle type and every per-step force path, stepped
10 s under each integrator. The numbers in ``tests/data/golden_trajectories.npz`` were written by
the numpy implementation of the per-step physics (the version before the native step), so the
native step must reproduce them (``tests/test_native.py``).

The world: a USV turning on differential propeller speeds in a depth-varying current, with a
constant body wrench; a REMUS with rudder and stern planes set, under a sinusoidal world-frame
force; a quadrotor at hover thrust with a small yaw torque in a gusty wind; a second quadrotor
falling from 3 m with its rotors off, which ditches and floats; random disturbances (uniform,
resampled every 0.5 s) on all of them.

Write anew (only when the physics is meant to change, and say so in the commit):
``python -m tests.golden --write``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from swarm_sim import VehicleSpec, World
from swarm_sim.disturbances import Disturbances
from swarm_sim.physics.environment import Current, Environment, Wind
from swarm_sim.scenario.schema import DisturbanceConfig
from swarm_sim.world import PhysicsOptions

GOLDEN = Path(__file__).parent / "data" / "golden_trajectories.npz"
INTEGRATORS = ("euler", "implicitfast", "rk4")
DURATION = 10.0  # s
IDS = ("usv", "auv", "quad", "wreck")


def golden_world(integrator: str) -> World:
    specs = [VehicleSpec("usv", "usv", pos=(0, 0, None), vel_body=(1.0, 0, 0)),
             VehicleSpec("auv", "remus100", pos=(30, 0, -15), vel_body=(1.4, 0, 0)),
             VehicleSpec("quad", "quadrotor", pos=(0, 20, 40), keyframe="hover"),
             VehicleSpec("wreck", "quadrotor", pos=(10, 20, 3))]
    env = Environment(current=Current(depths=[0.0, 30.0],
                                      velocities=[[0.3, 0.1, 0.0], [0.0, -0.2, 0.0]]),
                      wind=Wind(velocity=(2.0, 0.0, 0.0), gust_amplitude=(1.0, 0.5, 0.0),
                                gust_period=3.0))
    configs = [DisturbanceConfig(type="constant", vehicles=["usv"], force=(5.0, 2.0, 0.0),
                                 torque=(0.0, 0.0, 1.0)),
               DisturbanceConfig(type="sinusoidal", vehicles=["auv"], frame="world",
                                 force=(3.0, 0.0, 1.0), period=4.0, phase_deg=30.0),
               DisturbanceConfig(type="random", force=(0.5, 0.5, 0.2), torque=(0.01, 0.01, 0.02),
                                 interval=0.5, start=1.0)]
    world = World(specs, env, PhysicsOptions(0.002, integrator),
                  disturbances=Disturbances(configs, list(IDS), seed=7))
    world.command("usv", propeller_speeds=[70.0, 40.0])
    world.command("auv", rpm=1400, rudder=0.1, stern=-0.05)
    quad = world.vehicles["quad"]
    world.command("quad", thrust=quad.mass * 9.81, torque=(0.0, 0.0, 0.002))
    world.command("wreck", rotor_speeds=[0.0, 0.0, 0.0, 0.0])
    return world


def trajectories(integrator: str, every: float = 1.0) -> dict[str, np.ndarray]:
    """Positions (K, 4, 3) in m and quaternions (K, 4, 4) each ``every`` s up to 10 s."""
    world = golden_world(integrator)
    n = int(round(every / world.timestep))
    pos, quat = [], []
    for _ in range(int(round(DURATION / every))):
        world.step(n)
        states = [world.state(v) for v in IDS]
        pos.append([s.position for s in states])
        quat.append([s.quat for s in states])
    return {"pos": np.array(pos), "quat": np.array(quat)}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description="write the golden trajectories")
    p.add_argument("--write", action="store_true")
    args = p.parse_args(argv)
    out = {}
    for integrator in INTEGRATORS:
        t = trajectories(integrator)
        out[f"{integrator}_pos"], out[f"{integrator}_quat"] = t["pos"], t["quat"]
        print(integrator, np.round(t["pos"][-1], 3).tolist())
    if args.write:
        GOLDEN.parent.mkdir(exist_ok=True)
        np.savez(GOLDEN, **out)
        print("wrote", GOLDEN)


if __name__ == "__main__":
    main()
