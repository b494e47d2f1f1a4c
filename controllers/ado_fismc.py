"""Seed 001: distributed time-varying formation observer + ADO-FISMC (and the conventional SMC
it is compared with) for a fully actuated planar vessel (docs/seed001.md).

Per control tick of follower i (world ENU x, y, psi; body FLU u, v, r):

1. The formation observer (eq. 12, :mod:`controllers.formation_observer`) is advanced over the
   tick from the estimates xi_j = kappa_hat_j - z_j its neighbours sent (message payload
   ``formation_estimate``) and, if it hears the leader (``leader_gain`` b_i0 > 0), from the
   leader's state (its target). Its estimate kappa_hat_i is the pose to track, kappa_d.
2. The integral sliding surface (eq. 25) on the pose error e = kappa_d - kappa:
   S = e_dot + 2 chi e + chi^2 int e. Setting dS/dt = -k(S) sw(S) gives the commanded pose
   acceleration kappa_dd = kappa_d_dd + 2 chi e_dot + chi^2 e + k(S) sw(S) and, through
   kappa_dd = J nu_dot + J_dot nu (eq. 1),

       pi = M (J^T (kappa_dd - J_dot nu)) + C(nu) nu + D(nu) nu - pi_w_hat         (eq. 27, 29)

   with the controller's own model M, C, D (``model``: named coefficients, CyberShip II by
   default) and the disturbance estimate pi_w_hat of the ADO (eqs. 21-24).
3. Switching gain k(S): ``fuzzy`` (FISMC: k = k_max F(S / surface_scale), the 7-set Gaussian
   system of eqs. 32-34, :func:`controllers.ado_kernels.fuzzy_gain`) or ``fixed`` (k = k_max);
   sw = tanh (the paper's eq. 28) or sign (the conventional SMC).
4. What the thrusters gave: the ADO compares the motion with the force the vessel's allocation
   reports it achieved of the last command (``obs.achieved``; else the command), through the
   thrusters' lag (``actuator_time_constant``); ``tau_max`` clips the command; while either cuts
   it short the surface's integral holds (anti-windup; the paper assumes unbounded forces).

Commands: body-frame force_x, force_y (N) and torque_z (N m) for a fully actuated vessel.

One implementation: :class:`AdoFismcBatch` gathers a group's observations and what each
follower heard into arrays and calls the compiled row loop of :mod:`controllers.ado_kernels`
(the native tick calls the same); :class:`AdoFismc` and :class:`ConventionalSmc` are its row
views.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from swarm_sim.api import BatchController, Number, ParameterError, RowView, register
from swarm_sim.controllers import ado_kernels as K
from swarm_sim.controllers.ado_kernels import SIGNALS
from swarm_sim.controllers.sliding_mode import MODEL_DEFAULTS, PlanarModel
from swarm_sim.expressions import Expression, ExpressionError

Scalar = Number | str  # a number or an expression of t (s)
PAYLOAD_KEY = "formation_estimate"


class AdoFismcBatch(BatchController):
    """Seed 001's followers: formation observer + ADO-FISMC for a group of vessels (force_x,
    force_y, torque_z per row), row i for vehicle ``ids[i]``."""

    outputs = ("force_x", "force_y", "torque_z")
    param_types = {"offset": tuple[Scalar, Scalar, Scalar], "model": dict[str, Number],
                   "observer_init": tuple[Number, Number, Number] | None,
                   "tau_max": tuple[Number, Number, Number] | None,
                   "gain_schedule": Literal["fuzzy", "fixed"], "switching": Literal["tanh", "sign"]}
    bounds = {"s0": (1.0, None), "leader_gain": (0.0, None), "neighbour_gain": (0.0, None),
              "chi": (1e-6, None), "k_max": (0.0, None), "surface_scale": (1e-9, None),
              "fuzzy_sigma": (1e-3, None), "ado_gamma": (0.0, None), "ado_lambda": (0.0, None),
              "max_substep": (1e-5, None), "tau_max": (0.0, None),
              "actuator_time_constant": (0.0, None)}
    defaults = {
        # the virtual leader and the formation (eq. 12); A: the paper's leader (a unit circle)
        "A": [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
        "offset": [0.0, 0.0, 0.0],  # z_i(t): m, m, rad; numbers or expressions of t
        "observer_init": None,  # kappa_hat_i(0); None: the vehicle's pose at its first tick
        "s0": 1.0,
        "leader_gain": 0.0,  # b_i0: > 0 if this follower hears the leader (its target)
        "neighbour_gain": 1.0,  # b_ij of every neighbour heard
        "max_substep": 0.01,  # s, the longest RK4 sub-step of the observer (shorter while stiff)
        # the integral sliding surface and the switching term (OWN values: the paper's are lost)
        "chi": [1.0, 1.0, 1.0],  # 1/s
        "k_max": [0.5, 0.5, 0.5],  # m/s^2, m/s^2, rad/s^2
        "gain_schedule": "fuzzy",
        "switching": "tanh",
        "surface_scale": [1.0, 1.0, 1.0],  # m/s, m/s, rad/s: S / scale is the fuzzy input
        "fuzzy_sigma": 0.5,
        # the adaptive disturbance observer
        "disturbance_observer": True,
        "ado_gamma": [100.0, 100.0, 100.0],  # 1/s^2
        "ado_lambda": [14.0, 14.0, 14.0],  # 1/s
        # the model the controller believes (named coefficients; missing: CyberShip II's)
        "model": {},
        # what the thrusters can give (N, N, N m): the command is clipped to it, the ADO sees the
        # clipped command and the surface's integral holds while clipped (anti-windup); None: no
        # limit
        "tau_max": None,
        # the thrusters' first-order lag (s): the ADO compares the motion with the force the
        # thrusters give, the command through this lag, not with the command itself
        "actuator_time_constant": 0.0,
    }

    @classmethod
    def validate_params(cls, p: dict) -> dict:
        unknown = sorted(set(p["model"]) - set(MODEL_DEFAULTS))
        if unknown:
            raise ParameterError(f"model.{unknown[0]}", "not a coefficient of the planar model; "
                                 f"known: {', '.join(MODEL_DEFAULTS)}")
        for k, c in enumerate(p["offset"]):
            try:
                e = Expression(c)
            except ExpressionError as exc:
                raise ParameterError(f"offset.{k}", str(exc)) from None
            if e.program() is None:
                raise ParameterError(f"offset.{k}", f"{c!r}: the law's compiled observer evaluates "
                                     "arithmetic of t and the functions only (no comparisons or "
                                     "conditions)")
        A = np.asarray(p["A"], float)
        if A.shape != (3, 3):
            raise ParameterError("A", f"expected a 3x3 matrix, got shape {A.shape}")
        return p

    def reset(self) -> None:
        n, rows = len(self.ids), self.params
        coefficients = [{**MODEL_DEFAULTS, **c["model"]} for c in rows]
        self.model = PlanarModel({k: np.array([c[k] for c in coefficients]) for k in MODEL_DEFAULTS})
        self.coefficients = np.array([[c[k] for k in K.MODEL] for c in coefficients], float)
        self.M, self.M_inv = np.ascontiguousarray(self.model.M), np.ascontiguousarray(self.model.M_inv)
        self.A = np.array([c["A"] for c in rows], float).reshape(n, 3, 3)
        self.gains = np.array([_gains(c) for c in rows], float)
        self.z = [[Expression(x) for x in c["offset"]] for c in rows]
        self.ops, self.args, self.lens, self.constant = _programs(self.z)
        # the states of each row (the law's arrays: a native tick changes them in place)
        self.started = np.zeros(n, np.uint8)  # whether its observer has started
        self.kappa_hat, self.s = np.zeros((n, 3)), np.ones((n, 1))  # the observer's (eq. 12)
        self.sigma, self.estimate = np.zeros((n, 3)), np.zeros((n, 3))  # the ADO's (eqs. 21-24)
        self.integral = np.zeros((n, 3))  # the surface's integral of e (eq. 25)
        self.kd_prev, self.has_prev = np.zeros((n, 3)), np.zeros(n, np.uint8)  # d kappa_hat/dt
        self.pi = np.zeros((n, 3))  # the last command (N, N, N m)
        self.pi_applied = np.zeros((n, 3))  # the command through the thrusters' lag
        self.saturated = np.zeros(n, np.uint8)
        self.memo_tau, self.memo_phi = np.zeros((n, K.MEMO)), np.zeros((n, K.MEMO, 3, 3))
        self.memo_n = np.zeros((n, 1), np.int64)  # each row's exponentials made (a memo only)

    def offset(self, i: int, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Row i's z_i(t) and dz_i/dt (central difference of the expressions over
        ``ado_kernels.H``; 0 for a number)."""
        z, zdot = np.empty(3), np.empty(3)
        K.offset_at(self.ops[i], self.args[i], self.lens[i], self.constant[i], float(t), z, zdot)
        return z, zdot

    def broadcast(self, t: float) -> list[dict]:
        """xi_i = kappa_hat_i - z_i(t): each follower's estimate of the leader's state."""
        return [{PAYLOAD_KEY: self.kappa_hat[i] - self.offset(i, t)[0]} if self.started[i] else {}
                for i in range(len(self.ids))]

    def _heard(self, inbox):
        """Per row the estimates its neighbours sent: counts (N,), gains (N, W), estimates
        (N, W, 3) and send times (N, W), in the order first heard."""
        n = len(self.ids)
        lists = [[(np.asarray(m.payload[PAYLOAD_KEY], float), m.t_sent)
                  for m in inbox[i].values() if PAYLOAD_KEY in m.payload] for i in range(n)]
        W = max([1] + [len(h) for h in lists])
        count, b = np.zeros(n, np.int64), np.zeros((n, W))
        xi, ts = np.zeros((n, W, 3)), np.zeros((n, W))
        for i, heard in enumerate(lists):
            count[i] = len(heard)
            b[i, :len(heard)] = self.gains[i, K.G_NEIGHBOUR]
            for j, (x, t_sent) in enumerate(heard):
                xi[i, j], ts[i, j] = x, t_sent
        return count, b, xi, ts

    def step(self, t, obs, inbox, targets) -> dict:
        n = len(self.ids)
        achieved = np.full((n, 3), np.nan)
        for c, key in enumerate(self.outputs):
            if obs.achieved is not None and key in obs.achieved:
                achieved[:, c] = obs.achieved[key]
        count, b, xi, ts = self._heard(inbox)
        leader_on = (targets.valid & ~np.isnan(targets.heading)).astype(np.uint8)
        leader_k = np.column_stack([targets.position[:, 0], targets.position[:, 1],
                                    np.nan_to_num(targets.heading)])
        out, sig = np.empty((n, 3)), np.empty((n, len(SIGNALS)))
        stiff = K.ado_fismc_rows(
            self.dt, float(t), np.ascontiguousarray(obs.position), np.ascontiguousarray(obs.heading),
            np.ascontiguousarray(obs.vel_body), np.ascontiguousarray(obs.omega_body), achieved,
            count, b, xi, ts, leader_on, leader_k, self.ops, self.args, self.lens, self.constant,
            self.A, self.gains, self.coefficients, self.M, self.M_inv, self.started, self.kappa_hat,
            self.s, self.sigma, self.estimate, self.integral, self.kd_prev, self.has_prev, self.pi,
            self.pi_applied, self.saturated, self.memo_tau, self.memo_phi, self.memo_n, out, sig)
        if stiff >= 0:
            raise RuntimeError(f"formation observer of {self.ids[stiff]}: more than "
                               f"{K.MAX_SUBSTEPS} sub-steps in one {self.dt} s tick")
        self.signals = dict(zip(SIGNALS, sig.T))
        return {"force_x": out[:, 0], "force_y": out[:, 1], "torque_z": out[:, 2]}


def _gains(c: dict) -> list[float]:
    """A row's parameters in the order of ``ado_kernels.GAINS``."""
    limit = c["tau_max"] if c["tau_max"] is not None else [np.inf] * 3
    init = c["observer_init"] if c["observer_init"] is not None else [np.nan] * 3
    return [c["s0"], c["max_substep"], *c["chi"], *c["k_max"], *c["surface_scale"],
            c["fuzzy_sigma"], c["gain_schedule"] == "fuzzy", c["switching"] == "tanh",
            bool(c["disturbance_observer"]), *limit, c["actuator_time_constant"], *c["ado_gamma"],
            *c["ado_lambda"], c["leader_gain"], c["neighbour_gain"], *init]


def _programs(z: list[list[Expression]]):
    """The rows' offset expressions as programs: ops, args (N, 3, L), lengths (N, 3) and
    whether each is a number (N, 3)."""
    progs = [[e.program() for e in row] for row in z]
    L = max(len(p[0]) for row in progs for p in row)
    n = len(z)
    ops, args = np.zeros((n, 3, L), np.int64), np.zeros((n, 3, L))
    lens, constant = np.zeros((n, 3), np.int64), np.zeros((n, 3), np.uint8)
    for i, row in enumerate(progs):
        for c, (o, a) in enumerate(row):
            ops[i, c, :len(o)], args[i, c, :len(a)], lens[i, c] = o, a, len(o)
            constant[i, c] = z[i][c].constant
    return ops, args, lens, constant


class ConventionalSmcBatch(AdoFismcBatch):
    """The comparison of seed 001: the same surface and equivalent control, a fixed switching
    gain with sign(S), no disturbance observer."""

    defaults = {**AdoFismcBatch.defaults, "gain_schedule": "fixed", "switching": "sign",
                "disturbance_observer": False}


@register("ado_fismc")
class AdoFismc(RowView):
    """Seed 001's follower: formation observer + ADO-FISMC (:class:`AdoFismcBatch`)."""

    batched = AdoFismcBatch


@register("conventional_smc")
class ConventionalSmc(RowView):
    """Seed 001's comparison: conventional SMC (:class:`ConventionalSmcBatch`)."""

    batched = ConventionalSmcBatch
