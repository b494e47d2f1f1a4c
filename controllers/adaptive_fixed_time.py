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

import numpy as np

from swarm_sim.api import (
    BatchController,
    Number,
    ObservationBatch,
    ParameterError,
    RowView,
    TargetBatch,
    register,
)


def sig(x: np.ndarray, power: float) -> np.ndarray:
    """|x|^power sgn(x), elementwise."""
    return np.abs(x) ** power * np.sign(x)


def virtual_leader(leader_pos, leader_heading, d: float, beta_i: float) -> np.ndarray:
    """eta_id = eta_l - J1(psi_l) rho_i (eq. 16) in ENU, rho_i = [d sin b, d cos b] (NED, x fwd,
    y right) = [d sin b, -d cos b] in the leader's FLU heading frame."""
    c, s = np.cos(leader_heading), np.sin(leader_heading)
    rho = np.array([d * np.sin(beta_i), -d * np.cos(beta_i)])
    offset = np.array([c * rho[0] - s * rho[1], s * rho[0] + c * rho[1]])
    return np.asarray(leader_pos, float)[:2] - offset


class AdaptiveFixedTimeUSVBatch(BatchController):
    """Seed 000: adaptive fixed-time backstepping on the hand positions of a group of USVs
    (force_x, torque_z per row), row i for vehicle ``ids[i]``: eqs. 16, 20, 30 and the update
    law on the hand position, in arrays."""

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
        self.l = np.array(self.p["l_init"], float).reshape(len(self.ids), 3)
        self.on_board = np.array([c["leader"] is not None and c["d"] is not None for c in self.params])
        self.sway = np.array([bool(c["compensate_sway"]) for c in self.params])

    def _desired(self, obs: ObservationBatch, inbox, targets: TargetBatch):
        """Virtual leader position and velocity per row (N, 2 each; m, m/s) and which rows have
        one: from the leader's message (eq. 16, on board) or the target."""
        eta, v_d = targets.position[:, :2].copy(), targets.velocity[:, :2].copy()
        have = targets.valid.copy()
        for i in np.flatnonzero(self.on_board):  # the few vehicles that place their own slot
            c = self.params[i]
            msg = inbox[i].get(c["leader"])
            have[i] = msg is not None
            if msg is None:
                continue
            pos = msg.position + msg.velocity * (obs.measured[i] - msg.t_sent)
            heading = msg.heading
            if np.linalg.norm(msg.velocity[:2]) > 0.3:
                heading = float(np.arctan2(msg.velocity[1], msg.velocity[0]))
            eta[i] = virtual_leader(pos, heading, c["d"], np.deg2rad(c["beta_i_deg"]))
            v_d[i] = msg.velocity[:2]
        return eta, v_d, have

    def step(self, t, obs: ObservationBatch, inbox, targets: TargetBatch) -> dict:
        p = self.p
        eta_d, v_d, have = self._desired(obs, inbox, targets)
        beta, eps = p["beta"][:, None], p["epsilon"]
        psi = obs.heading
        c, s = np.cos(psi), np.sin(psi)
        speed_d = np.sqrt(v_d[:, 0] ** 2 + v_d[:, 1] ** 2)
        chi = np.where(speed_d > 0.05, np.arctan2(v_d[:, 1], v_d[:, 0]), psi)
        p_hd = eta_d + eps[:, None] * np.column_stack([np.cos(chi), np.sin(chi)])
        p_h = obs.position[:, :2] + eps[:, None] * np.column_stack([c, s])
        d = p_hd - p_h
        z1 = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])  # R^T d
        ff = np.column_stack([c * v_d[:, 0] + s * v_d[:, 1], -s * v_d[:, 0] + c * v_d[:, 1]])
        u, v, r = obs.vel_body[:, 0], obs.vel_body[:, 1], obs.omega_body[:, 2]
        a = p["K1"] * np.tanh(z1) + p["K2"] * sig(z1, beta - 1) + ff
        a[:, 1] = np.where(self.sway, a[:, 1] - v, a[:, 1])
        nu_d = np.column_stack([np.minimum(np.maximum(a[:, 0], p["u_min"]), p["u_max"]),
                                np.minimum(np.maximum(a[:, 1] / eps, -p["r_max"]), p["r_max"])])
        z2 = nu_d - np.column_stack([u, r])
        speed = np.sqrt(u * u + v * v + r * r)
        sigma = self.l[:, 0] + self.l[:, 1] * speed + self.l[:, 2] * speed**2
        P = np.column_stack([np.ones(len(eps)), eps])
        tau = P * z1 + p["K3"] * np.tanh(z2) + p["K4"] * sig(z2, beta - 1) + sigma[:, None] * z2
        nz2 = np.sqrt(z2[:, 0] ** 2 + z2[:, 1] ** 2)
        dl = (p["gamma"] * (nz2 ** (2 - p["beta"]))[:, None] - p["kappa1"][:, None] * self.l
              - p["kappa2"][:, None] * self.l ** beta)
        self.l = np.where(have[:, None], np.maximum(self.l + dl * self.dt, 0.0), self.l)
        nan = np.where(have, 0.0, np.nan)  # rows with nothing to follow report no signals
        self.signals = {"z1_x": z1[:, 0] + nan, "z1_y": z1[:, 1] + nan, "z2_u": z2[:, 0] + nan,
                        "z2_r": z2[:, 1] + nan, "u_d": nu_d[:, 0] + nan, "r_d": nu_d[:, 1] + nan,
                        "l0": self.l[:, 0] + nan, "l1": self.l[:, 1] + nan, "l2": self.l[:, 2] + nan,
                        "sigma": sigma + nan, "tau_u": tau[:, 0] + nan, "tau_r": tau[:, 1] + nan}
        return {"force_x": np.where(have, tau[:, 0], 0.0), "torque_z": np.where(have, tau[:, 1], 0.0)}


@register("adaptive_fixed_time")
class AdaptiveFixedTimeUSV(RowView):
    """Seed 000's law for one USV (:class:`AdaptiveFixedTimeUSVBatch`)."""

    batched = AdaptiveFixedTimeUSVBatch
