"""CyberShip II-class vessel: draft, stability and speed against closed forms from its hull and
the CyberShip II damping polynomial (Skjetne, Smogeli and Fossen 2004)."""

import numpy as np
import pytest
import trimesh
from scipy.optimize import brentq

from swarm_sim import VehicleSpec, World
from swarm_sim.models import MODELS_DIR
from swarm_sim.physics.hydrostatics import submerged_moments, up_axis_in_body
from tests.scripts import load_script

MODEL = MODELS_DIR / "cybership2"
RHO, G = 1025.0, 9.81


hull = load_script(MODEL / "assets" / "make_hull.py", "cs2_make_hull")
derive = load_script(MODEL / "derive.py", "cs2_derive")
D = derive.derive()
MASS = D["mass"]
COM = np.array([D["com_x"], 0.0, D["com_z"]])


def vessel(**kw):
    return World([VehicleSpec("cs2", "cybership2", pos=(0, 0, None), **kw)])


@pytest.mark.smoke
def test_design_draft_is_mass_over_rho_waterplane_and_it_floats_level():
    # wall-sided hull: T = m / (rho A_wp); its centre of flotation is at x_g, so no trim
    assert D["draft"] == pytest.approx(MASS / (RHO * hull.waterplane_area()), rel=1e-12)
    mesh = trimesh.load(MODEL / "assets" / "cybership2_hull.stl")
    assert mesh.bounds[0, 2] == pytest.approx(-D["draft"], abs=1e-6)
    assert mesh.bounds[1, 0] - mesh.bounds[0, 0] == pytest.approx(1.255, abs=1e-6)  # CS2's L (STL float32)
    assert mesh.bounds[1, 1] - mesh.bounds[0, 1] == pytest.approx(0.29, abs=1e-6)  # and B
    world = vessel(rpy=(0.1, 0.02, 0.0))
    world.step(5000)  # 10 s
    s = world.state("cs2")
    assert s.position[2] == pytest.approx(0.0, abs=2e-4)  # origin on the design waterline
    assert abs(s.rpy[0]) < 1e-4 and abs(s.rpy[1]) < 1e-4


@pytest.mark.parametrize("mass,x_g", [(20.0, 0.05), (43.0, 0.136)])
def test_a_table_1_vessel_sinks_to_its_draft_and_trims_by_the_closed_form(mass, x_g):
    # heavier: sinks by (m - m0) / (rho A_wp); CG ahead of the centre of flotation: trims by
    # the head by tan(theta) = (x_g - LCF) / GM_L (small-angle, wall-sided: LCF fixed)
    over = derive.instance_overrides(mass, 1.9, x_g)
    world = vessel(overrides=over)
    world.step(10000)  # 20 s
    s = world.state("cs2")
    hs = derive.hydrostatics(mass, derive.KG)
    # the origin's height at zero trim, then the pitch about the centre of flotation (x = LCF)
    sink = -(mass - MASS) / (RHO * D["waterplane_area"])
    theta = np.arctan((x_g - D["LCF"]) / hs["GM_L"])
    assert s.rpy[1] == pytest.approx(theta, rel=0.03, abs=2e-4)  # bow down: positive FLU pitch
    assert s.position[2] - np.sin(s.rpy[1]) * D["LCF"] == pytest.approx(sink, abs=5e-4)


@pytest.mark.parametrize("phi", [0.02, 0.05, 0.1])
def test_righting_moment_matches_the_wall_sided_formula(phi):
    # GZ = sin(phi) (GM + BM tan^2(phi) / 2) (Biran, Ship Hydrostatics, eq. 6.7), exact mesh
    # integral and the interpolated table the step uses
    mesh = trimesh.load(MODEL / "assets" / "cybership2_hull.stl")
    n = up_axis_in_body(phi, 0.0)
    V, S = submerged_moments(mesh.triangles, n[None], [0.0])
    assert V[0] == pytest.approx(MASS / RHO, rel=1e-5)
    gz = np.sin(phi) * (D["GM_T"] + 0.5 * D["BM_T"] * np.tan(phi) ** 2)
    moment = RHO * G * np.cross(S[0], n)[0] + np.cross(COM, -MASS * G * n)[0]
    assert moment == pytest.approx(-RHO * G * V[0] * gz, rel=1e-4)
    world = World([VehicleSpec("cs2", "cybership2", pos=(0, 0, 0), rpy=(phi, 0, 0))])
    world.forward()
    v = world.vehicles["cs2"]
    R = v.state().rotation
    buoyancy = world.data.qfrc_passive[v.dof_adr + 3]
    gravity = np.cross(COM, -MASS * G * (R.T @ [0, 0, 1]))[0]
    assert buoyancy + gravity == pytest.approx(-RHO * G * V[0] * gz, rel=3e-3)


def cs2_surge_speed(thrust: float) -> float:
    """Root of X_u u + X_u|u| u|u| + X_uuu u^3 + thrust = 0 (CyberShip II, Skjetne et al. 2004)."""
    c = derive.CS2
    return brentq(lambda u: c["X_u"] * u + c["X_u|u|"] * u * abs(u) + c["X_uuu"] * u**3 + thrust,
                  0.0, 5.0)


@pytest.mark.parametrize("n", [100.0, 150.0, 209.0])
def test_steady_surge_speed_is_the_root_of_the_cs2_damping_polynomial(n):
    # CyberShip II with its Munk moment is course-unstable (sway-yaw eigenvalue +0.65 1/s at
    # 0.5 m/s, README), so a weak 10 Hz heading hold on the tunnel thrusters (a pure moment:
    # T_bow = -T_stern) keeps the straight line; it pushes nothing in surge
    world = vessel()
    k = D["tunnel.kT"]
    for _ in range(800):  # 80 s: more than 10 time constants (m - X_udot) / (dX/du) (<= 7 s)
        s = world.state("cs2")
        N = -2.0 * s.rpy[2] - 2.0 * s.omega_body[2]  # N m
        tb = N / 0.9  # bow at x = 0.50, stern at -0.40: N = 0.9 T_bow
        nb = np.sign(tb) * np.sqrt(abs(tb) / k)
        world.command("cs2", thruster_speeds=[n, n, nb, -nb])
        world.step(50)
    s = world.state("cs2")
    thrust = 2 * D["main.kT_pos"] * n * n
    assert s.vel_body[0] == pytest.approx(cs2_surge_speed(thrust), rel=1e-3)
    assert abs(s.rpy[2]) < 1e-4


def test_allocation_gives_the_wrench_asked_for():
    world = vessel()
    v = world.vehicles["cs2"]
    n = v.allocate(1.2, 0.3, -0.1)
    k = np.where(n >= 0, [p["kT_pos"] for p in v.props], [p["kT_neg"] for p in v.props])
    T = k * n * np.abs(n)
    # main propellers at y = +-0.08 m along x; tunnel thrusters at x = 0.50, -0.40 m along y
    X, Y = T[0] + T[1], T[2] + T[3]
    N = -0.08 * T[0] + 0.08 * T[1] + 0.50 * T[2] - 0.40 * T[3]
    np.testing.assert_allclose([X, Y, N], [1.2, 0.3, -0.1], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(v.allocate(100.0, 0.0, 0.0)[:2], derive.N_MAX)  # saturates


def test_a_saturated_thruster_is_held_and_the_others_take_up_the_rest():
    # a sideways push with a yaw moment: plain least squares would ask 0.62 N of the 0.5 N bow
    # thruster; it is held at its limit and the stern thruster and main propellers make up the
    # sway force and the yaw moment as far as they can. achieved = B T exactly
    world = vessel()
    v = world.vehicles["cs2"]
    n = v.allocate(0.0, 0.9, 0.2)
    k = np.where(n >= 0, [p["kT_pos"] for p in v.props], [p["kT_neg"] for p in v.props])
    T = k * n * np.abs(n)
    assert n[2] == pytest.approx(derive.N_MAX)  # the bow thruster at its limit
    X, Y = T[0] + T[1], T[2] + T[3]
    N = -0.08 * T[0] + 0.08 * T[1] + 0.50 * T[2] - 0.40 * T[3]
    got = v.achieved
    np.testing.assert_allclose([got["force_x"], got["force_y"], got["torque_z"]], [X, Y, N],
                               rtol=1e-9, atol=1e-12)
    assert Y == pytest.approx(0.9, rel=1e-9)  # sway still met: the stern thruster took more
    plain = np.linalg.pinv(np.array([[1, 1, 0, 0], [0, 0, 1, 1], [-0.08, 0.08, 0.5, -0.4]])) \
        @ [0.0, 0.9, 0.2]
    assert plain[2] > 0.5  # what plain least squares would have asked of the bow thruster


def test_heave_period_from_waterplane_stiffness():
    # T = 2 pi sqrt((m - Z_wdot) / (rho g A_wp)), lengthened by 1/sqrt(1 - zeta^2), zeta = 0.3
    world = World([VehicleSpec("cs2", "cybership2", pos=(0, 0, 0.01))])
    z = []
    for _ in range(1000):
        world.step(1)
        z.append(world.state("cs2").position[2])
    z = np.array(z)
    down = np.nonzero((z[:-1] > 0) & (z[1:] <= 0))[0]
    period = np.diff(down)[:2].mean() * world.timestep
    Tn = 2 * np.pi * np.sqrt((MASS - D["Z_wdot"]) / (RHO * G * D["waterplane_area"]))
    assert period == pytest.approx(Tn / np.sqrt(1 - 0.3**2), rel=0.03)


def _active_set_reference(B, t_lo, t_hi, tau):
    """The allocation written out in numpy (the vessels' allocation before the compiled kernel):
    least squares with np.linalg.pinv on the free columns, thrusters past a limit fixed there."""
    T = np.zeros(B.shape[1])
    free = np.ones(B.shape[1], bool)
    for _ in range(B.shape[1]):
        T[free] = np.linalg.pinv(B[:, free]) @ (tau - B[:, ~free] @ T[~free])
        over = free & ((T < t_lo) | (T > t_hi))
        if not over.any():
            break
        T = np.clip(T, t_lo, t_hi)
        free &= ~over
        if not free.any():
            break
    return np.clip(T, t_lo, t_hi)


def test_the_compiled_allocation_matches_the_active_set_least_squares_in_numpy():
    # reference: _active_set_reference above, on 2000 random wrenches per vessel, many of them
    # saturating one or more thrusters (CyberShip II: 4 thrusters for X, Y, N; the Otter USV: 2
    # propellers for X, N), and several at once in one call
    from swarm_sim.native import allocation

    world = World([VehicleSpec("cs2", "cybership2", pos=(0, 0, None)),
                   VehicleSpec("usv", "usv", pos=(20, 0, None))])
    rng = np.random.default_rng(5)
    for vid, scale in (("cs2", [3.0, 1.5, 0.6]), ("usv", [400.0, 60.0])):
        B, pinv, *_, t_lo, t_hi = world.vehicles[vid]._allocation
        tau = rng.uniform(-1, 1, (2000, B.shape[0])) * scale
        want = np.array([_active_set_reference(B, t_lo, t_hi, w) for w in tau])
        got = np.empty_like(want)
        allocation.thrusts(B, pinv, t_lo, t_hi, tau, got)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
        saturated = ((np.isclose(want, t_lo) | np.isclose(want, t_hi)).any(1)).mean()
        assert 0.2 < saturated < 0.95, saturated  # both branches exercised
