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

import math
from typing import Literal

import numpy as np

from swarm_sim.api import (
    BatchController,
    Controller,
    Observation,
    ObservationBatch,
    ParameterError,
    Target,
    TargetBatch,
    register,
    wrap,
)
from swarm_sim.frames import wrap_angle
from swarm_sim.physics.aerodynamics import rotor_wrench_matrix


def nominal_mixer(p: dict) -> np.ndarray:
    """omega^2 (rad^2/s^2) per unit [T, tx, ty, tz] (N, N m) of the controller's nominal rotors
    (``rotor_xy``, ``rotor_spin``, ``k_f``, ``k_m``): the inverse of the rotors' wrench rows."""
    xy = np.asarray(p["rotor_xy"], float)
    positions = np.column_stack([xy, np.zeros(len(xy))])
    axes = np.tile([0.0, 0.0, 1.0], (len(xy), 1))
    B = rotor_wrench_matrix(positions, axes, p["rotor_spin"], p["k_f"], p["k_m"])
    return np.linalg.inv(B[2:6])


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
        p = self.p
        self.i_pos = [0.0, 0.0, 0.0]
        self.yaw_hold = None
        self.kp = (p["kp_xy"], p["kp_xy"], p["kp_z"])
        self.kd = (p["kd_xy"], p["kd_xy"], p["kd_z"])
        self.ki = (p["ki_xy"], p["ki_xy"], p["ki_z"])
        self.a_max = p["gravity"] * math.tan(math.radians(p["max_tilt_deg"]))
        self.mixer = nominal_mixer(p)

    # Scalar arithmetic on 3-vectors: at 250 Hz numpy's per-call cost on arrays of three would
    # be most of the run's time.
    def step(self, t, obs: Observation, neighbours, target: Target | None) -> dict:
        p = self.p
        m, g, dt = p["mass"], p["gravity"], self.dt
        if target is None:
            target = Target(position=obs.position.copy())
        pos, vel = obs.position.tolist(), obs.velocity.tolist()
        tp, tv, ta = (target.position.tolist(), target.velocity.tolist(),
                      target.acceleration.tolist())
        lim, zone, i_lim = p["max_speed_error"], p["i_zone"], p["i_limit"]
        e_p = [tp[k] - pos[k] for k in range(3)]
        e_v = [min(max(tv[k] - vel[k], -lim), lim) for k in range(3)]
        # conditional integration (anti-windup on large steps)
        self.i_pos = [min(max(i + (e if abs(e) < zone else 0.0) * dt, -i_lim), i_lim)
                      for i, e in zip(self.i_pos, e_p)]
        a = [ta[k] + self.kp[k] * e_p[k] + self.kd[k] * e_v[k] + self.ki[k] * self.i_pos[k]
             for k in range(3)]
        horiz = math.sqrt(a[0] * a[0] + a[1] * a[1])
        if horiz > self.a_max:
            a[0], a[1] = a[0] * (self.a_max / horiz), a[1] * (self.a_max / horiz)
        F = [m * a[0], m * a[1], max(m * (a[2] + g), 0.2 * m * g)]
        # desired yaw
        if self.yaw_hold is None:
            self.yaw_hold = obs.heading
        if target.heading is not None:
            yaw_d = target.heading
        elif p["yaw_mode"] == "reference" and math.sqrt(tv[0] * tv[0] + tv[1] * tv[1]) > 0.5:
            yaw_d = math.atan2(tv[1], tv[0])
        else:
            yaw_d = self.yaw_hold
        # desired roll and pitch from the thrust direction in the yaw-aligned frame:
        # Rz(-yaw) z_b = [sin(th) cos(ph), -sin(ph), cos(th) cos(ph)]
        c, s = math.cos(yaw_d), math.sin(yaw_d)
        norm = math.sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2])
        f = [F[0] / norm, F[1] / norm, F[2] / norm]
        fx, fy = c * f[0] + s * f[1], -s * f[0] + c * f[1]
        roll_d = math.asin(min(max(-fy, -1.0), 1.0))
        pitch_d = math.atan2(fx, f[2])
        roll, pitch, yaw = obs.rpy.tolist()
        cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        z_body = (math.cos(yaw) * sp * cr + math.sin(yaw) * sr,
                  math.sin(yaw) * sp * cr - math.cos(yaw) * sr, cp * cr)
        thrust = F[0] * z_body[0] + F[1] * z_body[1] + F[2] * z_body[2]
        att_err = (roll_d - roll, pitch_d - pitch, wrap(yaw_d - yaw))
        rate_d = [min(max(k * e, -r), r) for k, e, r in zip(p["k_att"], att_err, p["max_rate"])]
        J, w = p["inertia"], obs.omega_body.tolist()
        Jw = [J[k] * w[k] for k in range(3)]
        gyro = (w[1] * Jw[2] - w[2] * Jw[1], w[2] * Jw[0] - w[0] * Jw[2],
                w[0] * Jw[1] - w[1] * Jw[0])  # w x J w
        torque = tuple(J[k] * (p["k_rate"][k] * (rate_d[k] - w[k])) + gyro[k] for k in range(3))
        self.signals = {"pos_error": math.sqrt(sum(e * e for e in e_p)), "thrust": thrust,
                        "roll_cmd": roll_d, "pitch_cmd": pitch_d, "yaw_cmd": yaw_d,
                        "torque_x": torque[0], "torque_y": torque[1], "torque_z": torque[2]}
        if p["output"] == "rotor_speeds":
            w2 = (self.mixer @ np.array([max(thrust, 0.0), *torque])).tolist()
            speeds = [math.sqrt(min(max(x, 0.0), p["omega_max"] ** 2)) for x in w2]
            self.signals.update({f"rotor_{k}": x for k, x in enumerate(speeds)})
            return {"rotor_speeds": tuple(speeds)}
        return {"thrust": max(thrust, 0.0), "torque": torque}


class QuadrotorCascadePIDBatch(BatchController):
    """:class:`QuadrotorCascadePID` for a group of quadrotors, row i for vehicle ``ids[i]``, in
    arrays (the same equations; the per-vehicle class is reproduced to rounding,
    tests/test_controller_streams.py). A group shares its ``output``: ``thrust`` (N,) and
    ``torque`` (N, 3), or ``rotor_speeds`` (N, 4)."""

    param_types, bounds = QuadrotorCascadePID.param_types, QuadrotorCascadePID.bounds
    defaults = QuadrotorCascadePID.defaults
    command_keywords = QuadrotorCascadePID.command_keywords
    validate_params = QuadrotorCascadePID.validate_params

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
        self.mixer = np.array([nominal_mixer(c) for c in self.params])

    def step(self, t, obs: ObservationBatch, inbox, targets: TargetBatch) -> dict:
        p, dt = self.p, self.dt
        m, g = p["mass"], p["gravity"]
        none = ~targets.valid  # hold where it is
        tp = np.where(none[:, None], obs.position, targets.position)
        tv, ta = targets.velocity, targets.acceleration
        lim, zone, i_lim = p["max_speed_error"][:, None], p["i_zone"][:, None], p["i_limit"][:, None]
        e_p = tp - obs.position
        e_v = np.minimum(np.maximum(tv - obs.velocity, -lim), lim)
        self.i_pos = np.minimum(np.maximum(self.i_pos + np.where(np.abs(e_p) < zone, e_p, 0.0) * dt,
                                           -i_lim), i_lim)
        a = ta + self.kp * e_p + self.kd * e_v + self.ki * self.i_pos
        horiz = np.sqrt(a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1])
        scale = np.where(horiz > self.a_max, self.a_max / np.where(horiz > 0, horiz, 1.0), 1.0)
        a[:, 0] = np.where(horiz > self.a_max, a[:, 0] * scale, a[:, 0])
        a[:, 1] = np.where(horiz > self.a_max, a[:, 1] * scale, a[:, 1])
        F = np.column_stack([m * a[:, 0], m * a[:, 1], np.maximum(m * (a[:, 2] + g), 0.2 * m * g)])
        first = np.isnan(self.yaw_hold)
        self.yaw_hold[first] = obs.heading[first]
        along_path = self.by_reference & (np.sqrt(tv[:, 0] * tv[:, 0] + tv[:, 1] * tv[:, 1]) > 0.5)
        yaw_d = np.where(~np.isnan(targets.heading), targets.heading,
                         np.where(along_path, np.arctan2(tv[:, 1], tv[:, 0]), self.yaw_hold))
        c, s = np.cos(yaw_d), np.sin(yaw_d)
        norm = np.sqrt(F[:, 0] * F[:, 0] + F[:, 1] * F[:, 1] + F[:, 2] * F[:, 2])
        f = F / norm[:, None]
        fx, fy = c * f[:, 0] + s * f[:, 1], -s * f[:, 0] + c * f[:, 1]
        roll_d = np.arcsin(np.minimum(np.maximum(-fy, -1.0), 1.0))
        pitch_d = np.arctan2(fx, f[:, 2])
        roll, pitch, yaw = obs.rpy[:, 0], obs.rpy[:, 1], obs.rpy[:, 2]
        cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
        z_body = np.column_stack([np.cos(yaw) * sp * cr + np.sin(yaw) * sr,
                                  np.sin(yaw) * sp * cr - np.cos(yaw) * sr, cp * cr])
        thrust = F[:, 0] * z_body[:, 0] + F[:, 1] * z_body[:, 1] + F[:, 2] * z_body[:, 2]
        att_err = np.column_stack([roll_d - roll, pitch_d - pitch, wrap_angle(yaw_d - yaw)])
        rate_d = np.minimum(np.maximum(p["k_att"] * att_err, -p["max_rate"]), p["max_rate"])
        J, w = p["inertia"], obs.omega_body
        Jw = J * w
        gyro = np.column_stack([w[:, 1] * Jw[:, 2] - w[:, 2] * Jw[:, 1],
                                w[:, 2] * Jw[:, 0] - w[:, 0] * Jw[:, 2],
                                w[:, 0] * Jw[:, 1] - w[:, 1] * Jw[:, 0]])  # w x J w
        torque = J * (p["k_rate"] * (rate_d - w)) + gyro
        self.signals = {"pos_error": np.sqrt((e_p * e_p).sum(1)), "thrust": thrust,
                        "roll_cmd": roll_d, "pitch_cmd": pitch_d, "yaw_cmd": yaw_d,
                        "torque_x": torque[:, 0], "torque_y": torque[:, 1], "torque_z": torque[:, 2]}
        if self.output == "rotor_speeds":
            wrench = np.column_stack([np.maximum(thrust, 0.0), torque])
            w2 = np.einsum("nij,nj->ni", self.mixer, wrench)
            speeds = np.sqrt(np.minimum(np.maximum(w2, 0.0), p["omega_max"][:, None] ** 2))
            self.signals.update({f"rotor_{k}": speeds[:, k] for k in range(speeds.shape[1])})
            return {"rotor_speeds": speeds}
        return {"thrust": np.maximum(thrust, 0.0), "torque": torque}


QuadrotorCascadePID.batched = QuadrotorCascadePIDBatch
