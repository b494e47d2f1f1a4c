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

One implementation: :class:`CascadeBacksteppingBatch`, a compiled loop over a group's rows
(:func:`cascade_rows`); :class:`CascadeBackstepping` is its row view.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_sim.api import BatchController, RowView, Target, register
from swarm_sim.controllers.row_math import clamp, wrap

PAYLOAD_KEY = "yaw_rate"
# the columns of cascade_rows' gains, in this order (disturbance_observer as 1 / 0)
GAINS = ("k_x", "k_u", "k_psi", "k_r", "c_x", "c_psi", "lookahead", "u_max", "u_min", "r_max",
         "disturbance_observer", "observer_gain", "thrust_time_constant", "fin_time_constant",
         "m11", "m22", "m33", "X_u|u|", "N_ur", "N_r|r|", "depth", "k_depth", "pitch_max",
         "k_pitch", "k_q")
(K_X, K_U, K_PSI, K_R, C_X, C_PSI, LOOKAHEAD, U_MAX, U_MIN, R_MAX, OBSERVER, OBSERVER_GAIN,
 T_THRUST, T_FIN, M11, M22, M33, X_UU, N_UR, N_RR, DEPTH, K_DEPTH, PITCH_MAX, K_PITCH,
 K_Q) = range(len(GAINS))
OUT = ("force_x", "torque_y", "torque_z")
SIGNALS = ("x_e", "y_e", "psi_e", "z_u", "z_r", "alpha_u", "alpha_r", "d_u_hat", "d_r_hat",
           "tau_u", "tau_r", "position_error")
(X_E, Y_E, PSI_E, Z_U, Z_R, ALPHA_U, ALPHA_R, D_U_HAT, D_R_HAT, TAU_U, TAU_R,
 POSITION_ERROR) = range(len(SIGNALS))
# a leader's message as cascade_rows reads it
MSG = ("x", "y", "vx", "vy", "heading", "yaw_rate", "t_sent")


@njit(cache=True)
def heading_rate_of(vx: float, vy: float, ax: float, ay: float) -> float:
    """r_d (rad/s) of a reference moving at (vx, vy) with acceleration (ax, ay):
    (x' y'' - y' x'') / |v|^2 (0 below 3e-5 m/s)."""
    speed2 = vx * vx + vy * vy
    return (vx * ay - vy * ax) / speed2 if speed2 > 1e-9 else 0.0


def heading_rate(target: Target) -> float:
    """r_d (rad/s) of a reference from its velocity and acceleration (:func:`heading_rate_of`)."""
    return heading_rate_of(float(target.velocity[0]), float(target.velocity[1]),
                           float(target.acceleration[0]), float(target.acceleration[1]))


@njit(cache=True)
def slot_on_leader(p_L, v_L, psi_L, r_L, offset, age):
    """The slot (position m, velocity m/s, heading rad, yaw rate rad/s) of a point rigidly
    offset by ``offset`` (m, leader frame) from a leader seen ``age`` s ago, carried to now
    along the leader's turn (constant speed and yaw rate)."""
    psi = psi_L + r_L * age
    c0, s0 = math.cos(psi_L), math.sin(psi_L)
    vb0, vb1 = c0 * v_L[0] + s0 * v_L[1], -s0 * v_L[0] + c0 * v_L[1]  # body velocity then
    if abs(r_L) > 1e-9:  # the arc of the turn: integral of R(psi_L + r_L t) vb
        a, b = (math.sin(psi) - s0) / r_L, (math.cos(psi) - c0) / r_L
        dp0, dp1 = a * vb0 + b * vb1, -b * vb0 + a * vb1
    else:
        dp0, dp1 = v_L[0] * age, v_L[1] * age
    c, s = math.cos(psi), math.sin(psi)
    vw0, vw1 = c * vb0 - s * vb1, s * vb0 + c * vb1
    lx, ly = offset[0], offset[1]
    pos = (p_L[0] + dp0 + c * lx - s * ly, p_L[1] + dp1 + s * lx + c * ly)
    vel = (vw0 - r_L * (s * lx + c * ly), vw1 + r_L * (c * lx - s * ly))
    return pos, vel, psi, r_L


@njit(cache=True)
def observer_estimate(zeta: float, started: bool, gain: float, mass: float, x: float) -> float:
    """Chen's d_hat = zeta + L m x (0 before the first update)."""
    return zeta + gain * mass * x if started else 0.0


@njit(cache=True)
def observer_update(zeta: float, started: bool, gain: float, mass: float, x: float, f: float,
                    tau: float, dt: float) -> float:
    """zeta after one forward-Euler step of zeta_dot = -L zeta - L (L m x + f + tau), started
    at d_hat = 0 (zeta = -L m x) on the first call."""
    if not started:
        zeta = -gain * mass * x
    d_hat = zeta + gain * mass * x
    return zeta + dt * (-gain * (d_hat + f + tau))


class DisturbanceObserver1D:
    """Chen's nonlinear disturbance observer for m x_dot = f + tau + d (one channel): the
    estimate obeys d_hat_dot = L (d - d_hat). Forward Euler over the control period
    (:func:`observer_update`, what the law's rows run)."""

    def __init__(self, mass: float, gain: float):
        self.m, self.L = float(mass), float(gain)
        self.zeta: float | None = None

    def estimate(self, x: float) -> float:
        return observer_estimate(self.zeta or 0.0, self.zeta is not None, self.L, self.m, x)

    def update(self, x: float, f: float, tau: float, dt: float) -> None:
        self.zeta = observer_update(self.zeta or 0.0, self.zeta is not None, self.L, self.m, x,
                                    f, tau, dt)


@njit(cache=True)
def _lagged(given: float, target: float, T: float, dt: float) -> float:
    """What an actuator with first-order lag T (s) gives after dt s towards ``target``."""
    a = 1.0 - math.exp(-dt / max(T, 1e-12)) if T > 0 else 1.0
    return given + a * (target - given)


@njit(cache=True)
def cascade_rows(dt, t, pos, rpy, vel_body, omega, achieved, from_leader, heard, msg, tvalid,
                 tpos, tvel, tacc, thead, offset, gains, zeta, started, prev, has_prev, tau,
                 given, rate, out, sig):
    """One tick of the module's law for every row i: observed position (N, 3, m), attitude
    rpy (rad), body velocity (m/s) and rates (rad/s); achieved (N, 2) the surge force and yaw
    moment the vehicle reports (NaN: none, the last command is used); a follower's
    (from_leader) leader message (heard, msg (N, len(MSG))) or the target (valid, position,
    velocity, acceleration, heading or NaN). Updates the observer states (zeta, started), the
    virtual inputs of the last tick (prev, has_prev), the last command tau, the lagged
    actuators (given) and the yaw rate to broadcast (rate) in place; writes the OUT and
    SIGNALS columns (NaN for a signal a row does not report)."""
    for i in range(pos.shape[0]):
        g = gains[i]
        u, v, r = vel_body[i, 0], vel_body[i, 1], omega[i, 2]
        rate[i] = r
        d11 = -g[X_UU] * abs(u)
        d33 = -g[N_UR] * u - g[N_RR] * abs(r)
        f_u, f_r = g[M22] * v * r - d11 * u, (g[M11] - g[M22]) * u * v - d33 * r
        # what acted since the last tick: the achieved (clamped) surge force and yaw moment if
        # the vehicle reports them, through the actuators' lag
        got_u = tau[i, 0] if math.isnan(achieved[i, 0]) else achieved[i, 0]
        got_r = tau[i, 1] if math.isnan(achieved[i, 1]) else achieved[i, 1]
        given[i, 0] = _lagged(given[i, 0], got_u, g[T_THRUST], dt)
        given[i, 1] = _lagged(given[i, 1], got_r, g[T_FIN], dt)
        L = g[OBSERVER_GAIN]
        if g[OBSERVER] != 0.0:
            zeta[i, 0] = observer_update(zeta[i, 0], started[i], L, g[M11], u, f_u, given[i, 0], dt)
            zeta[i, 1] = observer_update(zeta[i, 1], started[i], L, g[M33], r, f_r, given[i, 1], dt)
            started[i] = True
        du_hat = observer_estimate(zeta[i, 0], started[i], L, g[M11], u)
        dr_hat = observer_estimate(zeta[i, 1], started[i], L, g[M33], r)
        pitch_d = clamp(g[K_DEPTH] * (pos[i, 2] + g[DEPTH]), -g[PITCH_MAX], g[PITCH_MAX])
        torque_y = -g[K_PITCH] * (rpy[i, 1] - pitch_d) - g[K_Q] * omega[i, 1]  # nose down if shallow
        for k in range(sig.shape[1]):
            sig[i, k] = math.nan
        have = False
        pdx = pdy = vdx = vdy = psi_d = r_d = 0.0
        if from_leader[i]:
            if heard[i]:
                m = msg[i]
                (pdx, pdy), (vdx, vdy), psi_d, r_d = slot_on_leader(
                    (m[0], m[1]), (m[2], m[3]), m[4], m[5], (offset[i, 0], offset[i, 1]), t - m[6])
                have = True
        elif tvalid[i] and not math.isnan(thead[i]):
            pdx, pdy, vdx, vdy, psi_d = tpos[i, 0], tpos[i, 1], tvel[i, 0], tvel[i, 1], thead[i]
            r_d = heading_rate_of(tvel[i, 0], tvel[i, 1], tacc[i, 0], tacc[i, 1])
            have = True
        if not have:  # nothing to follow yet: hold depth, no thrust
            sig[i, D_U_HAT], sig[i, D_R_HAT] = du_hat, dr_hat
            tau[i, 0] = tau[i, 1] = 0.0
            out[i, 0], out[i, 1], out[i, 2] = 0.0, torque_y, 0.0
            continue
        psi = rpy[i, 2]
        c, s = math.cos(psi), math.sin(psi)
        ex, ey = pos[i, 0] - pdx, pos[i, 1] - pdy
        x_e, y_e = c * ex + s * ey, -s * ex + c * ey
        cd, sd = math.cos(psi_d), math.sin(psi_d)
        psi_e0 = wrap(psi - psi_d)  # to the slot's heading: projects its velocity on ours
        if g[LOOKAHEAD] > 0:  # steer towards the slot's line: the approach angle
            psi_d = psi_d - math.atan(y_e / g[LOOKAHEAD])
        psi_e = wrap(psi - psi_d)
        u_d, v_d_b = cd * vdx + sd * vdy, -sd * vdx + cd * vdy
        # backstepping: virtual yaw rate and surge speed, their errors, the laws
        alpha_r = clamp(r_d - g[K_PSI] * psi_e, -g[R_MAX], g[R_MAX])
        alpha_u = u_d * math.cos(psi_e0) + v_d_b * math.sin(psi_e0) - g[K_X] * x_e
        alpha_u = clamp(alpha_u, g[U_MIN], g[U_MAX])
        da_u = da_r = 0.0
        if has_prev[i]:
            da_u, da_r = (alpha_u - prev[i, 0]) / dt, (alpha_r - prev[i, 1]) / dt
        prev[i, 0], prev[i, 1], has_prev[i] = alpha_u, alpha_r, True
        z_u, z_r = u - alpha_u, r - alpha_r
        d_u = du_hat if g[OBSERVER] != 0.0 else 0.0
        d_r = dr_hat if g[OBSERVER] != 0.0 else 0.0
        tau_u = g[M11] * (da_u - g[K_U] * z_u) - g[C_X] * x_e - f_u - d_u
        tau_r = g[M33] * (da_r - g[K_R] * z_r) - g[C_PSI] * psi_e - f_r - d_r
        tau[i, 0], tau[i, 1] = tau_u, tau_r
        o = sig[i]
        o[X_E], o[Y_E], o[PSI_E], o[Z_U], o[Z_R] = x_e, y_e, psi_e, z_u, z_r
        o[ALPHA_U], o[ALPHA_R], o[D_U_HAT], o[D_R_HAT] = alpha_u, alpha_r, d_u, d_r
        o[TAU_U], o[TAU_R], o[POSITION_ERROR] = tau_u, tau_r, math.hypot(x_e, y_e)
        out[i, 0], out[i, 1], out[i, 2] = tau_u, torque_y, tau_r


class CascadeBacksteppingBatch(BatchController):
    """Seed 003: backstepping on the cascade with a disturbance observer for a group of AUVs
    (force_x, torque_y, torque_z per row), row i for vehicle ``ids[i]``."""

    outputs = OUT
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
        n = len(self.ids)
        self.gains = np.array([[float(c[k]) for k in GAINS] for c in self.params])
        self.offset = np.array([c["offset"] for c in self.params], float).reshape(n, 2)
        self.leaders = [c["leader"] for c in self.params]
        self.from_leader = np.array([name is not None for name in self.leaders])
        self.zeta, self.started = np.zeros((n, 2)), np.zeros(n, bool)  # the observers' states
        self.prev, self.has_prev = np.zeros((n, 2)), np.zeros(n, bool)  # alpha_u, alpha_r
        self.tau = np.zeros((n, 2))  # the last command (surge N, yaw N m)
        self.given = np.zeros((n, 2))  # what the actuators gave: achieved, through their lag
        self.rate = np.zeros(n)  # rad/s, the yaw rate broadcast

    def broadcast(self, t: float) -> list[dict]:
        """The yaw rate (rad/s): the rest of the state travels in every message."""
        return [{PAYLOAD_KEY: r} for r in self.rate.tolist()]

    def _messages(self, inbox) -> tuple[np.ndarray, np.ndarray]:
        """(heard (N,), msg (N, len(MSG))): each follower's newest message from its leader."""
        n = len(self.ids)
        heard, msg = np.zeros(n, bool), np.zeros((n, len(MSG)))
        for i in np.flatnonzero(self.from_leader):
            m = inbox[i].get(self.leaders[i])
            if m is not None:
                heard[i] = True
                msg[i] = (m.position[0], m.position[1], m.velocity[0], m.velocity[1], m.heading,
                          float(m.payload.get(PAYLOAD_KEY, 0.0)), m.t_sent)
        return heard, msg

    def step(self, t, obs, inbox, targets) -> dict:
        n = len(self.ids)
        achieved = np.full((n, 2), np.nan)
        for c, key in enumerate(("force_x", "torque_z")):
            if obs.achieved is not None and key in obs.achieved:
                achieved[:, c] = obs.achieved[key]
        heard, msg = self._messages(inbox)
        out, sig = np.empty((n, len(OUT))), np.empty((n, len(SIGNALS)))
        cascade_rows(self.dt, float(t), obs.position, obs.rpy, obs.vel_body, obs.omega_body,
                     achieved, self.from_leader, heard, msg, targets.valid, targets.position,
                     targets.velocity, targets.acceleration, targets.heading, self.offset,
                     self.gains, self.zeta, self.started, self.prev, self.has_prev, self.tau,
                     self.given, self.rate, out, sig)
        self.signals = dict(zip(SIGNALS, sig.T))
        return dict(zip(OUT, out.T))


@register("cascade_backstepping")
class CascadeBackstepping(RowView):
    """Seed 003's law for one AUV (:class:`CascadeBacksteppingBatch`)."""

    batched = CascadeBacksteppingBatch
