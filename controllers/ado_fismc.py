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
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from swarm_sim.api import Controller, Number, Observation, ParameterError, Target, register
from swarm_sim.controllers.formation_observer import FormationObserver, wrap_heading
from swarm_sim.controllers.sliding_mode import (
    MODEL_DEFAULTS,
    DisturbanceObserver,
    FuzzyGain,
    IntegralSlidingSurface,
    PlanarModel,
    rotation,
)
from swarm_sim.expressions import Expression, ExpressionError

Scalar = Number | str  # a number or an expression of t (s)
PAYLOAD_KEY = "formation_estimate"
_H = 1e-4  # s: central difference for dz/dt


@register("ado_fismc")
class AdoFismc(Controller):
    """Seed 001's follower: formation observer + ADO-FISMC (force_x, force_y, torque_z)."""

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
        p = self.p
        self.model = PlanarModel({**MODEL_DEFAULTS, **p["model"]})
        self.z = [Expression(c) for c in p["offset"]]
        self.surface = IntegralSlidingSurface(p["chi"])
        self.fuzzy = FuzzyGain(p["fuzzy_sigma"])
        self.observer: FormationObserver | None = None
        self.ado: DisturbanceObserver | None = None
        self.kd_dot_prev: np.ndarray | None = None
        self.pi = np.zeros(3)
        self.pi_applied = np.zeros(3)  # the command through the thrusters' lag

    def offset(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """z_i(t) and dz_i/dt (central difference of the expressions)."""
        z = np.array([f(t) for f in self.z])
        zdot = np.array([(f(t + _H) - f(t - _H)) / (2 * _H) for f in self.z])
        return z, zdot

    def broadcast(self, t: float) -> dict:
        """xi_i = kappa_hat_i - z_i(t): this follower's estimate of the leader's state."""
        if self.observer is None:
            return {}
        return {PAYLOAD_KEY: self.observer.kappa_hat - self.offset(t)[0]}

    def _leader(self, target: Target | None):
        if self.p["leader_gain"] <= 0 or target is None or target.heading is None:
            return None
        k0 = np.array([target.position[0], target.position[1], target.heading])
        return self.p["leader_gain"], k0

    def _start(self, kappa, nu) -> None:
        p = self.p
        init = kappa if p["observer_init"] is None else p["observer_init"]
        self.observer = FormationObserver(p["A"], init, p["s0"], p["max_substep"])
        self.ado = DisturbanceObserver(self.model, p["ado_gamma"], p["ado_lambda"], nu)
        self.saturated = False

    def _force_given(self, obs: Observation) -> np.ndarray:
        """The force (N, N, N m) the thrusters gave since the last tick: what the allocation
        realised of the last command (if the vessel reports it, else the command) through the
        thrusters' lag. Notes whether the last command was cut short (``saturated``)."""
        given = self.pi
        if obs.achieved is not None:
            given = np.array([obs.achieved.get(k, 0.0) for k in self.outputs])
            self.saturated |= bool(np.any(np.abs(given - self.pi) > 1e-6 * (1 + np.abs(self.pi))))
        T = self.p["actuator_time_constant"]
        a = 1.0 - np.exp(-self.dt / T) if T > 0 else 1.0
        self.pi_applied = self.pi_applied + a * (given - self.pi_applied)  # exact, held command
        return self.pi_applied

    def _switching(self, S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(k(S), sw(S)): the fuzzy or fixed gain and tanh or sign."""
        p = self.p
        k_max = np.asarray(p["k_max"], float)
        k = k_max * self.fuzzy(S / np.asarray(p["surface_scale"], float)) \
            if p["gain_schedule"] == "fuzzy" else k_max
        return k, (np.tanh(S) if p["switching"] == "tanh" else np.sign(S))

    def step(self, t: float, obs: Observation, neighbours, target) -> dict:
        p, m = self.p, self.model
        kappa = np.array([obs.position[0], obs.position[1], obs.heading])
        nu = np.array([obs.vel_body[0], obs.vel_body[1], obs.omega_body[2]])
        if self.observer is None:
            self._start(kappa, nu)
        # the ADO over the last tick, from the force the thrusters gave
        tau0 = np.zeros(3)
        if p["disturbance_observer"]:
            tau0 = self.ado.update(nu, self._force_given(obs), self.dt)
        elif obs.achieved is not None:
            self._force_given(obs)
        # the formation observer (eq. 12) from what this follower heard
        heard = [(p["neighbour_gain"], np.asarray(msg.payload[PAYLOAD_KEY], float), msg.t_sent)
                 for msg in neighbours.values() if PAYLOAD_KEY in msg.payload]
        kappa_d, s_now = self.observer.kappa_hat.copy(), self.observer.s
        delta, kd_dot = self.observer.advance(t, self.dt, self.offset, heard, self._leader(target))
        kd_ddot = np.zeros(3) if self.kd_dot_prev is None else (kd_dot - self.kd_dot_prev) / self.dt
        self.kd_dot_prev = kd_dot
        # the integral sliding surface and the control (eqs. 25-29); its integral holds while
        # the thrusters cannot give what is asked (anti-windup)
        J = rotation(obs.heading)
        e = wrap_heading(kappa_d - kappa)
        e_dot = kd_dot - J @ nu
        if not self.saturated:
            self.surface.advance(e, self.dt)
        S = self.surface.value(e, e_dot)
        k, sw = self._switching(S)
        chi = self.surface.chi
        kappa_dd = kd_ddot + 2 * chi * e_dot + chi**2 * e + k * sw
        J_dot_nu = nu[2] * (J @ np.array([-nu[1], nu[0], 0.0]))
        pi_w = self.ado.estimate if p["disturbance_observer"] else np.zeros(3)
        pi = m.M @ (J.T @ (kappa_dd - J_dot_nu)) + m.coriolis(nu) + m.damping(nu) - pi_w
        self.saturated = False
        if p["tau_max"] is not None:
            limit = np.asarray(p["tau_max"], float)
            self.saturated = bool(np.any(np.abs(pi) > limit))
            pi = np.clip(pi, -limit, limit)
        self.pi = pi
        self.signals = {
            "s": s_now, "delta_norm": float(np.linalg.norm(delta)),
            "e_x": float(e[0]), "e_y": float(e[1]), "e_psi": float(e[2]),
            "S_x": float(S[0]), "S_y": float(S[1]), "S_psi": float(S[2]),
            "k_x": float(k[0]), "k_y": float(k[1]), "k_psi": float(k[2]),
            "pi_w_x": float(pi_w[0]), "pi_w_y": float(pi_w[1]), "pi_w_n": float(pi_w[2]),
            "tau0_norm": float(np.linalg.norm(tau0)), "saturated": float(self.saturated),
            "pi_given_x": float(self.pi_applied[0]), "pi_given_y": float(self.pi_applied[1]),
            "pi_given_n": float(self.pi_applied[2]),
            "kappa_hat_x": float(kappa_d[0]), "kappa_hat_y": float(kappa_d[1]),
            "kappa_hat_psi": float(kappa_d[2]),
        }
        return {"force_x": float(pi[0]), "force_y": float(pi[1]), "torque_z": float(pi[2])}


@register("conventional_smc")
class ConventionalSmc(AdoFismc):
    """The comparison of seed 001: the same surface and equivalent control, a fixed switching
    gain with sign(S), no disturbance observer."""

    defaults = {**AdoFismc.defaults, "gain_schedule": "fixed", "switching": "sign",
                "disturbance_observer": False}
