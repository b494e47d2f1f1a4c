"""Command line.

``swarm-sim run SCENARIO.yaml [--out DIR] [--duration S] [--seed N] [--no-record]``
    writes DIR/summary.json, DIR/recording.rrd and DIR/timeseries.npz. Exit 0: ran and every
    check passed; 1: a check failed; 2: invalid input; 3: the simulation diverged (its partial
    outputs are still written).
``swarm-sim validate SCENARIO.yaml``  exit 0, or 2 with the error.
``swarm-sim list``  models, controllers and scenarios.
``swarm-sim compare RUN_DIR ... [--json FILE]``  a table of formation metrics across runs.
``swarm-sim demo``  steps a three-vehicle world open loop and prints positions.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

EXIT_OK, EXIT_CHECKS, EXIT_INPUT, EXIT_DIVERGED = 0, 1, 2, 3
SCENARIOS_DIR = Path(__file__).resolve().parents[1] / "scenarios"


def _load(path):
    from swarm_sim.scenario import ScenarioError, load_scenario

    try:
        return load_scenario(path), None
    except ScenarioError as exc:
        return None, str(exc)


def _cmd_validate(args) -> int:
    scenario, err = _load(args.scenario)
    if err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_INPUT
    print(f"{args.scenario}: valid ({scenario.name}: {len(scenario.vehicles)} vehicles, "
          f"{scenario.duration:g} s)")
    return EXIT_OK


def _cmd_run(args) -> int:
    from swarm_sim.scenario import ScenarioError
    from swarm_sim.sim import Simulation

    scenario, err = _load(args.scenario)
    if err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_INPUT
    out = Path(args.out) if args.out else Path("runs") / scenario.name
    try:
        sim = Simulation(scenario, base_dir=Path(args.scenario).parent, seed=args.seed,
                         duration=args.duration, source=str(args.scenario))
    except ScenarioError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    result = sim.run(out, record=not args.no_record, progress=True)
    s = result.summary
    print(f"{scenario.name}: {s['status']} after {s['sim_time']:.1f} s sim in {s['wall_time']:.1f} s "
          f"wall ({s['real_time_factor']:.1f}x real time) -> {out}")
    if s["message"]:
        print(f"  {s['message']}")
    for c in s["checks"]:
        val = "n/a" if c["value"] is None else f"{c['value']:.3g}"
        who = f" ({c['worst_vehicle']})" if c["worst_vehicle"] else ""
        print(f"  [{'PASS' if c['passed'] else 'FAIL'}] {c['name']}: {val}{who}")
    return result.exit_code


def _cmd_compare(args) -> int:
    import json

    from swarm_sim.compare import compare, table

    try:
        rows = compare(args.runs)
    except (OSError, KeyError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(table(rows))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2))
    return EXIT_OK


def _cmd_list(args) -> int:
    from controllers import CONTROLLERS
    from swarm_sim import models

    print("models:")
    for name in models.available_models():
        texts = models.texts(models.load_model(name))
        print(f"  {name:12s} ({texts.get('adapter', '?')})")
    print("controllers:")
    for name, cls in sorted(CONTROLLERS.items()):
        doc = (cls.__doc__ or "").strip().splitlines()[0] if cls.__doc__ else ""
        print(f"  {name:16s} {doc}")
    print("scenarios:")
    for path in sorted(SCENARIOS_DIR.glob("*.yaml")):
        scenario, err = _load(path)
        print(f"  {path.name:32s} {'INVALID: ' + err if err else scenario.name}")
    return EXIT_OK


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
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="swarm-sim", description="MuJoCo sandbox for "
                                     "heterogeneous robot swarms")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scenario headless")
    run.add_argument("scenario")
    run.add_argument("--out", help="run folder (default runs/<scenario name>)")
    run.add_argument("--duration", type=float, help="override the scenario's duration (s)")
    run.add_argument("--seed", type=int, help="override the scenario's seed")
    run.add_argument("--no-record", action="store_true", help="skip the rerun recording")
    run.set_defaults(fn=_cmd_run)
    val = sub.add_parser("validate", help="check a scenario file")
    val.add_argument("scenario")
    val.set_defaults(fn=_cmd_validate)
    sub.add_parser("list", help="models, controllers, scenarios").set_defaults(fn=_cmd_list)
    cmp_ = sub.add_parser("compare", help="a table of formation metrics from run folders")
    cmp_.add_argument("runs", nargs="+", help="run folders holding summary.json")
    cmp_.add_argument("--json", help="also write the rows to this JSON file")
    cmp_.set_defaults(fn=_cmd_compare)
    demo = sub.add_parser("demo", help="step a three-vehicle world and print positions")
    demo.add_argument("--duration", type=float, default=10.0, help="simulated seconds")
    demo.set_defaults(fn=_cmd_demo)
    args = parser.parse_args(argv)
    if getattr(args, "duration", None) is not None and args.duration <= 0:
        parser.error("--duration must be positive")
    return args.fn(args)


if __name__ == "__main__":
    sys.exit(main())
