"""Seed 004 (a quadrotor swarm: ACSL attitude tracking, terminal sliding-mode formation on
lumped errors, pigeon-hierarchy avoidance) in MuJoCo, and the law's parts on their own.

The parts: attitude from thrust, the attitude tracker on a rigid body integrated here, the
terminal sliding-mode formation law on double integrators, the repulsive potential, the Levant
differentiator, the hierarchy (who is pushed by what). The scenarios: the CI variant of the
pillars course (45 s, the first pillar), the first 20 s of the seven-drone hexagon, and the PID +
potential-field baseline for 45 s. The paper's claims asserted where they hold; where they do not
(the formation within 4 s), the measured figure is asserted and docs/seed004.md says so.
"""

import math

import numpy as np
import pytest

from swarm_sim.api import Message, Observation, Target
from swarm_sim.controllers.pigeon_swarm import (
    AttitudeTracker,
    LevantDifferentiator,
    PigeonSwarm,
    TerminalSlidingFormation,
    attitude_from_thrust,
    quat_conj,
    quat_mul,
    repulsion,
)
from swarm_sim.evaluation.metrics import convergence_time
from swarm_sim.frames import quat_to_rotmat
from swarm_sim.runtime import execute, prepare


def test_attitude_from_thrust_points_the_body_z_axis_along_the_thrust():
    for force, yaw in (([0, 0, 1], 0.3), ([1.0, 0.5, 9.8], -2.0), ([0.2, -3.0, 5.0], 1.0)):
        R = quat_to_rotmat(attitude_from_thrust(force, yaw))
        np.testing.assert_allclose(R[:, 2], np.asarray(force) / np.linalg.norm(force), atol=1e-12)
        # x lies in the plane of z and the heading direction, on the heading's side
        heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        assert R[:, 0] @ np.cross(R[:, 2], heading) == pytest.approx(0.0, abs=1e-12)
        assert R[:, 0] @ heading > 0


def test_attitude_tracker_brings_a_tumbling_body_to_its_command():
    # a rigid body with the Iris inertia from 150 degrees off and 2 rad/s of spin, integrated
    # here (RK4 of q_dot = q (x) [0, w] / 2 and Euler's equations at 1 ms, torque held for 4 ms)
    J = np.array([0.029125, 0.029125, 0.055225])
    ctl = AttitudeTracker(J)
    axis = np.array([1.0, 1.0, 0.3]) / np.linalg.norm([1.0, 1.0, 0.3])
    q = np.concatenate([[math.cos(1.3)], math.sin(1.3) * axis])
    w = np.array([2.0, -1.0, 0.5])
    q_c = np.array([1.0, 0.0, 0.0, 0.0])

    def rhs(q, w, tau):
        dq = 0.5 * quat_mul(q, np.concatenate([[0.0], w]))
        dw = (tau - np.cross(w, J * w)) / J
        return dq, dw

    for _step in range(2000):  # 8 s
        tau, q_e = ctl.torque(q, q_c, w, 0.004)
        for _ in range(4):
            a = rhs(q, w, tau)
            b = rhs(q + 0.0005 * a[0], w + 0.0005 * a[1], tau)
            c = rhs(q + 0.0005 * b[0], w + 0.0005 * b[1], tau)
            d = rhs(q + 0.001 * c[0], w + 0.001 * c[1], tau)
            q = q + 0.001 / 6 * (a[0] + 2 * b[0] + 2 * c[0] + d[0])
            w = w + 0.001 / 6 * (a[1] + 2 * b[1] + 2 * c[1] + d[1])
            q = q / np.linalg.norm(q)
    q_e = quat_mul(quat_conj(q_c), q)
    assert np.linalg.norm(q_e[1:]) < 1e-3 and np.linalg.norm(w) < 1e-2


def test_terminal_sliding_formation_settles_double_integrators_in_finite_time():
    # three followers as double integrators p_ddot = a on a path graph 1-2-3, follower 1 hears a
    # leader moving at constant velocity; offsets d_i; the errors reach ~0 and stay there
    law = TerminalSlidingFormation()
    A = np.array([[0, 1, 0], [1, 0, 1], [0, 1, 0]], float)
    b = np.array([1.0, 0.0, 0.0])
    d = np.array([[-2.0, 2.0, 0.0], [-2.0, -2.0, 0.0], [-4.0, 0.0, 0.0]])
    p = np.array([[1.0, 5.0, 0.0], [-6.0, 1.0, 2.0], [3.0, -3.0, -1.0]])
    v = np.zeros((3, 3))
    vL = np.array([1.0, 0.5, 0.0])
    acc = np.zeros((3, 3))
    dt = 0.002
    for k in range(5000):  # 10 s
        t = k * dt
        pL = vL * t
        new = np.zeros((3, 3))
        for i in range(3):
            e = sum(A[i, j] * ((p[i] - d[i]) - (p[j] - d[j])) for j in range(3)) \
                + b[i] * (p[i] - d[i] - pL)
            ev = sum(A[i, j] * (v[i] - v[j]) for j in range(3)) + b[i] * (v[i] - vL)
            nb = sum(A[i, j] * acc[j] for j in range(3))
            new[i] = law.acceleration(e, ev, A[i].sum() + b[i], nb)
        acc = new
        v = v + dt * acc
        p = p + dt * v
    pL = vL * 10.0
    np.testing.assert_allclose(p, pL + d, atol=2e-2)
    np.testing.assert_allclose(v, np.tile(vL, (3, 1)), atol=2e-2)


def test_repulsion_is_the_gradient_of_the_potential():
    # U = eta/2 (1/d - 1/R)^2: -dU/dd = eta (1/d - 1/R) / d^2, away from the point
    a = repulsion([[0.0, 0.0, 0.0]], [3.0, 0.0, 0.0], radius=5.0, eta=2.0, a_max=100.0)
    np.testing.assert_allclose(a, [2.0 * (1 / 3 - 1 / 5) / 9, 0, 0], rtol=1e-12)
    assert not repulsion([[0.0, 0.0, 0.0]], [6.0, 0.0, 0.0], 5.0, 2.0, 100.0).any()
    np.testing.assert_allclose(repulsion([[0.0, 0, 0]], [0.1, 0, 0], 5.0, 2.0, 3.0), [3.0, 0, 0])


def test_levant_differentiator_finds_the_derivative_of_a_sine():
    diff = LevantDifferentiator(1, L=2.0)
    dt = 0.001
    for k in range(10000):
        t = k * dt
        z1 = diff.update([math.sin(t)], dt)
    assert z1[0] == pytest.approx(math.cos(10.0 - dt), abs=0.02)


# -- the hierarchy -----------------------------------------------------------------------------
def _observation(obstacles, vehicles_near):
    return Observation(0.0, np.array([0.0, 0.0, 10.0]), np.array([2.0, 0.0, 0.0]), np.zeros(3),
                       np.array([2.0, 0.0, 0.0]), np.zeros(3), obstacles=np.array(obstacles, float),
                       vehicles_near=np.array(vehicles_near, float))


def test_the_leader_is_pushed_by_obstacles_only_and_followers_by_neighbours_too():
    target = Target(np.array([0.0, 0.0, 10.0]), np.array([2.0, 0.0, 0.0]), 0.0, np.zeros(3))
    drone_beside = [[0.0, 1.0, 10.0]]  # another drone's near side 1 m to the left

    def acc(role, obstacles, near):
        params = {"role": role}
        neighbours = {}
        if role == "follower":
            params.update(leader="L", leader_gain=1.0, offset=[0.0, 0.0, 0.0])
            neighbours = {"L": Message("L", 0.0, np.array([0.0, 0.0, 10.0]),
                                       np.array([2.0, 0.0, 0.0]), 0.0)}
        law = PigeonSwarm("x", params, 0.004)
        law.step(0.0, _observation(obstacles, near), neighbours, target)
        return law.law.acc[0]  # the commanded acceleration: row 0 of the view's batch of one

    # on its reference and in its slot: nothing to do but what the pushes ask
    for role in ("leader", "follower"):
        np.testing.assert_allclose(acc(role, np.zeros((0, 3)), np.zeros((0, 3))), 0.0, atol=1e-9)
    # a drone beside: the leader ignores it, the follower is pushed away from it (-y) by the
    # neighbour potential, eta (1/d - 1/R) / d^2 at d = 1 - 0.35 m (the body) with eta = 30,
    # R = 2.5 m: 80.8 m/s^2, capped at repulsion_max = 10 (the defaults)
    np.testing.assert_allclose(acc("leader", np.zeros((0, 3)), drone_beside), 0.0, atol=1e-9)
    np.testing.assert_allclose(acc("follower", np.zeros((0, 3)), drone_beside), [0.0, -10.0, 0.0],
                               atol=1e-9)
    # an obstacle 2 m to the right pushes both (+y) by the obstacle potential (eta = 30,
    # R = 5 m, d = 1.65 m: 4.47 m/s^2; moving past it, not towards it, nothing brakes, and at its
    # slot the follower has no formation pull to fade); beyond the detection radius, nothing
    d = 2.0 - 0.35
    push = 30.0 * (1 / d - 1 / 5.0) / d**2
    for role in ("leader", "follower"):
        np.testing.assert_allclose(acc(role, [[0.0, -2.0, 10.0]], np.zeros((0, 3))), [0.0, push, 0.0],
                                   atol=1e-9)
    np.testing.assert_allclose(acc("leader", [[0.0, -6.0, 10.0]], np.zeros((0, 3))), 0.0, atol=1e-9)


# -- the scenarios -------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def runs():
    return {"ci": execute(prepare("seed004_quadrotor_swarm_ci"), record=False),
            "seven": execute(prepare("seed004_quadrotor_swarm_seven", duration=20.0), record=False),
            "baseline": execute(prepare("seed004_quadrotor_swarm_baseline", duration=45.0),
                                record=False)}


def _worst(run, key, vehicles):
    ts = run.timeseries
    return ts["t"], np.max([ts[f"{v}/{key}"] for v in vehicles], axis=0)


def _ids(run):
    return [k.split("/")[0] for k in run.timeseries if k.endswith("/position")]


@pytest.mark.slow
@pytest.mark.parametrize("case", ["ci", "seven"])
def test_attitude_errors_are_small_within_8_s_from_arbitrary_attitudes(runs, case):
    run = runs[case]
    t, att = _worst(run, "signal/attitude_error", _ids(run))
    assert att[0] > 0.5  # the drones start up to 45 degrees off in roll and pitch, any yaw
    # measured: below 0.05 rad from 4.6 s (5.3 s with seven drones); 0.03-0.04 rad at 8-16 s
    assert np.max(att[(t >= 8.0) & (t <= 16.0)]) < 0.05


@pytest.mark.slow
@pytest.mark.parametrize("case", ["ci", "seven"])
def test_the_formation_forms_within_6_s_not_4_s(runs, case):
    run = runs[case]
    followers = [v for v in _ids(run) if v != "leader"]
    t, err = _worst(run, "formation_error", followers)
    cruise = t <= 14.0  # before any drone senses a pillar (from 14.6 s in seven)
    assert err[0] > 2.5  # every follower starts 2.6-4.1 m from its slot
    # the paper: within 4 s; measured: 0.99 m (pillars) and 0.11 m, overshooting to 0.63 m (seven)
    # at 4 s; within 0.5 m for good from 4.6 s and 5.7 s
    assert convergence_time(t[cruise], err[cruise], 0.5) < 6.0
    assert np.max(err[(t >= 10.0) & cruise]) < 0.05


@pytest.mark.slow
def test_no_collision_and_the_formation_re_forms_after_the_pillar(runs):
    run = runs["ci"]
    ids = _ids(run)
    followers = [v for v in ids if v != "leader"]
    t, err = _worst(run, "formation_error", followers)
    ts = run.timeseries
    assert np.max(err[(t > 20.0) & (t < 38.0)]) > 5.0  # the pillar did push the swarm apart
    assert np.max(err[t >= 40.0]) < 0.5  # measured: 0.52 m at 39 s, 0.21 m at 40 s, 1 cm by 42 s
    gaps = ts["separation"] + np.where(np.eye(len(ids), dtype=bool), np.inf, 0.0)
    assert np.min(gaps) > 1.0  # surface to surface; measured 4.5 m
    assert np.min(ts["clearance/pillar1"]) > 0.5  # measured 1.1 m


@pytest.mark.slow
def test_the_plain_potential_field_is_trapped_where_the_hierarchy_passes(runs):
    # the baseline (cascaded PID + the same potentials, no hierarchy) on the same course: the
    # follower whose slot is straight behind the leader stops at the pillar's local minimum
    # (measured: at x = 39.2 m from 30 s on, 0.17 m inside the pillar's radius)
    ts = runs["baseline"].timeseries
    assert ts["f5/position"][-1, 0] < 40.0 and ts["f5/formation_error"][-1] > 20.0
    assert np.min(ts["clearance/pillar1"]) < 0.0
    # the law's f5 passed it and kept its slot
    assert runs["ci"].timeseries["f5/formation_error"][-1] < 0.1
