"""Quadrotor physics against the rotor model's closed forms (docs/references.md, quadrotor checks)."""

import numpy as np
import pytest

from swarm_sim import Environment, PhysicsOptions, VehicleSpec, Wind, World

K_F = 5.84e-6  # N/(rad/s)^2, PX4 Iris
K_M = 3.504e-7
MASS = 1.5
G = 9.81


def make(**kw):
    return World([VehicleSpec("uav", "quadrotor", pos=(0, 0, 10), **kw)])


def set_rotors(world, w):
    q = world.vehicles["uav"]
    q.command(rotor_speeds=w)
    world.data.act[q.rotor_act] = w  # start the motors at speed (no lag transient)


@pytest.mark.smoke
def test_hover_speed_formula():
    q = make().vehicles["uav"]
    assert q.hover_speed(G) == pytest.approx(np.sqrt(MASS * G / (4 * K_F)), rel=1e-12)
    assert q.hover_speed(G) == pytest.approx(793.68, abs=0.01)  # sqrt(m g / (4 k_f)) = 793.7 rad/s


@pytest.mark.smoke
@pytest.mark.parametrize("integrator", ["implicitfast", "euler", "rk4"])
def test_hover_holds_altitude_and_attitude(integrator):
    world = World([VehicleSpec("uav", "quadrotor", pos=(0, 0, 10), keyframe="hover")],
                  physics=PhysicsOptions(integrator=integrator))
    set_rotors(world, [world.vehicles["uav"].hover_speed()] * 4)
    world.step(5000)  # 10 s
    s = world.state("uav")
    assert abs(s.position[2] - 10) < 1e-6 and np.abs(s.position[:2]).max() < 1e-9
    assert np.abs(s.rpy).max() < 1e-9 and np.abs(s.omega_body).max() < 1e-9


def test_yaw_torques_cancel_at_hover():
    world = make()
    q = world.vehicles["uav"]
    set_rotors(world, [q.hover_speed()] * 4)
    world.forward()
    wrench = q.B @ (np.full(4, q.hover_speed()) ** 2)
    assert wrench[5] == pytest.approx(0.0, abs=1e-12)  # two ccw, two cw rotors
    assert wrench[2] == pytest.approx(MASS * G, rel=1e-12)
    np.testing.assert_allclose(world.data.qacc[3:6], 0, atol=1e-12)


def test_single_rotor_yaw_reaction_sign():
    # rotor 0 spins counter-clockwise about +z: its reaction torque on the body is -k_m w^2
    q = make().vehicles["uav"]
    w2 = np.array([1e5, 0, 0, 0])
    assert (q.B @ w2)[5] == pytest.approx(-K_M * 1e5, rel=1e-12)


@pytest.mark.smoke
@pytest.mark.parametrize("delta", [-100.0, 50.0, 200.0])
def test_collective_step_vertical_acceleration(delta):
    world = make()
    q = world.vehicles["uav"]
    set_rotors(world, [q.hover_speed() + delta] * 4)
    world.forward()
    expected = 4 * K_F * (q.hover_speed() + delta) ** 2 / MASS - G
    assert world.data.qacc[2] == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_motor_lag_is_first_order():
    # MuJoCo's exact filter: w(t) = w_c (1 - exp(-t / tau)), tau = 0.02 s (quadrotor.xml)
    world = make()
    world.vehicles["uav"].command(rotor_speeds=[800.0] * 4)
    world.step(10)  # 0.02 s
    w = world.state("uav").actuators["rotor_0"]
    assert w == pytest.approx(800.0 * (1 - np.exp(-1.0)), rel=1e-6)


def test_mixer_round_trip_and_saturation():
    q = make().vehicles["uav"]
    torque = np.array([0.2, -0.1, 0.03])
    w = q.mix(16.0, torque)
    np.testing.assert_allclose(q.B[2:6] @ w**2, [16.0, *torque], rtol=1e-10)
    assert np.all(q.mix(1000.0, [0, 0, 0]) <= 1100.0)  # PX4 max rotor speed


@pytest.mark.smoke
@pytest.mark.parametrize("wind", [(3.0, 0.0, 0.0), (0.0, -5.0, 0.0)])
def test_drag_of_a_hovering_quadrotor_in_wind_is_the_closed_form(wind):
    # at rest, level, rotors at hover in a horizontal wind w: rotor drag c_d (sum of omega) w
    # (PX4's rotorDragCoefficient times the rotor speeds, along the in-plane airspeed) plus body
    # drag 1/2 rho CdA |w| w, both pushing downwind: a = F / m (quadrotor.xml's coefficients)
    world = World([VehicleSpec("uav", "quadrotor", pos=(0, 0, 10))],
                  environment=Environment(wind=Wind(velocity=wind)))
    q = world.vehicles["uav"]
    set_rotors(world, [q.hover_speed()] * 4)
    world.forward()
    w = np.array(wind)
    rho = world.environment.air_density
    force = 1.75e-4 * 4 * q.hover_speed() * w + 0.5 * rho * np.array([0.025, 0.025, 0.05]) * np.abs(w) * w
    np.testing.assert_allclose(world.data.qacc[:3], force / MASS, rtol=1e-9, atol=1e-12)


@pytest.mark.smoke
def test_wind_drags_a_hovering_quadrotor_downwind():
    # steady drift: the only horizontal force is drag, which vanishes when the vehicle moves
    # with the air, so the vehicle approaches the wind speed
    world = World([VehicleSpec("uav", "quadrotor", pos=(0, 0, 10))],
                  environment=Environment(wind=Wind(velocity=(3.0, 0.0, 0.0))))
    q = world.vehicles["uav"]
    set_rotors(world, [q.hover_speed()] * 4)
    world.step(10000)
    v = world.state("uav").vel_world
    assert v[0] == pytest.approx(3.0, abs=0.05) and abs(v[1]) < 1e-9
