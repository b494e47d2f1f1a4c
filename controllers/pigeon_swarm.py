"""Seed 004: a quadrotor swarm with quaternion attitude tracking through an
auxiliary error system (ACSL), a terminal sliding-mode formation law on lumped errors (FTFCP)
and pigeon-hierarchy obstacle avoidance (PHOAP). World ENU, body FLU.

Most of the paper's equations and all of its numbers were lost in extraction; what follows is a
reconstruction of the structure its text describes.

Translational loop (per follower i, neighbours j over an undirected graph a_ij, leader link b_i):

    e_i = sum_j a_ij ((p_i - d_i) - (p_j - d_j)) + b_i (p_i - d_i - p_L)      lumped position error
    v_i = the same with velocities                                           lumped velocity error
    s_i = e_i + sig(v_i)^(p/q) / beta,  1 < p/q < 2                          nonsingular TSM
    a_i = (sum_j a_ij a_j + b_i a_L + w_i) / (sum_j a_ij + b_i)
    w_i = -(q beta / p) sig(v_i)^(2 - p/q) - k1 s_i - k2 sig(s_i)^rho        (s_i_dot = ...)

so that v_i_dot = w_i: s_i reaches zero in finite time, then e_i and v_i do (Feng, Yu and Man
2002), if every a_j is known now. Here a_j is each follower's consensus estimate of the leader's
acceleration (the neighbours' own broadcast accelerations, one tick late, make the commands
alternate over an odd cycle of the graph; they remain an option): the errors then converge
asymptotically, at the graph's pace (docs/seed004.md).

PHOAP adds repulsive potential gradients, U = eta/2 (1/d - 1/R)^2 for d < R, d the distance from
the drone's surface: the leader feels only obstacles inside its detection radius; followers feel
obstacles and the drones they sense, and put avoidance first (the formation pull fades near an
obstacle, they brake against their approach to it, and a speed governor holds the pull back).

Rotational loop (ACSL): the command attitude q_c from the thrust direction of m (a + g e_z) and
the yaw command; the error q_e = q_c^* (x) q; an adaptive command angular rate
w_c = -(k_q + k_hat) sgn(q_e0) q_ev with k_hat_dot = gamma |q_ev|^2 - sigma k_hat; the
auxiliary rate error w_e = w - w_c and the torque tau = J (w_c_dot - k_w w_e) + w x J w - c_q
sgn(q_e0) q_ev, w_c_dot from a second-order sliding-mode (Levant) differentiator.

One implementation: :class:`PigeonSwarmBatch`, the compiled row loop of
:mod:`swarm_sim.controllers.pigeon_kernels`; :class:`PigeonSwarm` is its row view, and the
per-part classes here (:class:`AttitudeTracker`, :class:`TerminalSlidingFormation`,
:class:`LevantDifferentiator`, :func:`repulsion`, ...) call the same compiled parts.
"""


from __future__ import annotations

from typing import Literal

import numpy as np

from swarm_sim.api import BatchController, RowView, TargetBatch, register
from swarm_sim.controllers import pigeon_kernels as K
from swarm_sim.controllers.quadrotor_cascade import (
    QuadrotorCascadePIDBatch,
    nominal_mixer,
)

PAYLOAD_KEY = "swarm"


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


def _points3(points) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(points, float).reshape(-1, 3))


def attitude_from_thrust(force, yaw: float) -> np.ndarray:
    """The quaternion [w, x, y, z] (w >= 0) whose body z-axis is along ``force`` (world) with
    heading ``yaw`` (rad): the x-axis is the yaw direction projected on the plane normal to z."""
    q = np.empty(4)
    K.attitude_from_thrust(np.asarray(force, float), float(yaw), q)
    return q


def approach_braking(points, position, velocity, radius: float, gain: float) -> np.ndarray:
    """A braking acceleration (m/s^2) against the speed of approach to each point within
    ``radius``: -gain (1 - d/R) (v . n) n where v . n < 0 (n from the point to the vehicle), so a
    fast approach is slowed before the potential's steep part (ours: the potential alone cannot
    stop a drone catching up at 5 m/s)."""
    pts, out = _points3(points), np.zeros(3)
    K.brake(pts, len(pts), np.asarray(position, float), np.asarray(velocity, float), radius,
            gain, out)
    return out


def repulsion(points, position, radius: float, eta: float, a_max: float,
              body: float = 0.0) -> np.ndarray:
    """Sum of the potential gradients -grad U, U = eta/2 (1/d - 1/R)^2 for d < R (m/s^2), of the
    points (k, 3) (closest obstacle points or neighbours' positions) within ``radius`` of the
    vehicle's surface (d: distance from ``position`` less the vehicle's radius ``body``); each
    term capped at ``a_max``."""
    pts, out = _points3(points), np.zeros(3)
    K.push(pts, len(pts), np.asarray(position, float), radius, eta, a_max, body, out)
    return out


class LevantDifferentiator:
    """Levant's robust exact differentiator (second order) of a vector signal: z0 -> f,
    z1 -> f_dot, with Lipschitz constant ``L`` of f_dot's derivative (Levant 2003;
    :func:`~swarm_sim.controllers.pigeon_kernels.levant_step`)."""

    def __init__(self, n: int, L: float):
        self.L = float(L)
        self.z0 = np.full(n, np.nan)  # NaN until the first sample
        self.z1 = np.zeros(n)

    def update(self, f, dt: float) -> np.ndarray:
        K.levant_step(self.z0, self.z1, np.asarray(f, float), self.L, dt)
        return self.z1.copy()


class AttitudeTracker:
    """The ACSL reconstruction: torque (N m, body) tracking a command quaternion through an
    adaptive command angular rate and the auxiliary rate error (module docstring;
    :func:`~swarm_sim.controllers.pigeon_kernels.acsl_torque`).

    J: principal inertia (kg m^2); k_q (1/s), k_w (1/s), c_q (N m): gains; gamma, sigma: the
    adaptive law of k_hat; L: the differentiator's Lipschitz constant (rad/s^3); w_max (rad/s):
    the command rate's limit."""

    def __init__(self, J, k_q=4.0, k_w=12.0, c_q=0.5, gamma=2.0, sigma=0.5, L=50.0, w_max=K.W_MAX):
        self.J = np.asarray(J, float)
        self.k_q, self.k_w, self.c_q = float(k_q), float(k_w), float(c_q)
        self.gamma, self.sigma, self.L, self.w_max = float(gamma), float(sigma), float(L), float(w_max)
        self.k_hat = 0.0
        self.z0, self.z1 = np.full(3, np.nan), np.zeros(3)  # the differentiator of w_c

    def torque(self, q, q_c, w, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(torque N m, q_e) for attitude q, command q_c (unit quaternions), body rates w (rad/s)."""
        tau, q_e = np.empty(3), np.empty(4)
        self.k_hat = K.acsl_torque(np.asarray(q, float), np.asarray(q_c, float),
                                   np.asarray(w, float), self.J, self.k_q, self.k_w, self.c_q,
                                   self.gamma, self.sigma, self.w_max, self.k_hat, self.z0,
                                   self.z1, self.L, dt, tau, q_e)
        return tau, q_e


class TerminalSlidingFormation:
    """The FTFCP reconstruction: the command acceleration (m/s^2) of a follower from its lumped
    errors (module docstring; :func:`~swarm_sim.controllers.pigeon_kernels.tsm_acceleration`).
    beta (1/s^(2-p/q) ...), p/q in (1, 2), k1 (1/s), k2, rho in (0, 1)."""

    def __init__(self, beta=1.0, p_over_q=5 / 3, k1=1.0, k2=1.0, rho=0.5):
        if not 1.0 < p_over_q < 2.0:
            raise ValueError(f"the nonsingular TSM needs 1 < p/q < 2, got {p_over_q}")
        self.beta, self.pq, self.k1, self.k2, self.rho = beta, p_over_q, k1, k2, rho

    def _components(self, e, v, degree: float, neighbour_acc):
        e, v, nb = (np.asarray(x, float) for x in (e, v, neighbour_acc))
        return np.array([K.tsm_acceleration(e[c], v[c], degree, nb[c], self.beta, self.pq, self.k1,
                                            self.k2, self.rho) for c in range(3)])

    def surface(self, e, v) -> np.ndarray:
        return self._components(e, v, 1.0, np.zeros(3))[:, 0]

    def acceleration(self, e, v, degree: float, neighbour_acc) -> np.ndarray:
        """a_i from the lumped errors e, v (3,), the follower's degree sum_j a_ij + b_i and
        sum_j a_ij a_j + b_i a_L (3,)."""
        return self._components(e, v, degree, neighbour_acc)[:, 1]


class PotentialFieldPIDBatch(QuadrotorCascadePIDBatch):
    """Seed 004's baseline: the cascaded PID on the formation slot (or the vehicle's own path)
    with a plain potential field added to the commanded acceleration: every obstacle point
    within ``detection_radius`` and every neighbour within ``safety_radius`` pushes, for leader
    and followers alike (no hierarchy); rows with a target only."""

    defaults = {**QuadrotorCascadePIDBatch.defaults, "output": "rotor_speeds",
                "detection_radius": 5.0, "eta": 30.0, "safety_radius": 2.5, "eta_neighbour": 30.0,
                "repulsion_max": 10.0, "body_radius": 0.35}

    def reset(self) -> None:
        super().reset()
        self.potential_gains = np.column_stack([self.p[k] for k in K.POTENTIAL_GAINS])

    def step(self, t, obs, inbox, targets) -> dict:
        n = len(self.ids)
        obstacles, counts = _points(obs.obstacles, n)
        near, near_counts = _points(obs.vehicles_near, n)
        acceleration = np.empty((n, 3))
        K.potential_rows(obstacles, counts, near, near_counts, obs.position, targets.valid,
                         targets.acceleration, self.potential_gains, acceleration)
        pushed = TargetBatch(targets.valid, targets.position, targets.velocity, targets.heading,
                             acceleration)
        command = super().step(t, obs, inbox, pushed)
        s = self.signals
        s["attitude_error"] = np.empty(n)
        K.attitude_errors(s["roll_cmd"], s["pitch_cmd"], s["yaw_cmd"], obs.rpy, s["attitude_error"])
        return command


@register("quadrotor_pid_potential")
class PotentialFieldPID(RowView):
    """The potential-field baseline for one quadrotor (:class:`PotentialFieldPIDBatch`)."""

    batched = PotentialFieldPIDBatch


class PigeonSwarmBatch(BatchController):
    """Seed 004: ACSL + FTFCP + PHOAP for a group of quadrotors (leaders and followers; rotor
    speeds through each one's own mixer), row i for vehicle ``ids[i]``, in one compiled loop
    (:func:`~swarm_sim.controllers.pigeon_kernels.pigeon_rows`). The inboxes are read into
    (N, M) arrays in each inbox's own order, and every sum over neighbours or points is taken
    in that order."""

    outputs = ("rotor_speeds",)
    param_types = {"role": Literal["leader", "follower"], "leader": str | None}
    bounds = {"mass": (1e-6, None), "k_f": (1e-12, None), "omega_max": (1e-6, None),
              "detection_radius": (0.0, None), "safety_radius": (0.0, None),
              "max_tilt_deg": (1.0, 80.0),
              "neighbour_filter": (0.0, None)}
    defaults = {
        "role": "follower", "leader": None, "offset": [0.0, 0.0, 0.0],  # m, world frame
        "leader_gain": 0.0, "neighbour_gain": 0.5,  # b_i and a_ij
        # the neighbours' broadcast accelerations, fed forward with this weight through a
        # low-pass (they answer one tick late; raw, on an odd cycle of the graph they alternate
        # sign from tick to tick and the swarm chatters; 0: not fed forward)
        "neighbour_feedforward": 0.0, "neighbour_filter": 0.0,  # -, s
        # instead: every follower estimates the leader's acceleration by consensus over the
        # graph (the leader's own where heard) and takes its neighbours to accelerate so
        "leader_acceleration_estimate": True,
        # FTFCP (OWN: the paper's values were lost)
        "beta": 1.5, "p_over_q": 1.6667, "k1": 2.5, "k2": 1.0, "rho": 0.5,
        # the leader's linear tracking law (m/s^2 per m, per m/s)
        "kp": 1.0, "kd": 1.8, "catch_up_speed": 0.5,  # m/s faster than the reference at most
        # PHOAP: obstacles within detection_radius of the surface push, and (followers)
        # neighbours within safety_radius
        "detection_radius": 5.0, "eta": 30.0, "safety_radius": 2.5, "eta_neighbour": 30.0,
        "repulsion_max": 10.0,  # m/s^2 per source
        "body_radius": 0.35,  # m: distances are to the drone's own surface
        "min_formation_weight": 0.1,  # the formation pull's weight at an obstacle's surface
        "fade_radius": 2.5,  # m: it fades linearly from 1 at this distance from the surface
        "k_brake": 2.0,  # 1/s: braking against the approach speed within detection_radius
        # m/s: the formation pull does not accelerate a follower beyond these, with an obstacle
        # in sensor range and without (a pigeon slows down among branches, not in open air)
        "max_speed_near": 3.5, "max_speed": 6.0,
        # ACSL
        "k_q": 6.0, "k_w": 15.0, "c_q": 0.5, "gamma": 2.0, "sigma": 0.5, "diff_L": 50.0,
        "yaw": 0.0,  # rad, the commanded heading
        # limits: the tracking/formation part first, then the total with the repulsion on top
        "max_tilt_deg": 40.0, "max_acceleration": 9.0, "max_total_acceleration": 12.0,
        # the vehicle it believes: PX4 Iris (models/quadrotor/README.md)
        "mass": 1.5, "inertia": [0.029125, 0.029125, 0.055225], "gravity": 9.81,
        "rotor_xy": [[0.13, -0.22], [-0.13, 0.20], [0.13, 0.22], [-0.13, -0.20]],
        "rotor_spin": [1, 1, -1, -1], "k_f": 5.84e-6, "k_m": 3.504e-7, "omega_max": 1100.0,
    }


    def reset(self) -> None:
        p, n = self.p, len(self.ids)
        self.leader_row = np.array([r == "leader" for r in p["role"]])
        self.mixer = np.array([nominal_mixer(c) for c in self.params])
        self.acc, self.nb_filtered, self.leader_acc = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        self.k_hat = np.zeros(n)  # the ACSL's adaptive gain
        self.z0, self.z1 = np.full((n, 3), np.nan), np.zeros((n, 3))  # Levant's differentiator
        rows = {**p, "leader_acceleration_estimate": np.array(
            [float(bool(c["leader_acceleration_estimate"])) for c in self.params])}
        self.gains = np.column_stack([rows[k] for k in K.GAINS])

    def broadcast(self, t: float) -> list[dict]:
        est = np.where(self.leader_row[:, None], self.acc, self.leader_acc)
        return [{PAYLOAD_KEY: {"acc": self.acc[i].tolist(), "offset": list(c["offset"]),
                               "leader_acc": est[i].tolist()}} for i, c in enumerate(self.params)]

    def _inbox_arrays(self, obs, inbox):
        """The neighbours' states carried to now, per row and message (N, M, ...), their weights
        (0 where no message), leader flags and payload offsets and estimates, and the count of
        messages per row."""
        n, m = len(self.ids), max((len(b) for b in inbox), default=0)
        pos, vel, acc = np.zeros((n, m, 3)), np.zeros((n, m, 3)), np.zeros((n, m, 3))
        off, est, age = np.zeros((n, m, 3)), np.zeros((n, m, 3)), np.zeros((n, m))
        weight, lead, hears_leader = np.zeros((n, m)), np.zeros((n, m), bool), np.zeros(n, bool)
        count = np.array([len(b) for b in inbox], np.int64)
        for i, (c, box) in enumerate(zip(self.params, inbox)):
            for k, (vid, msg) in enumerate(box.items()):
                info = msg.payload.get(PAYLOAD_KEY, {})
                age[i, k] = obs.measured[i] - msg.t_sent
                pos[i, k], vel[i, k] = msg.position, msg.velocity
                acc[i, k] = info.get("acc", (0.0, 0.0, 0.0))
                lead[i, k] = vid == c["leader"]
                hears_leader[i] |= lead[i, k]
                weight[i, k] = c["leader_gain"] if lead[i, k] else c["neighbour_gain"]
                off[i, k] = info.get("offset", (0.0, 0.0, 0.0))
                est[i, k] = info.get("leader_acc", (0.0, 0.0, 0.0))
        a = age[..., None]
        return (pos + vel * a + 0.5 * acc * a * a, vel + acc * a, acc, off, est, weight, lead,
                count, hears_leader)

    def step(self, t, obs, inbox, targets) -> dict:
        n = len(self.ids)
        obstacles, counts = _points(obs.obstacles, n)
        near, near_counts = _points(obs.vehicles_near, n)
        speeds, sig = np.empty((n, self.mixer.shape[1])), np.empty((n, len(K.SIGNALS)))
        K.pigeon_rows(self.dt, self.leader_row, self.gains, self.p["offset"], self.p["inertia"],
                      self.mixer, obs.position, obs.velocity, obs.rpy, obs.omega_body, targets.valid,
                      targets.position, targets.velocity, targets.acceleration, obstacles, counts,
                      near, near_counts, *self._inbox_arrays(obs, inbox), self.acc, self.nb_filtered,
                      self.leader_acc, self.k_hat, self.z0, self.z1, speeds, sig)
        self.signals = dict(zip(K.SIGNALS, sig.T))
        return {"rotor_speeds": speeds}


def _points(points, n: int) -> tuple[np.ndarray, np.ndarray]:
    """NaN-padded point sets (N, K, 3) or None as (N, K, 3) and the count of real points per
    row (padding at each row's end)."""
    if points is None:
        return np.zeros((n, 0, 3)), np.zeros(n, np.int64)
    return np.ascontiguousarray(points), (~np.isnan(points[..., 0])).sum(1).astype(np.int64)


@register("pigeon_swarm")
class PigeonSwarm(RowView):
    """Seed 004's law for one quadrotor (:class:`PigeonSwarmBatch`)."""

    batched = PigeonSwarmBatch
