"""Seed 004's pigeon-hierarchy law for one quadrotor as it was first written, in numpy, before
its compiled row loop (controllers/pigeon_kernels.py): the code the controller streams were
recorded from, kept as the independent oracle the shipped law is run beside on random inputs
(tests/test_controller_streams.py), with its parts (the ACSL attitude tracker, the terminal
sliding-mode formation, Levant's differentiator, the potential's push and the approach braking).
Not registered: the shipped law owns the name. The equations: the shipped module's docstring.
"""

from __future__ import annotations

import math

import numpy as np

from swarm_sim.api import Controller, Target
from swarm_sim.controllers.pigeon_swarm import PigeonSwarmBatch, quat_conj, quat_mul
from swarm_sim.frames import euler_to_quat, quat_to_rotmat, rotmat_to_quat
from swarm_sim.physics.aerodynamics import rotor_wrench_matrix

PAYLOAD_KEY = "swarm"


def sig(x, power: float):
    """|x|^power sgn(x), elementwise."""
    x = np.asarray(x, float)
    return np.abs(x) ** power * np.sign(x)


def _norm(v) -> float:
    """|v| of a small vector (m, m/s, ...), without np.linalg.norm's per-call overhead."""
    v = np.asarray(v, float)
    return math.sqrt(float(v @ v))


def cross(a, b) -> np.ndarray:
    """a x b of 3-vectors (numpy's general np.cross costs ten times as much per call)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def attitude_from_thrust(force, yaw: float) -> np.ndarray:
    """The quaternion [w, x, y, z] whose body z-axis is along ``force`` (world) with heading
    ``yaw`` (rad): the x-axis is the yaw direction projected on the plane normal to z."""
    z = np.asarray(force, float) / _norm(force)
    heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    y = cross(z, heading)
    if _norm(y) < 1e-9:  # thrust along the heading: any perpendicular
        y = cross(z, [0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    y = y / _norm(y)
    x = cross(y, z)
    return rotmat_to_quat(np.column_stack([x, y, z]))  # w >= 0


def approach_braking(points, position, velocity, radius: float, gain: float) -> np.ndarray:
    """:func:`swarm_sim.controllers.pigeon_swarm.approach_braking` in numpy (m/s^2)."""
    out = np.zeros(3)
    p, v = np.asarray(position, float), np.asarray(velocity, float)
    for x in np.asarray(points, float).reshape(-1, 3):
        r = p - x
        d = _norm(r)
        if d >= radius or d < 1e-9:
            continue
        n = r / d
        closing = float(v @ n)
        if closing < 0:
            out -= gain * (1.0 - d / radius) * closing * n
    return out


def repulsion(points, position, radius: float, eta: float, a_max: float,
              body: float = 0.0) -> np.ndarray:
    """:func:`swarm_sim.controllers.pigeon_swarm.repulsion` in numpy (m/s^2)."""
    out = np.zeros(3)
    p = np.asarray(position, float)
    for x in np.asarray(points, float).reshape(-1, 3):
        r = p - x
        dist = _norm(r)
        d = dist - body
        if d >= radius or dist < 1e-9:
            continue
        mag = a_max if d <= 1e-3 else min(eta * (1.0 / d - 1.0 / radius) / (d * d), a_max)
        out += mag * r / dist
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
        tau = J * (w_c_dot - self.k_w * w_e) + cross(w, J * w) - self.c_q * s * q_ev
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


class PigeonSwarm(Controller):
    """Seed 004: ACSL + FTFCP + PHOAP for one quadrotor (rotor speeds through its own mixer), as
    first written in numpy."""

    # the declarations are the shipped law's (parameters, not the logic under test)
    outputs, param_types = PigeonSwarmBatch.outputs, PigeonSwarmBatch.param_types
    bounds, defaults = PigeonSwarmBatch.bounds, PigeonSwarmBatch.defaults

    def reset(self) -> None:
        p = self.p
        self.attitude = AttitudeTracker(p["inertia"], p["k_q"], p["k_w"], p["c_q"], p["gamma"],
                                        p["sigma"], p["diff_L"])
        self.formation = TerminalSlidingFormation(p["beta"], p["p_over_q"], p["k1"], p["k2"], p["rho"])
        xy = np.asarray(p["rotor_xy"], float)
        B = rotor_wrench_matrix(np.column_stack([xy, np.zeros(len(xy))]),
                                np.tile([0.0, 0.0, 1.0], (len(xy), 1)), p["rotor_spin"], p["k_f"],
                                p["k_m"])
        self.mixer = np.linalg.inv(B[2:6])
        self.acc = np.zeros(3)
        self.nb_filtered = np.zeros(3)
        self.leader_acc = np.zeros(3)  # the estimate of the leader's acceleration

    def broadcast(self, t: float) -> dict:
        est = self.acc if self.p["role"] == "leader" else self.leader_acc
        return {PAYLOAD_KEY: {"acc": self.acc.tolist(), "offset": list(self.p["offset"]),
                              "leader_acc": np.asarray(est).tolist()}}

    def _leader_acc(self, obs, target: Target | None, obstacles) -> np.ndarray:
        p = self.p
        a = np.zeros(3)
        if target is not None:
            # kp e + kd e_dot with the position error's share of the velocity command capped:
            # held back by an obstacle, the leader does not sprint after its reference
            v_cmd = target.velocity + _clip((p["kp"] / p["kd"]) * (target.position - obs.position),
                                            p["catch_up_speed"])
            a = np.asarray(target.acceleration, float) + p["kd"] * (v_cmd - obs.velocity)
        return _clip(a, p["max_acceleration"]) + repulsion(
            obstacles, obs.position, p["detection_radius"], p["eta"], p["repulsion_max"],
            p["body_radius"])

    def _lumped_errors(self, obs, neighbours):
        """(e, v, sum_j a_ij a_j + b_i a_L, degree) from the messages heard, each carried to
        the present by the sender's commanded acceleration; updates the consensus estimate of
        the leader's acceleration (the leader's own where heard, the neighbours' estimates)."""
        p = self.p
        d_i = np.asarray(p["offset"], float)
        e, v, nb, degree = np.zeros(3), np.zeros(3), np.zeros(3), 0.0
        nb_neighbours, est_sum = np.zeros(3), np.zeros(3)
        for vid, msg in neighbours.items():
            age = obs.t - msg.t_sent
            info = msg.payload.get(PAYLOAD_KEY, {})
            acc = np.asarray(info.get("acc", [0.0, 0.0, 0.0]), float)
            pos = msg.position + msg.velocity * age + 0.5 * acc * age * age
            vel = msg.velocity + acc * age
            if vid == p["leader"]:
                w = p["leader_gain"]
                e += w * (obs.position - d_i - pos)
                nb += w * acc
                est_sum += w * acc
            else:
                w = p["neighbour_gain"]
                d_j = np.asarray(info.get("offset", [0.0, 0.0, 0.0]), float)
                e += w * ((obs.position - d_i) - (pos - d_j))
                nb_neighbours += w * acc
                est_sum += w * np.asarray(info.get("leader_acc", [0.0, 0.0, 0.0]), float)
            v += w * (obs.velocity - vel)
            degree += w
        if degree <= 0:
            return e, v, nb, 0.0
        self.leader_acc = est_sum / degree
        if p["leader_acceleration_estimate"]:  # neighbours taken to accelerate as the leader
            nb = nb + (degree - p["leader_gain"] * (p["leader"] in neighbours)) * self.leader_acc
        # the neighbours' own accelerations answer one tick late: optionally fed forward through
        # a low-pass (raw, on an odd cycle of the graph they alternate sign from tick to tick)
        T_n = p["neighbour_filter"]
        a_n = 1.0 - math.exp(-self.dt / T_n) if T_n > 0 else 1.0
        self.nb_filtered = self.nb_filtered + a_n * (nb_neighbours - self.nb_filtered)
        return e, v, nb + p["neighbour_feedforward"] * self.nb_filtered, degree

    def _follower_acc(self, obs, neighbours, obstacles) -> tuple[np.ndarray, float]:
        """The follower's command (m/s^2) and |s_i|: the formation pull, governed and faded
        near obstacles, plus the pushes of obstacles and sensed drones."""
        p = self.p
        e, v, nb, degree = self._lumped_errors(obs, neighbours)
        if degree <= 0:
            return np.zeros(3), 0.0
        a = _clip(self.formation.acceleration(e, v, degree, nb), p["max_acceleration"])
        # the speed governor: beyond max_speed the pull may not speed the drone up further
        speed = _norm(obs.velocity)
        if speed > (p["max_speed_near"] if len(obstacles) else p["max_speed"]):
            along = float(a @ obs.velocity) / speed
            if along > 0:
                a = a - along * obs.velocity / speed
        # the pigeon hierarchy: near an obstacle, avoiding it comes before keeping the slot (the
        # formation pull fades with the distance to the nearest obstacle surface)
        if len(obstacles):
            near = float(np.min(np.linalg.norm(obstacles - obs.position, axis=1))) - p["body_radius"]
            a = a * min(max(near / p["fade_radius"], p["min_formation_weight"]), 1.0)
        push = (repulsion(obstacles, obs.position, p["detection_radius"], p["eta"],
                          p["repulsion_max"], p["body_radius"])
                + approach_braking(obstacles, obs.position, obs.velocity, p["detection_radius"],
                                   p["k_brake"])
                + repulsion(_near(obs), obs.position, p["safety_radius"], p["eta_neighbour"],
                            p["repulsion_max"], p["body_radius"]))
        return a + push, _norm(self.formation.surface(e, v))

    def step(self, t, obs, neighbours, target) -> dict:
        p = self.p
        obstacles = obs.obstacles if obs.obstacles is not None else np.zeros((0, 3))
        if p["role"] == "leader":
            a, s_norm = self._leader_acc(obs, target, obstacles), 0.0
        else:
            a, s_norm = self._follower_acc(obs, neighbours, obstacles)
        a = _clip(a, p["max_total_acceleration"])
        self.acc = a
        m, g = p["mass"], p["gravity"]
        F = m * (a + np.array([0.0, 0.0, g]))
        horiz, tilt_max = math.hypot(F[0], F[1]), math.tan(math.radians(p["max_tilt_deg"]))
        F[2] = max(F[2], 0.2 * m * g)
        if horiz > tilt_max * F[2]:
            F[:2] *= tilt_max * F[2] / horiz
        q = euler_to_quat(*obs.rpy)
        q_c = attitude_from_thrust(F, p["yaw"])
        tau, q_e = self.attitude.torque(q, q_c, obs.omega_body, self.dt)
        z_body = quat_to_rotmat(q)[:, 2]  # the body z-axis in the world
        thrust = max(float(F @ z_body), 0.0)
        w2 = self.mixer @ np.concatenate([[thrust], tau])
        speeds = np.sqrt(np.clip(w2, 0.0, p["omega_max"] ** 2))
        self.signals = {"attitude_error": 2.0 * math.asin(min(_norm(q_e[1:]), 1.0)),
                        "surface_norm": s_norm, "acc_norm": _norm(a),
                        "k_hat": self.attitude.k_hat, "thrust": thrust,
                        "obstacles_seen": float(len(obstacles))}
        return {"rotor_speeds": tuple(float(x) for x in speeds)}


def _near(obs) -> np.ndarray:
    """The sensed near sides of other vehicles (k, 3), none without a proximity sensor."""
    return obs.vehicles_near if obs.vehicles_near is not None else np.zeros((0, 3))


def _clip(a: np.ndarray, limit: float) -> np.ndarray:
    """a scaled down to at most ``limit`` in magnitude."""
    n = _norm(a)
    return a * (limit / n) if n > limit else a


