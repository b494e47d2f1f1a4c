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

One implementation per vehicle kind: :class:`USVLineOfSightPIDBatch` and
:class:`AUVLineOfSightPIDBatch`, compiled loops over a group's rows (:func:`los_rows`); the
per-vehicle classes are their row views.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_sim.api import BatchController, RowView, register
from swarm_sim.controllers.row_math import clamp, wrap

# the columns of los_rows' gains, in this order
GAINS = ("lookahead", "k_x", "u_max", "min_path_speed", "hold_radius", "k_u", "k_ui", "i_limit_u",
         "k_psi", "k_psi_i", "i_limit_psi", "k_r", "surge_mass", "surge_damping_lin",
         "surge_damping_quad", "yaw_inertia", "max_force_x")
(LOOKAHEAD, K_X, U_MAX, MIN_PATH_SPEED, HOLD_RADIUS, K_U, K_UI, I_LIMIT_U, K_PSI, K_PSI_I,
 I_LIMIT_PSI, K_R, SURGE_MASS, D_LIN, D_QUAD, YAW_INERTIA, MAX_FORCE_X) = range(len(GAINS))
# the columns of los_rows' output
OUT = ("u_d", "psi_d", "along_track_error", "cross_track_error", "force_x", "torque_z",
       "heading_error")


@njit(cache=True)
def los_rows(dt, pos, heading, u, r, valid, tp, tv, th, gains, i_speed, i_heading, hold, out):
    """One tick of LOS guidance and the speed/heading PID (the module's equations) for every
    row i: observed position (N, 3, m), heading (rad), body surge speed u (m/s) and yaw rate r
    (rad/s); the target (valid, position, velocity, heading or NaN); ``gains`` (N, len(GAINS)).
    Updates the PID integrals and the held heading (NaN until the first tick) in place; writes
    the OUT columns (along/cross-track errors NaN for a row without a target)."""
    for i in range(pos.shape[0]):
        g, o = gains[i], out[i]
        if math.isnan(hold[i]):
            hold[i] = heading[i]
        e_x = e_y = math.nan
        if not valid[i]:
            u_d, psi_d = 0.0, hold[i]
        else:
            ex, ey = tp[i, 0] - pos[i, 0], tp[i, 1] - pos[i, 1]
            vx, vy = tv[i, 0], tv[i, 1]
            U_d = math.sqrt(vx * vx + vy * vy)
            if U_d > g[MIN_PATH_SPEED]:  # a moving target: lookahead LOS along its course
                chi = math.atan2(vy, vx)
                tx, ty = math.cos(chi), math.sin(chi)  # path tangent; normal (-ty, tx)
                e_x, e_y = ex * tx + ey * ty, -ex * ty + ey * tx
                psi_d = chi + math.atan2(e_y, g[LOOKAHEAD])
                u_d = U_d + g[K_X] * e_x
            else:  # at rest: along the line of sight, held within hold_radius
                dist = math.sqrt(ex * ex + ey * ey)
                e_x, e_y = dist, 0.0
                if dist > g[HOLD_RADIUS]:
                    psi_d = math.atan2(ey, ex)
                    hold[i] = psi_d
                    u_d = g[K_X] * dist
                else:
                    psi_d = hold[i] if math.isnan(th[i]) else th[i]
                    u_d = 0.0
            u_d = clamp(u_d, 0.0, g[U_MAX])
        ff = g[D_LIN] * u_d + g[D_QUAD] * u_d * abs(u_d)
        e_u = u_d - u[i]
        i_speed[i] = clamp(i_speed[i] + e_u * dt, -g[I_LIMIT_U], g[I_LIMIT_U])
        X = ff + g[SURGE_MASS] * (g[K_U] * e_u + g[K_UI] * i_speed[i])
        e_psi = wrap(psi_d - heading[i])
        i_heading[i] = clamp(i_heading[i] + e_psi * dt, -g[I_LIMIT_PSI], g[I_LIMIT_PSI])
        N = g[YAW_INERTIA] * ((g[K_PSI] * e_psi + g[K_PSI_I] * i_heading[i]) - g[K_R] * r[i])
        o[0], o[1], o[2], o[3] = u_d, psi_d, e_x, e_y
        o[4], o[5], o[6] = clamp(X, -g[MAX_FORCE_X], g[MAX_FORCE_X]), N, e_psi


# the columns of auv_depth_rows' gains and output
DEPTH_GAINS = ("k_z", "max_pitch", "k_theta", "k_q", "pitch_inertia")
DEPTH_OUT = ("depth_error", "theta_d", "torque_y")


@njit(cache=True)
def auv_depth_rows(z, valid, tz, pitch, q, gains, out):
    """The AUVs' depth loop for every row i: the pitch command theta_d = -clamp(atan(k_z e_z),
    +-max_pitch) from the depth error e_z = z_target - z (m; 0 without a target, ENU: up is
    +z, and nose down is +pitch), and the pitch moment M = I (k_theta (theta_d - theta) - k_q q)
    (N m) from pitch theta (rad) and its rate q (rad/s); writes DEPTH_OUT (N, 3: -e_z, theta_d,
    M)."""
    for i in range(z.shape[0]):
        g = gains[i]
        e_z = (tz[i] if valid[i] else z[i]) - z[i]
        theta_d = -clamp(math.atan(g[0] * e_z), -g[1], g[1])
        out[i, 0], out[i, 1] = -e_z, theta_d
        out[i, 2] = g[4] * (g[2] * (theta_d - pitch[i]) - g[3] * q[i])


_COMMON = {
    "lookahead": 8.0, "k_x": 0.2, "u_max": 2.0, "min_path_speed": 0.05, "hold_radius": 1.0,
    "k_u": 1.0, "k_ui": 0.1, "i_limit_u": 5.0,
    "k_psi": 1.5, "k_psi_i": 0.05, "i_limit_psi": 2.0, "k_r": 2.5,
}
_BOUNDS = {name: (0.0, None) for name in (
    "lookahead", "k_x", "u_max", "min_path_speed", "hold_radius", "k_u", "k_ui", "i_limit_u", "k_psi",
    "k_psi_i", "i_limit_psi", "k_r", "surge_mass", "surge_damping_lin", "surge_damping_quad",
    "yaw_inertia", "max_force_x")}


class _LOSGuidanceBatch(BatchController):
    """The LOS guidance and PID speed/heading loops of the module docstring for a group of
    vehicles, row i for vehicle ``ids[i]``."""

    def reset(self) -> None:
        n = len(self.ids)
        self.i_speed, self.i_heading = np.zeros(n), np.zeros(n)  # PID integrals (m, rad s)
        self.heading_hold = np.full(n, np.nan)  # rad, NaN until the first tick
        self.gains = np.column_stack([self.p[k] for k in GAINS])

    def guide(self, obs, targets) -> dict:
        """The OUT columns per row, as (N,) arrays."""
        out = np.empty((len(self.ids), len(OUT)))
        los_rows(self.dt, obs.position, obs.rpy[:, 2], obs.vel_body[:, 0], obs.omega_body[:, 2],
                 targets.valid, targets.position, targets.velocity, targets.heading, self.gains,
                 self.i_speed, self.i_heading, self.heading_hold, out)
        return dict(zip(OUT, out.T))


class USVLineOfSightPIDBatch(_LOSGuidanceBatch):
    """Surge force + yaw moment for two-propeller USVs (``force_x``, ``torque_z`` per row)."""

    outputs = ("force_x", "torque_z")
    bounds = _BOUNDS
    defaults = {**_COMMON,
                "surge_mass": 55.0,  # m - X_udot (kg), 50 kg USV
                "surge_damping_lin": 77.55, "surge_damping_quad": 0.0,  # -X_u (N s/m)
                "yaw_inertia": 33.75,  # I_z - N_rdot (kg m^2)
                "max_force_x": 240.0, "u_max": 2.5}

    def step(self, t, obs, inbox, targets) -> dict:
        self.signals = s = self.guide(obs, targets)
        return {"force_x": s["force_x"], "torque_z": s["torque_z"]}


class AUVLineOfSightPIDBatch(_LOSGuidanceBatch):
    """Surge force, pitch and yaw moments for torpedo AUVs (``force_x``, ``torque_y``,
    ``torque_z`` per row), mapped by the vehicle onto propeller and fins."""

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

    def reset(self) -> None:
        super().reset()
        p = self.p
        self.depth_gains = np.column_stack([p["k_z"], np.radians(p["max_pitch_deg"]), p["k_theta"],
                                            p["k_q"], p["pitch_inertia"]])

    def step(self, t, obs, inbox, targets) -> dict:
        s = self.guide(obs, targets)
        depth = np.empty((len(self.ids), len(DEPTH_OUT)))
        auv_depth_rows(obs.position[:, 2], targets.valid, targets.position[:, 2], obs.rpy[:, 1],
                       obs.omega_body[:, 1], self.depth_gains, depth)
        self.signals = {**s, **dict(zip(DEPTH_OUT, depth.T))}
        return {"force_x": s["force_x"], "torque_y": self.signals["torque_y"],
                "torque_z": s["torque_z"]}


@register("usv_los_pid")
class USVLineOfSightPID(RowView):
    """LOS + PID for one USV (:class:`USVLineOfSightPIDBatch`)."""

    batched = USVLineOfSightPIDBatch


@register("auv_los_pid")
class AUVLineOfSightPID(RowView):
    """LOS + PID for one torpedo AUV (:class:`AUVLineOfSightPIDBatch`)."""

    batched = AUVLineOfSightPIDBatch
