"""Fully distributed time-varying formation observer (seed 001, eq. 12; docs/seed001.md).

Follower i estimates its own desired pose kappa_hat_i -> kappa_0 + z_i from what it hears:

    d kappa_hat_i/dt = A kappa_hat_i - s_i (1 + delta_i^T delta_i)^3 delta_i + phi_i
    d s_i/dt         = delta_i^T delta_i,                 s_i(0) >= 1
    phi_i            = -A z_i + dz_i/dt
    delta_i          = sum_j b_ij [(kappa_hat_i - z_i) - (kappa_hat_j - z_j)]
                       + b_i0 (kappa_hat_i - z_i - kappa_0)

kappa = [x, y, psi] (m, m, rad); A is the virtual leader's matrix (d kappa_0/dt = A kappa_0);
z_i(t) the follower's formation offset. Each follower sends xi_i = kappa_hat_i - z_i, its
estimate of the leader's state; a neighbour's message sent at t_s is carried to now by the
leader's own dynamics, xi_j(t) = expm(A (t - t_s)) xi_j(t_s) (exact once the estimates agree).
Between its ticks a follower integrates its own states with RK4 sub-steps short enough for the
coupling gain s_i (1 + delta^T delta)^3 (stiff while the estimates disagree), its neighbours'
estimates and the leader's state moved with expm(A tau) and z_i evaluated at each sub-step.
The heading entry of delta is wrapped to (-pi, pi] (a heading error of 2 pi is none).
Pure numpy and scipy; never MuJoCo.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm


def wrap_heading(delta: np.ndarray) -> np.ndarray:
    """delta with its third (heading) entry wrapped to (-pi, pi] (rad)."""
    out = np.array(delta, float)
    out[2] = math.pi - (math.pi - out[2]) % (2 * math.pi)
    return out


class FormationObserver:
    """One follower's observer state (kappa_hat, s) and its eq. 12 right-hand side.

    A: (3, 3) leader matrix; kappa_hat0: initial estimate [x, y, psi]; s0: initial coupling gain
    (>= 1); max_substep: the longest RK4 sub-step (s) used by :meth:`advance`.
    """

    MAX_SUBSTEPS = 100000

    def __init__(self, A, kappa_hat0, s0: float = 1.0, max_substep: float = 0.01):
        if s0 < 1.0:
            raise ValueError(f"the coupling gain starts at s_i(0) >= 1, got {s0}")
        self.A = np.asarray(A, float).reshape(3, 3)
        self.kappa_hat = np.asarray(kappa_hat0, float).copy()
        self.s = float(s0)
        self.max_substep = float(max_substep)
        self._expm: dict[float, np.ndarray] = {}

    def propagate(self, xi: np.ndarray, tau: float) -> np.ndarray:
        """A leader-state estimate carried tau s ahead by the leader's dynamics: expm(A tau) xi."""
        key = round(float(tau), 9)
        Phi = self._expm.get(key)
        if Phi is None:
            Phi = expm(self.A * key)
            if len(self._expm) < 64:
                self._expm[key] = Phi
        return Phi @ xi

    def delta(self, kappa_hat, z, neighbours, leader) -> np.ndarray:
        """delta_i (eq. 12) from own estimate and offset, neighbours [(b_ij, xi_j)] and leader
        (b_i0, kappa_0) or None."""
        own = kappa_hat - z
        d = np.zeros(3)
        for b, xi in neighbours:
            d += b * (own - xi)
        if leader is not None:
            b0, kappa0 = leader
            d += b0 * (own - kappa0)
        return wrap_heading(d)

    def rates(self, kappa_hat, s, z, zdot, neighbours, leader):
        """(d kappa_hat/dt, ds/dt, delta) of eq. 12."""
        d = self.delta(kappa_hat, z, neighbours, leader)
        dd = float(d @ d)
        phi = -self.A @ z + zdot
        return self.A @ kappa_hat - s * (1.0 + dd) ** 3 * d + phi, dd, d

    def advance(self, t: float, dt: float, offset, neighbours, leader):
        """Integrate from t to t + dt (s).

        offset(t) -> (z, dz/dt); neighbours: [(b_ij, xi_j, t_sent)] (xi_j at t_sent); leader:
        (b_i0, kappa_0 at t) or None. Returns (delta at t, d kappa_hat/dt at t).
        """
        weight = sum(b for b, _, _ in neighbours) + (leader[0] if leader is not None else 0.0)

        def at(tt):
            z, zdot = offset(tt)
            nb = [(b, self.propagate(xi, tt - ts)) for b, xi, ts in neighbours]
            ld = None if leader is None else (leader[0], self.propagate(leader[1], tt - t))
            return z, zdot, nb, ld

        first = None
        k, s = self.kappa_hat, self.s
        t0, t1 = t, t + dt
        a = at(t0)
        for _ in range(self.MAX_SUBSTEPS):
            k1, s1, d1 = self.rates(k, s, *a)
            if first is None:
                first = (d1, k1)
            # the coupling term is a gain s (1 + delta^T delta)^3 sum(b) on one's own estimate:
            # sub-steps short enough for RK4 on it (h gain <= 1), at most max_substep
            gain = s * (1.0 + float(d1 @ d1)) ** 3 * weight
            h = min(self.max_substep, 1.0 / gain if gain > 0 else self.max_substep, t1 - t0)
            mid, b = at(t0 + 0.5 * h), at(t0 + h)
            k2, s2, _ = self.rates(k + 0.5 * h * k1, s + 0.5 * h * s1, *mid)
            k3, s3, _ = self.rates(k + 0.5 * h * k2, s + 0.5 * h * s2, *mid)
            k4, s4, _ = self.rates(k + h * k3, s + h * s3, *b)
            k = k + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            s = s + h / 6 * (s1 + 2 * s2 + 2 * s3 + s4)
            t0, a = t0 + h, b
            if t0 >= t1 - 1e-12:
                break
        else:
            raise RuntimeError(f"formation observer: more than {self.MAX_SUBSTEPS} sub-steps in "
                               f"one {dt} s tick (|delta| = {float(np.linalg.norm(first[0])):.3g})")
        self.kappa_hat, self.s = k, s
        return first
