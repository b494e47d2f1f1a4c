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
   system of eqs. 32-34, :class:`controllers.sliding_mode.FuzzyGain`) or ``fixed`` (k = k_max);
   sw = tanh (the paper's eq. 28) or sign (the conventional SMC).
4. What the thrusters gave: the ADO compares the motion with the force the vessel's allocation
   reports it achieved of the last command (``obs.achieved``; else the command), through the
   thrusters' lag (``actuator_time_constant``); ``tau_max`` clips the command; while either cuts
   it short the surface's integral holds (anti-windup; the paper assumes unbounded forces).

Commands: body-frame force_x, force_y (N) and torque_z (N m) for a fully actuated vessel.

One implementation: :class:`AdoFismcBatch` takes a group's rows, the ADO, the surface and the
control law as (N, 3) arrays and each follower's observer (its own RK4 sub-steps) row by row;
:class:`AdoFismc` and :class:`ConventionalSmc` are its row views.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from swarm_sim.api import BatchController, Number, ParameterError, RowView, register
from swarm_sim.controllers.formation_observer import FormationObserver
from swarm_sim.controllers.sliding_mode import (
    MODEL_DEFAULTS,
    DisturbanceObserver,
    FuzzyGain,
    IntegralSlidingSurface,
    PlanarModel,
    _mv,
    rotation,
)
from swarm_sim.expressions import Expression, ExpressionError

Scalar = Number | str  # a number or an expression of t (s)
PAYLOAD_KEY = "formation_estimate"
_H = 1e-4  # s: central difference for dz/dt
SIGNALS = ("s", "delta_norm", "e_x", "e_y", "e_psi", "S_x", "S_y", "S_psi", "k_x", "k_y", "k_psi",
           "pi_w_x", "pi_w_y", "pi_w_n", "tau0_norm", "saturated", "pi_given_x", "pi_given_y",
           "pi_given_n", "kappa_hat_x", "kappa_hat_y", "kappa_hat_psi")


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
                Expression(c)
            except ExpressionError as exc:
                raise ParameterError(f"offset.{k}", str(exc)) from None
        A = np.asarray(p["A"], float)
        if A.shape != (3, 3):
            raise ParameterError("A", f"expected a 3x3 matrix, got shape {A.shape}")
        return p

    def reset(self) -> None:
        n, rows = len(self.ids), self.params
        self.model = PlanarModel({k: np.array([{**MODEL_DEFAULTS, **c["model"]}[k] for c in rows])
                                  for k in MODEL_DEFAULTS})
        self.z = [[Expression(x) for x in c["offset"]] for c in rows]
        self._offsets: list[dict] = [{} for _ in rows]  # t -> (z, dz/dt) per row
        self.surface = IntegralSlidingSurface(np.array([c["chi"] for c in rows], float))
        self.fuzzy = FuzzyGain(np.array([c["fuzzy_sigma"] for c in rows], float)[:, None, None])
        self.k_max = np.array([c["k_max"] for c in rows], float)
        self.scale = np.array([c["surface_scale"] for c in rows], float)
        self.fuzzy_rows = np.array([c["gain_schedule"] == "fuzzy" for c in rows])
        self.tanh_rows = np.array([c["switching"] == "tanh" for c in rows])
        self.ado_rows = np.array([bool(c["disturbance_observer"]) for c in rows])
        self.limit = np.array([c["tau_max"] if c["tau_max"] is not None else [np.inf] * 3
                               for c in rows], float)
        self.lag = np.array([c["actuator_time_constant"] for c in rows], float)
        self.observers: list[FormationObserver | None] = [None] * n
        self.ado = DisturbanceObserver(self.model, np.array([c["ado_gamma"] for c in rows], float),
                                       np.array([c["ado_lambda"] for c in rows], float),
                                       np.zeros((n, 3)))
        self.kd_dot_prev, self.has_prev = np.zeros((n, 3)), np.zeros(n, bool)
        self.pi = np.zeros((n, 3))
        self.pi_applied = np.zeros((n, 3))  # the command through the thrusters' lag
        self.saturated = np.zeros(n, bool)

    def offset(self, i: int, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Row i's z_i(t) and dz_i/dt (central difference of the expressions; 0 for a
        number), kept for the few latest t (the broadcast and the observer's first stage ask
        at the same instant, a sub-step's end is the next one's start)."""
        cache = self._offsets[i]
        hit = cache.get(t)
        if hit is not None:
            return hit
        z = np.array([f(t) for f in self.z[i]])
        zdot = np.array([0.0 if f.constant else (f(t + _H) - f(t - _H)) / (2 * _H)
                         for f in self.z[i]])
        if len(cache) >= 8:
            cache.clear()
        cache[t] = (z, zdot)
        return z, zdot

    def broadcast(self, t: float) -> list[dict]:
        """xi_i = kappa_hat_i - z_i(t): each follower's estimate of the leader's state."""
        return [{} if o is None else {PAYLOAD_KEY: o.kappa_hat - self.offset(i, t)[0]}
                for i, o in enumerate(self.observers)]

    def _start(self, i: int, kappa, nu) -> None:
        c = self.params[i]
        init = kappa if c["observer_init"] is None else c["observer_init"]
        self.observers[i] = FormationObserver(c["A"], init, c["s0"], c["max_substep"])
        self.ado.sigma[i], self.ado.estimate[i] = nu, 0.0
        self.saturated[i] = False

    def _reported(self, obs) -> tuple[np.ndarray, np.ndarray]:
        """(rows that report what their thrusters achieved (N,), that force (N, 3), 0 for a
        keyword a reporting row lacks)."""
        n = len(self.ids)
        if obs.achieved is None:
            return np.zeros(n, bool), np.zeros((n, 3))
        got = np.column_stack([obs.achieved.get(k, np.full(n, np.nan)) for k in self.outputs])
        return ~np.isnan(got).all(axis=1), np.where(np.isnan(got), 0.0, got)

    def _force_given(self, reported, got, rows) -> np.ndarray:
        """The force (N, N, N m) the thrusters gave since the last tick, updated in ``rows``:
        what the allocation realised of the last command (where the vessel reports it, else
        the command) through the thrusters' lag. Notes which last commands were cut short."""
        given = np.where(reported[:, None], got, self.pi)
        cut = np.any(np.abs(given - self.pi) > 1e-6 * (1 + np.abs(self.pi)), axis=1)
        self.saturated |= reported & cut & rows
        a = np.ones(len(self.ids))
        lagged = self.lag > 0
        a[lagged] = 1.0 - np.exp(-self.dt / self.lag[lagged])
        applied = self.pi_applied + a[:, None] * (given - self.pi_applied)  # exact, held command
        self.pi_applied = np.where(rows[:, None], applied, self.pi_applied)
        return self.pi_applied

    def _observers(self, t: float, inbox, targets):
        """Each row's observer advanced over the tick (eq. 12) from what it heard: the estimates
        before (N, 3), the coupling gains s then (N,), delta and d kappa_hat/dt at t (N, 3)."""
        n = len(self.ids)
        kappa_d, s_now = np.empty((n, 3)), np.empty(n)
        delta, kd_dot = np.empty((n, 3)), np.empty((n, 3))
        for i, obs_i in enumerate(self.observers):
            c = self.params[i]
            heard = [(c["neighbour_gain"], np.asarray(msg.payload[PAYLOAD_KEY], float), msg.t_sent)
                     for msg in inbox[i].values() if PAYLOAD_KEY in msg.payload]
            leader = None
            if c["leader_gain"] > 0 and targets.valid[i] and not np.isnan(targets.heading[i]):
                leader = (c["leader_gain"], np.array([targets.position[i, 0],
                                                      targets.position[i, 1], targets.heading[i]]))
            kappa_d[i], s_now[i] = obs_i.kappa_hat, obs_i.s
            delta[i], kd_dot[i] = obs_i.advance(t, self.dt, lambda tt, i=i: self.offset(i, tt),
                                                heard, leader)
        return kappa_d, s_now, delta, kd_dot

    def _switching(self, S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(k(S), sw(S)) per row: the fuzzy or fixed gain and tanh or sign."""
        k = np.where(self.fuzzy_rows[:, None], self.k_max * self.fuzzy(S / self.scale), self.k_max)
        return k, np.where(self.tanh_rows[:, None], np.tanh(S), np.sign(S))

    def step(self, t, obs, inbox, targets) -> dict:
        m, dt = self.model, self.dt
        kappa = np.column_stack([obs.position[:, 0], obs.position[:, 1], obs.heading])
        nu = np.column_stack([obs.vel_body[:, 0], obs.vel_body[:, 1], obs.omega_body[:, 2]])
        for i in (i for i, o in enumerate(self.observers) if o is None):
            self._start(i, kappa[i], nu[i])
        # the ADO over the last tick, from the force the thrusters gave
        reported, got = self._reported(obs)
        given = self._force_given(reported, got, self.ado_rows | reported)
        tau0 = np.zeros((len(self.ids), 3))
        if self.ado_rows.any():
            tau0 = np.where(self.ado_rows[:, None], self.ado.update(nu, given, dt, self.ado_rows), 0.0)
        # the formation observers (eq. 12) from what each follower heard
        kappa_d, s_now, delta, kd_dot = self._observers(t, inbox, targets)
        kd_ddot = np.where(self.has_prev[:, None], (kd_dot - self.kd_dot_prev) / dt, 0.0)
        self.kd_dot_prev, self.has_prev[:] = kd_dot, True
        # the integral sliding surface and the control (eqs. 25-29); its integral holds while
        # the thrusters cannot give what is asked (anti-windup)
        J = rotation(obs.heading)
        e = kappa_d - kappa
        e[:, 2] = np.pi - (np.pi - e[:, 2]) % (2 * np.pi)
        e_dot = kd_dot - _mv(J, nu)
        self.surface.advance(e, dt, where=~self.saturated)
        S = self.surface.value(e, e_dot)
        k, sw = self._switching(S)
        chi = self.surface.chi
        kappa_dd = kd_ddot + 2 * chi * e_dot + chi**2 * e + k * sw
        J_dot_nu = nu[:, 2:3] * _mv(J, np.column_stack([-nu[:, 1], nu[:, 0], np.zeros(len(nu))]))
        pi_w = np.where(self.ado_rows[:, None], self.ado.estimate, 0.0)
        JT = J.transpose(0, 2, 1)
        pi = _mv(m.M, _mv(JT, kappa_dd - J_dot_nu)) + m.coriolis(nu) + m.damping(nu) - pi_w
        self.saturated = np.any(np.abs(pi) > self.limit, axis=1)
        pi = np.minimum(np.maximum(pi, -self.limit), self.limit)
        self.pi = pi
        columns = (s_now, np.linalg.norm(delta, axis=1), *e.T, *S.T, *k.T, *pi_w.T,
                   np.linalg.norm(tau0, axis=1), self.saturated.astype(float), *self.pi_applied.T,
                   *kappa_d.T)
        self.signals = dict(zip(SIGNALS, (np.asarray(c, float) for c in columns)))
        return {"force_x": pi[:, 0], "force_y": pi[:, 1], "torque_z": pi[:, 2]}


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
