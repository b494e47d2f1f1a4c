"""A drone that reaches the sea stops being a drone: impact reported, rotors off, the wreck
floats, the run goes on for the others."""

import numpy as np
import pytest

from swarm_sim import Environment, PhysicsOptions, VehicleSpec, World
from swarm_sim.runtime import execute, prepare

G, RHO_AIR, RHO_W = 9.81, 1.225, 1025.0
M, CDA_Z = 1.5, 0.05  # kg, m^2: the quadrotor model's mass and vertical drag area
V_WRECK, H_WRECK = 0.0025, 0.1  # m^3, m: its wreck_volume and wreck_height


def falling_impact(z0: float) -> tuple[float, float]:
    """Time (s) and speed (m/s) at which a body falling from rest at z0 (m) with quadratic drag
    1/2 rho CdA v^2 reaches z = 0: v = v_t tanh(g t / v_t), z0 - z = v_t^2 / g ln cosh(g t / v_t)."""
    vt = np.sqrt(2 * M * G / (RHO_AIR * CDA_Z))
    t = vt / G * np.arccosh(np.exp(z0 * G / vt**2))
    return float(t), float(vt * np.tanh(G * t / vt))


@pytest.mark.parametrize("integrator", ["implicitfast", "rk4"])
def test_a_drone_with_its_rotors_cut_falls_ditches_and_floats(integrator):
    world = World([VehicleSpec("uav", "quadrotor", pos=(0, 0, 20))], Environment(water_density=RHO_W),
                  PhysicsOptions(integrator=integrator))
    world.step(1500)  # 3 s
    impacts = world.new_impacts()
    assert len(impacts) == 1 and impacts[0][0] == "uav"
    _, t, v = impacts[0]
    t_ref, speed_ref = falling_impact(20.0)  # 2.159 s, 16.38 m/s
    assert t == pytest.approx(t_ref, abs=2 * world.timestep)  # detected within a step or two
    assert np.linalg.norm(v) == pytest.approx(speed_ref, rel=1e-3)  # measured: 1e-4, 2.4e-4 (rk4)
    assert world.new_impacts() == []  # reported once
    # commanded to hover afterwards: the rotors stay off
    world.command("uav", rotor_speeds=[900.0] * 4)
    world.step(2500)  # 5 s more
    s = world.state("uav")
    assert max(s.actuators.values()) < 1e-6 and world.crashed().tolist() == [True]
    # floating: rho g V f = m g with f = (h/2 - z) / h  ->  z = h/2 - m h / (rho V)
    assert s.position[2] == pytest.approx(H_WRECK / 2 - M * H_WRECK / (RHO_W * V_WRECK), abs=1e-3)
    assert np.linalg.norm(s.vel_world) < 1e-3


def test_a_ditched_drone_is_reported_and_the_run_goes_on(tmp_path):
    import rerun.chunk as rc

    data = {"name": "ditch", "duration": 6.0,
            "vehicles": {
                "uav": {"model": "quadrotor", "initial": {"pos": [0, 0, 10]}},  # rotors never spin
                "usv": {"model": "usv", "initial": {"pos": [20, 0, None]},
                        "reference": {"type": "line", "start": [20, 0, 0], "speed": 1.0},
                        "controller": {"type": "usv_los_pid", "rate": 10}}},
            "checks": [{"name": "the drone never ditches", "metric": "crashed", "vehicles": ["uav"],
                        "statistic": "max", "below": 0.5},
                       {"name": "the boat never ditches", "metric": "crashed", "vehicles": ["usv"],
                        "statistic": "max", "below": 0.5}]}
    result = execute(prepare(data), tmp_path)
    s = result.summary
    assert result.status == "checks_failed" and s["sim_time"] == pytest.approx(6.0)
    assert s["vehicle_status"] == {"uav": "crashed", "usv": "ok"}
    crash = s["metrics"]["crashes"]["uav"]
    t_ref, speed_ref = falling_impact(10.0)
    assert crash["time"] == pytest.approx(t_ref, abs=0.004)  # two 2 ms steps
    assert crash["speed"] == pytest.approx(speed_ref, rel=1e-3)  # measured: 1e-4 (implicitfast), 2.4e-4 (rk4)
    assert any("uav hit the water" in e["text"] for e in s["events"])
    assert [c["passed"] for c in s["checks"]] == [False, True]
    ts = result.timeseries
    after = ts["t"] > t_ref + 0.1
    assert np.all(ts["uav/crashed"][after] == 1.0) and np.all(ts["uav/crashed"][ts["t"] < t_ref] == 0.0)
    assert ts["usv/vel_body"][-1, 0] > 0.5  # the boat kept going after the crash
    logged = [c.entity_path for c in rc.RrdReader(tmp_path / "recording.rrd").stream()]
    assert "/events/encounters" in logged and "/events/markers" in logged
