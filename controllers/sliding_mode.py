"""The parts of seed 001's dynamic controller (docs/seed001.md): the planar vessel model the
controller believes, the integral sliding surface, the fuzzy switching gain and the adaptive
disturbance observer. Pure numpy; frames: world ENU (x, y, psi), body FLU (u, v, r).

The 3-DOF model (Fossen 2021, eqs. 6.60 and 7.19; seed 001 eq. 2):

    M nu_dot + C(nu) nu + D(nu) nu = pi + pi_w

with M = [[m - X_udot, 0, 0], [0, m - Y_vdot, m x_g - Y_rdot], [0, m x_g - N_vdot, I_z - N_rdot]],
C = C_RB + C_A, and D(nu) the CyberShip II polynomial (d11 = -X_u - X_|u|u |u| - X_uuu u^2, ...).
Published coefficients are FRD-signed; the model is mirror-symmetric (every sway and yaw term is
odd in (v, r) together), so the same numbers hold in FLU.

The forces, the fuzzy gain and the observer's step are the compiled row functions of
:mod:`controllers.ado_kernels` (what the law runs); these classes are them on one vehicle's
3-vectors, for use and testing on their own.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.controllers import ado_kernels as K

# the model's named parameters (kg, kg m^2, m, and the CyberShip II damping names) with
# CyberShip II's values (Skjetne, Fossen and Kokotovic 2005)
MODEL_DEFAULTS = {
    "m": 23.8, "I_z": 1.76, "x_g": 0.046,
    "X_udot": -2.0, "Y_vdot": -10.0, "Y_rdot": 0.0, "N_vdot": 0.0, "N_rdot": -1.0,
    "X_u": -0.7225, "X_u|u|": -1.3274, "X_uuu": -5.8664,
    "Y_v": -0.8612, "Y_v|v|": -36.2823, "Y_|r|v": -0.805, "Y_r": 0.1079, "Y_|v|r": -0.845,
    "Y_|r|r": -3.45,
    "N_v": 0.1052, "N_v|v|": 5.0437, "N_|r|v": 0.13, "N_r": -1.9, "N_|v|r": 0.08, "N_|r|r": -0.75,
}


class PlanarModel:
    """M, C(nu) nu and D(nu) nu of the 3-DOF model from named coefficients (FRD names): numbers,
    or (N,) arrays for a group's rows (then M is (N, 3, 3))."""

    def __init__(self, c: dict):
        self.c = {k: np.asarray(c[k], float) if np.ndim(c[k]) else float(c[k])
                  for k in MODEL_DEFAULTS}
        c = self.c
        m, xg = c["m"], c["x_g"]
        zero = np.zeros_like(np.asarray(m, float))
        M = np.array([[m - c["X_udot"], zero, zero],
                      [zero, m - c["Y_vdot"], m * xg - c["Y_rdot"]],
                      [zero, m * xg - c["N_vdot"], c["I_z"] - c["N_rdot"]]], float)
        self.M = M if M.ndim == 2 else np.moveaxis(M, -1, 0)  # (3, 3) or (N, 3, 3)
        self.M_inv = np.linalg.inv(self.M)

    def forces(self, nu) -> np.ndarray:
        """C(nu) nu + D(nu) nu (N, N, N m) of one vehicle (a model of numbers): Fossen 2021,
        eqs. 6.99-6.100, and the CyberShip II damping (:func:`controllers.ado_kernels.coriolis_damping`)."""
        out = np.empty(3)
        nu = np.asarray(nu, float)
        K.coriolis_damping(np.array([self.c[k] for k in K.MODEL], float), nu[0], nu[1], nu[2], out)
        return out

    def acceleration(self, nu, pi, pi_w=None) -> np.ndarray:
        """nu_dot = M^-1 (pi + pi_w - C(nu) nu - D(nu) nu) of one vehicle."""
        f = np.asarray(pi, float) - self.forces(nu)
        if pi_w is not None:
            f = f + pi_w
        return self.M_inv @ f


class FuzzyGain:
    """A single-input fuzzy system (seed 001, eqs. 32-34): seven Gaussian sets NB..PB on the
    input domain [-2, 2] (centres -2, -4/3, ..., 2, width sigma), singleton outputs on [-1, 1], and
    the weighted average of the fired rules. The rule base maps |S| to the gain (NB -> PB,
    NM -> PM, NS -> PS, ZE -> ZE, PS -> PS, ...), so the output lies in [0, 1]: large far from the
    surface, near zero on it (:func:`controllers.ado_kernels.fuzzy_gain`)."""

    def __init__(self, sigma=0.5):
        self.sigma = float(sigma)

    def __call__(self, x) -> np.ndarray:
        """F(x) per entry of x."""
        x = np.atleast_1d(np.asarray(x, float))
        return np.array([K.fuzzy_gain(v, self.sigma) for v in x.ravel().tolist()]).reshape(x.shape)


class DisturbanceObserver:
    """Adaptive disturbance observer (seed 001, eqs. 21-24, as reconstructed in docs/seed001.md).

    sigma_dot  = M^-1 (pi - C(nu) nu - D(nu) nu + pi_w_hat) - lam tau0,   tau0 = sigma - nu
    pi_w_hat_dot = -gamma M alpha sgn(tau0),                              alpha = ||tau0||

    tau0 (m/s, rad/s) is the error of the model's velocity prediction; with an exact model
    tau0_dot = -lam tau0 - M^-1 (pi_w - pi_w_hat), so pi_w_hat is driven to the disturbance
    (per channel a second-order loop s^2 + lam s + gamma; lam is this reconstruction's damping,
    without which the printed law leaves that loop undamped). Integrated with forward Euler
    over each control period, the applied pi held (:func:`controllers.ado_kernels.ado_update`).
    One vehicle (a model of numbers).
    """

    def __init__(self, model: PlanarModel, gamma, lam, nu0):
        self.model = model
        self._c = np.array([model.c[k] for k in K.MODEL], float)
        self.gamma = np.asarray(gamma, float)
        self.lam = np.asarray(lam, float)
        self.sigma = np.asarray(nu0, float).copy()
        self.estimate = np.zeros_like(self.sigma)

    def update(self, nu, pi_applied, dt: float) -> np.ndarray:
        """One forward-Euler step; returns tau0."""
        nu = np.asarray(nu, float)
        tau0 = np.empty(3)
        K.ado_update(self._c, self.model.M, self.model.M_inv, self.gamma, self.lam, self.sigma,
                     self.estimate, nu[0], nu[1], nu[2], np.asarray(pi_applied, float), float(dt),
                     tau0, np.empty((5, 3)))
        return tau0
