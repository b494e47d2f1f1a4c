"""Quadrotor: rotor thrust k_f omega^2, yaw reaction +-k_m omega^2, motor lag, drag.

Commands, at either level:

* ``command(rotor_speeds=[w0, w1, w2, w3])`` (rad/s), clamped to the actuators' range;
* ``command(thrust=T, torque=(tx, ty, tz))`` (N, N m, body FLU): the mixer solves
  B_4x4 omega^2 = [T, tau] (Mahony et al. 2012, eq. 5) and clips omega^2 to [0, omega_max^2].

The rotor speed setpoints go through MuJoCo's first-order filter (the motor lag); forces come
from the filtered speeds in :class:`QuadrotorGroup`.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.physics import aerodynamics
from swarm_sim.vehicles.base import Vehicle, register_adapter


@register_adapter
class Quadrotor(Vehicle):
    family = "quadrotor"
    adapter_name = "quadrotor"
    ROTORS = ("rotor_0", "rotor_1", "rotor_2", "rotor_3")

    def setup(self, site_pose) -> None:
        """Rotor geometry from the compiled sites; ``site_pose(name) -> (pos, R)`` in body frame."""
        self.k_f = float(self.param("k_f")[0])
        self.k_m = float(self.param("k_m")[0])
        spins = self.param("rotor_spin")
        if spins.size != 4:
            raise ValueError(f"{self.id}: rotor_spin must have 4 entries")
        pos, axes = [], []
        for name in self.ROTORS:
            p, R = site_pose(name)
            pos.append(p)
            axes.append(R[:, 2])
        self.rotor_pos = np.array(pos)
        self.rotor_axes = np.array(axes)
        self.B = aerodynamics.rotor_wrench_matrix(self.rotor_pos, self.rotor_axes, spins,
                                                   self.k_f, self.k_m)
        self.mixer = np.linalg.inv(self.B[2:6])  # rows fz, tx, ty, tz
        self.rotor_act = np.array([self.act_adr[self.actuator_names.index(n)] for n in self.ROTORS])
        self.rotor_ctrl = np.array([self.actuator(n) for n in self.ROTORS])
        self.omega_max = float(self.model.actuator_ctrlrange[self.rotor_ctrl[0], 1])

    def hover_speed(self, gravity: float = 9.81) -> float:
        """Rotor speed (rad/s) at which four rotors carry the weight: sqrt(m g / (4 k_f))."""
        return float(np.sqrt(self.mass * gravity / (4 * self.k_f)))

    def mix(self, thrust: float, torque) -> np.ndarray:
        """Rotor speeds (rad/s) for a collective thrust (N) and body torques (N m), saturated."""
        w2 = self.mixer @ np.concatenate([[thrust], np.asarray(torque, float)])
        return np.sqrt(np.clip(w2, 0.0, self.omega_max**2))

    def command(self, rotor_speeds=None, thrust=None, torque=(0.0, 0.0, 0.0)) -> None:
        if rotor_speeds is not None:
            if thrust is not None:
                raise ValueError(f"{self.id}: give rotor_speeds or thrust + torque, not both")
            w = np.asarray(rotor_speeds, float)
            if w.shape != (4,):
                raise ValueError(f"{self.id}: rotor_speeds needs 4 values (rad/s)")
        elif thrust is not None:
            w = self.mix(float(thrust), torque)
        else:
            raise ValueError(f"{self.id}: command needs rotor_speeds or thrust (+ torque)")
        self.data.ctrl[self.rotor_ctrl] = w


class QuadrotorGroup:
    """Forces of all quadrotors of a world in one vectorised pass."""

    def __init__(self, vehicles: list[Quadrotor], environment):
        self.vehicles = vehicles
        self.index = np.array([v.index for v in vehicles], int)
        self.env = environment
        self.B = np.stack([v.B for v in vehicles])  # (n, 6, 4)
        self.rotor_act = np.stack([v.rotor_act for v in vehicles])  # (n, 4)
        self.rotor_axis = np.stack([v.rotor_axes.mean(0) / np.linalg.norm(v.rotor_axes.mean(0))
                                    for v in vehicles])
        self.c_rotor = np.array([float(v.param("rotor_drag", 0.0)[0]) for v in vehicles])
        self.drag_area = np.stack([v.param("drag_area", [0, 0, 0]) for v in vehicles])
        self.angular_drag = np.stack([v.param("angular_drag", [0, 0, 0]) for v in vehicles])

    def wrench(self, d, t, pos, R, v_world, omega_body) -> np.ndarray:
        """Body-frame wrench (n, 6) about each body origin (N, N m)."""
        omega = d.act[self.rotor_act]
        wind = self.env.wind.velocity_at(pos, t)
        v_rel = np.einsum("nji,nj->ni", R, v_world - wind)
        w = aerodynamics.rotor_wrench(self.B, omega)
        w += aerodynamics.airframe_drag(v_rel, omega_body, omega.sum(1), self.rotor_axis,
                                        self.c_rotor, self.drag_area, self.angular_drag,
                                        self.env.air_density)
        return w
