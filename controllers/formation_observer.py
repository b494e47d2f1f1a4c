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
The integration is compiled (:func:`controllers.ado_kernels.observer_advance`, what the law's
rows call); this class is one follower's observer on its own. Never MuJoCo.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.controllers import ado_kernels as K
from swarm_sim.expressions import Expression


class FormationObserver:
    """One follower's observer state (kappa_hat, s), integrated by eq. 12.

    A: (3, 3) leader matrix; kappa_hat0: initial estimate [x, y, psi]; s0: initial coupling gain
    (>= 1); max_substep: the longest RK4 sub-step (s); offset: z_i(t), three numbers or
    expressions of t (m, m, rad).
    """

    def __init__(self, A, kappa_hat0, s0: float = 1.0, max_substep: float = 0.01,
                 offset=(0.0, 0.0, 0.0)):
        if s0 < 1.0:
            raise ValueError(f"the coupling gain starts at s_i(0) >= 1, got {s0}")
        from swarm_sim.controllers.ado_fismc import _programs

        self.A = np.asarray(A, float).reshape(3, 3)
        self._kappa_hat = np.asarray(kappa_hat0, float).copy()
        self._s = np.array([float(s0)])
        self.max_substep = float(max_substep)
        self.z = [Expression(x) for x in offset]
        ops, args, lens, constant = _programs([self.z])
        self._program = ops[0], args[0], lens[0], constant[0]
        self._memo = np.zeros(K.MEMO), np.zeros((K.MEMO, 3, 3)), np.zeros(1, np.int64)

    @property
    def kappa_hat(self) -> np.ndarray:
        return self._kappa_hat.copy()

    @property
    def s(self) -> float:
        return float(self._s[0])

    def offset(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """z_i(t) and dz_i/dt (a central difference of the expressions)."""
        z, zdot = np.empty(3), np.empty(3)
        K.offset_at(*self._program, float(t), z, zdot)
        return z, zdot

    def advance(self, t: float, dt: float, neighbours, leader):
        """Integrate from t to t + dt (s). neighbours: [(b_ij, xi_j, t_sent)] (xi_j at t_sent);
        leader: (b_i0, kappa_0 at t) or None. Returns (delta at t, d kappa_hat/dt at t)."""
        n = len(neighbours)
        b, xi, ts = np.zeros(max(n, 1)), np.zeros((max(n, 1), 3)), np.zeros(max(n, 1))
        for j, (bj, x, t_sent) in enumerate(neighbours):
            b[j], xi[j], ts[j] = bj, x, t_sent
        b0, k0 = 0.0, np.zeros(3)
        if leader is not None:
            b0, k0 = float(leader[0]), np.asarray(leader[1], float)
        first = np.empty((2, 3))
        if K.observer_advance(self.A, self._kappa_hat, self._s, self.max_substep, float(t), float(dt),
                              *self._program, b, xi, ts, n, b0, k0, first, *self._memo,
                              K.observer_scratch(n)) < 0:
            raise RuntimeError(f"formation observer: more than {K.MAX_SUBSTEPS} sub-steps in "
                               f"one {dt} s tick (|delta| = {float(np.linalg.norm(first[0])):.3g})")
        return first[0].copy(), first[1].copy()
