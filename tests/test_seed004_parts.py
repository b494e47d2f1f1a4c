"""Seed 004's controller parts on their own (work in progress): attitude from thrust, the
attitude tracker on a rigid body integrated here, the terminal sliding-mode formation law on
double integrators, the repulsive potential, the Levant differentiator."""

import math

import numpy as np
import pytest

from controllers.pigeon_swarm import (
    AttitudeTracker,
    LevantDifferentiator,
    TerminalSlidingFormation,
    attitude_from_thrust,
    quat_conj,
    quat_mul,
    repulsion,
)
from swarm_sim.frames import quat_to_rotmat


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
