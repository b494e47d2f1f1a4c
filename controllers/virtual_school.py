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

import numpy as np

from swarm_sim.api import BatchController, RowView, register
from swarm_sim.controllers import school_kernels as K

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
    and the pitch and yaw terms; each with a constant (bias) term. FRD, SI; ds, dr the fin angles
    (:func:`controllers.school_kernels.basis_into`)."""
    out = {"ul": np.empty(K.N_UL), "q": np.empty(K.N_Q), "r": np.empty(K.N_R)}
    K.basis_into(*(float(x) for x in (u, v, w, q, r, theta, ds, dr, theta_a, psi_a)),
                 out["ul"], out["q"], out["r"])
    return out


def bump(xi, h: float):
    """rho(xi) of eq. 19: 1 on [0, h), exp(-(xi - h)^2 / (xi - 1)^2) on [h, 1], 0 beyond."""
    xi = np.asarray(xi, float)
    return np.array([K.bump_at(x, float(h)) for x in xi.ravel()]).reshape(xi.shape)


def potential_slope(zeta, a: float, c_o: float, h: float):
    """df_p/dzeta = -c_o (a / zeta^2 - 1 / zeta) rho(zeta / a) (<= 0, eq. 18)."""
    zeta = np.asarray(zeta, float)
    return np.array([K.slope_at(z, float(a), float(c_o), float(h))
                     for z in zeta.ravel()]).reshape(zeta.shape)


def potential(zeta, a: float, c_o: float, h: float):
    """f_p(zeta, a) of eq. 18 by the trapezoidal rule on a log-spaced grid (the recorded
    ``potential_nearest``)."""
    tau, terms = np.empty(K.POTENTIAL_POINTS), np.empty(K.POTENTIAL_POINTS)
    return np.array([K.potential_at(z, float(a), float(c_o), float(h), tau, terms)
                     for z in np.atleast_1d(np.asarray(zeta, float))])


def spherical(u: float, v: float, w: float, theta: float, psi: float):
    """The velocity in spherical coordinates (eqs. 3-5, as corrected in Remark 2): speed u_l
    (m/s), the attack and sideslip-like angles theta_a = atan(w / u), psi_a = atan(v / sqrt(u^2 + w^2)),
    and the velocity's polar angle theta_l (positive climbs, NED) and azimuth psi_l (rad), for
    FRD body velocities and NED pitch / yaw with roll neglected (5-DOF). Needs u > 0."""
    return K.spherical_of(float(u), float(v), float(w), float(theta), float(psi))


class VirtualSchoolBatch(BatchController):
    """Propeller thrust, rudder and stern plane for a group of REMUS following their virtual
    leaders (the targets) with the obstacle potential over each row's ``obs.obstacles``
    (occupied grid cells), row i for vehicle ``ids[i]``: the backstepping and adaptation of
    eqs. 11-39, one compiled loop over the rows (:func:`controllers.school_kernels.school_rows`).
    Rows without a target hold (propeller stopped, fins centred) and keep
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

    def reset(self) -> None:
        n = len(self.ids)
        w0 = basis_weights()
        self.W0 = {k: self.p["W0_scale"][:, None] * w[None, :] for k, w in w0.items()}
        self.W = {k: w.copy() for k, w in self.W0.items()}
        self.prev = np.full((n, len(K.DIFFERENTIATED)), np.nan)  # the differentiated signals
        self.rate = np.zeros((n, len(K.DIFFERENTIATED)))  # their filtered rates (per s)
        self.fins = np.zeros((n, 2))
        self.gains = np.ascontiguousarray(np.column_stack([self.p[k] for k in K.GAINS]), float)
        self.model = np.array([PRESTERO[k] for k in K.MODEL])

    def step(self, t, obs, inbox, targets) -> dict:
        n = len(self.ids)
        out, signals = np.empty((n, 3)), np.empty((n, len(K.SIGNALS)))
        if obs.obstacles is None:
            cells = np.empty((n, 0, 3))
        else:
            cells = np.ascontiguousarray(obs.obstacles, float)
        K.school_rows(self.dt, self.gains, self.model, self.W["ul"], self.W["q"], self.W["r"],
                      self.W0["ul"], self.W0["q"], self.W0["r"], self.prev, self.rate, self.fins,
                      *(np.ascontiguousarray(x, float) for x in (
                          obs.position, obs.velocity, obs.rpy, obs.vel_body, obs.omega_body)),
                      np.ascontiguousarray(targets.valid, np.bool_),
                      np.ascontiguousarray(targets.position, float),
                      np.ascontiguousarray(targets.velocity, float), cells, out, signals)
        self.signals = dict(zip(K.SIGNALS, signals.T))
        return {"force_x": out[:, 0], "rudder": out[:, 2], "stern": out[:, 1]}


@register("remus_virtual_school")
class VirtualSchool(RowView):
    """Seed 002's law for one REMUS (:class:`VirtualSchoolBatch`)."""

    batched = VirtualSchoolBatch
