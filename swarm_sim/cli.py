"""Command line: ``swarm-sim list`` and ``swarm-sim demo`` (the scenario runner adds ``run``)."""

from __future__ import annotations

import argparse
import sys
import time


def _cmd_list(args) -> int:
    from swarm_sim import models

    for name in models.available_models():
        texts = models.texts(models.load_model(name))
        print(f"{name:12s} adapter={texts.get('adapter', '?')}  {models.model_dirs()[name]}")
    return 0


def _cmd_demo(args) -> int:
    """A quadrotor hovering over a USV under way and a REMUS at 1500 rpm, open loop."""
    import numpy as np

    from swarm_sim import Environment, VehicleSpec, World

    world = World([
        VehicleSpec("uav", "quadrotor", pos=(0, 0, 20), keyframe="hover"),
        VehicleSpec("usv", "usv", pos=(0, 0, None)),
        VehicleSpec("auv", "remus100", pos=(0, 5, -20), vel_body=(1.5, 0, 0)),
    ], environment=Environment(water_density=1025.0))
    world.command("usv", propeller_speeds=[70.0, 70.0])
    world.command("auv", rpm=1500)
    quad = world.vehicles["uav"]
    quad.command(rotor_speeds=[quad.hover_speed(world.environment.gravity)] * 4)
    steps = int(round(args.duration / world.timestep))
    chunk = max(1, int(round(1.0 / world.timestep)))
    t0 = time.perf_counter()
    print(f"{'t (s)':>6} " + " ".join(f"{vid + ' x, y, z (m)':>26}" for vid in world.vehicles))
    done = 0
    while done < steps:
        k = min(chunk, steps - done)
        world.step(k)
        done += k
        row = " ".join(f"{np.array2string(s.position, precision=2, suppress_small=True):>26}"
                       for s in world.states().values())
        print(f"{world.time:6.1f} {row}")
    wall = time.perf_counter() - t0
    print(f"simulated {world.time:.1f} s in {wall:.2f} s wall ({world.time / wall:.1f}x real time)")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="swarm-sim", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list the vehicle models").set_defaults(fn=_cmd_list)
    demo = sub.add_parser("demo", help="step a three-vehicle world and print positions")
    demo.add_argument("--duration", type=float, default=10.0, help="simulated seconds")
    demo.set_defaults(fn=_cmd_demo)
    args = parser.parse_args(argv)
    return args.fn(args)


if __name__ == "__main__":
    sys.exit(main())
