"""Seed 003: leader-follower tracking of an underactuated AUV by backstepping on a cascade,
with a nonlinear disturbance observer (docs/seed003.md). Pure numpy; world ENU, body FLU.

The paper's equations were lost in extraction; this is the published design its words describe
(global change of coordinates, cascade system, Lyapunov's direct method, backstepping;
Lefeber, Pettersen and Nijmeijer 2003; Jiang 2002), on the planar model

    m11 u_dot = m22 v r - d11(u) u + tau_u + d_u
    m22 v_dot = -m11 u r - d22(u, v) v                (sway: not actuated)
    m33 r_dot = (m11 - m22) u v - d33(u, r) r + tau_r + d_r.

**Reference** (the follower's slot on the leader's *actual* trajectory): the leader's position
p_L, velocity and heading psi_L from its messages (its yaw rate r_L in the payload), carried to
now along the leader's own turn; the slot p_d = p_L + R(psi_L) l (l: offset in the leader's
frame), p_d_dot = p_L_dot + r_L R(psi_L) S l, psi_d = psi_L, r_d = r_L. Without a leader the
vehicle tracks its own reference path (a target with position, velocity and heading).

**The change of coordinates** (global: a rotation by the vehicle's own heading) gives the error
in the body frame, [x_e, y_e] = R(psi)^T (p - p_d), psi_e = psi - psi_d, with

    x_e_dot = u + r y_e - u_d cos psi_e - v_d sin psi_e
    y_e_dot = v - r x_e + u_d sin psi_e - v_d cos psi_e
    psi_e_dot = r - r_d

([u_d, v_d] = R(psi_d)^T p_d_dot). It is a cascade: the yaw subsystem (psi_e, r) is stabilised
first, and with psi_e = 0, r = r_d the position subsystem is driven by surge. Backstepping:

    yaw:   alpha_r = r_d - k_psi psi_e,       z_r = r - alpha_r
           tau_r = m33 (alpha_r_dot - k_r z_r) - c_psi psi_e - (m11 - m22) u v + d33 r - d_r_hat
    surge: alpha_u = u_d cos psi_e + v_d sin psi_e - k_x x_e,   z_u = u - alpha_u
           tau_u = m11 (alpha_u_dot - k_u z_u) - c_x x_e - m22 v r + d11 u - d_u_hat

With V = c_psi psi_e^2/2 + m33 z_r^2/2 the yaw subsystem decays exponentially; then (psi_e = 0,
r = r_d) the position subsystem is x_e_dot = -k_x x_e + z_u + r_d y_e, y_e_dot = v - v_d -
r_d x_e, with V = c_x (x_e^2 + y_e^2)/2 + m11 z_u^2/2: V_dot = -c_x k_x x_e^2 - m11 k_u z_u^2 +
c_x y_e (v - v_d). The sway error y_e has no input of its own: it is steered through the
rotation r_d of the error frame, so it converges when the reference turns (r_d persistently
exciting, the condition of these cascade designs; Lefeber et al. 2003) and is left to the sway
dynamics on a straight line.

**Approach angle** (``lookahead`` Delta > 0, ours): the yaw subsystem tracks psi_d - atan(y_e /
Delta) instead of psi_d, so with psi_e' -> 0 the sway error obeys y_e_dot ~ -u_d y_e / Delta + ...
and converges on a straight line too (the line-of-sight idea, Fossen 2021 Ch. 12);
``lookahead: 0`` is the pure cascade.

**Nonlinear disturbance observer** (Chen 2000; the paper's eqs. 31-33): for m nu_dot =
f(nu) + tau + d per channel, d_hat = zeta + L m nu, zeta_dot = -L zeta - L (L m nu + f(nu) + tau),
so d_hat_dot = L (d - d_hat); switched off by ``disturbance_observer: false``.

Depth (the paper is planar): a pitch reference from the depth error and a PD on pitch through
the stern planes (``torque_y``). Commands: force_x (N), torque_y and torque_z (N m).
"""

from __future__ import annotations

import math

import numpy as np

from swarm_sim.api import Controller, Observation, Target, register, wrap

PAYLOAD_KEY = "yaw_rate"


def heading_rate(target: Target) -> float:
    """r_d (rad/s) of a reference from its velocity and acceleration: (x' y'' - y' x'') / |v|^2."""
    vx, vy = float(target.velocity[0]), float(target.velocity[1])
    ax, ay = float(target.acceleration[0]), float(target.acceleration[1])
    speed2 = vx * vx + vy * vy
    return (vx * ay - vy * ax) / speed2 if speed2 > 1e-9 else 0.0


def slot_on_leader(p_L, v_L, psi_L: float, r_L: float, offset, age: float):
    """The slot (position m, velocity m/s, heading rad, yaw rate rad/s) of a point rigidly
    offset by ``offset`` (m, leader frame) from a leader seen ``age`` s ago, carried to now
    along the leader's turn (constant speed and yaw rate)."""
    psi = psi_L + r_L * age
    c0, s0 = math.cos(psi_L), math.sin(psi_L)
    vb = (c0 * v_L[0] + s0 * v_L[1], -s0 * v_L[0] + c0 * v_L[1])  # body velocity then
    if abs(r_L) > 1e-9:  # the arc of the turn: integral of R(psi_L + r_L t) vb
        a, b = (math.sin(psi) - s0) / r_L, (math.cos(psi) - c0) / r_L
        dp = (a * vb[0] + b * vb[1], -b * vb[0] + a * vb[1])
    else:
        dp = (v_L[0] * age, v_L[1] * age)
    c, s = math.cos(psi), math.sin(psi)
    vw = (c * vb[0] - s * vb[1], s * vb[0] + c * vb[1])
    lx, ly = offset
    pos = (p_L[0] + dp[0] + c * lx - s * ly, p_L[1] + dp[1] + s * lx + c * ly)
    vel = (vw[0] - r_L * (s * lx + c * ly), vw[1] + r_L * (c * lx - s * ly))
    return pos, vel, psi, r_L


class DisturbanceObserver1D:
    """Chen's nonlinear disturbance observer for m x_dot = f + tau + d (one channel): the
    estimate obeys d_hat_dot = L (d - d_hat). Forward Euler over the control period."""

    def __init__(self, mass: float, gain: float):
        self.m, self.L = float(mass), float(gain)
        self.zeta: float | None = None

    def estimate(self, x: float) -> float:
        return 0.0 if self.zeta is None else self.zeta + self.L * self.m * x

    def update(self, x: float, f: float, tau: float, dt: float) -> None:
        if self.zeta is None:
            self.zeta = -self.L * self.m * x  # d_hat(0) = 0
        d_hat = self.zeta + self.L * self.m * x
        self.zeta += dt * (-self.L * (d_hat + f + tau))


@register("cascade_backstepping")
class CascadeBackstepping(Controller):
    """Seed 003: backstepping on the cascade with a disturbance observer (force_x, torque_y,
    torque_z)."""

    outputs = ("force_x", "torque_y", "torque_z")
    param_types = {"leader": str | None}
    bounds = {"k_x": (0.0, None), "k_u": (0.0, None), "k_psi": (0.0, None), "k_r": (0.0, None),
              "c_x": (0.0, None), "c_psi": (0.0, None), "lookahead": (0.0, None),
              "observer_gain": (0.0, None), "u_max": (0.0, None), "r_max": (0.0, None),
              "m11": (1e-6, None), "m22": (1e-6, None), "m33": (1e-6, None),
              "thrust_time_constant": (0.0, None), "fin_time_constant": (0.0, None)}
    defaults = {
        # whom to follow (its actual state, heard over the comms graph) and where, in its frame
        "leader": None, "offset": [0.0, 0.0],  # m: ahead, to the left
        # gains (the paper's tables are lost: OWN)
        "k_x": 0.2, "k_u": 0.5, "k_psi": 0.8, "k_r": 2.0,  # 1/s
        "c_x": 2.0, "c_psi": 2.0,  # N/m, N m/rad: the cross terms' weights in V
        "lookahead": 0.0,  # m: the approach angle's Delta; 0 = the pure cascade
        "u_max": 3.0, "u_min": 0.3,  # m/s, limits of the virtual surge speed
        "r_max": 0.3,  # rad/s, limit of the virtual yaw rate
        "disturbance_observer": True, "observer_gain": 2.0,  # 1/s
        # the actuators' lags (s), known to the observer: propeller speed, rudder
        "thrust_time_constant": 1.0, "fin_time_constant": 0.1,
        # the planar model it believes: REMUS (Prestero 2001) at 2 m/s, diagonal
        "m11": 31.41, "m22": 65.98, "m33": 8.33,  # kg, kg, kg m^2 (with added mass)
        "X_u|u|": -1.62, "Y_uv": -28.6, "Y_v|v|": -1310.0, "N_ur": -3.93, "N_r|r|": -94.0,
        # depth hold through the stern planes
        "depth": 10.0,  # m below the surface
        "k_depth": 0.1, "pitch_max": 0.3,  # rad/m, rad
        "k_pitch": 20.0, "k_q": 10.0,  # N m/rad, N m s/rad
    }

    def reset(self) -> None:
        p = self.p
        self.ndo_u = DisturbanceObserver1D(p["m11"], p["observer_gain"])
        self.ndo_r = DisturbanceObserver1D(p["m33"], p["observer_gain"])
        self.prev: tuple[float, float] | None = None  # alpha_u, alpha_r at the last tick
        self.tau = (0.0, 0.0)  # the last command (surge N, yaw N m)
        self.given = np.zeros(2)  # what the actuators gave: achieved, through their lag
        self.r = 0.0

    def broadcast(self, t: float) -> dict:
        """The yaw rate (rad/s): the rest of the state travels in every message."""
        return {PAYLOAD_KEY: self.r}

    def _reference(self, t: float, neighbours, target: Target | None):
        """(p_d, p_d_dot, psi_d, r_d) or None."""
        p = self.p
        if p["leader"] is not None:
            msg = neighbours.get(p["leader"])
            if msg is None:
                return None
            return slot_on_leader(msg.position, msg.velocity, msg.heading,
                                  float(msg.payload.get(PAYLOAD_KEY, 0.0)), p["offset"],
                                  t - msg.t_sent)
        if target is None or target.heading is None:
            return None
        return (target.position[:2], target.velocity[:2], float(target.heading),
                heading_rate(target))

    def _model(self, u: float, v: float, r: float):
        """(f_u, f_r): the surge and yaw right-hand sides without the inputs (N, N m)."""
        p = self.p
        d11 = -p["X_u|u|"] * abs(u)
        d33 = -p["N_ur"] * u - p["N_r|r|"] * abs(r)
        return (p["m22"] * v * r - d11 * u, (p["m11"] - p["m22"]) * u * v - d33 * r)

    def _depth(self, obs: Observation) -> float:
        p = self.p
        pitch_d = float(np.clip(p["k_depth"] * (obs.position[2] + p["depth"]), -p["pitch_max"],
                                p["pitch_max"]))  # too shallow: nose down (FLU pitch > 0)
        return -p["k_pitch"] * (float(obs.rpy[1]) - pitch_d) - p["k_q"] * float(obs.omega_body[1])

    def step(self, t: float, obs: Observation, neighbours, target) -> dict:
        p = self.p
        u, v, r = float(obs.vel_body[0]), float(obs.vel_body[1]), float(obs.omega_body[2])
        self.r = r
        f_u, f_r = self._model(u, v, r)
        # what acted since the last tick: the achieved (clamped) surge force and yaw moment if
        # the vehicle reports them, through the actuators' lag
        got = obs.achieved or {}
        target_tau = np.array([got.get("force_x", self.tau[0]), got.get("torque_z", self.tau[1])])
        T = np.array([p["thrust_time_constant"], p["fin_time_constant"]])
        a = np.where(T > 0, 1.0 - np.exp(-self.dt / np.maximum(T, 1e-12)), 1.0)
        self.given = self.given + a * (target_tau - self.given)
        if p["disturbance_observer"]:
            self.ndo_u.update(u, f_u, float(self.given[0]), self.dt)
            self.ndo_r.update(r, f_r, float(self.given[1]), self.dt)
        ref = self._reference(t, neighbours, target)
        torque_y = self._depth(obs)
        if ref is None:  # nothing to follow yet: hold depth, no thrust
            self.signals = {"d_u_hat": self.ndo_u.estimate(u), "d_r_hat": self.ndo_r.estimate(r)}
            self.tau = (0.0, 0.0)
            return {"force_x": 0.0, "torque_y": torque_y, "torque_z": 0.0}
        p_d, v_d, psi_d, r_d = ref
        psi = obs.heading
        c, s = math.cos(psi), math.sin(psi)
        ex, ey = obs.position[0] - p_d[0], obs.position[1] - p_d[1]
        x_e, y_e = c * ex + s * ey, -s * ex + c * ey
        cd, sd = math.cos(psi_d), math.sin(psi_d)
        psi_e0 = wrap(psi - psi_d)  # to the slot's heading: projects its velocity on ours
        if p["lookahead"] > 0:  # steer towards the slot's line: the approach angle
            psi_d = psi_d - math.atan(y_e / p["lookahead"])
        psi_e = wrap(psi - psi_d)
        u_d, v_d_b = cd * v_d[0] + sd * v_d[1], -sd * v_d[0] + cd * v_d[1]
        # backstepping: virtual yaw rate and surge speed, their errors, the laws
        alpha_r = float(np.clip(r_d - p["k_psi"] * psi_e, -p["r_max"], p["r_max"]))
        alpha_u = u_d * math.cos(psi_e0) + v_d_b * math.sin(psi_e0) - p["k_x"] * x_e
        alpha_u = float(np.clip(alpha_u, p["u_min"], p["u_max"]))
        if self.prev is None:
            da_u = da_r = 0.0
        else:
            da_u, da_r = (alpha_u - self.prev[0]) / self.dt, (alpha_r - self.prev[1]) / self.dt
        self.prev = (alpha_u, alpha_r)
        z_u, z_r = u - alpha_u, r - alpha_r
        d_u = self.ndo_u.estimate(u) if p["disturbance_observer"] else 0.0
        d_r = self.ndo_r.estimate(r) if p["disturbance_observer"] else 0.0
        tau_u = p["m11"] * (da_u - p["k_u"] * z_u) - p["c_x"] * x_e - f_u - d_u
        tau_r = p["m33"] * (da_r - p["k_r"] * z_r) - p["c_psi"] * psi_e - f_r - d_r
        self.tau = (tau_u, tau_r)
        self.signals = {"x_e": x_e, "y_e": y_e, "psi_e": psi_e, "z_u": z_u, "z_r": z_r,
                        "alpha_u": alpha_u, "alpha_r": alpha_r, "d_u_hat": d_u, "d_r_hat": d_r,
                        "tau_u": tau_u, "tau_r": tau_r,
                        "position_error": math.hypot(x_e, y_e)}
        return {"force_x": tau_u, "torque_y": torque_y, "torque_z": tau_r}
