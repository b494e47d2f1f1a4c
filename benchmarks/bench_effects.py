"""The cost of each switchable effect (docs/sea-and-air.md): per-step wall time of small fleets
with one effect on, over the same fleet with none, and over MuJoCo's floor, measured in turns in
one run (2 ms steps, implicitfast, every vehicle under way).

The fleets: four USVs (waves: JONSWAP Hs 0.5 m, Tp 4 s, 24 components, spread; wind 8 m/s),
four REMUS at 20 m (waves; propeller inflow; fin stall) and four drones stacked 3 m apart over
the water 0.5 m up (downwash; ground effect).

Run: python benchmarks/bench_effects.py
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from common import floor_model, interleaved, no_callback  # noqa: E402

from swarm_sim import Environment, VehicleSpec, World  # noqa: E402
from swarm_sim.effects import Effects  # noqa: E402
from swarm_sim.physics.environment import Wind  # noqa: E402
from swarm_sim.physics.waves import WaveField  # noqa: E402

SEA = WaveField.from_spectrum("jonswap", 0.5, 4.0, np.pi / 4, spreading=4.0, components=24)
CASES = [  # (family, effect, environment with what it needs)
    ("usv", "waves", Environment(waves=SEA)),
    ("usv", "hull_wind", Environment(wind=Wind(velocity=(8.0, 0.0, 0.0)))),
    ("usv", "propeller_inflow", Environment()),
    ("remus100", "waves", Environment(waves=SEA)),
    ("remus100", "propeller_inflow", Environment()),
    ("remus100", "fin_stall", Environment()),
    ("quadrotor", "downwash", Environment()),
    ("quadrotor", "ground_effect", Environment()),
]


def fleet(model: str, effects: Effects) -> list[VehicleSpec]:
    if model == "usv":
        return [VehicleSpec(f"b{i}", "usv", pos=(10.0 * i, 0, None), vel_body=(1.0, 0, 0),
                            effects=effects) for i in range(4)]
    if model == "remus100":
        return [VehicleSpec(f"a{i}", "remus100", pos=(10.0 * i, 0, -20.0), vel_body=(1.5, 0, 0),
                            effects=effects) for i in range(4)]
    return [VehicleSpec(f"d{i}", "quadrotor", pos=(0.0, 0.0, 0.5 + 3.0 * i), keyframe="hover",
                        effects=effects) for i in range(4)]


def _under_way(world: World) -> World:
    for v in world.vehicles.values():
        if v.family == "marine" and hasattr(v, "allocate"):
            v.command(propeller_speeds=[60.0, 60.0])
        elif v.family == "marine":
            v.command(rpm=1500, rudder=0.1, stern=0.05)
    return world


def measure(model: str, effect: str, env: Environment, steps: int = 2000) -> dict:
    """Per-step times (us) of the floor, the fleet without the effect and with it."""
    worlds = {on: _under_way(World(fleet(model, Effects(**{"waves": False, effect: on})), env))
              for on in (False, True)}
    m, d = floor_model(worlds[True])

    def floor(k):
        with no_callback():
            mujoco.mj_step(m, d, nstep=k)

    t = interleaved({"floor": floor, "off": worlds[False].step, "on": worlds[True].step}, steps)
    return {"model": model, "effect": effect, **{k: v * 1e6 for k, v in t.items()},
            "on_over_off": t["on"] / t["off"], "on_over_floor": t["on"] / t["floor"]}


def table_rows(results: list[dict]) -> list[str]:
    rows = ["| fleet of four | effect | floor (us/step) | without (us/step) | with (us/step) | "
            "with / without | with / floor | cost per vehicle (us/step) |",
            "|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        rows.append(f"| {r['model']} | {r['effect']} | {r['floor']:.1f} | {r['off']:.1f} | "
                    f"{r['on']:.1f} | {r['on_over_off']:.2f} | {r['on_over_floor']:.1f} | "
                    f"{(r['on'] - r['off']) / 4:.1f} |")
    return rows


def main(argv=None) -> list[dict]:
    results = [measure(model, effect, env) for model, effect, env in CASES]
    print("\n".join(table_rows(results)))
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
