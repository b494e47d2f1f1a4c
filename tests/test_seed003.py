"""Seed 003 (leader-follower REMUS, backstepping on a cascade with a nonlinear disturbance
observer, with and without the observer) in MuJoCo, and the law's parts on their own.

The scenario tests run the shipped line and circle cases (60 s CI variants of the 100 s runs)
with and without the observer: the paper's claims are that the formation errors converge in
about 20 s without instability, and that with the observer they are smaller and converge
faster; the observers' estimates should follow the disturbance acting (the run records it).
"""

import math

import numpy as np
import pytest

from swarm_sim.api import Target
from swarm_sim.controllers.cascade_backstepping import (
    CascadeBackstepping,
    DisturbanceObserver1D,
    heading_rate,
    slot_on_leader,
)
from swarm_sim.evaluation.metrics import convergence_time
from swarm_sim.runtime import execute, prepare

FOLLOWERS = ["follower1", "follower2"]


def test_slot_on_a_turning_leader_is_carried_along_the_arc():
    # a leader at the origin heading east at 2 m/s turning 0.05 rad/s: after tau s it is on the
    # circle of radius 40 m about (0, 40); the slot 5 m to its right, outside the turn, is on
    # the 45 m circle
    r, V, tau = 0.05, 2.0, 3.0
    pos, vel, psi, rr = slot_on_leader((0.0, 0.0), (V, 0.0), 0.0, r, (0.0, -5.0), tau)
    a = r * tau
    R = V / r
    leader = np.array([R * math.sin(a), R - R * math.cos(a)])
    right = np.array([math.sin(a), -math.cos(a)])  # the leader's right at heading a
    np.testing.assert_allclose(pos, leader + 5.0 * right, atol=1e-12)
    assert psi == pytest.approx(a) and rr == r
    # the slot moves on its own circle: speed (R + 5) r along the heading
    np.testing.assert_allclose(vel, (R + 5.0) * r * np.array([math.cos(a), math.sin(a)]), atol=1e-12)
    # a straight leader: plain dead reckoning
    pos, vel, _, _ = slot_on_leader((1.0, 2.0), (0.0, 1.5), math.pi / 2, 0.0, (0.0, 5.0), 2.0)
    np.testing.assert_allclose(pos, [1.0 - 5.0, 2.0 + 3.0], atol=1e-12)


def test_heading_rate_of_a_reference_from_its_velocity_and_acceleration():
    # a circle of radius 40 m at 2 m/s: r = V / R
    tg = Target(np.zeros(3), np.array([2.0, 0.0, 0.0]), 0.0, np.array([0.0, 0.1, 0.0]))
    assert heading_rate(tg) == pytest.approx(0.05)


def test_disturbance_observer_converges_at_its_gain():
    # m x_dot = f + tau + d with d constant: d_hat - d decays like exp(-L t) (Chen 2000); here
    # integrated exactly for the plant, forward Euler for the observer at 20 Hz
    m, L, d = 31.41, 2.0, 3.0
    ndo = DisturbanceObserver1D(m, L)
    x, dt = 1.0, 0.05
    for k in range(200):  # 10 s
        tau = 2.0 * math.sin(0.3 * k * dt)
        f = -1.62 * abs(x) * x
        ndo.update(x, f, tau, dt)
        x += dt * (f + tau + d) / m
    assert ndo.estimate(x) == pytest.approx(d, abs=1e-3)


def test_the_yaw_and_surge_laws_close_the_cascade_on_the_planar_model():
    # the law on its own planar model (the plant it believes, integrated here with RK4 at 1 ms)
    # tracking a straight reference from 3 m behind and 2 m to the side, heading off by 0.3 rad:
    # with the approach angle every error goes to zero
    law = CascadeBackstepping("auv", {"lookahead": 10.0, "disturbance_observer": False}, 0.05)
    p = law.p
    state = np.array([-3.0, 2.0, 0.3, 1.5, 0.0, 0.0])  # x, y, psi, u, v, r

    def rhs(s, tau):
        x, y, psi, u, v, r = s
        d11, d22 = -p["X_u|u|"] * abs(u), -p["Y_uv"] * u - p["Y_v|v|"] * abs(v)
        d33 = -p["N_ur"] * u - p["N_r|r|"] * abs(r)
        return np.array([u * math.cos(psi) - v * math.sin(psi), u * math.sin(psi) + v * math.cos(psi),
                         r, (p["m22"] * v * r - d11 * u + tau[0]) / p["m11"],
                         (-p["m11"] * u * r - d22 * v) / p["m22"],
                         ((p["m11"] - p["m22"]) * u * v - d33 * r + tau[1]) / p["m33"]])

    from swarm_sim.api import Observation
    for k in range(1200):  # 60 s at 20 Hz
        t = k * 0.05
        ref = Target(np.array([2.0 * t, 0.0, 0.0]), np.array([2.0, 0.0, 0.0]), 0.0)
        s = state
        obs = Observation(t, np.array([s[0], s[1], -10.0]), np.zeros(3), np.array([0, 0, s[2]]),
                          np.array([s[3], s[4], 0.0]), np.array([0.0, 0.0, s[5]]))
        cmd = law.step(t, obs, {}, ref)
        tau = (cmd["force_x"], cmd["torque_z"])
        for _ in range(50):
            k1 = rhs(state, tau)
            k2 = rhs(state + 0.0005 * k1, tau)
            k3 = rhs(state + 0.0005 * k2, tau)
            k4 = rhs(state + 0.001 * k3, tau)
            state = state + 0.001 / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    t = 60.0
    assert abs(state[0] - 2.0 * t) < 0.05 and abs(state[1]) < 0.05 and abs(state[2]) < 0.01


# -- the scenarios ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def runs():
    names = ["seed003_remus_line", "seed003_remus_line_no_observer", "seed003_remus_circle",
             "seed003_remus_circle_no_observer"]
    return {n: execute(prepare(n, duration=60.0), record=False) for n in names}


def errors(run, vid):
    ts = run.timeseries
    return ts["t"], ts[f"{vid}/formation_error"]


@pytest.mark.slow
@pytest.mark.parametrize("case", ["line", "circle"])
def test_with_the_observer_the_errors_converge_in_about_20_s(runs, case):
    run = runs[f"seed003_remus_{case}"]
    for vid in FOLLOWERS:
        t, e = errors(run, vid)
        assert e[0] > 3.0  # it starts 3.6-4.2 m off its slot (the printed initial states)
        # measured: within 0.6 m from 18-27 s on; max 0.36-0.51 m after 30 s
        assert convergence_time(t, e, 0.6) < 30.0, vid
        assert np.max(e[t >= 30.0]) < 0.6
    depth = -run.timeseries["leader/position"][:, 2]
    assert np.all(np.abs(depth[run.timeseries["t"] > 10] - 10.0) < 1.0)  # no instability


@pytest.mark.slow
@pytest.mark.parametrize("case", ["line", "circle"])
def test_the_observer_makes_the_errors_smaller_and_converge_faster(runs, case):
    on, off = runs[f"seed003_remus_{case}"], runs[f"seed003_remus_{case}_no_observer"]
    for vid in FOLLOWERS:
        t, e_on = errors(on, vid)
        _, e_off = errors(off, vid)
        late = t >= 40.0
        rms_on, rms_off = np.sqrt(np.mean(e_on[late] ** 2)), np.sqrt(np.mean(e_off[late] ** 2))
        assert rms_on < 0.75 * rms_off, (vid, rms_on, rms_off)  # measured: 0.4-0.6 times
        c_on, c_off = convergence_time(t, e_on, 0.6), convergence_time(t, e_off, 0.6)
        assert c_on is not None and (c_off is None or c_on < c_off)


@pytest.mark.slow
def test_the_observers_estimates_follow_the_disturbance_acting(runs):
    # the run records the disturbance wrench acting on each vehicle; the observers estimate
    # it plus the mismatch of their planar model: measured RMS errors 0.4-1.1 N against a
    # 2.4 N RMS surge disturbance, 0.17-0.26 N m against 0.6 N m in yaw
    ts = runs["seed003_remus_line"].timeseries
    w = ts["t"] >= 20.0
    for vid in ["leader", *FOLLOWERS]:
        for signal, col in (("d_u_hat", 0), ("d_r_hat", 5)):
            est, true = ts[f"{vid}/signal/{signal}"][w], ts[f"{vid}/disturbance"][w, col]
            assert np.sqrt(np.mean((est - true) ** 2)) < 0.5 * np.sqrt(np.mean(true**2)), (vid, signal)
