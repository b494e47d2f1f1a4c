"""The switchable sea and air effects against their closed forms (each test names its source):
Airy waves and spectra, the wave pressure on a hull, heave in regular waves, wind on a hull,
K_T(J) propellers, stalling fins, downwash and ground effect."""

import numpy as np
import pytest
import trimesh
from scipy import integrate, optimize

from swarm_sim import Environment, VehicleSpec, World
from swarm_sim.effects import Effects
from swarm_sim.evaluation.seakeeping import heave_response
from swarm_sim.models import MODELS_DIR
from swarm_sim.native import effects as fx
from swarm_sim.native import sea
from swarm_sim.physics import waves as wv
from swarm_sim.physics.hydrostatics import submerged_moments, up_axis_in_body
from tests.test_remus import fin_hold

G = 9.81


# -- waves ----------------------------------------------------------------------------------


@pytest.mark.parametrize("depth", [None, 8.0])
def test_regular_wave_is_airy(depth):
    # Airy wave (Newman 1977, Sec. 6.2): eta = a cos(kx - wt + phi), w^2 = g k tanh(kh), velocity
    # a w cosh(k(z+h))/sinh(kh) cos(.) and a w sinh(k(z+h))/sinh(kh) sin(.) (deep: a w e^{kz})
    field = wv.WaveField.from_spectrum("regular", 0.6, 5.0, 0.0, depth=depth, seed=3)
    a, w, k, phi = 0.3, 2 * np.pi / 5.0, field.k[0], field.phase[0]
    h = depth if depth is not None else np.inf
    assert w**2 == pytest.approx(G * k * np.tanh(k * h), rel=1e-10)
    if depth is None:
        assert k == pytest.approx(w**2 / G, rel=1e-12)
    x, t = np.array([0.0, 3.0, 11.0]), 2.3
    psi = k * x - w * t + phi
    np.testing.assert_allclose(field.elevation(x, 0 * x, t), a * np.cos(psi), atol=1e-12)
    for z in (0.0, -1.0, -4.0):
        if depth is None:
            zc = zs = np.exp(k * z)
        else:
            zc, zs = np.cosh(k * (z + h)) / np.sinh(k * h), np.sinh(k * (z + h)) / np.sinh(k * h)
        vel, acc = field.kinematics(np.stack([x, 0 * x, np.full(3, z)], 1), t)
        np.testing.assert_allclose(vel[:, 0], a * w * zc * np.cos(psi), atol=1e-12)
        np.testing.assert_allclose(vel[:, 2], a * w * zs * np.sin(psi), atol=1e-12)
        np.testing.assert_allclose(acc[:, 2], -a * w * w * zs * np.cos(psi), atol=1e-12)
    # the orbit's horizontal speed 4 m down over the surface's: e^{-4k} in deep water,
    # cosh(k (h - 4)) / cosh(k h) in finite depth
    top = field.kinematics([[0, 0, 0.0]], 0.0)[0]
    low = field.kinematics([[0, 0, -4.0]], 0.0)[0]
    ratio = np.exp(-4 * k) if depth is None else np.cosh(k * (h - 4)) / np.cosh(k * h)
    assert low[0, 0] / top[0, 0] == pytest.approx(ratio, rel=1e-12)


def test_native_wave_point_matches_the_numpy_field():
    # the compiled kernel against the numpy reference, in a spread finite-depth JONSWAP sea
    field = wv.WaveField.from_spectrum("jonswap", 1.2, 6.0, 0.4, spreading=4, depth=30.0, seed=1)
    a = field.arrays()
    rng = np.random.default_rng(0)
    out = np.zeros(8)
    for p in rng.uniform([-50, -50, -20], [50, 50, 0.5], (20, 3)):
        sea.wave_at(*p, 7.5, a["amplitude"], a["omega"], a["k"], a["cos"], a["sin"], a["phase"],
                    30.0, out)
        vel, acc = field.kinematics(p, 7.5)
        head = field.dynamic_pressure(p, 7.5, rho=1.0) / G
        np.testing.assert_allclose(out, np.concatenate([[field.elevation(p[0], p[1], 7.5)], vel, acc,
                                                        [head]]), atol=1e-12)


@pytest.mark.parametrize("spectrum", ["jonswap", "pierson_moskowitz"])
def test_sampled_significant_height(spectrum):
    # Hs = 4 sqrt(m0): the realised components carry the spectrum's energy in [0.6, 4] wp (the
    # integral, scipy quad), which is 99.5 % of the whole for PM (its CDF exp(-5/4 (wp/w)^4));
    # and 4 std(eta) over a 3-hour record at a point is that Hs
    hs, tp = 2.0, 8.0
    field = wv.WaveField.from_spectrum(spectrum, hs, tp, components=200, seed=5)
    S = (lambda w: wv.jonswap(w, hs, tp)) if spectrum == "jonswap" else (
        lambda w: wv.pierson_moskowitz(w, hs, tp))
    wp = 2 * np.pi / tp
    m0_band = integrate.quad(S, 0.6 * wp, 4 * wp, limit=200)[0]
    assert field.significant_height == pytest.approx(4 * np.sqrt(m0_band), rel=0.01)
    assert field.significant_height == pytest.approx(hs, rel=0.02)
    t = np.arange(0, 3 * 3600, 0.5)
    eta = np.array([field.elevation(0.0, 0.0, ti) for ti in t])
    assert 4 * eta.std() == pytest.approx(field.significant_height, rel=0.03)


def _usv_mesh():
    mesh = trimesh.load(MODELS_DIR / "usv" / "assets" / "usv_hull.stl")
    v, f = trimesh.remesh.subdivide_to_size(mesh.vertices, mesh.faces, 0.25)
    return mesh, v, f.astype(np.int64)


@pytest.mark.parametrize("h, roll, pitch", [(0.0, 0.0, 0.0), (0.02, 0.1, -0.05), (-0.1, -0.3, 0.08)])
def test_hull_pressure_in_calm_water_is_buoyancy(h, roll, pitch):
    # calm water: -int p N dA over the wet hull = rho g V up and rho g S x up (Archimedes), with V
    # and S from the exact clipped-mesh integrator the hydrostatic tables are made with
    mesh, v, f = _usv_mesh()
    n = up_axis_in_body(roll, pitch)
    # a rotation whose third row is n (world up in the body frame)
    R = np.array([[np.cos(pitch), np.sin(roll) * np.sin(pitch), np.cos(roll) * np.sin(pitch)],
                  [0.0, np.cos(roll), -np.sin(roll)], n])
    out = np.zeros(6)
    empty = np.zeros(0)
    sea.hull_pressure(v, f, np.zeros(6), np.array([0.0, 0.0, h]), R, 0.0, empty, empty, empty,
                      empty, empty, empty, 0.0, 0.0, 0.0, 1025.0, G, np.zeros(len(v)), np.zeros(1),
                      np.zeros((4, 4)), out)
    V, S = submerged_moments(mesh.triangles, n[None], np.array([h]))
    rg = 1025.0 * G
    np.testing.assert_allclose(out[:3], rg * V[0] * n, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(out[3:], rg * np.cross(S[0], n), rtol=1e-9, atol=1e-9)


def test_hull_pressure_on_the_grid_matches_the_vertex_sums():
    # the wave's head summed at the grid nodes and interpolated (what the step does) against the
    # same sum at every vertex: within 1 % of the hull's weight in force, 1 % of weight x 1 m in
    # moment, in a JONSWAP sea (Hs 0.5 m, Tp 4 s) at several instants and attitudes
    from swarm_sim.vehicles.hull_waves import pressure_grid

    _, v, f = _usv_mesh()
    field = wv.WaveField.from_spectrum("jonswap", 0.5, 4.0, 0.7, spreading=4, seed=2)
    a = field.arrays()
    grid = pressure_grid(v, field)
    assert grid[2] > 0
    weight = 50 * G
    for t, roll in ((0.0, 0.0), (3.3, 0.1), (7.9, -0.15)):
        R = np.array([[1, 0, 0], [0, np.cos(roll), -np.sin(roll)], [0, np.sin(roll), np.cos(roll)]])
        out = {}
        for name, g in (("grid", grid), ("vertices", np.zeros(6))):
            w = np.zeros(6)
            sea.hull_pressure(v, f, g, np.array([3.0, -2.0, 0.0]), R, t, a["amplitude"], a["omega"],
                              a["k"], a["cos"], a["sin"], a["phase"], 0.0, field.crest_bound,
                              field.slope_bound, 1025.0, G, np.zeros(len(v)),
                              np.zeros(int(2 * grid[2] * grid[5])), np.zeros((4, 4)), w)
            out[name] = w
        assert np.abs(out["grid"][:3] - out["vertices"][:3]).max() < 0.01 * weight
        assert np.abs(out["grid"][3:] - out["vertices"][3:]).max() < 0.01 * weight * 1.0


def test_update_interval_is_the_linear_interpolations_error_bound():
    # linear interpolation of cos(w t) over tau errs by at most (w tau)^2 / 8: for one component
    # met at w_e = w + k U the interval is sqrt(8 error) / w_e, rounded down to whole steps
    a, w = np.array([0.3]), np.array([4.0])
    k = w**2 / G
    for speed, error in ((0.0, 0.01), (2.0, 0.01), (1.0, 0.002)):
        tau = np.sqrt(8 * error) / (w[0] + k[0] * speed)
        got = sea.update_interval(speed, 0.002, error, a, w, k)
        assert got == pytest.approx(np.floor(tau / 0.002) * 0.002, abs=1e-12)
    assert sea.update_interval(0.0, 0.002, 0.05, a, np.array([0.1]), np.array([0.001])) == \
        pytest.approx(sea.SEA_LONGEST)  # a long swell: at most the longest interval
    # and for a spectrum the interval bounds the error of the interpolated acceleration (here the
    # surface's own, d^2 eta / dt^2 at the origin) to `error` of its RMS
    field = wv.WaveField.from_spectrum("jonswap", 0.5, 4.0, 0.0, components=24, seed=1)
    tau = sea.update_interval(0.0, 0.002, 0.01, field.amplitude, field.omega, field.k)
    t = np.arange(0.0, 60.0, 0.002)
    accel = lambda tt: -np.sum(field.amplitude * field.omega**2  # noqa: E731
                               * np.cos(field.phase - field.omega * tt[:, None]), axis=1)
    knots = np.arange(0.0, 60.0 + tau, tau)
    interp = np.interp(t, knots, accel(knots))
    rms = np.sqrt(np.mean(accel(t) ** 2))
    assert np.sqrt(np.mean((interp - accel(t)) ** 2)) < 0.01 * rms


def test_rotate_ahead_is_the_exponential_of_the_body_rate():
    # R exp([w]x tau) against scipy's matrix exponential
    from scipy.linalg import expm

    rng = np.random.default_rng(4)
    for _ in range(5):
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        w = rng.normal(size=3)
        out = np.empty((3, 3))
        sea.rotate_ahead(R, w, 0.04, out)
        W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        np.testing.assert_allclose(out, R @ expm(W * 0.04), atol=1e-14)


def test_waves_interpolated_between_updates_move_the_hull_as_evaluated_every_step():
    # the default (waves on the hull updated every ~20 steps, interpolated between) against the
    # same USV with the waves evaluated at every step (wave_update_error 0), under way at
    # ~1.5 m/s in a JONSWAP sea (Hs 0.5 m, Tp 4 s, spread) for 20 s: the heave, roll and pitch
    # histories agree to 2 % of their RMS motion (measured: 0.2 %, 0.7 %, 0.4 %)
    from swarm_sim.world import PhysicsOptions

    field = wv.WaveField.from_spectrum("jonswap", 0.5, 4.0, 0.7, spreading=4, seed=2)
    runs = []
    for error in (0.0, 0.01):
        world = World([VehicleSpec("b", "usv", pos=(0, 0, None), vel_body=(1.5, 0, 0))],
                      Environment(waves=field), PhysicsOptions(wave_update_error=error))
        world.command("b", propeller_speeds=[70.0, 70.0])
        rows = []
        for _ in range(400):
            world.step(25)
            s = world.state("b")
            rows.append([s.position[2], s.rpy[0], s.rpy[1]])
        runs.append(np.array(rows))
        if error:
            row = world.marine.sea[0]
            assert 10 <= (row[sea.SEA_T1] - row[sea.SEA_T0]) / world.timestep <= 50
    exact, interpolated = runs
    motion = np.sqrt(np.mean((exact - exact.mean(0)) ** 2, axis=0))
    diff = np.sqrt(np.mean((exact - interpolated) ** 2, axis=0))
    assert (diff < 0.02 * motion).all(), diff / motion


def test_floating_hull_heaves_with_long_waves():
    # RAO -> 1 as the wavelength grows past the 2 m hull (lambda = g T^2 / 2 pi: 25 m, 100 m)
    for heading in (0.0, 90.0):
        rao4, _ = heave_response(4.0, heading)
        rao8, phase8 = heave_response(8.0, heading)
        assert 0.97 < rao4 < 1.02 and abs(rao8 - 1) < 0.005 and abs(phase8) < 1.0


def test_heave_resonance_near_the_waterplane_frequency():
    # omega_n = sqrt(rho g A_wp / (m + A33)) = sqrt(1025 9.81 0.868 / (50 + 50)) = 9.34 rad/s
    # (usv/derive.py's A_wp, Z_wdot = -m). In beam seas the RAO peaks near it (the two pontoons
    # 0.79 m apart see the short waves out of phase, which moves the peak a little below); in
    # head seas the 2 m hull spans three resonant wavelengths and no peak appears (README).
    omega_n = np.sqrt(1025 * G * 0.868 / 100.0)
    omegas = np.array([6.5, 7.5, 8.0, 8.5, 9.0, 9.5, 10.5])
    rao = np.array([heave_response(2 * np.pi / w, 90.0)[0] for w in omegas])
    peak = omegas[np.argmax(rao)]
    assert abs(peak - omega_n) / omega_n < 0.15
    assert rao.max() > 1.5 * rao[0] and rao.max() > 2 * rao[-1]


def test_waves_move_a_submerged_auv_with_the_orbit():
    # a neutrally buoyant AUV under long waves: (m + A11) dv/dt = (rho V + A11) a_w (Morison
    # inertia: Froude-Krylov rho V a_w and diffraction A11 a_w, with rho V = m), so started with
    # the water it moves with the water's orbit, a w e^{kz} (deep water)
    field = wv.WaveField.from_spectrum("regular", 0.02, 10.0, 0.0)
    v0, _ = field.kinematics([0.0, 0.0, -10.0], 0.0)  # started with the water's velocity
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -10), vel_body=tuple(v0),
                               overrides={"displaced_volume": 30.479 / 1025.0})],
                  Environment(waves=field))
    for _ in range(20):  # 40 s, four wave periods
        world.step(int(2 / world.timestep))
        s = world.state("auv")
        vel, _ = field.kinematics(s.position, world.time)
        speed = 0.01 * (2 * np.pi / 10) * np.exp(field.k[0] * s.position[2])
        assert np.linalg.norm(vel) == pytest.approx(speed, rel=1e-9)
        # within 2 % (1.1 % measured after 40 s, whatever the height): the CG 19.6 mm below the
        # CB makes it sway like a pendulum in the accelerating water (m r_g x a has no
        # counterpart in the pressure force at the CB), and pitch couples into heave through the
        # added mass's Z_qdot
        assert np.linalg.norm(s.vel_world - vel) < 0.02 * speed


# -- wind on a hull -------------------------------------------------------------------------


def _passive(world, vid):
    d, v = world.data, world.vehicle(vid)
    return d.qfrc_passive[v.dof_adr:v.dof_adr + 6].copy()


def test_hull_wind_force_and_moment_match_fossens_formula():
    # Fossen 2021 eqs. 10.10-10.16 with the usv's A_F, A_L, L_oa, c_x, c_y, c_n (usv.xml): a vessel
    # at rest, wind 8 m/s from 45 deg off the starboard bow -> relative wind angle -45 deg
    A_F, A_L, L, cx, cy, cn = 0.162701, 0.553903, 2.0, 0.7, 0.8, 0.1
    speed, rho_a = 8.0, 1.225
    wind = (-speed * np.cos(np.pi / 4), speed * np.sin(np.pi / 4), 0.0)  # toward -x, +y (ENU)
    worlds = [World([VehicleSpec("b", "usv", pos=(0, 0, None), effects=Effects(hull_wind=on))],
                    Environment(wind=_wind(wind))) for on in (True, False)]
    diff = _passive(worlds[0], "b") - _passive(worlds[1], "b")
    u_rw, v_rw = -wind[0], wind[1]  # FRD: body - wind velocity; ENU +y is port, FRD -y
    gam = -np.arctan2(v_rw, u_rw)
    q = 0.5 * rho_a * speed**2
    X, Y, N = -cx * np.cos(gam) * q * A_F, cy * np.sin(gam) * q * A_L, cn * np.sin(2 * gam) * q * A_L * L
    np.testing.assert_allclose(diff[[0, 1, 5]], [X, -Y, -N], rtol=1e-9)
    assert X < 0 and -Y > 0  # pushed back and to port: down the wind


def _wind(v):
    from swarm_sim.physics.environment import Wind
    return Wind(velocity=v)


def test_beam_wind_drift_speed():
    # steady sideways drift in a 10 m/s beam wind: c_y q(V - v) A_L = -(Y_v v + Y_v|v| v|v|)
    # (Fossen's wind with the usv's Y_v = -125, Y_v|v| = -115.207), solved by brentq
    world = World([VehicleSpec("b", "usv", pos=(0, 0, None), effects=Effects(hull_wind=True))],
                  Environment(wind=_wind((0.0, 10.0, 0.0))))
    world.step(int(40 / world.timestep))
    v = world.state("b").vel_world[1]
    f = lambda x: 0.8 * 0.5 * 1.225 * (10 - x) ** 2 * 0.553903 - 125.0 * x - 115.207 * x * x  # noqa: E731
    assert v == pytest.approx(optimize.brentq(f, 0, 5), rel=0.01)


# -- propellers -----------------------------------------------------------------------------


def _remus(u=0.0, rpm=1500.0, inflow=True):
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20), vel_body=(u, 0, 0),
                               overrides={"displaced_volume": 30.479 / 1030.0},
                               effects=Effects(propeller_inflow=inflow))],
                  Environment(water_density=1030.0))
    n = rpm * 2 * np.pi / 60
    world.data.act[world.vehicle("auv").props[0]["act"]] = n
    world.command("auv", propeller_speed=n)
    world.forward()
    return world, n


@pytest.mark.parametrize("u", [0.0, 1.0, 1.5436])
def test_propeller_thrust_against_KT_J(u):
    # Fossen's remus100.py: X = k n^2 (1 - J / J0), J = 2 pi (1 - w) u / (n D), w = 0.056,
    # D = 0.14 m, J0 = 0.4566 / ((0.4566 - 0.1798) / 0.6632); bollard (u = 0) unchanged
    with_inflow, n = _remus(u, inflow=True)
    without, _ = _remus(u, inflow=False)
    k, j0 = 1.5644e-4, 0.4566 / ((0.4566 - 0.1798) / 0.6632)  # 1.093992
    J = 2 * np.pi * 0.944 * u / (n * 0.14)
    diff = _passive(with_inflow, "auv")[0] - _passive(without, "auv")[0]
    assert diff == pytest.approx(k * n * n * (1 - J / j0) - k * n * n, rel=1e-6, abs=1e-12)
    if u == 1.5436:  # Prestero's service point: 62 % of the bollard thrust with inflow
        assert 1 - J / j0 == pytest.approx(0.62, abs=0.01)


def test_remus_and_usv_steady_speeds_with_inflow():
    # REMUS at 1500 rpm: k n^2 (1 - b u) = 1.62 u^2 (Prestero's X_u|u|), b = 2 pi 0.944 / (n D J0);
    # the USV at full speed on both: 2 k n^2 (1 - c u) = 77.55 u (Otter's X_u), c = 2 pi / (n D J0)
    j0 = 1.093992
    world, n = _remus(0.0)
    fin_hold(world, 900)  # 90 s
    k = 1.5644e-4
    b = 2 * np.pi * 0.944 / (n * 0.14 * j0)
    u_closed = optimize.brentq(lambda x: k * n * n * (1 - b * x) - 1.62 * x * x, 0, 3)
    assert world.state("auv").vel_body[0] == pytest.approx(u_closed, rel=5e-3)
    assert u_closed == pytest.approx(1.278, abs=0.005)  # from 1.544 m/s without inflow
    usv = World([VehicleSpec("b", "usv", pos=(0, 0, None), effects=Effects(propeller_inflow=True))])
    usv.command("b", propeller_speeds=[103.93, 103.93])
    usv.step(15000)
    kp, D = 0.01108, 0.174848
    c = 2 * np.pi / (103.93 * D * j0)
    u_usv = 2 * kp * 103.93**2 / (77.5544 + 2 * kp * 103.93**2 * c)
    assert usv.state("b").vel_body[0] == pytest.approx(u_usv, rel=3e-3)
    assert u_usv == pytest.approx(1.56, abs=0.01)  # from 3.10 m/s without inflow


def test_force_command_reaches_its_thrust_with_inflow():
    # the adapter inverts K_T(J) at the present speed: the commanded 2.5 N is what acts
    world, _ = _remus(1.2)
    world.command("auv", force_x=2.5)
    v = world.vehicle("auv")
    n = world.data.ctrl[v.props[0]["ctrl"]]
    J = 2 * np.pi * 0.944 * 1.2 / (n * 0.14)
    assert 1.5644e-4 * n * n * (1 - J / 1.093992) == pytest.approx(2.5, rel=1e-6)


# -- fins -----------------------------------------------------------------------------------


STALL = np.deg2rad(15)


def beard_mclain(alpha, cla=3.12, a0=STALL, M=50.0):
    """Beard & McLain (2012), eqs. 4.9-4.10, written out here as the test's own reference."""
    s = (1 + np.exp(-M * (alpha - a0)) + np.exp(M * (alpha + a0))) / (
        (1 + np.exp(-M * (alpha - a0))) * (1 + np.exp(M * (alpha + a0))))
    return (1 - s) * cla * alpha + s * 2 * np.sign(alpha) * np.sin(alpha) ** 2 * np.cos(alpha)


def test_fin_lift_is_linear_below_stall_and_falls_beyond():
    alphas = np.deg2rad(np.linspace(-40, 40, 81))
    cl = np.array([fx.lift_coefficient(a, 3.12, np.deg2rad(15), 50.0) for a in alphas])
    np.testing.assert_allclose(cl, beard_mclain(alphas), atol=1e-12)
    small = np.abs(alphas) <= np.deg2rad(10)
    np.testing.assert_allclose(cl[small], 3.12 * alphas[small], rtol=0.012, atol=1e-12)
    beyond = np.abs(alphas) >= np.deg2rad(20)
    assert np.all(np.abs(cl[beyond]) < 0.35 * 3.12 * np.abs(alphas[beyond]))
    # the lift peaks just below the stated 15 deg (the blend starts early) and halves by 18 deg
    up_to_25 = (alphas >= 0) & (alphas <= np.deg2rad(25))
    peak = np.rad2deg(alphas[up_to_25][np.argmax(cl[up_to_25])])
    assert 11 <= peak <= 15
    past = (alphas >= np.deg2rad(18)) & (alphas <= np.deg2rad(22))
    assert np.all(cl[past] < 0.5 * cl[up_to_25].max())


def _fin_wrench(fin_stall, v, rudder):
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20), vel_body=(1.5, v, 0),
                               effects=Effects(fin_stall=fin_stall))])
    world.data.act[world.vehicle("auv").fin_act[0]] = rudder
    world.forward()
    return _passive(world, "auv")


def test_fins_below_stall_are_the_linear_fin_terms():
    # Prestero's linear fin terms Y_uudr u^2 dr - |Y_uudr| u v_f at small angles (alpha = 2.5 deg
    # here): the stall model's side force and yaw moment differ only by C_L's curvature
    lin, stall = _fin_wrench(False, 0.02, 0.03), _fin_wrench(True, 0.02, 0.03)
    np.testing.assert_allclose(stall[[1, 5]], lin[[1, 5]], rtol=0.01)
    # and it adds the lift's tilt and the induced drag (Anderson eq. 5.62) along x:
    # -F_x = L sin(beta) + |Y_uudr| U^2 C_L^2 / (c_La pi e AR) cos(beta)
    beta = np.arctan2(-0.02, 1.5)  # FRD v = -0.02
    alpha, U2 = 0.03 - beta, 1.5**2 + 0.02**2
    cl = beard_mclain(alpha)
    lift, drag = 9.64 * U2 * cl / 3.12, 9.64 * U2 * cl**2 / (3.12 * np.pi * 0.9 * 2.21)
    assert lin[0] - stall[0] == pytest.approx(lift * np.sin(beta) + drag * np.cos(beta), rel=1e-6)


def test_fins_beyond_stall_lose_their_lift():
    # a sideslip of -10 deg puts the rudder at 10 deg of angle of attack; deflecting it 15 deg
    # more takes it to 25 deg, past the stall: the side force it adds is the curve's
    # c U^2 (C_L(25) - C_L(10)) / c_La cos(beta) less the change in induced drag times sin(beta)
    # (negative: the stalled fin lifts less), against +c u^2 dr in the linear model
    v = 1.5 * np.tan(np.deg2rad(10))  # FLU sway: FRD v = -v, beta = -10 deg
    beta, U2, c = -np.deg2rad(10), 1.5**2 + v**2, 9.64
    added = {on: _fin_wrench(on, v, 0.2618)[1] - _fin_wrench(on, v, 0.0)[1] for on in (False, True)}
    assert -added[False] == pytest.approx(c * 1.5**2 * 0.2618, rel=1e-6)
    a1, a0 = np.deg2rad(10) + 0.2618, np.deg2rad(10)
    k = c * U2 / 3.12
    drag = lambda a: k * beard_mclain(a) ** 2 / (np.pi * 0.9 * 2.21)  # noqa: E731
    expected_frd = (k * (beard_mclain(a1) - beard_mclain(a0)) * np.cos(beta)
                    - (drag(a1) - drag(a0)) * np.sin(beta))
    assert -added[True] == pytest.approx(expected_frd, rel=1e-6)
    assert expected_frd < 0


# -- rotors ---------------------------------------------------------------------------------


def _drones(dz, dxy=0.0, downwash=True):
    specs = [VehicleSpec("low", "quadrotor", pos=(0, 0, 20), keyframe="hover",
                         effects=Effects(downwash=downwash)),
             VehicleSpec("up", "quadrotor", pos=(dxy, 0, 20 + dz), keyframe="hover")]
    world = World(specs)
    return world


@pytest.mark.parametrize("dz", [2.0, 4.0, 8.0, 16.0])
def test_downwash_thrust_loss_under_another_drone(dz):
    # gym-pybullet-drones: F = c1 (R / 4 dz)^2 exp(-dxy^2 / 2 b^2), b = c2 dz + c3 (Crazyflie
    # c1 = 2267.18 N, c2 = 0.16, c3 = -0.11 m, R = 0.0231348 m, hover thrust 0.2646 N), carried to
    # the 1.5 kg drone by similarity: c1 x 14.715 / 0.2646, c3 x 0.128 / 0.0231348; at most the
    # upper drone's thrust (14.715 N at hover)
    R, weight = 0.128, 1.5 * G
    c1, c3 = 2267.18 * weight / 0.2646, -0.11 * R / 0.0231348
    for dxy in (0.0, 0.5):
        on, off = _drones(dz, dxy, True), _drones(dz, dxy, False)
        loss = _passive(off, "low")[2] - _passive(on, "low")[2]
        b = max(abs(0.16 * dz + c3), R)
        expected = min(c1 * (R / (4 * dz)) ** 2 * np.exp(-0.5 * (dxy / b) ** 2), weight)
        assert loss == pytest.approx(expected, rel=1e-6)
    # the lost share of the hover thrust at the model's distances (docs/sea-and-air.md)
    share = min(c1 * (R / (4 * dz)) ** 2, weight) / weight
    assert share == pytest.approx({2.0: 1.0, 4.0: 0.55, 8.0: 0.14, 16.0: 0.034}[dz], abs=0.01)


def test_no_downwash_beside_or_above():
    for dz in (0.0, -3.0):
        on, off = _drones(dz, 0.0, True), _drones(dz, 0.0, False)
        np.testing.assert_array_equal(_passive(on, "low"), _passive(off, "low"))


@pytest.mark.parametrize("height", [0.1, 0.2, 0.5, 1.0])
def test_ground_effect_over_the_water(height):
    # Cheeseman & Bennett (1955): T / T_inf = 1 / (1 - (R / 4 h)^2), h = rotor height >= R / 2
    def world(on):
        return World([VehicleSpec("d", "quadrotor", pos=(0, 0, height), keyframe="hover",
                                  effects=Effects(ground_effect=on))])
    extra = _passive(world(True), "d")[2] - _passive(world(False), "d")[2]
    rotor_z = height + 0.023  # quadrotor.xml's rotor sites
    h = max(rotor_z, 0.064)
    assert extra == pytest.approx(1.5 * G * (1 / (1 - (0.128 / (4 * h)) ** 2) - 1), rel=1e-6)


def test_ground_effect_over_a_deck():
    # hovering 0.3 m above the USV's deck box (top at z = 0.295 m on the hull): the deck, not the
    # water 0.6 m below, sets h
    boat = VehicleSpec("b", "usv", pos=(0, 0, 0.0))
    def world(on):
        return World([boat, VehicleSpec("d", "quadrotor", pos=(-0.05, 0, 0.295 + 0.3 - 0.023),
                                        keyframe="hover", effects=Effects(ground_effect=on))])
    extra = _passive(world(True), "d")[2] - _passive(world(False), "d")[2]
    assert extra == pytest.approx(1.5 * G * (1 / (1 - (0.128 / (4 * 0.3)) ** 2) - 1), rel=1e-6)


def test_numpy_reference_refuses_the_effects():
    with pytest.raises(ValueError, match="calm conditions only"):
        World([VehicleSpec("d", "quadrotor", pos=(0, 0, 1), effects=Effects(downwash=True))],
              native=False)


def test_the_sea_state_scenario_runs_and_records_the_moving_surface(tmp_path):
    # seed 000's sea-state variant for 3 s: runs, and its recording has the wave surface every
    # 0.5 s from the first sample at 0.1 s (world/sea: 6 frames) in place of the flat one
    import rerun.chunk as rc

    from swarm_sim.cli import main

    out = tmp_path / "sea"
    assert main(["run", "seed000_uav_usv_line_sea_state", "--out", str(out), "--duration", "3"]) in (0, 1)
    rows, heights = {}, []
    for chunk in rc.RrdReader(out / "recording.rrd").stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
        if chunk.entity_path == "/world/sea":
            rb = chunk.to_record_batch()
            col = [n for n in rb.schema.names if n.endswith("LineStrips3D:strips")][0]
            heights += [p[2] for row in rb.column(col).to_pylist() for strip in row for p in strip]
    assert rows.get("/world/sea") == 6 and "/world/surface" not in rows
    heights = np.array(heights)
    # the recorded heights are the sea's: their spread over the patch and the six frames is the
    # realised sea's standard deviation Hs / 4 (to the sampling of a finite patch, 25 %), and no
    # point is higher than the crest bound
    from swarm_sim.runtime import prepare
    from swarm_sim.runtime.build import sea_state

    field = sea_state(prepare("seed000_uav_usv_line_sea_state").scenario.environment, 0)
    assert heights.std() == pytest.approx(field.significant_height / 4, rel=0.25)
    assert np.abs(heights).max() <= field.crest_bound
