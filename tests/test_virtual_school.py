"""Seed 002's controller: the potential, the spherical coordinates, the prior model, the signs."""

import numpy as np
import pytest

from swarm_sim.api import Observation, Target
from swarm_sim.controllers.virtual_school import (
    PRESTERO,
    VirtualSchool,
    basis,
    basis_weights,
    bump,
    potential,
    potential_slope,
    spherical,
)


def test_bump_is_one_then_decays_smoothly_to_zero():
    h = 0.9
    assert bump([0.0, 0.5, 0.8999], h) == pytest.approx([1, 1, 1])
    assert bump([1.0, 1.2, -0.1], h)[:2] == pytest.approx([0, 0])
    xi = np.linspace(h, 1.0, 201)
    r = bump(xi, h)
    assert r[0] == pytest.approx(1.0) and np.all(np.diff(r) <= 1e-15)  # eq. 19: monotone on [h, 1]


def test_potential_matches_its_closed_form_and_its_slope():
    a, c_o, h = 200.0, 3.0, 0.9
    # for zeta < h a (rho = 1): f(z1) - f(z2) = c_o (a (1/z1 - 1/z2) - ln(z2 / z1))  (eq. 18)
    z1, z2 = 20.0, 150.0
    diff = potential(z1, a, c_o, h)[0] - potential(z2, a, c_o, h)[0]
    assert diff == pytest.approx(c_o * (a * (1 / z1 - 1 / z2) - np.log(z2 / z1)), rel=1e-4)
    assert potential(a, a, c_o, h)[0] == 0.0 and potential(250.0, a, c_o, h)[0] == 0.0
    z = np.array([10.0, 60.0, 185.0])
    numeric = (potential(z + 1e-3, a, c_o, h) - potential(z - 1e-3, a, c_o, h)) / 2e-3
    assert potential_slope(z, a, c_o, h) == pytest.approx(numeric, rel=1e-3)
    assert np.all(potential_slope(z, a, c_o, h) < 0)  # decreasing: repulsive


@pytest.mark.parametrize("uvw,theta,psi", [((1.5, 0.0, 0.0), 0.2, 1.0), ((1.4, 0.2, -0.1), 0.1, -2.0),
                                           ((1.0, -0.3, 0.25), -0.3, 3.0)])
def test_spherical_angles_are_the_world_velocity_direction(uvw, theta, psi):
    # NED velocity of an FRD body velocity with zero roll: R = Rz(psi) Ry(theta) (Fossen eq. 2.18)
    cth, sth, cps, sps = np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    R = np.array([[cps * cth, -sps, cps * sth], [sps * cth, cps, sps * sth], [-sth, 0, cth]])
    vel = R @ np.asarray(uvw)
    ul, _, _, th_l, ps_l = spherical(*uvw, theta, psi)
    e = np.array([np.cos(th_l) * np.cos(ps_l), np.cos(th_l) * np.sin(ps_l), -np.sin(th_l)])
    assert ul == pytest.approx(np.linalg.norm(vel))
    assert e * ul == pytest.approx(vel, abs=1e-12)  # theta_l climbs: z_ned = -sin(theta_l)


def test_prior_model_is_prestero_surge_deceleration():
    # coasting straight at 1.5 m/s: u' = X_u|u| u^2 / (m - X_udot) (Prestero 2001, App. B)
    W = basis_weights()
    phi = basis(1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    c = PRESTERO
    assert W["ul"] @ phi["ul"] == pytest.approx(c["X_uu"] * 2.25 / (c["m"] - c["X_udot"]))
    # pitched 0.1 rad, the righting moment -z_g W sin(theta) / (I_yy - M_qdot)
    phi = basis(1.5, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0)
    assert W["q"] @ phi["q"] == pytest.approx(-c["z_g"] * c["W"] * np.sin(0.1) / (c["I_yy"] - c["M_qdot"]))


def test_prior_surge_model_matches_the_simulated_remus(tmp_path):
    # the controller's f_u against the plant: the REMUS coasting at 1.5 m/s in MuJoCo
    from swarm_sim.vehicles.base import VehicleSpec
    from swarm_sim.world import PhysicsOptions, World

    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -50), vel_body=(1.5, 0, 0),
                               overrides={"displaced_volume": 0.029591})],
                  physics=PhysicsOptions(0.001, "rk4"))
    world.step(10)
    u0 = world.state("auv").vel_body[0]
    world.step(10)
    measured = (world.state("auv").vel_body[0] - u0) / 0.01
    predicted = basis_weights()["ul"] @ basis(u0, 0, 0, 0, 0, 0, 0, 0, 0, 0)["ul"]
    # same published coefficients on both sides; 1 % covers the finite-difference estimate
    assert measured == pytest.approx(predicted, rel=0.01)


def _obs(obstacles=None):
    return Observation(t=0.0, position=np.array([0.0, 0.0, -100.0]), velocity=np.array([1.5, 0.0, 0.0]),
                       rpy=np.zeros(3), vel_body=np.array([1.5, 0.0, 0.0]), omega_body=np.zeros(3),
                       obstacles=obstacles)


def _step(ctrl, obstacles=None):
    target = Target(np.array([15.0, 0.0, -100.0]), np.array([1.5, 0.0, 0.0]))
    return ctrl.step(0.0, _obs(obstacles), {}, target)


def test_on_its_slot_it_cruises_with_fins_centred():
    ctrl = VirtualSchool("auv", {}, 0.05)
    cmd = _step(ctrl)
    assert ctrl.signals["distance_error"] == pytest.approx(0.0)
    assert abs(cmd["rudder"]) < 1e-9 and abs(cmd["stern"]) < 0.05
    # u_le = 0 and no obstacle: the thrust cancels the prior drag estimate, which starts at half
    # Prestero's (W_0 = 0.5 W): 0.5 |X_u|u|| u^2 = 0.5 x 1.62 x 1.5^2 N
    assert cmd["force_x"] == pytest.approx(0.5 * 1.62 * 1.5**2, rel=1e-9)


@pytest.mark.parametrize("side", [+1, -1])
def test_obstacle_to_one_side_turns_the_vehicle_away(side):
    # cells 40 m ahead and 20 m to the left (side +1, ENU y > 0) must turn it right: in
    # Prestero's signs a positive rudder turns to port, so the rudder goes negative
    cells = np.array([[40.0, 20.0 * side, -100.0 + dz] for dz in (-5.0, 0.0, 5.0)])
    free = VirtualSchool("auv", {}, 0.05)
    _step(free)
    ctrl = VirtualSchool("auv", {}, 0.05)
    cmd = _step(ctrl, cells)
    assert ctrl.signals["obstacle_cells"] == 3 and ctrl.signals["repulsion"] > 0
    assert np.sign(cmd["rudder"]) == -side
    assert ctrl.signals["alpha_r"] * side > 0  # FRD yaw rate: positive turns to starboard


def test_obstacle_below_pitches_the_vehicle_up():
    cells = np.array([[40.0, dy, -120.0] for dy in (-5.0, 0.0, 5.0)])
    ctrl = VirtualSchool("auv", {}, 0.05)
    cmd = _step(ctrl, cells)
    assert ctrl.signals["alpha_q"] > 0  # FRD pitch rate: nose up
    assert cmd["stern"] < 0  # Prestero: a positive stern plane pitches the nose down


def test_without_avoidance_gain_obstacles_are_ignored():
    cells = np.array([[40.0, 20.0, -100.0]])
    ctrl = VirtualSchool("auv", {"gamma_ob": 0.0}, 0.05)
    cmd = _step(ctrl, cells)
    assert ctrl.signals["repulsion"] == 0.0 and abs(cmd["rudder"]) < 1e-9
