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
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from swarm_sim.api import Controller, Observation, ParameterError, Target, register, wrap
from swarm_sim.physics.aerodynamics import rotor_wrench_matrix


@register("quadrotor_pid")
class QuadrotorCascadePID(Controller):
    """Cascaded position/attitude/rate PID: thrust + body torques, or rotor speeds (rad/s)."""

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
        # nominal rotors for output 'rotor_speeds' (PX4 Iris, swarm_sim/models/quadrotor/README.md)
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
        self.i_pos = np.zeros(3)
        self.yaw_hold = None
        p = self.p
        xy = np.asarray(p["rotor_xy"], float)
        positions = np.column_stack([xy, np.zeros(len(xy))])
        axes = np.tile([0.0, 0.0, 1.0], (len(xy), 1))
        B = rotor_wrench_matrix(positions, axes, p["rotor_spin"], p["k_f"], p["k_m"])
        self.mixer = np.linalg.inv(B[2:6])  # rows T, tx, ty, tz per unit omega^2

    def step(self, t, obs: Observation, neighbours, target: Target | None) -> dict:
        p = self.p
        m, g = p["mass"], p["gravity"]
        J = np.asarray(p["inertia"], float)
        if target is None:
            target = Target(position=obs.position.copy())
        e_p = target.position - obs.position
        e_v = np.clip(target.velocity - obs.velocity, -p["max_speed_error"], p["max_speed_error"])
        near = np.abs(e_p) < p["i_zone"]  # conditional integration (anti-windup on large steps)
        self.i_pos = np.clip(self.i_pos + np.where(near, e_p, 0.0) * self.dt, -p["i_limit"], p["i_limit"])
        kp = np.array([p["kp_xy"], p["kp_xy"], p["kp_z"]])
        kd = np.array([p["kd_xy"], p["kd_xy"], p["kd_z"]])
        ki = np.array([p["ki_xy"], p["ki_xy"], p["ki_z"]])
        a = target.acceleration + kp * e_p + kd * e_v + ki * self.i_pos
        a_max = g * np.tan(np.deg2rad(p["max_tilt_deg"]))
        horiz = np.linalg.norm(a[:2])
        if horiz > a_max:
            a[:2] *= a_max / horiz
        F = m * (a + np.array([0.0, 0.0, g]))
        F[2] = max(F[2], 0.2 * m * g)
        # desired yaw
        if self.yaw_hold is None:
            self.yaw_hold = obs.heading
        if target.heading is not None:
            yaw_d = target.heading
        elif p["yaw_mode"] == "reference" and np.linalg.norm(target.velocity[:2]) > 0.5:
            yaw_d = float(np.arctan2(target.velocity[1], target.velocity[0]))
        else:
            yaw_d = self.yaw_hold
        # desired roll and pitch from the thrust direction in the yaw-aligned frame:
        # Rz(-yaw) z_b = [sin(th) cos(ph), -sin(ph), cos(th) cos(ph)]
        c, s = np.cos(yaw_d), np.sin(yaw_d)
        f = F / np.linalg.norm(F)
        fx, fy = c * f[0] + s * f[1], -s * f[0] + c * f[1]
        roll_d = float(np.arcsin(np.clip(-fy, -1, 1)))
        pitch_d = float(np.arctan2(fx, f[2]))
        roll, pitch, yaw = obs.rpy
        cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
        z_body = np.array([np.cos(yaw) * sp * cr + np.sin(yaw) * sr,
                           np.sin(yaw) * sp * cr - np.cos(yaw) * sr, cp * cr])
        thrust = float(F @ z_body)
        att_err = np.array([roll_d - roll, pitch_d - pitch, wrap(yaw_d - yaw)])
        rate_d = np.clip(np.asarray(p["k_att"]) * att_err, -np.asarray(p["max_rate"]),
                         np.asarray(p["max_rate"]))
        w = obs.omega_body
        Jw = J * w
        gyro = np.array([w[1] * Jw[2] - w[2] * Jw[1], w[2] * Jw[0] - w[0] * Jw[2],
                         w[0] * Jw[1] - w[1] * Jw[0]])  # w x J w (np.cross is 10x slower here)
        torque = J * (np.asarray(p["k_rate"]) * (rate_d - w)) + gyro
        self.signals = {"pos_error": float(np.linalg.norm(e_p)), "thrust": thrust,
                        "roll_cmd": roll_d, "pitch_cmd": pitch_d, "yaw_cmd": yaw_d,
                        "torque_x": float(torque[0]), "torque_y": float(torque[1]),
                        "torque_z": float(torque[2])}
        if p["output"] == "rotor_speeds":
            w2 = self.mixer @ np.concatenate([[max(thrust, 0.0)], torque])
            speeds = np.sqrt(np.clip(w2, 0.0, p["omega_max"] ** 2))
            self.signals.update({f"rotor_{k}": float(x) for k, x in enumerate(speeds)})
            return {"rotor_speeds": tuple(float(x) for x in speeds)}
        return {"thrust": max(thrust, 0.0), "torque": tuple(float(x) for x in torque)}
