"""The physics step against MuJoCo's floor, for 1 to 100 marine vehicles, and one REMUS against
Fossen's PythonVehicleSimulator.

Per fleet size (USVs and REMUS alternating on a grid, all under way, 2 ms, implicitfast): the
floor (the same bodies and collision geoms, bare ``mj_step``, no actuators, no callback), the
same compiled model stepped bare (actuator filters, no forces), and the sandbox step (the
native passive step: fluid forces, added mass into ``d.M``, ``mj_factorM``), with the ratios
sandbox / floor and sandbox / bare measured in one run.

One REMUS: wall time per simulated second of the sandbox (2 ms steps) and of
PythonVehicleSimulator's ``remus100`` (its own 20 ms Euler step: ``dynamics`` and
``attitudeEuler``, the loop of its ``simulate`` without the growing log). That package is not on
PyPI: give its ``src`` folder with ``--pvs DIR`` (or ``PYTHON_VEHICLE_SIMULATOR=DIR``); it is
imported from there, never copied into this repository (it imports matplotlib, which swarm-sim
does not need: install it for this comparison).

Run: python benchmarks/bench_physics.py [--sizes 1 5 20 100] [--pvs DIR]
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from common import floor_model, interleaved, no_callback  # noqa: E402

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


def _commanded(world: World) -> World:
    for vid, v in world.vehicles.items():
        if vid.startswith("usv"):
            v.command(propeller_speeds=[60.0, 60.0])
        else:
            v.command(rpm=1500)
    return world


def measure(n: int, steps: int = 2000, repeats: int = 7) -> dict:
    """Per-step wall times (us) of floor, bare and sandbox for n vehicles (medians, measured in
    turns), and their ratios."""
    world = _commanded(World(fleet(n)))
    m = world.model
    floor_m, floor_d = floor_model(world)
    bare = mujoco.MjData(m)
    bare.qpos[:], bare.qvel[:], bare.act[:], bare.ctrl[:] = (world.data.qpos, world.data.qvel,
                                                           world.data.act, world.data.ctrl)

    def without_callback(model, data):
        def step(k):
            with no_callback():
                mujoco.mj_step(model, data, k)
        return step

    t = interleaved({"floor": without_callback(floor_m, floor_d), "bare": without_callback(m, bare),
                     "sim": world.step}, steps, repeats)
    t_floor, t_bare, t_sim = t["floor"], t["bare"], t["sim"]
    return {"n": n, "floor_us": t_floor * 1e6, "bare_us": t_bare * 1e6, "sim_us": t_sim * 1e6,
            "ratio_floor": t_sim / t_floor, "ratio_bare": t_sim / t_bare,
            "per_vehicle_us": (t_sim - t_bare) * 1e6 / n, "rtf": world.timestep / t_sim}


def pvs_remus_stepper(src: str):
    """step(k): k of PythonVehicleSimulator's 20 ms REMUS steps, or None without the package."""
    if not src or not Path(src).is_dir():
        return None
    sys.path.insert(0, str(Path(src).resolve()))
    from python_vehicle_simulator.lib.gnc import attitudeEuler
    from python_vehicle_simulator.vehicles import remus100

    vehicle = remus100("depthHeadingAutopilot", 30, 50, 1525, 0.5, 170)
    dt = 0.02
    eta, nu, u_actual = np.zeros(6), vehicle.nu.copy(), vehicle.u_actual.copy()
    u_control = np.array([0.0, 0.0, 1525.0])
    state = [eta, nu, u_actual]

    def step(k):  # k Euler steps of 20 ms
        eta, nu, u_actual = state
        for _ in range(k):
            nu, u_actual = vehicle.dynamics(eta, nu, u_actual, u_control, dt)
            eta = attitudeEuler(eta, nu, dt)
        state[:] = eta, nu, u_actual

    return step


def one_remus(pvs: str | None, repeats: int = 7) -> dict:
    """One REMUS under way: sandbox wall time per simulated second (2 ms) against PVS (20 ms),
    measured in turns."""
    world = _commanded(World([VehicleSpec("auv1", "remus100", pos=(0, 0, -20), vel_body=(1.5, 0, 0))]))
    steps = int(round(1.0 / world.timestep))
    steppers = {"ours": world.step}
    theirs = pvs_remus_stepper(pvs) if pvs else None
    if theirs is not None:
        steppers["pvs"] = lambda k: theirs(k // 10)  # one 20 ms step per ten of ours
    t = interleaved(steppers, steps, repeats)
    ours = t["ours"] * steps
    pvs_s = t["pvs"] * steps if theirs is not None else None
    return {"ours_s": ours, "pvs_s": pvs_s, "ratio": None if pvs_s is None else ours / pvs_s}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--sizes", type=int, nargs="+", default=[1, 5, 20, 100])
    p.add_argument("--pvs", default=os.environ.get("PYTHON_VEHICLE_SIMULATOR"),
                   help="the src folder of a PythonVehicleSimulator clone")
    args = p.parse_args(argv)
    print(f"mujoco {mujoco.__version__}, numpy {np.__version__}, timestep 2 ms, implicitfast")
    print(f"{'vehicles':>8} {'floor':>10} {'bare':>10} {'sandbox':>10} {'/floor':>7} {'/bare':>6} "
          f"{'ours/vehicle':>13} {'real time':>10}")
    for n in args.sizes:
        r = measure(n, args.steps if n <= 20 else max(200, args.steps // 4))
        print(f"{n:>8} {r['floor_us']:>7.1f} us {r['bare_us']:>7.1f} us {r['sim_us']:>7.1f} us "
              f"{r['ratio_floor']:>7.2f} {r['ratio_bare']:>6.2f} {r['per_vehicle_us']:>10.2f} us "
              f"{r['rtf']:>9.0f}x")
    r = one_remus(args.pvs)
    pvs = "not measured (give --pvs)" if r["pvs_s"] is None else \
        f"{r['pvs_s'] * 1e3:.2f} ms (ratio {r['ratio']:.2f})"
    print(f"one REMUS, wall per simulated second: sandbox at 2 ms {r['ours_s'] * 1e3:.2f} ms, "
          f"PythonVehicleSimulator at 20 ms {pvs}")


if __name__ == "__main__":
    main()
