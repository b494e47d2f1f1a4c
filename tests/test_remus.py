"""REMUS 100 (Prestero 2001 App. B) in MuJoCo against his mass matrix and published speeds."""

import numpy as np
import pytest

from swarm_sim import Environment, PhysicsOptions, VehicleSpec, World, frames

RHO = 1030.0  # Prestero's seawater
M = 30.479  # kg, W/g = 299/9.81
ZG = 0.0196  # m, CG below CB
NEUTRAL = {"displaced_volume": M / RHO}  # B = W, as some of Prestero's runs (Prestero 2001)


def prestero_mass_matrix_flu(cross_terms=True, zg=ZG):
    """M_RB + M_A about the CB from Prestero's eq. 6.8 (Prestero 2001, App. B), FRD -> FLU."""
    Mm = np.diag([M + 0.93, M + 35.5, M + 35.5, 0.177 + 0.0704, 3.45 + 4.88, 3.45 + 4.88])
    Mm[0, 4] = Mm[4, 0] = M * zg
    Mm[1, 3] = Mm[3, 1] = -M * zg
    if cross_terms:
        Mm[1, 5] = Mm[5, 1] = -1.93
        Mm[2, 4] = Mm[4, 2] = 1.93
    return frames.matrix_frd_to_flu(Mm)


def body_acceleration(world):
    d = world.data
    R = world.state("auv").rotation
    return np.concatenate([R.T @ d.qacc[:3], d.qacc[3:6]])


def make(rpy=(0, 0, 0), integrator="implicitfast", overrides=None, **kw):
    return World([VehicleSpec("auv", "remus100", pos=(0, 0, -50), rpy=rpy,
                              overrides={**NEUTRAL, **(overrides or {})}, **kw)],
                 environment=Environment(water_density=RHO),
                 physics=PhysicsOptions(integrator=integrator))


@pytest.mark.parametrize("integrator", ["euler", "implicitfast", "rk4"])
@pytest.mark.parametrize("rpy", [(0, 0, 0), (0.3, -0.4, 1.0), (2.0, 1.2, -2.0)])
def test_initial_acceleration_equals_inverse_mass_times_force(integrator, rpy):
    world = make(rpy, integrator)
    F, T = np.array([10.0, 5.0, -3.0]), np.array([0.5, 1.0, -0.7])
    world.set_disturbance("auv", force_body=F, torque_body=T)
    world.forward()
    # restoring moment of gravity at the CG (B = W acts at the CB, the origin)
    n_up = world.state("auv").rotation.T @ [0, 0, 1]
    restoring = np.cross([0, 0, -ZG], -M * 9.81 * n_up)
    expected = np.linalg.solve(prestero_mass_matrix_flu(),
                               np.concatenate([F, T + restoring]))
    # 4-5 digits: inertia rounding (0.177 kg m^2 given to 3 digits) and the mesh CB (<1 um off)
    np.testing.assert_allclose(body_acceleration(world), expected, rtol=1e-4, atol=5e-5)


@pytest.mark.parametrize("axis,added", [(0, 0.93), (1, 35.5), (2, 35.5)])
def test_decoupled_linear_acceleration_is_F_over_m_plus_added_mass(axis, added):
    # without the CG offset and the added-mass cross terms, a = F / (m - X_udot) etc. exactly
    world = make((0.2, -0.3, 0.7), overrides={"com": [0, 0, 0], "Y_rdot": 0, "N_vdot": 0,
                                              "Z_qdot": 0, "M_wdot": 0})
    F = np.zeros(3)
    F[axis] = 7.0
    world.set_disturbance("auv", force_body=F)
    world.forward()
    assert body_acceleration(world)[axis] == pytest.approx(7.0 / (M + added), rel=1e-9)


# inertia about the CG as remus100.xml states it: Prestero's about-CB values minus m z_g^2 on x
# and y, rounded to 5 digits
I_CG = (0.16529, 3.43829, 3.45)


@pytest.mark.parametrize("axis,inertia", [(3, I_CG[0] + 0.0704), (4, I_CG[1] + 4.88),
                                          (5, I_CG[2] + 4.88)])
def test_decoupled_angular_acceleration(axis, inertia):
    # rotational analogue: tau / (I - K_pdot) etc.; with the CoM moved to the origin the body's
    # inertia about the origin is I_CG
    world = make(overrides={"com": [0, 0, 0], "Y_rdot": 0, "N_vdot": 0, "Z_qdot": 0, "M_wdot": 0})
    T = np.zeros(3)
    T[axis - 3] = 0.4
    world.set_disturbance("auv", torque_body=T)
    world.forward()
    # 1e-5: the hull STL stores float32 vertices, which leaves its CB ~1e-8 m off the origin
    assert body_acceleration(world)[axis] == pytest.approx(0.4 / inertia, rel=1e-5)


def test_sway_with_added_mass_above_body_mass_is_stable():
    # docs/physics-in-mujoco.md: an explicit -M_A a_prev force diverges for Y_vdot = 35.5 > m =
    # 30.5 kg. Here a
    # sway force step gives the smooth first-order approach to v = sqrt(F / |Y_v|v||).
    world = make(overrides={"com": [0, 0, 0], "Y_rdot": 0, "N_vdot": 0, "N_uv": 0, "N_v|v|": 0})
    world.set_disturbance("auv", force_body=(0, 20.0, 0))
    v = []
    for _ in range(200):
        world.step(10)
        v.append(world.state("auv").vel_body[1])
    v = np.array(v)
    assert np.all(np.diff(v) > -1e-12)  # monotone, no oscillation
    assert v[-1] == pytest.approx(np.sqrt(20.0 / 1310.0), rel=1e-3)


def fin_hold(world, steps, dt_ctrl=0.1, **cmd):
    """Hold pitch and heading at zero with a PD on the fins (a test-local stabiliser: Prestero's
    vehicle is open-loop unstable in sway-yaw and heave-pitch, Prestero 2001)."""
    n = int(round(dt_ctrl / world.timestep))
    for _ in range(steps):
        s = world.state("auv")
        world.command("auv", torque_y=-20 * s.rpy[1] - 10 * s.omega_body[1],
                      torque_z=-20 * s.rpy[2] - 10 * s.omega_body[2])
        world.step(n)


@pytest.mark.smoke
def test_terminal_speed_at_1500_rpm():
    # Prestero Table 8.1: 3.86 N at 1500 rpm against X_u|u| = -1.62 -> sqrt(3.86/1.62) = 1.5436
    world = make()
    world.command("auv", rpm=1500)
    fin_hold(world, 600)  # 60 s
    u = world.state("auv").vel_body[0]
    assert u == pytest.approx(np.sqrt(3.86 / 1.62), rel=0.02)
    assert u == pytest.approx(np.sqrt(3.86 / 1.62), rel=2e-3)  # and in fact much closer


@pytest.mark.smoke
def test_neutral_trim_holds_depth():
    world = make()
    world.step(15000)  # 30 s at rest, B = W, CG under CB
    s = world.state("auv")
    assert abs(s.position[2] + 50) < 1e-6 and np.abs(s.rpy).max() < 1e-6


def test_positive_buoyancy_rises():
    # Prestero's B - W = 306 - 299 = 7 N: the default model rises, with the heave acceleration of
    # his mass matrix (heave couples to pitch through Z_qdot = M_wdot = -1.93)
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -50))],
                  environment=Environment(water_density=RHO))
    world.forward()
    net = 0.030285 * RHO * 9.81 - M * 9.81
    assert net == pytest.approx(7.0, abs=0.02)
    expected = np.linalg.solve(prestero_mass_matrix_flu(), [0, 0, net, 0, 0, 0])
    np.testing.assert_allclose(body_acceleration(world), expected, rtol=1e-5, atol=1e-7)


def test_cg_below_cb_rights_a_rolled_vehicle():
    # small-angle roll period: T = 2 pi sqrt((I_xx - K_pdot) / (m g z_g)) (CB-origin inertia)
    world = make(rpy=(0.3, 0, 0), integrator="rk4")
    roll = []
    for _ in range(3000):
        world.step(1)
        roll.append(world.state("auv").rpy[0])
    roll = np.array(roll)
    assert abs(roll[-1]) < 0.3 and np.max(np.abs(roll[-500:])) < 0.25  # decays (K_p|p| damping)
    crossings = np.nonzero(np.diff(np.sign(roll)) > 0)[0]
    period = np.diff(crossings).mean() * world.timestep
    expected = 2 * np.pi * np.sqrt((0.177 + 0.0704) / (M * 9.81 * ZG))
    assert period == pytest.approx(expected, rel=0.03)  # finite amplitude and damping shift it


def test_rudder_sign_turns_to_port():
    # Prestero: +dr (trailing edge to port) -> +Y at the tail -> negative yaw rate (FRD), i.e.
    # a turn to port: positive yaw rate in FLU
    world = make(vel_body=(1.5, 0, 0))
    world.command("auv", rpm=1500, rudder=0.1)
    world.step(1000)
    assert world.state("auv").omega_body[2] > 0.05


def test_stern_plane_sign_pitches_nose_down():
    world = make(vel_body=(1.5, 0, 0))
    world.command("auv", rpm=1500, stern=0.1)
    world.step(500)
    assert world.state("auv").omega_body[1] > 0.02  # +q in FLU (y left) = nose down


def test_fin_saturation_15_degrees():
    world = make()
    world.command("auv", rudder=1.0, stern=-1.0)
    world.step(2000)
    a = world.state("auv").actuators
    assert a["rudder"] == pytest.approx(np.deg2rad(15), abs=1e-3)
    assert a["stern"] == pytest.approx(-np.deg2rad(15), abs=1e-3)


def test_open_loop_sway_yaw_instability_growth_rate():
    # Prestero's model is open-loop unstable in sway-yaw at 1.54 m/s; the planar linearisation
    # has eigenvalue +1.02 /s (Prestero's App. B set linearised at 1.54 m/s). A small yaw-rate
    # seed grows at about
    # that rate until nonlinear terms take over.
    world = make(vel_body=(1.5436, 0, 0), omega_body=(0, 0, 1e-6),
                 overrides={"com": [0, 0, 0]})
    world.set_disturbance("auv", force_body=(3.86, 0, 0))
    r = []
    for _ in range(40):
        world.step(50)
        r.append(world.state("auv").omega_body[2])
    r = np.abs(np.array(r))
    rate = np.polyfit(np.arange(20, 40) * 0.1, np.log(r[20:]), 1)[0]
    assert rate == pytest.approx(1.02, rel=0.05)  # measured 1.027


def test_thrust_and_fin_angles_mix_per_channel():
    # a thrust (N) through the propeller map T = k_T n|n| with fin angles given directly
    world = make(vel_body=(1.5, 0, 0))
    v = world.vehicles["auv"]
    world.command("auv", force_x=4.0, rudder=0.1, stern=-0.05)
    kT = v.props[0]["kT_pos"]
    assert world.data.ctrl[v.props[0]["ctrl"]] == pytest.approx(np.sqrt(4.0 / kT))
    assert world.data.ctrl[v.actuator("rudder")] == 0.1 and world.data.ctrl[v.actuator("stern")] == -0.05
    with pytest.raises(ValueError, match="stern or torque_y, not both"):
        world.command("auv", stern=0.1, torque_y=1.0)
    with pytest.raises(ValueError, match="propeller_speed/rpm or force_x"):
        world.command("auv", rpm=1000.0, force_x=2.0)
