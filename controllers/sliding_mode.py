"""The parts of seed 001's dynamic controller (docs/seed001.md): the planar vessel model the
controller believes, the integral sliding surface, the fuzzy switching gain and the adaptive
disturbance observer. Pure numpy; frames: world ENU (x, y, psi), body FLU (u, v, r).

The 3-DOF model (Fossen 2021, eqs. 6.60 and 7.19; seed 001 eq. 2):

    M nu_dot + C(nu) nu + D(nu) nu = pi + pi_w

with M = [[m - X_udot, 0, 0], [0, m - Y_vdot, m x_g - Y_rdot], [0, m x_g - N_vdot, I_z - N_rdot]],
C = C_RB + C_A, and D(nu) the CyberShip II polynomial (d11 = -X_u - X_|u|u |u| - X_uuu u^2, ...).
Published coefficients are FRD-signed; the model is mirror-symmetric (every sway and yaw term is
odd in (v, r) together), so the same numbers hold in FLU.

Every part works on one vehicle's 3-vectors or on a group's rows (N, 3): a model's
coefficients may be (N,) arrays, one per row (then M is (N, 3, 3)).
"""

from __future__ import annotations

import math

import numpy as np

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


def _mv(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A x for one matrix (3, 3) and vector (3,), or row by row for (N, 3, 3) and (N, 3)."""
    return A @ x if A.ndim == 2 else np.einsum("nij,nj->ni", A, x)


class PlanarModel:
    """M, C(nu) nu and D(nu) nu of the 3-DOF model from named coefficients (FRD names): numbers,
    or (N,) arrays for a group's rows."""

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

    def coriolis(self, nu) -> np.ndarray:
        """C(nu) nu = C_RB(nu) nu + C_A(nu) nu (N, N, N m), Fossen 2021 eqs. 6.99 and 6.100."""
        c = self.c
        nu = np.asarray(nu, float)
        u, v, r = nu[..., 0], nu[..., 1], nu[..., 2]
        m, xg = c["m"], c["x_g"]
        a1 = -c["X_udot"] * u
        a2 = -c["Y_vdot"] * v - 0.5 * (c["Y_rdot"] + c["N_vdot"]) * r
        return np.stack([-m * (xg * r + v) * r - a2 * r,
                         m * u * r + a1 * r,
                         m * xg * u * r + a2 * u - a1 * v], axis=-1)

    def damping(self, nu) -> np.ndarray:
        """D(nu) nu (N, N, N m): the CyberShip II polynomial (Skjetne et al. 2004, eq. 8)."""
        c = self.c
        nu = np.asarray(nu, float)
        u, v, r = nu[..., 0], nu[..., 1], nu[..., 2]
        au, av, ar = np.abs(u), np.abs(v), np.abs(r)
        d11 = -c["X_u"] - c["X_u|u|"] * au - c["X_uuu"] * u * u
        d22 = -c["Y_v"] - c["Y_v|v|"] * av - c["Y_|r|v"] * ar
        d23 = -c["Y_r"] - c["Y_|v|r"] * av - c["Y_|r|r"] * ar
        d32 = -c["N_v"] - c["N_v|v|"] * av - c["N_|r|v"] * ar
        d33 = -c["N_r"] - c["N_|v|r"] * av - c["N_|r|r"] * ar
        return np.stack([d11 * u, d22 * v + d23 * r, d32 * v + d33 * r], axis=-1)

    def acceleration(self, nu, pi, pi_w=None) -> np.ndarray:
        """nu_dot = M^-1 (pi + pi_w - C(nu) nu - D(nu) nu)."""
        f = np.asarray(pi, float) - self.coriolis(nu) - self.damping(nu)
        if pi_w is not None:
            f = f + pi_w
        return _mv(self.M_inv, f)


class FuzzyGain:
    """A single-input fuzzy system (seed 001, eqs. 32-34): seven Gaussian sets NB..PB on the
    input domain [-2, 2] (centres -2, -4/3, ..., 2, width sigma), singleton outputs on [-1, 1], and
    the weighted average of the fired rules. The rule base maps |S| to the gain (NB -> PB,
    NM -> PM, NS -> PS, ZE -> ZE, PS -> PS, ...), so the output lies in [0, 1]: large far from the
    surface, near zero on it."""

    CENTRES = np.linspace(-2.0, 2.0, 7)
    RULES = np.abs(np.linspace(-1.0, 1.0, 7))  # output singleton of each input set

    def __init__(self, sigma=0.5):
        self.sigma = float(sigma) if np.ndim(sigma) == 0 else np.asarray(sigma, float)

    def __call__(self, x) -> np.ndarray:
        """F(x) per entry of x (a vector, or rows (N, 3) with sigma (N, 1, 1) per row)."""
        x = np.clip(np.atleast_1d(np.asarray(x, float)), -2.0, 2.0)
        mu = np.exp(-(((x[..., None] - self.CENTRES) / self.sigma) ** 2))
        return (mu @ self.RULES) / mu.sum(axis=-1)


class IntegralSlidingSurface:
    """S = e_dot + 2 chi e + chi^2 int e (seed 001, eq. 25: (d/dt + chi)^2 int e, Slotine and Li
    1991, eq. 7.3 with n = 2) on the pose error e = kappa_d - kappa (m, m, rad; world frame)."""

    def __init__(self, chi):
        self.chi = np.asarray(chi, float)
        self.integral = np.zeros(3)

    def value(self, e, e_dot) -> np.ndarray:
        return e_dot + 2 * self.chi * e + self.chi**2 * self.integral

    def advance(self, e, dt: float, where=None) -> None:
        """int e += e dt (only the rows ``where`` is True, if given: (N,) for rows (N, 3))."""
        new = self.integral + np.asarray(e, float) * dt
        self.integral = new if where is None else np.where(np.asarray(where)[..., None], new,
                                                           self.integral)


class DisturbanceObserver:
    """Adaptive disturbance observer (seed 001, eqs. 21-24, as reconstructed in docs/seed001.md).

    sigma_dot  = M^-1 (pi - C(nu) nu - D(nu) nu + pi_w_hat) - lam tau0,   tau0 = sigma - nu
    pi_w_hat_dot = -gamma M alpha sgn(tau0),                              alpha = ||tau0||

    tau0 (m/s, rad/s) is the error of the model's velocity prediction; with an exact model
    tau0_dot = -lam tau0 - M^-1 (pi_w - pi_w_hat), so pi_w_hat is driven to the disturbance
    (per channel a second-order loop s^2 + lam s + gamma; lam is this reconstruction's damping,
    without which the printed law leaves that loop undamped). Integrated with forward Euler
    over each control period, the applied pi held.
    """

    def __init__(self, model: PlanarModel, gamma, lam, nu0):
        self.model = model
        self.gamma = np.asarray(gamma, float)
        self.lam = np.asarray(lam, float)
        self.sigma = np.asarray(nu0, float).copy()
        self.estimate = np.zeros_like(self.sigma)

    def update(self, nu, pi_applied, dt: float, where=None) -> np.ndarray:
        """One forward-Euler step; returns tau0. For rows, only those ``where`` is True (if
        given) move."""
        nu = np.asarray(nu, float)
        tau0 = self.sigma - nu
        pred = self.model.acceleration(nu, pi_applied, self.estimate)
        alpha = np.linalg.norm(tau0, axis=-1, keepdims=True)
        sigma = self.sigma + dt * (pred - self.lam * tau0)
        estimate = self.estimate - dt * self.gamma * _mv(self.model.M, alpha * np.sign(tau0))
        if where is None:
            self.sigma, self.estimate = sigma, estimate
        else:
            moving = np.asarray(where)[..., None]
            self.sigma = np.where(moving, sigma, self.sigma)
            self.estimate = np.where(moving, estimate, self.estimate)
        return tau0


def rotation(psi) -> np.ndarray:
    """J(psi): body (u, v, r) -> world (x_dot, y_dot, psi_dot) (seed 001, eq. 1): (3, 3) for
    one heading (rad), (N, 3, 3) for (N,)."""
    if np.ndim(psi) == 0:
        c, s = math.cos(psi), math.sin(psi)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    c, s = np.cos(psi), np.sin(psi)
    J = np.zeros((len(c), 3, 3))
    J[:, 0, 0], J[:, 0, 1], J[:, 1, 0], J[:, 1, 1], J[:, 2, 2] = c, -s, s, c, 1.0
    return J
