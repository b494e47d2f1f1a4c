"""The per-vehicle laws as they were written before their batched, compiled forms: the code the
controller streams (tests/data/controller_streams.pickle.xz) were recorded from, kept here as
independent oracles for the branches a short recorded run does not reach
(tests/test_controller_streams.py runs each beside the shipped law on random inputs). Not
registered: the shipped laws own the names.

The cascaded quadrotor PID (scalar arithmetic) and seed 004's potential-field baseline on it;
the equations are those of the shipped modules' docstrings.
"""

from __future__ import annotations

import math

import numpy as np

from swarm_sim.api import Controller, Observation, Target, wrap
from swarm_sim.controllers.quadrotor_cascade import QuadrotorCascadePIDBatch, nominal_mixer
from swarm_sim.frames import euler_to_quat
from tests.reference_pigeon import _near, _norm, quat_conj, quat_mul, repulsion


class QuadrotorCascadePID(Controller):
    """Cascaded position/attitude/rate PID: thrust + body torques, or rotor speeds (rad/s)."""

    # the declarations are the shipped law's (parameters, not the logic under test)
    param_types, bounds = QuadrotorCascadePIDBatch.param_types, QuadrotorCascadePIDBatch.bounds
    defaults = QuadrotorCascadePIDBatch.defaults
    command_keywords = QuadrotorCascadePIDBatch.command_keywords
    validate_params = QuadrotorCascadePIDBatch.validate_params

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


class PotentialFieldPID(QuadrotorCascadePID):
    """Seed 004's baseline: the cascaded PID on the formation slot (or the vehicle's own path)
    with a plain potential field added to the commanded acceleration: every obstacle point
    within ``detection_radius`` and every neighbour within ``safety_radius`` pushes, for leader
    and followers alike (no hierarchy)."""

    defaults = {**QuadrotorCascadePID.defaults, "output": "rotor_speeds",
                "detection_radius": 5.0, "eta": 30.0, "safety_radius": 2.5, "eta_neighbour": 30.0,
                "repulsion_max": 10.0, "body_radius": 0.35}

    def step(self, t, obs, neighbours, target):
        if target is not None:
            obstacles = obs.obstacles if obs.obstacles is not None else np.zeros((0, 3))
            p = self.p
            push = (repulsion(obstacles, obs.position, p["detection_radius"], p["eta"],
                              p["repulsion_max"], p["body_radius"])
                    + repulsion(_near(obs), obs.position, p["safety_radius"], p["eta_neighbour"],
                                p["repulsion_max"], p["body_radius"]))
            target = Target(target.position, target.velocity, target.heading,
                            np.asarray(target.acceleration, float) + push)
        command = super().step(t, obs, neighbours, target)
        sig_ = self.signals
        if "roll_cmd" in sig_:  # the same attitude error as the ACSL's: the angle of q_c^* q
            q_c = euler_to_quat(sig_["roll_cmd"], sig_["pitch_cmd"], sig_["yaw_cmd"])
            q_e = quat_mul(quat_conj(q_c), euler_to_quat(*obs.rpy))
            sig_["attitude_error"] = 2.0 * math.asin(min(_norm(q_e[1:]), 1.0))
        return command


