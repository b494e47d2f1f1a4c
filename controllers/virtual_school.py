"""Seed 002: adaptive formation control of underactuated torpedo AUVs in a virtual school
(Li, Kang, Kim, Lee, Cho & Jin, J. Mar. Sci. Eng. 10 (2022) 1233).

Each AUV follows its own virtual leader p_d(t) in spherical coordinates: the distance
p_e = |p_d - p| -> c, and the velocity's polar/azimuth angles (theta_l, psi_l) -> the angles of
the line of sight to the target (theta_b, psi_b) (eqs. 11-14), by backstepping:

* step 1 (kinematics, eqs. 17, 23, 24): u_R = u_ld A_ld + k_p (p_e - c);
  alpha_q = g_theta^-1 (thetadot_b - f_theta + (Lambda_theta + k_theta theta_le) / gamma_theta),
  alpha_r = g_psi^-1 (psidot_b - f_psi + (Lambda_psi + k_psi psi_le) / gamma_psi);
* step 2 (dynamics, eqs. 29-31): tau_a = g_a^-1 (xdot_R - W_a^T phi_a + d_aM eta(.) + (k_a e_a + .) / gamma_a)
  for the speed u_l and the rates q, r, with the NN-basis estimates W_a adapted by eqs. 37-39
  (sigma-modification towards W_a0): W_a' = -Gamma_a^-1 (gamma_a e_a phi_a + k_Wa (W_a - W_a0));
* obstacles: the smooth potential f_p(zeta, a) = c_o int_zeta^a (a / tau^2 - 1 / tau) rho(tau / a) dtau
  with the bump rho (eqs. 18-19) summed over the occupied grid cells near the vehicle; its
  gradient B enters Lambda_theta, Lambda_psi and Lambda_ul (eqs. 21-26).

The printed paper lost several signs and the Lambda terms are garbled; this module re-derives
step 1 from the paper's Lyapunov function (halved), V1 = (p_e - c)^2 / 2 + gamma_theta theta_le^2 / 2
+ gamma_psi psi_le^2 / 2 + gamma_OB sum_k f_p(|p - p_k|, a), with the half-angle identities the
paper uses, so every cross term is cancelled exactly (docs/seed002.md lists each choice). The
paper works in NED / FRD with the 5-DOF kinematics (roll neglected); the observation is converted
at the boundary. The inputs are mapped onto the REMUS's real actuators: tau_u is thrust (N; the
vehicle turns it into propeller speed through its own propeller map), tau_q and tau_r are the
stern-plane and rudder angles (rad),
so g_q = M_u|u|ds u|u| / (I_yy - M_qdot) and g_r = N_u|u|dr u|u| / (I_zz - N_rdot) (Prestero 2001,
eq. 4.49), saturated at the fins' 15 degrees.

The basis vectors phi_a were not printed. Here they are the terms of Prestero's REMUS equations
(5-DOF, p = phi = 0), N = 20 / 7 / 5 for u_l / q / r (the paper's 25 / 11 / 7), and the "true"
weights W_a are Prestero's published coefficients divided by the diagonal masses; the estimates
start at W_a0 = 0.5 W_a as in the paper.
"""

from __future__ import annotations

import math

import numpy as np

from swarm_sim.api import BatchController, RowView, register
from swarm_sim.frames import ENU_TO_NED, wrap_angle, yaw_enu_to_ned

# Prestero (2001), App. B, REMUS 100, about the centre of buoyancy, FRD (SI). The controller's
# prior model: what a designer would write down from the published table.
PRESTERO = {
    "m": 30.48, "W": 299.0, "B": 306.0, "z_g": 0.0196, "I_yy": 3.45, "I_zz": 3.45,
    "X_udot": -0.93, "Y_vdot": -35.5, "Z_wdot": -35.5, "M_qdot": -4.88, "N_rdot": -4.88,
    "X_uu": -1.62, "X_wq": -35.5, "X_qq": -1.93, "X_vr": 35.5, "X_rr": -1.93,
    "Y_vv": -1310.0, "Y_rr": 0.632, "Y_uv": -28.6, "Y_ur": 5.22, "Y_uudr": 9.64,
    "Z_ww": -131.0, "Z_qq": -0.632, "Z_uw": -28.6, "Z_uq": -5.22, "Z_uuds": -9.64,
    "M_ww": 3.18, "M_qq": -188.0, "M_uw": 24.0, "M_uq": -2.0, "M_uuds": -6.15,
    "N_vv": -3.18, "N_rr": -94.0, "N_uv": -4.47, "N_ur": -2.0, "N_uudr": -6.15,
}


def basis_weights(c: dict = PRESTERO) -> dict[str, np.ndarray]:
    """The weights W_a of :func:`basis` that reproduce Prestero's model (the unknown 'true' W)."""
    m = c["m"]
    m11, m22, m33 = m - c["X_udot"], m - c["Y_vdot"], m - c["Z_wdot"]
    m55, m66 = c["I_yy"] - c["M_qdot"], c["I_zz"] - c["N_rdot"]
    wb = c["W"] - c["B"]
    Wu = np.array([c["X_uu"], c["X_wq"] - m, c["X_qq"], c["X_vr"] + m, c["X_rr"], -wb, 0.0]) / m11
    Wv = np.array([c["Y_vv"], c["Y_rr"], c["Y_uv"], c["Y_ur"] - m, c["Y_uudr"], 0.0]) / m22
    Ww = np.array([c["Z_ww"], c["Z_qq"], c["Z_uw"], c["Z_uq"] + m, wb, c["Z_uuds"], 0.0]) / m33
    Wq = np.array([c["M_ww"], c["M_qq"], c["M_uw"], c["M_uq"], -c["z_g"] * c["W"], 0.0, 0.0]) / m55
    Wr = np.array([c["N_vv"], c["N_rr"], c["N_uv"], c["N_ur"], 0.0]) / m66
    return {"ul": np.concatenate([Wu, Wv, Ww]), "q": Wq, "r": Wr}


def basis(u, v, w, q, r, theta, ds, dr, theta_a, psi_a) -> dict[str, np.ndarray]:
    """phi_ul (20), phi_q (7), phi_r (5): Prestero's surge, sway, heave terms projected on the
    velocity direction as in eq. 3 (f_ul = f_u cos th_a cos ps_a + f_v sin ps_a + f_w sin th_a cos ps_a),
    and the pitch and yaw terms; each with a constant (bias) term. FRD, SI; ds, dr the fin angles."""
    uu = u * abs(u)
    fu = np.array([uu, w * q, q * q, v * r, r * r, math.sin(theta), 1.0])
    fv = np.array([v * abs(v), r * abs(r), u * v, u * r, uu * dr, 1.0])
    fw = np.array([w * abs(w), q * abs(q), u * w, u * q, math.cos(theta), uu * ds, 1.0])
    ca, sa = math.cos(psi_a), math.sin(psi_a)
    ul = np.concatenate([fu * math.cos(theta_a) * ca, fv * sa, fw * math.sin(theta_a) * ca])
    fq = np.array([w * abs(w), q * abs(q), u * w, u * q, math.sin(theta), math.cos(theta), 1.0])
    fr = np.array([v * abs(v), r * abs(r), u * v, u * r, 1.0])
    return {"ul": ul, "q": fq, "r": fr}


def bump(xi, h: float):
    """rho(xi) of eq. 19: 1 on [0, h), exp(-(xi - h)^2 / (xi - 1)^2) on [h, 1], 0 beyond."""
    xi = np.asarray(xi, float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        mid = np.exp(-((xi - h) ** 2) / (xi - 1.0) ** 2)
    return np.where(xi < h, 1.0, np.where(xi <= 1.0, np.nan_to_num(mid), 0.0))


def potential_slope(zeta, a: float, c_o: float, h: float):
    """df_p/dzeta = -c_o (a / zeta^2 - 1 / zeta) rho(zeta / a) (<= 0, eq. 18)."""
    zeta = np.maximum(np.asarray(zeta, float), 1e-3)
    return -c_o * (a / zeta**2 - 1.0 / zeta) * bump(zeta / a, h)


def potential(zeta, a: float, c_o: float, h: float, n: int = 400):
    """f_p(zeta, a) of eq. 18 by the trapezoidal rule on a log-spaced grid (for the recording)."""
    zeta = np.atleast_1d(np.maximum(np.asarray(zeta, float), 1e-3))
    out = np.zeros_like(zeta)
    for k, z in enumerate(zeta):
        if z < a:
            tau = np.geomspace(z, a, n)
            out[k] = -np.trapezoid(potential_slope(tau, a, c_o, h), tau)
    return out


def spherical(u: float, v: float, w: float, theta: float, psi: float):
    """The velocity in spherical coordinates (eqs. 3-5, as corrected in Remark 2): speed u_l
    (m/s), the attack and sideslip-like angles theta_a = atan(w / u), psi_a = atan(v / sqrt(u^2 + w^2)),
    and the velocity's polar angle theta_l (positive climbs, NED) and azimuth psi_l (rad), for
    FRD body velocities and NED pitch / yaw with roll neglected (5-DOF). Needs u > 0."""
    ul = float(math.sqrt(u * u + v * v + w * w))
    th_a = math.atan(w / u)
    ps_a = math.atan(v / math.sqrt(u * u + w * w))
    th_l = math.asin(math.cos(ps_a) * math.sin(theta - th_a))
    ps_l = psi + math.atan(math.tan(ps_a) / math.cos(theta - th_a))
    return ul, th_a, ps_a, th_l, ps_l


def _sinc_half(x):
    """sin(x / 2) / (x / 2), 1 at 0."""
    return math.sin(x / 2) / (x / 2) if x != 0.0 else 1.0


def _eta(xi, eps: float, kappa: float = 0.2785):
    """eta(xi) = tanh(kappa xi / eps), |xi| - xi eta(xi) <= eps (Proposition 2, Remark 7)."""
    return math.tanh(kappa * xi / eps)


def basis_rows(u, v, w, q, r, theta, ds, dr, theta_a, psi_a) -> dict[str, np.ndarray]:
    """:func:`basis` for rows (each argument (N,)): phi_ul (N, 20), phi_q (N, 7), phi_r (N, 5)."""
    one = np.ones_like(u)
    uu = u * np.abs(u)
    fu = np.column_stack([uu, w * q, q * q, v * r, r * r, np.sin(theta), one])
    fv = np.column_stack([v * np.abs(v), r * np.abs(r), u * v, u * r, uu * dr, one])
    fw = np.column_stack([w * np.abs(w), q * np.abs(q), u * w, u * q, np.cos(theta), uu * ds, one])
    ca, sa = np.cos(psi_a), np.sin(psi_a)
    ul = np.concatenate([fu * (np.cos(theta_a) * ca)[:, None], fv * sa[:, None],
                         fw * (np.sin(theta_a) * ca)[:, None]], axis=1)
    fq = np.column_stack([w * np.abs(w), q * np.abs(q), u * w, u * q, np.sin(theta), np.cos(theta), one])
    fr = np.column_stack([v * np.abs(v), r * np.abs(r), u * v, u * r, one])
    return {"ul": ul, "q": fq, "r": fr}


class VirtualSchoolBatch(BatchController):
    """Propeller thrust, rudder and stern plane for a group of REMUS following their virtual
    leaders (the targets) with the obstacle potential over each row's ``obs.obstacles``
    (occupied grid cells), row i for vehicle ``ids[i]``: the backstepping and adaptation of
    eqs. 11-39 in arrays. Rows without a target hold (propeller stopped, fins centred) and keep
    their state."""

    outputs = ("force_x", "rudder", "stern")
    bounds = {"derivative_filter": (0.0, None), "u_min": (0.0, None), "u_max": (0.0, None),
              "fin_limit_deg": (0.0, 90.0), "max_thrust": (0.0, None), "min_fin_speed": (1e-3, None),
              "epsilon": (1e-9, None), "h": (0.0, 1.0), "a": (1e-9, None)}
    defaults = {
        # the paper's design parameters (Sec. 5)
        "c": 15.0, "k_p": 1.0, "k_u": 15.0, "k_theta": 15000.0, "k_psi": 6000.0, "k_q": 120.0,
        "k_r": 2000.0, "gamma_u": 14.0, "gamma_theta": 200.0, "gamma_psi": 200.0, "gamma_ob": 20.0,
        "gamma_q": 60.0, "gamma_r": 10.0, "Gamma_ul": 5.0, "Gamma_q": 1.0, "Gamma_r": 1.0,
        "k_Wu": 8.0, "k_Wq": 0.1, "k_Wr": 0.1, "W0_scale": 0.5,
        "c_o": 3.0, "a": 200.0, "h": 0.9,
        "d_uM": 1.5, "d_qM": 0.3, "d_rM": 0.3,  # disturbance bounds (the paper's amplitudes)
        # lost in the paper: own values
        "epsilon": 1.0,  # Proposition 2's epsilon for all three robust terms
        "derivative_filter": 0.2,  # s: first-order filter on numerically differentiated signals
        "u_min": 0.3, "u_max": 2.5,  # m/s: bounds on the speed command u_R (Assumption 1: u > 0)
        # the REMUS: fin limit and the thrust at 2500 rpm (1.5644e-4 N s^2 x 261.8^2 rad^2/s^2),
        # the ends of tau_q, tau_r and tau_u (the adaptation stops while an input sits on one)
        "fin_limit_deg": 15.0, "max_thrust": 10.72,
        "min_fin_speed": 0.5,  # m/s: g_q, g_r use at least this speed
    }
    _SIGNALS = ("th_a", "ps_a", "u_ld_A_ld", "alpha_q", "alpha_r")

    def reset(self) -> None:
        n = len(self.ids)
        w0 = basis_weights()
        self.W0 = {k: self.p["W0_scale"][:, None] * w[None, :] for k, w in w0.items()}
        self.W = {k: w.copy() for k, w in self.W0.items()}
        self._prev = {k: np.full(n, np.nan) for k in self._SIGNALS}
        self._rate = {k: np.zeros(n) for k in self._SIGNALS}
        self.fins = np.zeros((n, 2))

    def _ddt(self, name: str, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """VirtualSchool._ddt per row, updating only ``rows`` (those with a target)."""
        prev, rate = self._prev[name], self._rate[name]
        first = np.isnan(prev)
        k = self.dt / (self.p["derivative_filter"] + self.dt)
        new = np.where(first, 0.0, rate + k * ((x - prev) / self.dt - rate))
        self._rate[name] = np.where(rows, new, rate)
        self._prev[name] = np.where(rows, x, prev)
        return self._rate[name]

    def step(self, t, obs, inbox, targets) -> dict:
        p, go = self.p, targets.valid
        pos, vel = obs.position @ ENU_TO_NED.T, obs.velocity @ ENU_TO_NED.T
        u, v, w = obs.vel_body[:, 0], -obs.vel_body[:, 1], -obs.vel_body[:, 2]
        q, r = -obs.omega_body[:, 1], -obs.omega_body[:, 2]
        theta, psi = -obs.rpy[:, 1], yaw_enu_to_ned(obs.rpy[:, 2])
        pd, vd = targets.position @ ENU_TO_NED.T, targets.velocity @ ENU_TO_NED.T
        with np.errstate(all="ignore"):  # rows without a target compute on zeros, unused
            return self._step(p, go, pos, vel, u, v, w, q, r, theta, psi, pd, vd, obs)

    def _step(self, p, go, pos, vel, u, v, w, q, r, theta, psi, pd, vd, obs) -> dict:
        # -- spherical coordinates of the velocity (eqs. 3-6)
        uc = np.maximum(u, 1e-3)
        ul = np.sqrt(uc * uc + v * v + w * w)
        th_a = np.arctan(w / uc)
        ps_a = np.arctan(v / np.sqrt(uc * uc + w * w))
        th_l = np.arcsin(np.cos(ps_a) * np.sin(theta - th_a))
        ps_l = psi + np.arctan(np.tan(ps_a) / np.cos(theta - th_a))
        s = theta - th_a
        D = 1.0 - np.cos(ps_a) ** 2 * np.sin(s) ** 2
        th_a_dot, ps_a_dot = self._ddt("th_a", th_a, go), self._ddt("ps_a", ps_a, go)
        g_th = np.cos(ps_a) * np.cos(s) / np.sqrt(D)
        f_th = -(th_a_dot * np.cos(ps_a) * np.cos(s) + ps_a_dot * np.sin(ps_a) * np.sin(s)) / np.sqrt(D)
        g_ps = 1.0 / np.cos(theta)
        f_ps = (ps_a_dot * np.cos(s) + (q - th_a_dot) * np.sin(ps_a) * np.cos(ps_a) * np.sin(s)) / D
        # -- the line of sight to the virtual leader (eqs. 11-14)
        d, dd = pd - pos, vd - vel
        pe = np.maximum(np.sqrt((d * d).sum(1)), 1e-6)
        hor = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-6)
        th_b, ps_b = np.arctan2(-d[:, 2], hor), np.arctan2(d[:, 1], d[:, 0])
        hor_dot = (d[:, 0] * dd[:, 0] + d[:, 1] * dd[:, 1]) / hor
        th_b_dot = (-dd[:, 2] * hor + d[:, 2] * hor_dot) / (hor * hor + d[:, 2] ** 2)
        ps_b_dot = (d[:, 0] * dd[:, 1] - d[:, 1] * dd[:, 0]) / (hor * hor)
        uld = np.sqrt((vd * vd).sum(1))
        th_ld = np.where(uld > 1e-9, np.arcsin(np.clip(-vd[:, 2] / uld, -1.0, 1.0)), 0.0)
        ps_ld = np.arctan2(vd[:, 1], vd[:, 0])
        A_ld = np.cos(th_ld) * np.cos(th_b) * np.cos(ps_ld - ps_b) + np.sin(th_ld) * np.sin(th_b)
        th_le, ps_le = th_b - th_l, wrap_angle(ps_b - ps_l)
        # -- the obstacle potential's gradient (eq. 21), per row over its cells
        B, n_cells, f_nearest = self._obstacles(obs, pos, go)
        g_ob = p["gamma_ob"]
        # -- step 1 (eqs. 17, 23, 24)
        c_ = p["c"]
        u_R_free = uld * A_ld + p["k_p"] * (pe - c_)
        u_R = np.minimum(np.maximum(u_R_free, p["u_min"]), p["u_max"])
        e_l = np.column_stack([np.cos(th_l) * np.cos(ps_l), np.cos(th_l) * np.sin(ps_l), -np.sin(th_l)])
        th_m, ps_m = 0.5 * (th_l + th_b), ps_b - 0.5 * ps_le
        S_th = np.where(th_le != 0.0, np.sin(th_le / 2) / (th_le / 2), 1.0)
        S_ps = np.where(ps_le != 0.0, np.sin(ps_le / 2) / (ps_le / 2), 1.0)
        m_th = np.column_stack([np.sin(th_m) * np.cos(ps_b), np.sin(th_m) * np.sin(ps_b), np.cos(th_m)])
        m_ps = np.column_stack([np.sin(ps_m), -np.cos(ps_m), np.zeros_like(ps_m)])
        lam_th = ((pe - c_) * ul * S_th * np.sin(th_le / 2) + g_ob * u_R * S_th * (B * m_th).sum(1))
        lam_ps = ((pe - c_) * ul * np.cos(th_l) * np.cos(th_b) * S_ps * np.sin(ps_le / 2)
                  + g_ob * u_R * np.cos(th_l) * S_ps * (B * m_ps).sum(1))
        lam_ul = (pe - c_) - g_ob * (B * e_l).sum(1)
        e_b = np.column_stack([np.cos(th_b) * np.cos(ps_b), np.cos(th_b) * np.sin(ps_b), -np.sin(th_b)])
        lam_ob = g_ob * u_R * (B * e_b).sum(1)
        alpha_q = (th_b_dot - f_th + (lam_th + p["k_theta"] * th_le) / p["gamma_theta"]) / g_th
        alpha_r = (ps_b_dot - f_ps + (lam_ps + p["k_psi"] * ps_le) / p["gamma_psi"]) / g_ps
        u_le, e_q, e_r = u_R - ul, alpha_q - q, alpha_r - r
        # -- step 2 (eqs. 29-31)
        phi = basis_rows(u, v, w, q, r, theta, self.fins[:, 0], self.fins[:, 1], th_a, ps_a)
        c = PRESTERO
        g_u = np.cos(th_a) * np.cos(ps_a) / (c["m"] - c["X_udot"])
        uf = np.maximum(np.abs(u), p["min_fin_speed"])
        g_q = c["M_uuds"] * uf * uf / (c["I_yy"] - c["M_qdot"])
        g_r = c["N_uudr"] * uf * uf / (c["I_zz"] - c["N_rdot"])
        eps = p["epsilon"]
        pe_dot = (dd * d).sum(1) / pe
        free = (p["u_min"] < u_R_free) & (u_R_free < p["u_max"])
        ld = self._ddt("u_ld_A_ld", uld * A_ld, go & free)
        u_R_dot = np.where(free, ld + p["k_p"] * pe_dot, 0.0)
        Wphi = {k: (self.W[k] * phi[k]).sum(1) for k in phi}
        tau_u = (u_R_dot - Wphi["ul"] + p["d_uM"] * np.tanh(0.2785 * (p["gamma_u"] * u_le * p["d_uM"]) / eps)
                 + (p["k_u"] * u_le + lam_ul) / p["gamma_u"]) / g_u
        tau_q = (self._ddt("alpha_q", alpha_q, go) - Wphi["q"]
                 + p["d_qM"] * np.tanh(0.2785 * (p["gamma_q"] * e_q * p["d_qM"]) / eps)
                 + (p["k_q"] * e_q + p["gamma_theta"] * th_le * g_th) / p["gamma_q"]) / g_q
        tau_r = (self._ddt("alpha_r", alpha_r, go) - Wphi["r"]
                 + p["d_rM"] * np.tanh(0.2785 * (p["gamma_r"] * e_r * p["d_rM"]) / eps)
                 + (p["k_r"] * e_r + p["gamma_psi"] * ps_le * g_ps) / p["gamma_r"]) / g_r
        fin = np.radians(p["fin_limit_deg"])
        stern = np.where(go, np.minimum(np.maximum(tau_q, -fin), fin), 0.0)
        rudder = np.where(go, np.minimum(np.maximum(tau_r, -fin), fin), 0.0)
        self.fins = np.where(go[:, None], np.column_stack([stern, rudder]), self.fins)
        thrust = np.where(go, np.minimum(np.maximum(tau_u, 0.0), p["max_thrust"]), 0.0)
        saturated = {"ul": thrust != tau_u, "q": np.abs(tau_q) > fin, "r": np.abs(tau_r) > fin}
        # -- adaptation (eqs. 37-39), as the per-vehicle law
        for key, e, gam, Gam, kW in (("ul", u_le, p["gamma_u"], p["Gamma_ul"], p["k_Wu"]),
                                     ("q", e_q, p["gamma_q"], p["Gamma_q"], p["k_Wq"]),
                                     ("r", e_r, p["gamma_r"], p["Gamma_r"], p["k_Wr"])):
            learns = (u >= p["min_fin_speed"]) & ~saturated[key]
            learn = np.where(learns[:, None], (gam * e)[:, None] * phi[key], 0.0)
            pull = kW[:, None] * (self.W[key] - self.W0[key])
            new = self.W[key] - (self.dt / Gam)[:, None] * (learn + pull)
            self.W[key] = np.where(go[:, None], new, self.W[key])
        hold = np.where(go, np.nan, 1.0)  # "holding" where there is no target; the rest NaN there
        live = np.where(go, 0.0, np.nan)
        norms = {k: np.sqrt((self.W[k] * self.W[k]).sum(1)) for k in self.W}
        self.signals = {k: x + live for k, x in {
            "distance_error": pe - c_, "theta_le": th_le, "psi_le": ps_le, "u_le": u_le, "e_q": e_q,
            "e_r": e_r, "u_R": u_R, "alpha_q": alpha_q, "alpha_r": alpha_r,
            "W_ul_norm": norms["ul"], "W_q_norm": norms["q"], "W_r_norm": norms["r"],
            "repulsion": np.sqrt((B * B).sum(1)), "obstacle_cells": n_cells,
            "potential_nearest": f_nearest, "Lambda_ob": lam_ob, "tau_u": tau_u, "thrust": thrust,
            "stern": stern, "rudder": rudder}.items()}
        self.signals["holding"] = hold
        return {"force_x": thrust, "rudder": rudder, "stern": stern}

    def _obstacles(self, obs, pos, go):
        """B (N, 3), the cells within ``a`` (N,) and the potential of the nearest (N,), per row as
        the per-vehicle law (its own cells, in their order)."""
        p, n = self.p, len(self.ids)
        B, n_cells, f_nearest = np.zeros((n, 3)), np.zeros(n), np.zeros(n)
        if obs.obstacles is None:
            return B, n_cells, f_nearest
        for i in np.flatnonzero(go & (p["gamma_ob"] > 0)):
            cells = obs.obstacles[i]
            cells = cells[~np.isnan(cells[:, 0])] @ ENU_TO_NED.T
            if not len(cells):
                continue
            rel = pos[i] - cells
            dist = np.linalg.norm(rel, axis=1)
            near = dist < p["a"][i]
            n_cells[i] = int(near.sum())
            if n_cells[i]:
                a, c_o, h = p["a"][i], p["c_o"][i], p["h"][i]
                slope = potential_slope(dist[near], a, c_o, h)
                B[i] = (slope[:, None] * rel[near] / dist[near, None]).sum(axis=0)
                f_nearest[i] = float(potential(dist[near].min(), a, c_o, h)[0])
        return B, n_cells, f_nearest


@register("remus_virtual_school")
class VirtualSchool(RowView):
    """Seed 002's law for one REMUS (:class:`VirtualSchoolBatch`)."""

    batched = VirtualSchoolBatch
