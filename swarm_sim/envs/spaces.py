"""What a learning agent commands and sees.

Actions: the vehicle's actuators at their setpoint level, each normalised to [-1, 1] and mapped
linearly onto the actuator's range in the compiled model (``actuator_ctrlrange``): rotor speeds
(rad/s, a quadrotor), propeller or thruster speeds (rad/s, surface vessels), propeller speed
(rad/s), rudder and stern-plane angles (rad, a torpedo AUV). The vehicle's own lags and limits act
on them as on any controller's command.

Observations: one flat float vector per agent, in this layout (world ENU, body FLU, SI units):

    [0:3]    position (m), as its navigation sensor reports it (noise, delay)
    [3:6]    velocity, world (m/s)
    [6:9]    roll, pitch, yaw (rad)
    [9:12]   velocity, body (m/s)
    [12:15]  angular rates, body (rad/s)
    [15:18]  target position - position (m): its path or formation slot; 0 without one
    [18:21]  target velocity (m/s)
    [21:23]  sin, cos of (target heading - yaw); 0, 1 without a heading
    then per other vehicle of the scenario, in the scenario's order (8 each):
             relative position (m), relative velocity (m/s) from its last message heard,
             the message's age (s), 1 if one was ever heard (else all 0)
    then the ``obstacle_points`` nearest obstacle points the vehicle senses (occupied grid cells
    or proximity points; 4 each): relative position (m), 1 if present (else 0)
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

OWN, TARGET, PER_NEIGHBOUR, PER_OBSTACLE = 15, 8, 8, 4


@dataclass
class ActionMap:
    """The agent's command: normalised [-1, 1]^n -> ``keyword`` values within [low, high]."""

    keywords: list[tuple[str, slice]]  # command keyword -> its slice of the action vector
    low: np.ndarray
    high: np.ndarray
    names: list[str]  # the actuators, in the action vector's order

    @property
    def size(self) -> int:
        return len(self.low)

    def command(self, action) -> dict:
        a = np.clip(np.asarray(action, float).reshape(-1), -1.0, 1.0)
        if a.shape != self.low.shape:
            raise ValueError(f"action needs {self.size} values ({', '.join(self.names)}), got {a.size}")
        x = 0.5 * (1.0 - a) * self.low + 0.5 * (1.0 + a) * self.high  # exact at -1 and 1
        out = {}
        for key, sl in self.keywords:
            v = x[sl]
            out[key] = v.tolist() if sl.stop - sl.start > 1 or key.endswith("speeds") else float(v[0])
        return out

    def normalise(self, command: dict) -> np.ndarray:
        """The normalised action of a command in these keywords (the inverse of :meth:`command`)."""
        x = np.concatenate([np.atleast_1d(np.asarray(command[k], float)) for k, _ in self.keywords])
        return np.clip(2.0 * (x - self.low) / (self.high - self.low) - 1.0, -1.0, 1.0)


def action_map(vehicle) -> ActionMap:
    """The actuator-level command of a vehicle adapter (see the module docstring)."""
    kind = vehicle.adapter_name
    if kind == "quadrotor":
        groups = [("rotor_speeds", list(vehicle.rotor_ctrl))]
    elif kind in ("surface_vessel", "fully_actuated_vessel"):
        key = "propeller_speeds" if kind == "surface_vessel" else "thruster_speeds"
        groups = [(key, [p["ctrl"] for p in vehicle.props])]
    elif kind == "torpedo_auv":
        groups = [("propeller_speed", [vehicle.props[0]["ctrl"]]), ("rudder", [vehicle.actuator("rudder")]),
                  ("stern", [vehicle.actuator("stern")])]
    else:
        raise ValueError(f"vehicle {vehicle.id!r}: no action map for adapter {kind!r}")
    rng = vehicle.model.actuator_ctrlrange
    keywords, ctrl, start = [], [], 0
    for key, ids in groups:
        keywords.append((key, slice(start, start + len(ids))))
        ctrl += [int(i) for i in ids]
        start += len(ids)
    names = [mujoco.mj_id2name(vehicle.model, mujoco.mjtObj.mjOBJ_ACTUATOR, i) or str(i) for i in ctrl]
    return ActionMap(keywords, rng[ctrl, 0].astype(float).copy(), rng[ctrl, 1].astype(float).copy(), names)


def observation_size(n_others: int, obstacle_points: int) -> int:
    return OWN + TARGET + PER_NEIGHBOUR * n_others + PER_OBSTACLE * obstacle_points


def observation_vector(obs, target, inbox: dict, others: list[str], obstacle_points: int) -> np.ndarray:
    """The flat observation (module docstring) from a controller's inputs at a control tick."""
    out = np.zeros(observation_size(len(others), obstacle_points))
    p = np.asarray(obs.position, float)
    out[0:3], out[3:6], out[6:9] = p, obs.velocity, obs.rpy
    out[9:12], out[12:15] = obs.vel_body, obs.omega_body
    out[22] = 1.0
    if target is not None:
        out[15:18] = np.asarray(target.position, float) - p
        out[18:21] = target.velocity
        if target.heading is not None:
            e = float(target.heading) - float(obs.rpy[2])
            out[21:23] = np.sin(e), np.cos(e)
    k = OWN + TARGET
    for vid in others:
        msg = inbox.get(vid)
        if msg is not None:
            out[k:k + 3] = np.asarray(msg.position, float) - p
            out[k + 3:k + 6] = np.asarray(msg.velocity, float) - np.asarray(obs.velocity, float)
            out[k + 6], out[k + 7] = obs.t - msg.t_sent, 1.0
        k += PER_NEIGHBOUR
    if obstacle_points and obs.obstacles is not None and len(obs.obstacles):
        rel = np.asarray(obs.obstacles, float) - p
        near = rel[np.argsort(np.einsum("ij,ij->i", rel, rel))[:obstacle_points]]
        for r in near:
            out[k:k + 3], out[k + 3] = r, 1.0
            k += PER_OBSTACLE
    return out
