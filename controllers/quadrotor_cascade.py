"""Cascaded PID for a quadrotor: position -> acceleration -> thrust and attitude -> rates -> torques.

Outer loop (Mellinger & Kumar 2011, eq. 6-8, small-angle form): a_cmd = a_ff + K_p e_p + K_d e_v
+ K_i int e_p (integrated only within ``i_zone`` of the target: anti-windup), horizontal part
clipped to the tilt limit; F = m (a_cmd + g e_z); the desired body
z-axis is F/|F| and the thrust its projection on the current body z-axis. Attitude: P on the zyx
angle errors gives rate setpoints; rate loop: PD on the body rates, torque = J (k (w_d - w)) +
w x J w. Output: ``{"thrust": T, "torque": (tx, ty, tz)}`` (N, N m, body FLU) for the vehicle's mixer,
or with ``output: rotor_speeds`` the controller's own mixer (its *nominal* rotor layout, k_f, k_m
and speed limit: the Iris's by default) inverts [T, tau] = B omega^2 and commands the four rotor
speeds (rad/s) directly, as a flight controller's motor outputs. Nominal mass, inertia and rotor
data are parameters (the plant's may differ).

One implementation, :class:`QuadrotorCascadePIDBatch`: a compiled loop over a group's rows
(:func:`cascade_rows`); the per-vehicle :class:`QuadrotorCascadePID` is its row view.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numba import njit

from swarm_sim.api import BatchController, ObservationBatch, ParameterError, RowView, TargetBatch, register
from swarm_sim.controllers.row_math import wrap
from swarm_sim.physics.aerodynamics import rotor_wrench_matrix


def nominal_mixer(p: dict) -> np.ndarray:
    """omega^2 (rad^2/s^2) per unit [T, tx, ty, tz] (N, N m) of the controller's nominal rotors
    (``rotor_xy``, ``rotor_spin``, ``k_f``, ``k_m``): the inverse of the rotors' wrench rows."""
    xy = np.asarray(p["rotor_xy"], float)
    positions = np.column_stack([xy, np.zeros(len(xy))])
    axes = np.tile([0.0, 0.0, 1.0], (len(xy), 1))
    B = rotor_wrench_matrix(positions, axes, p["rotor_spin"], p["k_f"], p["k_m"])
    return np.linalg.inv(B[2:6])


# the columns of cascade_rows' signals
SIGNALS = ("pos_error", "thrust", "roll_cmd", "pitch_cmd", "yaw_cmd", "torque_x", "torque_y", "torque_z")


@njit(cache=True)
def cascade_rows(dt, pos, vel, rpy, omega, valid, tp, tv, ta, th, mass, g, kp, kd, ki, lim, zone,
                 i_lim, a_max, by_reference, inertia, k_att, k_rate, max_rate, i_pos, yaw_hold,
                 thrust_out, torque_out, signals):
    """One tick of the cascade for every row i (the module's equations): observed position,
    velocity (m, m/s, (N, 3)), rpy (rad) and body rates (rad/s); the target (valid (N,): where
    False the row holds its position; tp, tv, ta (N, 3); th (N,) heading, NaN for none); gains
    per row. Updates the integrator i_pos (N, 3) and yaw_hold (N,; NaN until the first tick) in
    place; writes the thrust (N, N), torques (N, 3, N m) and the SIGNALS columns (N, 8)."""
    for i in range(pos.shape[0]):
        m = mass[i]
        e_p = np.empty(3)
        a = np.empty(3)
        for k in range(3):
            target = tp[i, k] if valid[i] else pos[i, k]
            e_p[k] = target - pos[i, k]
            e_v = min(max(tv[i, k] - vel[i, k], -lim[i]), lim[i])
            step = e_p[k] if abs(e_p[k]) < zone[i] else 0.0
            i_pos[i, k] = min(max(i_pos[i, k] + step * dt, -i_lim[i]), i_lim[i])
            a[k] = ta[i, k] + kp[i, k] * e_p[k] + kd[i, k] * e_v + ki[i, k] * i_pos[i, k]
        horiz = math.sqrt(a[0] * a[0] + a[1] * a[1])
        if horiz > a_max[i]:  # the tilt limit
            a[0], a[1] = a[0] * (a_max[i] / horiz), a[1] * (a_max[i] / horiz)
        F0, F1, F2 = m * a[0], m * a[1], max(m * (a[2] + g[i]), 0.2 * m * g[i])
        if math.isnan(yaw_hold[i]):
            yaw_hold[i] = rpy[i, 2]
        if not math.isnan(th[i]):
            yaw_d = th[i]
        elif by_reference[i] and math.sqrt(tv[i, 0] * tv[i, 0] + tv[i, 1] * tv[i, 1]) > 0.5:
            yaw_d = math.atan2(tv[i, 1], tv[i, 0])
        else:
            yaw_d = yaw_hold[i]
        # desired roll and pitch from the thrust direction in the yaw-aligned frame:
        # Rz(-yaw) z_b = [sin(th) cos(ph), -sin(ph), cos(th) cos(ph)]
        c, s = math.cos(yaw_d), math.sin(yaw_d)
        norm = math.sqrt(F0 * F0 + F1 * F1 + F2 * F2)
        f0, f1, f2 = F0 / norm, F1 / norm, F2 / norm
        fx, fy = c * f0 + s * f1, -s * f0 + c * f1
        roll_d = math.asin(min(max(-fy, -1.0), 1.0))
        pitch_d = math.atan2(fx, f2)
        roll, pitch, yaw = rpy[i, 0], rpy[i, 1], rpy[i, 2]
        cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        zb0 = math.cos(yaw) * sp * cr + math.sin(yaw) * sr
        zb1 = math.sin(yaw) * sp * cr - math.cos(yaw) * sr
        thrust = F0 * zb0 + F1 * zb1 + F2 * (cp * cr)
        err = (roll_d - roll, pitch_d - pitch, wrap(yaw_d - yaw))
        J, w = inertia[i], omega[i]
        Jw0, Jw1, Jw2 = J[0] * w[0], J[1] * w[1], J[2] * w[2]
        gyro = (w[1] * Jw2 - w[2] * Jw1, w[2] * Jw0 - w[0] * Jw2, w[0] * Jw1 - w[1] * Jw0)  # w x J w
        for k in range(3):
            rate_d = min(max(k_att[i, k] * err[k], -max_rate[i, k]), max_rate[i, k])
            torque_out[i, k] = J[k] * (k_rate[i, k] * (rate_d - w[k])) + gyro[k]
        thrust_out[i] = thrust
        sig = signals[i]
        sig[0] = math.sqrt(e_p[0] * e_p[0] + e_p[1] * e_p[1] + e_p[2] * e_p[2])
        sig[1], sig[2], sig[3], sig[4] = thrust, roll_d, pitch_d, yaw_d
        sig[5], sig[6], sig[7] = torque_out[i, 0], torque_out[i, 1], torque_out[i, 2]


@njit(cache=True)
def mixed_speeds(mixer, thrust, torque, omega_max, out):
    """Rotor speeds (rad/s) of each row: omega^2 = B^-1 [max(T, 0), tau], clipped to
    [0, omega_max^2] before the root. mixer (N, 4, 4), thrust (N,), torque (N, 3), out (N, 4)."""
    for i in range(thrust.shape[0]):
        wrench = (max(thrust[i], 0.0), torque[i, 0], torque[i, 1], torque[i, 2])
        top = omega_max[i] * omega_max[i]
        for r in range(mixer.shape[1]):
            w2 = 0.0
            for c in range(4):
                w2 += mixer[i, r, c] * wrench[c]
            out[i, r] = math.sqrt(min(max(w2, 0.0), top))


class QuadrotorCascadePIDBatch(BatchController):
    """Cascaded position/attitude/rate PID for a group of quadrotors, row i for vehicle
    ``ids[i]``: thrust (N,) and body torques (N, 3), or rotor speeds (N, 4, rad/s). A group
    shares its ``output``."""

    param_types = {"yaw_mode": Literal["reference", "fixed"], "output": Literal["wrench", "rotor_speeds"]}
    bounds = {"mass": (1e-6, None), "inertia": (1e-9, None), "gravity": (0.0, None),
              "max_tilt_deg": (0.0, 89.0), "max_speed_error": (0.0, None), "i_zone": (0.0, None),
              "i_limit": (0.0, None), "k_att": (0.0, None), "k_rate": (0.0, None), "max_rate": (0.0, None),
              "rotor_spin": (-1, 1), "k_f": (1e-12, None), "k_m": (0.0, None), "omega_max": (1e-6, None),
              **{k: (0.0, None) for k in ("kp_xy", "kd_xy", "ki_xy", "kp_z", "kd_z", "ki_z")}}
    defaults = {
        "mass": 1.5, "inertia": [0.029125, 0.029125, 0.055225], "gravity": 9.81,
        "kp_xy": 2.5, "kd_xy": 3.0, "ki_xy": 0.5, "kp_z": 4.0, "kd_z": 3.0, "ki_z": 0.5,
        "max_tilt_deg": 30.0, "max_speed_error": 5.0,
        "i_zone": 1.0, "i_limit": 4.0,  # integrate position error only within i_zone (m): anti-windup
        "k_att": [8.0, 8.0, 3.0], "k_rate": [18.0, 18.0, 6.0], "max_rate": [4.0, 4.0, 2.0],
        "yaw_mode": "reference",  # 'reference' (target heading, else path direction) or 'fixed'
        "output": "wrench",  # 'wrench' (thrust + torques) or 'rotor_speeds'
        # nominal rotors for output 'rotor_speeds' (PX4 Iris, models/quadrotor/README.md)
        "rotor_xy": [[0.13, -0.22], [-0.13, 0.20], [0.13, 0.22], [-0.13, -0.20]],
        "rotor_spin": [1, 1, -1, -1], "k_f": 5.84e-6, "k_m": 3.504e-7, "omega_max": 1100.0,
    }

    @classmethod
    def command_keywords(cls, params: dict) -> set[str]:
        return {"rotor_speeds"} if params["output"] == "rotor_speeds" else {"thrust", "torque"}

    @classmethod
    def validate_params(cls, p: dict) -> dict:
        if len(p["rotor_spin"]) != len(p["rotor_xy"]):
            raise ParameterError("rotor_spin", f"one spin per rotor of rotor_xy ({len(p['rotor_xy'])})")
        return p

    def reset(self) -> None:
        p, n = self.p, len(self.ids)
        outputs = set(p["output"])
        if len(outputs) != 1:
            raise ValueError(f"a batch of quadrotor_pid shares its output; got {sorted(outputs)}")
        self.output = outputs.pop()
        self.i_pos = np.zeros((n, 3))
        self.yaw_hold = np.full(n, np.nan)
        self.kp = np.column_stack([p["kp_xy"], p["kp_xy"], p["kp_z"]])
        self.kd = np.column_stack([p["kd_xy"], p["kd_xy"], p["kd_z"]])
        self.ki = np.column_stack([p["ki_xy"], p["ki_xy"], p["ki_z"]])
        self.a_max = p["gravity"] * np.tan(np.radians(p["max_tilt_deg"]))
        self.by_reference = np.array([m == "reference" for m in p["yaw_mode"]])
        self.mixer = np.array([nominal_mixer(c) for c in self.params]) \
            if self.output == "rotor_speeds" else None

    def step(self, t, obs: ObservationBatch, inbox, targets: TargetBatch) -> dict:
        p, n = self.p, len(self.ids)
        thrust, torque, sig = np.empty(n), np.empty((n, 3)), np.empty((n, len(SIGNALS)))
        cascade_rows(self.dt, obs.position, obs.velocity, obs.rpy, obs.omega_body, targets.valid,
                     targets.position, targets.velocity, targets.acceleration, targets.heading,
                     p["mass"], p["gravity"], self.kp, self.kd, self.ki, p["max_speed_error"],
                     p["i_zone"], p["i_limit"], self.a_max, self.by_reference, p["inertia"],
                     p["k_att"], p["k_rate"], p["max_rate"], self.i_pos, self.yaw_hold,
                     thrust, torque, sig)
        self.signals = dict(zip(SIGNALS, sig.T))
        if self.output == "rotor_speeds":
            speeds = np.empty((n, self.mixer.shape[1]))
            mixed_speeds(self.mixer, thrust, torque, p["omega_max"], speeds)
            self.signals.update({f"rotor_{k}": speeds[:, k] for k in range(speeds.shape[1])})
            return {"rotor_speeds": speeds}
        return {"thrust": np.maximum(thrust, 0.0), "torque": torque}


@register("quadrotor_pid")
class QuadrotorCascadePID(RowView):
    """Cascaded position/attitude/rate PID: thrust + body torques, or rotor speeds (rad/s)."""

    batched = QuadrotorCascadePIDBatch
