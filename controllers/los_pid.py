"""LOS guidance + PID speed/heading(/depth) for underactuated marine craft (the baselines).

Guidance (Fossen 2021, Sec. 12.4, lookahead-based LOS for a moving target): with the target
moving along chi_p = atan2(v_d), the along-track error e_x and cross-track error e_y of the
target seen from the vehicle give

    psi_d = chi_p + atan2(e_y, Delta)        u_d = |v_d| + k_x e_x   (clipped to [0, u_max])

and a target at rest is approached along the line of sight (psi_d = atan2(e), u_d = k_x |e|),
held within ``hold_radius``. Control (Fossen 2021, Sec. 15.x, PID with model feedforward):

    X = d_u(u_d) u_d + m_u (k_u (u_d - u) + k_ui int)         (surge force, N)
    N = m_r (k_psi wrap(psi_d - psi) - k_r r + k_psi_i int)   (yaw moment, N m)

The AUV adds depth: pitch setpoint theta_d = -atan(k_z e_z) clipped (FLU: positive pitch is
nose down) and a pitch PD, M = m_q (k_theta (theta_d - theta) - k_q q).
Nominal model numbers are parameters: by default the 50 kg USV's and Prestero's REMUS.
"""

from __future__ import annotations

import math

import numpy as np

from swarm_sim.api import (
    BatchController,
    Controller,
    Observation,
    ObservationBatch,
    Target,
    TargetBatch,
    register,
    wrap,
)
from swarm_sim.controllers.pid import PID
from swarm_sim.frames import wrap_angle


class _LOSGuidance(Controller):
    def reset(self) -> None:
        p = self.p
        self.speed_pid = PID(p["k_u"], p["k_ui"], 0.0, i_limit=p["i_limit_u"])
        self.heading_pid = PID(p["k_psi"], p["k_psi_i"], 0.0, i_limit=p["i_limit_psi"])
        self.heading_hold = None

    # Scalar arithmetic on 2-vectors: numpy's per-call cost on arrays of two would dominate.
    def guidance(self, obs: Observation, target: Target | None) -> tuple[float, float, dict]:
        """Desired speed (m/s) and heading (rad, ENU) toward the target."""
        p = self.p
        if self.heading_hold is None:
            self.heading_hold = obs.heading
        if target is None:
            return 0.0, self.heading_hold, {}
        ex = float(target.position[0] - obs.position[0])
        ey = float(target.position[1] - obs.position[1])
        vx, vy = float(target.velocity[0]), float(target.velocity[1])
        U_d = math.sqrt(vx * vx + vy * vy)
        if U_d > p["min_path_speed"]:
            chi = math.atan2(vy, vx)
            tx, ty = math.cos(chi), math.sin(chi)  # path tangent; normal (-ty, tx)
            e_x, e_y = ex * tx + ey * ty, -ex * ty + ey * tx
            psi_d = chi + math.atan2(e_y, p["lookahead"])
            u_d = U_d + p["k_x"] * e_x
        else:
            dist = math.sqrt(ex * ex + ey * ey)
            e_x, e_y = dist, 0.0
            if dist > p["hold_radius"]:
                psi_d = math.atan2(ey, ex)
                self.heading_hold = psi_d
                u_d = p["k_x"] * dist
            else:
                psi_d = target.heading if target.heading is not None else self.heading_hold
                u_d = 0.0
        u_d = min(max(u_d, 0.0), p["u_max"])
        return u_d, psi_d, {"along_track_error": e_x, "cross_track_error": e_y}

    def surge_heading(self, obs: Observation, u_d: float, psi_d: float) -> tuple[float, float]:
        p = self.p
        u, r = float(obs.vel_body[0]), float(obs.omega_body[2])
        ff = p["surge_damping_lin"] * u_d + p["surge_damping_quad"] * u_d * abs(u_d)
        X = ff + p["surge_mass"] * self.speed_pid(u_d - u, self.dt)
        e_psi = wrap(psi_d - obs.heading)
        N = p["yaw_inertia"] * (self.heading_pid(e_psi, self.dt) - p["k_r"] * r)
        return min(max(X, -p["max_force_x"]), p["max_force_x"]), N


_COMMON = {
    "lookahead": 8.0, "k_x": 0.2, "u_max": 2.0, "min_path_speed": 0.05, "hold_radius": 1.0,
    "k_u": 1.0, "k_ui": 0.1, "i_limit_u": 5.0,
    "k_psi": 1.5, "k_psi_i": 0.05, "i_limit_psi": 2.0, "k_r": 2.5,
}
_BOUNDS = {name: (0.0, None) for name in (
    "lookahead", "k_x", "u_max", "min_path_speed", "hold_radius", "k_u", "k_ui", "i_limit_u", "k_psi",
    "k_psi_i", "i_limit_psi", "k_r", "surge_mass", "surge_damping_lin", "surge_damping_quad",
    "yaw_inertia", "max_force_x")}


@register("usv_los_pid")
class USVLineOfSightPID(_LOSGuidance):
    """Surge force + yaw moment for a two-propeller USV (``force_x``, ``torque_z``)."""

    outputs = ("force_x", "torque_z")
    bounds = _BOUNDS
    defaults = {**_COMMON,
                "surge_mass": 55.0,  # m - X_udot (kg), 50 kg USV
                "surge_damping_lin": 77.55, "surge_damping_quad": 0.0,  # -X_u (N s/m)
                "yaw_inertia": 33.75,  # I_z - N_rdot (kg m^2)
                "max_force_x": 240.0, "u_max": 2.5}

    def step(self, t, obs, neighbours, target) -> dict:
        u_d, psi_d, g = self.guidance(obs, target)
        X, N = self.surge_heading(obs, u_d, psi_d)
        self.signals = {**g, "u_d": u_d, "psi_d": psi_d, "force_x": X, "torque_z": N,
                        "heading_error": wrap(psi_d - obs.heading)}
        return {"force_x": X, "torque_z": N}


@register("auv_los_pid")
class AUVLineOfSightPID(_LOSGuidance):
    """Surge force, pitch and yaw moments for a torpedo AUV (``force_x``, ``torque_y``,
    ``torque_z``), mapped by the vehicle onto propeller and fins."""

    outputs = ("force_x", "torque_y", "torque_z")
    bounds = {**_BOUNDS, "pitch_inertia": (0.0, None), "k_z": (0.0, None),
              "max_pitch_deg": (0.0, 90.0), "k_theta": (0.0, None), "k_q": (0.0, None)}
    defaults = {**_COMMON,
                "surge_mass": 31.4,  # m - X_udot (kg), Prestero
                "surge_damping_lin": 0.0, "surge_damping_quad": 1.62,  # -X_u|u| (kg/m)
                "yaw_inertia": 8.33, "pitch_inertia": 8.33,  # I - N_rdot, I - M_qdot (kg m^2)
                "k_psi": 2.4, "k_r": 1.2,
                "k_z": 0.15, "max_pitch_deg": 20.0, "k_theta": 2.4, "k_q": 1.2,
                "max_force_x": 4.0, "u_max": 1.6, "lookahead": 10.0}

    def step(self, t, obs, neighbours, target) -> dict:
        p = self.p
        u_d, psi_d, g = self.guidance(obs, target)
        X, N = self.surge_heading(obs, u_d, psi_d)
        z = float(obs.position[2])
        e_z = (z if target is None else float(target.position[2])) - z
        theta_max = math.radians(p["max_pitch_deg"])
        theta_d = -min(max(math.atan(p["k_z"] * e_z), -theta_max), theta_max)
        M = p["pitch_inertia"] * (p["k_theta"] * (theta_d - float(obs.rpy[1]))
                                  - p["k_q"] * float(obs.omega_body[1]))
        self.signals = {**g, "u_d": u_d, "psi_d": psi_d, "depth_error": -e_z, "theta_d": theta_d,
                        "force_x": X, "torque_y": M, "torque_z": N,
                        "heading_error": wrap(psi_d - obs.heading)}
        return {"force_x": X, "torque_y": M, "torque_z": N}


class _LOSGuidanceBatch(BatchController):
    """The LOS guidance and PID speed/heading loops of the module docstring for a group of
    vehicles at once, row i for vehicle ``ids[i]`` (the same equations as the per-vehicle
    classes, which it reproduces to rounding: tests/test_controller_streams.py)."""

    def reset(self) -> None:
        n = len(self.ids)
        self.i_speed, self.i_heading = np.zeros(n), np.zeros(n)  # PID integrals (m, rad s)
        self.heading_hold = np.full(n, np.nan)  # rad, NaN until the first tick

    def guidance(self, obs: ObservationBatch, tg: TargetBatch):
        """Desired speed (m/s) and heading (rad) per row, and the along/cross-track errors (m,
        NaN for rows without a target)."""
        p = self.p
        first = np.isnan(self.heading_hold)
        self.heading_hold[first] = obs.heading[first]
        ex, ey = tg.position[:, 0] - obs.position[:, 0], tg.position[:, 1] - obs.position[:, 1]
        vx, vy = tg.velocity[:, 0], tg.velocity[:, 1]
        U_d = np.sqrt(vx * vx + vy * vy)
        moving = U_d > p["min_path_speed"]
        chi = np.arctan2(vy, vx)
        tx, ty = np.cos(chi), np.sin(chi)
        dist = np.sqrt(ex * ex + ey * ey)
        far = ~moving & (dist > p["hold_radius"])
        e_x = np.where(moving, ex * tx + ey * ty, dist)
        e_y = np.where(moving, -ex * ty + ey * tx, 0.0)
        sight = np.arctan2(ey, ex)
        hold = np.where(np.isnan(tg.heading), self.heading_hold, tg.heading)
        psi_d = np.where(moving, chi + np.arctan2(e_y, p["lookahead"]), np.where(far, sight, hold))
        u_d = np.where(moving, U_d + p["k_x"] * e_x, np.where(far, p["k_x"] * dist, 0.0))
        self.heading_hold = np.where(tg.valid & far, sight, self.heading_hold)
        none = ~tg.valid
        u_d, psi_d = np.where(none, 0.0, u_d), np.where(none, self.heading_hold, psi_d)
        u_d = np.minimum(np.maximum(u_d, 0.0), p["u_max"])
        return u_d, psi_d, np.where(none, np.nan, e_x), np.where(none, np.nan, e_y)

    def surge_heading(self, obs: ObservationBatch, u_d, psi_d):
        """Surge force X (N) and yaw moment N (N m) per row."""
        p, dt = self.p, self.dt
        u, r = obs.vel_body[:, 0], obs.omega_body[:, 2]
        ff = p["surge_damping_lin"] * u_d + p["surge_damping_quad"] * u_d * np.abs(u_d)
        e_u = u_d - u
        self.i_speed = np.minimum(np.maximum(self.i_speed + e_u * dt, -p["i_limit_u"]), p["i_limit_u"])
        X = ff + p["surge_mass"] * (p["k_u"] * e_u + p["k_ui"] * self.i_speed)
        e_psi = wrap_angle(psi_d - obs.heading)
        self.i_heading = np.minimum(np.maximum(self.i_heading + e_psi * dt, -p["i_limit_psi"]),
                                    p["i_limit_psi"])
        N = p["yaw_inertia"] * ((p["k_psi"] * e_psi + p["k_psi_i"] * self.i_heading) - p["k_r"] * r)
        return np.minimum(np.maximum(X, -p["max_force_x"]), p["max_force_x"]), N, e_psi


class USVLineOfSightPIDBatch(_LOSGuidanceBatch):
    """:class:`USVLineOfSightPID` for a group of USVs (``force_x``, ``torque_z`` per row)."""

    outputs = USVLineOfSightPID.outputs
    bounds, defaults = USVLineOfSightPID.bounds, USVLineOfSightPID.defaults

    def step(self, t, obs, inbox, targets) -> dict:
        u_d, psi_d, e_x, e_y = self.guidance(obs, targets)
        X, N, e_psi = self.surge_heading(obs, u_d, psi_d)
        self.signals = {"along_track_error": e_x, "cross_track_error": e_y, "u_d": u_d,
                        "psi_d": psi_d, "force_x": X, "torque_z": N, "heading_error": e_psi}
        return {"force_x": X, "torque_z": N}


class AUVLineOfSightPIDBatch(_LOSGuidanceBatch):
    """:class:`AUVLineOfSightPID` for a group of AUVs (``force_x``, ``torque_y``, ``torque_z``)."""

    outputs = AUVLineOfSightPID.outputs
    bounds, defaults = AUVLineOfSightPID.bounds, AUVLineOfSightPID.defaults

    def step(self, t, obs, inbox, targets) -> dict:
        p = self.p
        u_d, psi_d, e_x, e_y = self.guidance(obs, targets)
        X, N, e_psi = self.surge_heading(obs, u_d, psi_d)
        z = obs.position[:, 2]
        e_z = np.where(targets.valid, targets.position[:, 2], z) - z
        theta_max = np.radians(p["max_pitch_deg"])
        theta_d = -np.minimum(np.maximum(np.arctan(p["k_z"] * e_z), -theta_max), theta_max)
        M = p["pitch_inertia"] * (p["k_theta"] * (theta_d - obs.rpy[:, 1]) - p["k_q"] * obs.omega_body[:, 1])
        self.signals = {"along_track_error": e_x, "cross_track_error": e_y, "u_d": u_d,
                        "psi_d": psi_d, "depth_error": -e_z, "theta_d": theta_d, "force_x": X,
                        "torque_y": M, "torque_z": N, "heading_error": e_psi}
        return {"force_x": X, "torque_y": M, "torque_z": N}


USVLineOfSightPID.batched = USVLineOfSightPIDBatch
AUVLineOfSightPID.batched = AUVLineOfSightPIDBatch
