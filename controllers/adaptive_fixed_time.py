"""Adaptive fixed-time backstepping formation control of a USV after seed 000 (UAV-USV formation).

The paper (seed 000, docs/papers.md) tracks a virtual leader eta_id = eta_l - J1 rho_i
(eq. 16), rho_i = [d_i sin(beta_i), d_i cos(beta_i), 0] in the UAV projection's NED heading frame,
with the error z1 = J1^T (eta_id - eta_i) and

    virtual law (eq. 20):  upsilon_d = P^-1 (-K1 tanh(z1) - K2 |z1|^(beta-1) sgn(z1) + ...)
    actual law (eq. 30):   tau = P^T z1 + K3 tanh(z2) + K4 |z2|^(beta-1) sgn(z2) + sigma z2
    adaptive gain:         sigma = l0 + l1 |upsilon| + l2 |upsilon|^2
    update law:            dl_i/dt = gamma_i |z2|^(2-beta) - kappa_i1 l_i - kappa_i2 l_i^beta

with z2 = upsilon_d - upsilon. **As printed it is ill-posed**: P = diag(1, 0, 0) maps the body
velocities onto the body-frame position error of an underactuated hull (no sway actuator), so
P^-1 does not exist (and the sign of P upsilon_d in its eq. 21 is inconsistent with eq. 18).

**The well-posed version implemented here** tracks the *hand position* p_h = p + epsilon
[cos psi, sin psi], a point epsilon metres ahead of the hull, whose velocity the two inputs do
control: dp_h/dt = R(psi) [u, v + epsilon r]. With z1 = R^T (p_hd - p_h) (body frame, m),

    dz1/dt = -S(r) z1 + R^T dp_hd/dt - P [u, r] - [0, v],      P = diag(1, epsilon)

so P is invertible and the paper's laws apply unchanged on the 2-vector (u, r):

    P upsilon_d = K1 tanh(z1) + K2 |z1|^(beta-1) sgn(z1) + R^T dp_hd/dt - [0, v]
    tau = [tau_u, tau_r] = P^T z1 + K3 tanh(z2) + K4 |z2|^(beta-1) sgn(z2) + sigma z2

(-S(r) z1 is skew and drops out of V1 = z1^T z1 / 2; the measured sway v is compensated). The
desired hand point leads the virtual leader by epsilon along its course, so in steady state the
hull itself sits on eta_id. The paper's values are defaults (beta = 1.5, gamma_i = 0.1,
kappa_i1 = kappa_i2 = 0.01); its K1..K4 were lost in extraction, so the defaults here are OWN
choices for the 50 kg USV (tau_u in N, tau_r in N m), stated in the scenario.

Frames: world ENU, body FLU (the paper uses NED; the virtual leader's rho_i is converted at this
boundary: NED (x fwd, y right) [d sin b, d cos b] is FLU [d sin b, -d cos b]).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_sim.api import (
    BatchController,
    Number,
    ObservationBatch,
    ParameterError,
    RowView,
    TargetBatch,
    register,
)

# the columns of aft_rows' gains, in this order (beta, epsilon, K1-K4 per input, gamma and the
# update law's kappas, the virtual velocities' limits, sway compensation, d and beta_i (rad))
GAINS = ("beta", "epsilon", "K1_u", "K1_r", "K2_u", "K2_r", "K3_u", "K3_r", "K4_u", "K4_r",
         "gamma_0", "gamma_1", "gamma_2", "kappa1", "kappa2", "u_min", "u_max", "r_max",
         "compensate_sway", "d", "beta_i")
(BETA, EPS, K1U, K1R, K2U, K2R, K3U, K3R, K4U, K4R, GAMMA0, GAMMA1, GAMMA2, KAPPA1, KAPPA2,
 U_MIN, U_MAX, R_MAX, SWAY, D, BETA_I) = range(len(GAINS))
SIGNALS = ("z1_x", "z1_y", "z2_u", "z2_r", "u_d", "r_d", "l0", "l1", "l2", "sigma", "tau_u", "tau_r")
MOVING_SPEED = 0.3  # m/s: the leader's course replaces its heading above this (eq. 16's frame)


@njit(cache=True)
def _sig(x, power):
    """|x|^power sgn(x)."""
    return abs(x) ** power * (1.0 if x > 0 else (-1.0 if x < 0 else 0.0))


@njit(cache=True)
def leader_point(px, py, heading, d, beta_i):
    """eta_id = eta_l - J1(psi_l) rho_i (eq. 16) in ENU (x, y, m), rho_i = [d sin b, d cos b]
    (NED, x fwd, y right) = [d sin b, -d cos b] in the leader's FLU heading frame."""
    c, s = math.cos(heading), math.sin(heading)
    r0, r1 = d * math.sin(beta_i), -d * math.cos(beta_i)
    return px - (c * r0 - s * r1), py - (s * r0 + c * r1)


def virtual_leader(leader_pos, leader_heading, d: float, beta_i: float) -> np.ndarray:
    """:func:`leader_point` of a leader position (m) and heading (rad): eta_id (2,)."""
    return np.array(leader_point(float(leader_pos[0]), float(leader_pos[1]),
                                 float(leader_heading), float(d), float(beta_i)))


@njit(cache=True)
def aft_rows(dt, on_board, gains, pos, rpy, vel_body, omega, valid, tp, tv, heard, m_pos, m_vel,
             m_heading, age, l, signals, command):
    """One tick for every row i (module docstring: eqs. 16, 20, 30 and the update law on the
    hand position): the virtual leader from the leader's message (rows ``on_board``: heard[i],
    its position m_pos, velocity m_vel (N, 3) and heading m_heading carried over ``age`` s,
    eq. 16) or the target (valid, tp, tv); updates the adaptive gains l (N, 3) in place; writes
    the SIGNALS (N, 12; NaN for a row with nothing to follow) and the command (N, 2: force_x N,
    torque_z N m; 0 without)."""
    for i in range(pos.shape[0]):
        g = gains[i]
        if on_board[i]:
            have = heard[i] != 0
            e0 = e1 = vd0 = vd1 = 0.0
            if have:
                px, py = m_pos[i, 0] + m_vel[i, 0] * age[i], m_pos[i, 1] + m_vel[i, 1] * age[i]
                heading = m_heading[i]
                if math.sqrt(m_vel[i, 0] * m_vel[i, 0] + m_vel[i, 1] * m_vel[i, 1]) > MOVING_SPEED:
                    heading = math.atan2(m_vel[i, 1], m_vel[i, 0])
                e0, e1 = leader_point(px, py, heading, g[D], g[BETA_I])
                vd0, vd1 = m_vel[i, 0], m_vel[i, 1]
        else:
            have = valid[i] != 0
            e0, e1, vd0, vd1 = tp[i, 0], tp[i, 1], tv[i, 0], tv[i, 1]
        beta, eps, psi = g[BETA], g[EPS], rpy[i, 2]
        c, s = math.cos(psi), math.sin(psi)
        chi = math.atan2(vd1, vd0) if math.sqrt(vd0 * vd0 + vd1 * vd1) > 0.05 else psi
        d0 = (e0 + eps * math.cos(chi)) - (pos[i, 0] + eps * c)  # p_hd - p_h
        d1 = (e1 + eps * math.sin(chi)) - (pos[i, 1] + eps * s)
        z0, z1 = c * d0 + s * d1, -s * d0 + c * d1  # R^T (p_hd - p_h)
        f0, f1 = c * vd0 + s * vd1, -s * vd0 + c * vd1
        u, v, r = vel_body[i, 0], vel_body[i, 1], omega[i, 2]
        a0 = g[K1U] * math.tanh(z0) + g[K2U] * _sig(z0, beta - 1) + f0
        a1 = g[K1R] * math.tanh(z1) + g[K2R] * _sig(z1, beta - 1) + f1
        if g[SWAY] != 0.0:
            a1 = a1 - v
        ud = min(max(a0, g[U_MIN]), g[U_MAX])
        rd = min(max(a1 / eps, -g[R_MAX]), g[R_MAX])
        w0, w1 = ud - u, rd - r  # z2
        speed = math.sqrt(u * u + v * v + r * r)
        sigma = l[i, 0] + l[i, 1] * speed + l[i, 2] * speed ** 2
        tau_u = z0 + g[K3U] * math.tanh(w0) + g[K4U] * _sig(w0, beta - 1) + sigma * w0
        tau_r = eps * z1 + g[K3R] * math.tanh(w1) + g[K4R] * _sig(w1, beta - 1) + sigma * w1
        nz2 = math.sqrt(w0 * w0 + w1 * w1)
        if have:
            for k, gamma in enumerate((g[GAMMA0], g[GAMMA1], g[GAMMA2])):
                dl = gamma * nz2 ** (2 - beta) - g[KAPPA1] * l[i, k] - g[KAPPA2] * l[i, k] ** beta
                l[i, k] = max(l[i, k] + dl * dt, 0.0)
        out = signals[i]
        out[0], out[1], out[2], out[3], out[4], out[5] = z0, z1, w0, w1, ud, rd
        out[6], out[7], out[8], out[9], out[10], out[11] = l[i, 0], l[i, 1], l[i, 2], sigma, tau_u, tau_r
        if not have:
            for k in range(12):
                out[k] = np.nan
        command[i, 0] = tau_u if have else 0.0
        command[i, 1] = tau_r if have else 0.0


class AdaptiveFixedTimeUSVBatch(BatchController):
    """Seed 000: adaptive fixed-time backstepping on the hand positions of a group of USVs
    (force_x, torque_z per row), row i for vehicle ``ids[i]``: eqs. 16, 20, 30 and the update
    law on the hand position, in one compiled row loop (:func:`aft_rows`)."""

    outputs = ("force_x", "torque_z")
    param_types = {"leader": str | None, "d": Number | None, "beta_i_deg": Number | None}
    bounds = {"beta": (1.0, 2.0), "gamma": (0.0, None), "kappa1": (0.0, None), "kappa2": (0.0, None),
              "K1": (0.0, None), "K2": (0.0, None), "K3": (0.0, None), "K4": (0.0, None),
              "epsilon": (1e-6, None), "r_max": (0.0, None), "d": (0.0, None)}
    defaults = {
        # the paper's values (Table 2)
        "beta": 1.5, "gamma": [0.1, 0.1, 0.1], "kappa1": 0.01, "kappa2": 0.01,
        "l_init": [0.0, 0.0, 0.0],
        # lost in extraction: OWN choices for the 50 kg USV
        "K1": [1.0, 1.0],  # m/s: catch-up speed ~ K1 + K2 |z1|^(beta-1) closes ~10 m in 10-20 s,
        "K2": [0.2, 0.2],  # m^(1 - beta)/s  the formation time the paper reports
        "K3": [60.0, 15.0],  # N, N m
        "K4": [250.0, 40.0],  # N (m/s)^(1 - beta), N m (rad/s)^(1 - beta)
        "epsilon": 3.0,  # m, hand-position lookahead
        "u_max": 3.0, "u_min": -0.5, "r_max": 0.6,  # limits on the virtual velocities
        "compensate_sway": True,
        # optional: compute the virtual leader here (eq. 16) from the leader's message
        "leader": None, "d": None, "beta_i_deg": None,
    }

    @classmethod
    def validate_params(cls, p: dict) -> dict:
        given = [k for k in ("leader", "d", "beta_i_deg") if p[k] is not None]
        if given and len(given) < 3:
            missing = next(k for k in ("leader", "d", "beta_i_deg") if p[k] is None)
            raise ParameterError(missing, "computing the virtual leader on board needs all of "
                                 "leader, d and beta_i_deg")
        return p

    def reset(self) -> None:
        self.l = np.array(self.p["l_init"], float).reshape(len(self.ids), 3).copy()
        self.on_board = np.array([c["leader"] is not None and c["d"] is not None for c in self.params])
        p = self.p
        rows = {"beta": p["beta"], "epsilon": p["epsilon"], "kappa1": p["kappa1"],
                "kappa2": p["kappa2"], "u_min": p["u_min"], "u_max": p["u_max"], "r_max": p["r_max"],
                "compensate_sway": [float(bool(c["compensate_sway"])) for c in self.params],
                "d": [float(c["d"] or 0.0) for c in self.params],
                "beta_i": [np.deg2rad(c["beta_i_deg"] or 0.0) for c in self.params]}
        for name in ("K1", "K2", "K3", "K4"):
            k = np.asarray(p[name], float).reshape(len(self.ids), 2)
            rows[f"{name}_u"], rows[f"{name}_r"] = k[:, 0], k[:, 1]
        gamma = np.asarray(p["gamma"], float).reshape(len(self.ids), 3)
        for j in range(3):
            rows[f"gamma_{j}"] = gamma[:, j]
        self.gains = np.ascontiguousarray(
            np.column_stack([np.broadcast_to(np.asarray(rows[k], float), len(self.ids)) for k in GAINS]))

    def _messages(self, obs: ObservationBatch, inbox):
        """The leader's newest message per on-board row: heard (N,), position, velocity (N, 3),
        heading (N,) and age at the observation (N, s)."""
        n = len(self.ids)
        heard, m_pos, m_vel = np.zeros(n, np.uint8), np.zeros((n, 3)), np.zeros((n, 3))
        m_heading, age = np.zeros(n), np.zeros(n)
        for i in np.flatnonzero(self.on_board):  # the few vehicles that place their own slot
            msg = inbox[i].get(self.params[i]["leader"])
            if msg is not None:
                heard[i], m_pos[i], m_vel[i] = 1, msg.position, msg.velocity
                m_heading[i], age[i] = msg.heading, obs.measured[i] - msg.t_sent
        return heard, m_pos, m_vel, m_heading, age

    def step(self, t, obs: ObservationBatch, inbox, targets: TargetBatch) -> dict:
        n = len(self.ids)
        signals, command = np.empty((n, len(SIGNALS))), np.empty((n, 2))
        aft_rows(self.dt, self.on_board, self.gains, obs.position, obs.rpy, obs.vel_body,
                 obs.omega_body, targets.valid, targets.position, targets.velocity,
                 *self._messages(obs, inbox), self.l, signals, command)
        self.signals = dict(zip(SIGNALS, signals.T))
        return {"force_x": command[:, 0], "torque_z": command[:, 1]}


@register("adaptive_fixed_time")
class AdaptiveFixedTimeUSV(RowView):
    """Seed 000's law for one USV (:class:`AdaptiveFixedTimeUSVBatch`)."""

    batched = AdaptiveFixedTimeUSVBatch
