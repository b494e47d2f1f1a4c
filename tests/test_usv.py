"""Catamaran USV: floating, righting and speed against hydrostatic and thrust-balance formulas."""

import numpy as np
import pytest
import trimesh

from swarm_sim import VehicleSpec, World
from swarm_sim.models import MODELS_DIR
from swarm_sim.physics.hydrostatics import submerged_moments, up_axis_in_body
from tests.scripts import load_script

MODEL = MODELS_DIR / "usv"
RHO, G, MASS = 1025.0, 9.81, 50.0
COM = np.array([-0.12166, 0.0, 0.14380])  # usv.xml inertial pos


hull = load_script(MODEL / "assets" / "make_hull.py", "make_hull")
derive = load_script(MODEL / "derive.py", "derive")
D = derive.derive()


@pytest.mark.smoke
def test_computed_draft_is_mass_over_rho_waterplane():
    # wall-sided hull: T = m / (rho A_wp); the mesh's keel sits at -T for the design mass
    assert D["design_draft"] == pytest.approx(MASS / (RHO * hull.waterplane_area()), rel=1e-12)
    mesh = trimesh.load(MODEL / "assets" / "usv_hull.stl")
    assert mesh.bounds[0, 2] == pytest.approx(-D["design_draft"], abs=1e-6)
    V, _ = submerged_moments(mesh.triangles, [[0, 0, 1]], [0.0])
    assert V[0] * RHO == pytest.approx(MASS, rel=1e-5)


@pytest.mark.smoke
def test_settles_at_its_draft_and_upright_from_a_heeled_drop():
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, 0.05), rpy=(0.2, 0.05, 0.3))])
    world.step(5000)  # 10 s
    s = world.state("usv")
    assert s.position[2] == pytest.approx(0.0, abs=2e-4)  # origin on the design waterline
    assert abs(s.rpy[0]) < 1e-4 and abs(s.rpy[1]) < 1e-4
    assert np.linalg.norm(s.vel_world) < 1e-4


def test_float_height_helper_finds_the_draft():
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None))])
    assert world.state("usv").position[2] == pytest.approx(0.0, abs=1e-4)
    heavy = World([VehicleSpec("usv", "usv", pos=(0, 0, None), overrides={"mass": 60.0})])
    # 10 kg more sinks a wall-sided hull by 10 / (rho A_wp)
    assert heavy.state("usv").position[2] == pytest.approx(-10.0 / (RHO * D["waterplane_area"]),
                                                           abs=2e-4)


@pytest.mark.parametrize("phi", [0.02, 0.05, 0.1])
def test_righting_moment_matches_wall_sided_formula(phi):
    # wall-sided formula: GZ = sin(phi) (GM + BM tan^2(phi) / 2) (e.g. Biran, Ship Hydrostatics,
    # eq. 6.7); moment = -rho g V GZ. BM = I_T / V from the waterplane outline (derive.py)
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, 0), rpy=(phi, 0, 0))])
    world.forward()
    v = world.vehicles["usv"]
    R = v.state().rotation
    buoyancy_moment = world.data.qfrc_passive[v.dof_adr + 3]  # about the origin, body x
    gravity_moment = np.cross(COM, -MASS * G * (R.T @ [0, 0, 1]))[0]
    V = MASS / RHO
    gz = np.sin(phi) * (D["GM_T"] + 0.5 * D["I_T"] / V * np.tan(phi) ** 2)
    assert buoyancy_moment + gravity_moment == pytest.approx(-RHO * G * V * gz, rel=2e-3)


def test_exact_integrator_matches_wall_sided_formula():
    # the same formula against the exact mesh integral (no table): the hull is wall-sided, so
    # this holds to rounding while the deck edge stays dry
    mesh = trimesh.load(MODEL / "assets" / "usv_hull.stl")
    for phi in (0.01, 0.05, 0.1):
        n = up_axis_in_body(phi, 0.0)
        V, S = submerged_moments(mesh.triangles, n[None], [0.0])
        assert V[0] == pytest.approx(MASS / RHO, rel=1e-5)  # heel about the centreline: V fixed
        moment = RHO * G * np.cross(S[0], n)[0] + np.cross(COM, -MASS * G * n)[0]
        gz = np.sin(phi) * (D["GM_T"] + 0.5 * D["I_T"] / V[0] * np.tan(phi) ** 2)
        assert moment == pytest.approx(-RHO * G * V[0] * gz, rel=1e-4)


@pytest.mark.smoke
@pytest.mark.parametrize("n", [40.0, 80.0, 103.0])
def test_steady_speed_is_thrust_over_linear_damping(n):
    # equal thrust T = k n^2 on both propellers against X_u = -77.55 N s/m (Otter): U = 2T/|X_u|
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None))])
    world.command("usv", propeller_speeds=[n, n])
    world.step(15000)  # 30 s >> (m - X_udot)/|X_u| = 0.7 s
    s = world.state("usv")
    assert s.vel_body[0] == pytest.approx(2 * 0.01108 * n * n / 77.5544, rel=2e-3)
    assert abs(s.vel_body[1]) < 1e-6 and abs(s.omega_body[2]) < 1e-6


def test_differential_thrust_turns_toward_the_slower_propeller():
    # Otter convention: left propeller faster -> starboard turn (negative yaw rate in FLU)
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None))])
    world.command("usv", propeller_speeds=[90.0, 60.0])
    world.step(2500)
    assert world.state("usv").omega_body[2] < -0.05


def test_thrust_allocation_round_trip():
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None))])
    v = world.vehicles["usv"]
    n = v.allocate(100.0, 10.0)
    thrust = [0.01108 * x * abs(x) if x >= 0 else 0.006445 * x * abs(x) for x in n]
    assert sum(thrust) == pytest.approx(100.0, rel=1e-9)
    assert -0.395 * thrust[0] + 0.395 * thrust[1] == pytest.approx(10.0, rel=1e-9)
    sat = v.allocate(1000.0, 0.0)
    np.testing.assert_allclose(sat, 103.93)  # Otter's maximum propeller speed


def test_heave_period_from_waterplane_stiffness():
    # undamped small heave: T = 2 pi sqrt((m - Z_wdot) / (rho g A_wp)); the model's heave damping
    # (zeta = 0.3) lengthens the damped period by 1/sqrt(1 - zeta^2)
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, 0.01))])
    z = []
    for _ in range(1000):
        world.step(1)
        z.append(world.state("usv").position[2])
    z = np.array(z)
    down = np.nonzero((z[:-1] > 0) & (z[1:] <= 0))[0]
    period = np.diff(down)[:2].mean() * world.timestep if len(down) > 2 else None
    Tn = 2 * np.pi * np.sqrt((MASS + 50.0) / (RHO * G * D["waterplane_area"]))
    assert period == pytest.approx(Tn / np.sqrt(1 - 0.3**2), rel=0.03)
