"""The measured tables of docs/sea-and-air.md, generated from real runs: the USV's heave
response in regular waves, the steady speeds with and without propeller inflow, the downwash
and ground effect at their model's distances, and the cost of each effect (bench_effects).

Run: python benchmarks/sea_reports.py   (about two minutes)
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")
sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_effects  # noqa: E402
import numpy as np  # noqa: E402
from seed_reports import DOCS, write_tables  # noqa: E402

from swarm_sim import Environment, VehicleSpec, World  # noqa: E402
from swarm_sim.effects import Effects  # noqa: E402
from swarm_sim.evaluation.seakeeping import heave_response  # noqa: E402
from swarm_sim.native import effects as fx  # noqa: E402

G = 9.81


def rao_table() -> str:
    omega_n = np.sqrt(1025 * G * 0.868 / 100.0)
    rows = [f"ω_n = sqrt(ρ g A_wp / (m + A33)) = {omega_n:.2f} rad/s (T = {2 * np.pi / omega_n:.2f} s).", "",
            "| ω (rad/s) | period (s) | wavelength (m) | RAO head seas | phase | RAO beam seas | phase |",
            "|---:|---:|---:|---:|---:|---:|---:|"]
    for w in (0.79, 1.57, 3.14, 4.83, 6.28, 7.5, 8.5, 9.34, 10.2, 12.6):
        T = 2 * np.pi / w
        head, beam = heave_response(T, 0.0), heave_response(T, 90.0)
        rows.append(f"| {w:.2f} | {T:.2f} | {G * T * T / (2 * np.pi):.2f} | {head[0]:.3f} | "
                    f"{head[1]:.0f}° | {beam[0]:.3f} | {beam[1]:.0f}° |")
    return "\n".join(rows)


def _hold_level(world, seconds: float, dt: float = 0.1) -> None:
    n = int(round(dt / world.timestep))
    for _ in range(int(seconds / dt)):
        s = world.state("auv")
        world.command("auv", torque_y=-20 * s.rpy[1] - 10 * s.omega_body[1],
                      torque_z=-20 * s.rpy[2] - 10 * s.omega_body[2])
        world.step(n)


def _speed_row(label: str, u: dict) -> str:
    return f"| {label} | {u[False]:.3f} m/s | {u[True]:.3f} m/s | {100 * (u[True] / u[False] - 1):+.0f} % |"


def speed_table() -> str:
    rows = ["| vehicle, command | steady speed, thrust k n² | with K_T(J) inflow | change |",
            "|---|---:|---:|---:|"]
    for label, rpm in (("REMUS, 1500 rpm", 1500.0), ("REMUS, 1000 rpm", 1000.0)):
        u = {}
        for on in (False, True):
            world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20),
                                       overrides={"displaced_volume": 30.479 / 1030.0},
                                       effects=Effects(propeller_inflow=on))],
                          Environment(water_density=1030.0))
            world.command("auv", rpm=rpm)
            _hold_level(world, 90.0)
            u[on] = world.state("auv").vel_body[0]
        rows.append(_speed_row(label, u))
    for label, n in (("USV, both propellers 103.9 rad/s", 103.93), ("USV, both 60 rad/s", 60.0)):
        u = {}
        for on in (False, True):
            world = World([VehicleSpec("b", "usv", pos=(0, 0, None), effects=Effects(propeller_inflow=on))])
            world.command("b", propeller_speeds=[n, n])
            world.step(15000)
            u[on] = world.state("b").vel_body[0]
        rows.append(_speed_row(label, u))
    return "\n".join(rows)


def _vertical(world, vid):
    v = world.vehicle(vid)
    return world.data.qfrc_passive[v.dof_adr + 2]


def rotor_table() -> str:
    rows = ["| drone below another, dz (m) | downwash force (N) | share of the hover thrust |",
            "|---:|---:|---:|"]
    for dz in (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0):
        f = {}
        for on in (False, True):
            world = World([VehicleSpec("low", "quadrotor", pos=(0, 0, 30), keyframe="hover",
                                       effects=Effects(downwash=on)),
                           VehicleSpec("up", "quadrotor", pos=(0, 0, 30 + dz), keyframe="hover")])
            f[on] = _vertical(world, "low")
        loss = f[False] - f[True]
        rows.append(f"| {dz:g} | {loss:.2f} | {loss / (1.5 * G):.3f} |")
    rows += ["", "| rotor height over the water (m) | thrust gain at hover speed | T / T∞ |",
             "|---:|---:|---:|"]
    for z in (0.04, 0.1, 0.2, 0.3, 0.5, 1.0):
        f = {}
        for on in (False, True):
            world = World([VehicleSpec("d", "quadrotor", pos=(0, 0, z - 0.023), keyframe="hover",
                                       effects=Effects(ground_effect=on))])
            f[on] = _vertical(world, "d")
        rows.append(f"| {z:g} | {f[True] - f[False]:.2f} N | {f[True] / f[False]:.3f} |")
    return "\n".join(rows)


def lift_table() -> str:
    rows = ["| angle of attack | C_L (stall model) | c_Lα α (linear) | ratio |", "|---:|---:|---:|---:|"]
    for deg in (2, 5, 10, 12, 13, 15, 18, 20, 25, 30):
        a = np.deg2rad(deg)
        cl = fx.lift_coefficient(a, 3.12, np.deg2rad(15), 50.0)
        rows.append(f"| {deg}° | {cl:.3f} | {3.12 * a:.3f} | {cl / (3.12 * a):.2f} |")
    return "\n".join(rows)


def main() -> None:
    tables = {"sea-rao": rao_table(), "sea-speeds": speed_table(), "sea-rotors": rotor_table(),
              "sea-lift": lift_table(),
              "sea-costs": "\n".join(bench_effects.table_rows(bench_effects.main([])))}
    write_tables(DOCS / "sea-and-air.md", tables, "generated by python benchmarks/sea_reports.py")
    for key, table in tables.items():
        print(f"\n{key}\n{table}")


if __name__ == "__main__":
    main()
