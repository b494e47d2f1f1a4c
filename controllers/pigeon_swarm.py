"""Seed 004 (work in progress): a quadrotor swarm with quaternion attitude tracking through an
auxiliary error system (ACSL), a terminal sliding-mode formation law on lumped errors (FTFCP)
and pigeon-hierarchy obstacle avoidance (PHOAP). Pure numpy; world ENU, body FLU.

Most of the paper's equations and all of its numbers were lost in extraction; what follows is a
reconstruction of the structure its text describes.

Translational loop (per follower i, neighbours j over an undirected graph a_ij, leader link b_i):

    e_i = sum_j a_ij ((p_i - d_i) - (p_j - d_j)) + b_i (p_i - d_i - p_L)      lumped position error
    v_i = the same with velocities                                           lumped velocity error
    s_i = e_i + sig(v_i)^(p/q) / beta,  1 < p/q < 2                          nonsingular TSM
    a_i = (sum_j a_ij a_j + b_i a_L + w_i) / (sum_j a_ij + b_i)
    w_i = -(q beta / p) sig(v_i)^(2 - p/q) - k1 s_i - k2 sig(s_i)^rho        (s_i_dot = ...)

so that v_i_dot = w_i: s_i reaches zero in finite time, then e_i and v_i do (Feng, Yu and Man
2002). PHOAP adds repulsive potential gradients: the leader feels only obstacles inside its
detection radius; followers feel obstacles and neighbours (U = eta/2 (1/d - 1/R)^2 for d < R,
d the distance to the surface).

Rotational loop (ACSL): the command attitude q_c from the thrust direction of m (a + g e_z) and
the yaw command; the error q_e = q_c^* (x) q; an adaptive command angular rate
w_c = -(k_q + k_hat) sgn(q_e0) q_ev with k_hat_dot = gamma |q_ev|^2 - sigma k_hat; the
auxiliary rate error w_e = w - w_c and the torque tau = J (w_c_dot - k_w w_e) + w x J w - c_q
sgn(q_e0) q_ev, w_c_dot from a second-order sliding-mode (Levant) differentiator.
"""

from __future__ import annotations

import math

import numpy as np


def sig(x, power: float):
    """|x|^power sgn(x), elementwise."""
    x = np.asarray(x, float)
    return np.abs(x) ** power * np.sign(x)


def quat_mul(a, b) -> np.ndarray:
    """Hamilton product a (x) b of quaternions [w, x, y, z]."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


def quat_conj(q) -> np.ndarray:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def attitude_from_thrust(force, yaw: float) -> np.ndarray:
    """The quaternion [w, x, y, z] whose body z-axis is along ``force`` (world) with heading
    ``yaw`` (rad): the x-axis is the yaw direction projected on the plane normal to z."""
    z = np.asarray(force, float) / np.linalg.norm(force)
    heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    y = np.cross(z, heading)
    if np.linalg.norm(y) < 1e-9:  # thrust along the heading: any perpendicular
        y = np.cross(z, [0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    y = y / np.linalg.norm(y)
    x = np.cross(y, z)
    R = np.column_stack([x, y, z])
    # Shepperd's method for a proper rotation matrix
    tr = np.trace(R)
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2]) * 2
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2]) * 2
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1]) * 2
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q if q[0] >= 0 else -q


def repulsion(points, position, radius: float, eta: float, a_max: float) -> np.ndarray:
    """Sum of the potential gradients -grad U, U = eta/2 (1/d - 1/R)^2 for d < R (m/s^2), of the
    points (k, 3) (closest obstacle points or neighbours' surfaces) within ``radius`` of
    ``position``; each term capped at ``a_max``."""
    out = np.zeros(3)
    p = np.asarray(position, float)
    for x in np.asarray(points, float).reshape(-1, 3):
        r = p - x
        d = float(np.linalg.norm(r))
        if d >= radius or d < 1e-9:
            continue
        mag = min(eta * (1.0 / d - 1.0 / radius) / (d * d), a_max)
        out += mag * r / d
    return out


class LevantDifferentiator:
    """Levant's robust exact differentiator (second order) of a vector signal: z0 -> f,
    z1 -> f_dot, with Lipschitz constant ``L`` of f_dot's derivative (Levant 2003)."""

    def __init__(self, n: int, L: float):
        self.L = float(L)
        self.z0: np.ndarray | None = None
        self.z1 = np.zeros(n)

    def update(self, f, dt: float) -> np.ndarray:
        f = np.asarray(f, float)
        if self.z0 is None:
            self.z0 = f.copy()
            return self.z1
        L = self.L
        e = self.z0 - f
        v0 = -1.5 * math.sqrt(L) * np.sqrt(np.abs(e)) * np.sign(e) + self.z1
        self.z1 = self.z1 + dt * (-1.1 * L * np.sign(self.z1 - v0))
        self.z0 = self.z0 + dt * v0
        return self.z1


class AttitudeTracker:
    """The ACSL reconstruction: torque (N m, body) tracking a command quaternion through an
    adaptive command angular rate and the auxiliary rate error (module docstring).

    J: principal inertia (kg m^2); k_q (1/s), k_w (1/s), c_q (N m): gains; gamma, sigma: the
    adaptive law of k_hat; L: the differentiator's Lipschitz constant (rad/s^3)."""

    def __init__(self, J, k_q=4.0, k_w=12.0, c_q=0.5, gamma=2.0, sigma=0.5, L=50.0, w_max=6.0):
        self.J = np.asarray(J, float)
        self.k_q, self.k_w, self.c_q = k_q, k_w, c_q
        self.gamma, self.sigma, self.w_max = gamma, sigma, w_max
        self.k_hat = 0.0
        self.diff = LevantDifferentiator(3, L)

    def torque(self, q, q_c, w, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(torque N m, q_e) for attitude q, command q_c (unit quaternions), body rates w (rad/s)."""
        q_e = quat_mul(quat_conj(q_c), q)
        s = 1.0 if q_e[0] >= 0 else -1.0  # the shorter way round
        q_ev = q_e[1:]
        w_c = np.clip(-(self.k_q + self.k_hat) * s * q_ev, -self.w_max, self.w_max)
        self.k_hat = max(self.k_hat + dt * (self.gamma * float(q_ev @ q_ev) - self.sigma * self.k_hat),
                         0.0)
        w_c_dot = self.diff.update(w_c, dt)
        w = np.asarray(w, float)
        w_e = w - w_c
        J = self.J
        tau = J * (w_c_dot - self.k_w * w_e) + np.cross(w, J * w) - self.c_q * s * q_ev
        return tau, q_e


class TerminalSlidingFormation:
    """The FTFCP reconstruction: the command acceleration (m/s^2) of a follower from its lumped
    errors (module docstring). beta (1/s^(2-p/q) ...), p/q in (1, 2), k1 (1/s), k2, rho in (0, 1)."""

    def __init__(self, beta=1.0, p_over_q=5 / 3, k1=1.0, k2=1.0, rho=0.5):
        if not 1.0 < p_over_q < 2.0:
            raise ValueError(f"the nonsingular TSM needs 1 < p/q < 2, got {p_over_q}")
        self.beta, self.pq, self.k1, self.k2, self.rho = beta, p_over_q, k1, k2, rho

    def surface(self, e, v) -> np.ndarray:
        return np.asarray(e, float) + sig(v, self.pq) / self.beta

    def acceleration(self, e, v, degree: float, neighbour_acc) -> np.ndarray:
        """a_i from the lumped errors e, v (3,), the follower's degree sum_j a_ij + b_i and
        sum_j a_ij a_j + b_i a_L (3,)."""
        s = self.surface(e, v)
        w = (-(self.beta / self.pq) * sig(v, 2.0 - self.pq) - self.k1 * s
             - self.k2 * sig(s, self.rho))
        return (np.asarray(neighbour_acc, float) + w) / degree
