"""Controllers alone (no MuJoCo) and in closed loop on the real vehicles."""

import sys

import numpy as np
import pytest

from swarm_sim.api import Observation, Target
from swarm_sim.plugins import available, controller_class


def make(name, vehicle_id, params, dt):
    return controller_class(name)(vehicle_id, params, dt)

G = 9.81


def obs(pos=(0, 0, 0), vel=(0, 0, 0), rpy=(0, 0, 0), vel_body=None, omega=(0, 0, 0)):
    vel = np.asarray(vel, float)
    return Observation(0.0, np.asarray(pos, float), vel, np.asarray(rpy, float),
                       vel if vel_body is None else np.asarray(vel_body, float),
                       np.asarray(omega, float))


def test_controllers_do_not_load_mujoco():
    import subprocess

    code = ("import sys, swarm_sim.controllers, swarm_sim.frames, swarm_sim.references; "
            "print('mujoco' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_controllers_import_only_the_api_and_pure_helpers():
    # controllers/ may use swarm_sim.api and the pure-numpy helpers, nothing of the engine
    import ast
    from pathlib import Path

    allowed = {"swarm_sim.api", "swarm_sim.frames", "swarm_sim.physics.aerodynamics",
               "swarm_sim.expressions", "swarm_sim.compiled_math"}
    for path in sorted((Path(__file__).resolve().parents[1] / "controllers").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [node.module] if isinstance(node, ast.ImportFrom) and node.module else \
                [a.name for a in node.names] if isinstance(node, ast.Import) else []
            for name in names:
                if name.startswith("swarm_sim.controllers"):
                    continue  # one law built on another
                if name.startswith(("swarm_sim", "mujoco", "dm_control")):
                    assert name in allowed, f"{path.name} imports {name}"


def test_registry_names():
    assert {"quadrotor_pid", "usv_los_pid", "auv_los_pid"} <= set(available())
    with pytest.raises(ValueError, match="unknown parameter"):
        make("usv_los_pid", "x", {"kp": 1.0}, 0.1)


def test_quadrotor_pid_at_its_setpoint_asks_for_the_weight():
    c = make("quadrotor_pid", "q", {}, 0.004)
    cmd = c.step(0.0, obs(pos=(1, 2, 3)), {}, Target(np.array([1.0, 2, 3])))
    assert cmd["thrust"] == pytest.approx(1.5 * G, rel=1e-9)
    np.testing.assert_allclose(cmd["torque"], 0, atol=1e-12)


def test_quadrotor_pid_tilts_toward_the_target():
    c = make("quadrotor_pid", "q", {}, 0.004)
    c.step(0.0, obs(), {}, Target(np.array([5.0, 0, 0])))
    assert c.signals["pitch_cmd"] > 0.1  # FLU: positive pitch tilts the thrust forward (+x)
    c = make("quadrotor_pid", "q", {}, 0.004)
    c.step(0.0, obs(), {}, Target(np.array([0.0, 5, 0])))
    assert c.signals["roll_cmd"] < -0.1  # negative roll tilts the thrust to the left (+y)


@pytest.mark.parametrize("name", ["usv_los_pid", "auv_los_pid"])
def test_los_guidance_geometry(name):
    c = make(name, "v", {}, 0.1)
    moving_east = np.array([1.0, 0, 0])
    c.step(0.0, obs(), {}, Target(np.array([0.0, 0, 0]), moving_east))
    assert c.signals["psi_d"] == pytest.approx(0.0)  # on the path: steer along it
    c.step(0.0, obs(), {}, Target(np.array([0.0, 4, 0]), moving_east))
    assert c.signals["psi_d"] > 0.2  # the path lies to the left: turn left (ENU, ccw)
    c.step(0.0, obs(), {}, Target(np.array([10.0, 0, 0]), moving_east))
    assert c.signals["u_d"] > 1.0  # behind the target: go faster than it
    c.step(0.0, obs(), {}, Target(np.array([0.0, -10, 0])))  # a target at rest
    assert c.signals["psi_d"] == pytest.approx(-np.pi / 2)


def test_auv_depth_sign():
    c = make("auv_los_pid", "v", {}, 0.1)
    cmd = c.step(0.0, obs(pos=(0, 0, -20), vel_body=(1.5, 0, 0)), {},
                 Target(np.array([0.0, 0, -40]), np.array([1.5, 0, 0])))
    assert c.signals["theta_d"] > 0 and cmd["torque_y"] > 0  # deeper target: nose down


def closed_loop(data, duration):
    from swarm_sim.runtime import execute, prepare

    return execute(prepare(data, duration=duration), record=False).timeseries


def test_quadrotor_pid_flies_a_5m_step():
    ts = closed_loop({"name": "step", "duration": 8,
                      "vehicles": {"q": {"model": "quadrotor", "keyframe": "hover",
                                         "initial": {"pos": [0, 0, 10]},
                                         "controller": {"type": "quadrotor_pid", "rate": 250},
                                         "reference": {"type": "point", "position": [5, 0, 12]}}}}, 8)
    # a step response: under 5 % overshoot, within 0.15 m of the target after 8 s
    assert ts["q/position"][:, 0].max() < 5.25
    np.testing.assert_allclose(ts["q/position"][-1], [5, 0, 12], atol=0.15)


def test_usv_baseline_reaches_a_waypoint_and_auv_holds_depth():
    ts = closed_loop({"name": "wp", "duration": 60, "environment": {"water_density": 1030.0},
                      "vehicles": {
                          "u": {"model": "usv", "initial": {"pos": [0, 0, None]},
                                "controller": {"type": "usv_los_pid", "rate": 10},
                                "reference": {"type": "point", "position": [30, 20, 0]}},
                          "a": {"model": "remus100",
                                "initial": {"pos": [0, 50, -20], "vel_body": [1.5, 0, 0]},
                                "overrides": {"displaced_volume": 0.029591},
                                "controller": {"type": "auv_los_pid", "rate": 10},
                                "reference": {"type": "line", "start": [0, 50, -30], "speed": 1.5}}}}, 60)
    assert np.linalg.norm(ts["u/position"][-1][:2] - [30, 20]) < 1.5  # within the hold radius
    depth = -ts["a/position"][:, 2]
    assert depth[-1] == pytest.approx(30, abs=0.5)
    assert np.max(depth) < 32  # no large overshoot
    assert abs(ts["a/position"][-1][1] - 50) < 1.0  # on the line's track


def test_quadrotor_pid_rotor_speed_output_matches_the_vehicle_mixer():
    # the controller's nominal mixer (Iris) and the vehicle's own mixer agree
    from swarm_sim import VehicleSpec, World

    c = make("quadrotor_pid", "q", {"output": "rotor_speeds"}, 0.004)
    cmd = c.step(0.0, obs(pos=(0, 0, 10)), {}, Target(np.array([0.5, -0.3, 10.2])))
    wrench = make("quadrotor_pid", "q", {}, 0.004).step(
        0.0, obs(pos=(0, 0, 10)), {}, Target(np.array([0.5, -0.3, 10.2])))
    quad = World([VehicleSpec("q", "quadrotor", pos=(0, 0, 10))]).vehicles["q"]
    np.testing.assert_allclose(cmd["rotor_speeds"], quad.mix(wrench["thrust"], wrench["torque"]),
                               rtol=1e-9)
    hover = make("quadrotor_pid", "q", {"output": "rotor_speeds"}, 0.004).step(
        0.0, obs(pos=(0, 0, 10)), {}, Target(np.array([0.0, 0, 10])))
    np.testing.assert_allclose(hover["rotor_speeds"], quad.hover_speed(), rtol=1e-9)
