"""Quadrotor: rotor thrust k_f omega^2, yaw reaction +-k_m omega^2, motor lag, drag.

Commands, at either level:

* ``command(rotor_speeds=[w0, w1, w2, w3])`` (rad/s), clamped to the actuators' range;
* ``command(thrust=T, torque=(tx, ty, tz))`` (N, N m, body FLU): the mixer solves
  B_4x4 omega^2 = [T, tau] (Mahony et al. 2012, eq. 5) and clips omega^2 to [0, omega_max^2].

The rotor speed setpoints go through MuJoCo's first-order filter (the motor lag); forces come
from the filtered speeds in :class:`QuadrotorGroup`.

A quadrotor whose origin reaches the water (z < 0) has ditched: from that physics step on its
rotors are off whatever it is commanded, and the wreck floats with buoyancy rho g V f (f: the
submerged fraction of a ``wreck_height`` slab of volume ``wreck_volume``), quadratic water drag
-1/2 rho_w CdA |v| v and linear damping (the model's ``water_damping`` parameters). The impact
time and velocity are kept (:meth:`QuadrotorGroup.new_impacts`).
"""

from __future__ import annotations

import numpy as np

from swarm_sim.native import allocation, kernels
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

    def effect_row(self, environment) -> np.ndarray:
        """This drone's row of the native step's effects table (columns QX_*): its flags, its
        rotor radius and its wake's downwash coefficients. The published coefficients
        (gym-pybullet-drones, for a Crazyflie: ``downwash_reference`` = c1 N, c2, c3 m, rotor
        radius m, hover thrust N) are carried over by similarity: lengths with the rotor radius,
        the force with the hover thrust (the wake's momentum flux)."""
        K, e = kernels, self.spec.effects
        row = np.zeros(K.N_QX)
        row[K.QX_DOWNWASH], row[K.QX_GROUND] = float(e.downwash), float(e.ground_effect)
        row[K.QX_WAVES] = float(e.waves and environment.waves is not None)
        names = ["rotor_radius"] + (["downwash_reference"] if e.downwash else [])
        missing = [n for n in names if n not in self.params]
        if missing and (e.downwash or e.ground_effect):
            raise ValueError(f"vehicles.{self.id}.effects: model {self.spec.model!r} has no "
                             f"{', '.join(missing)} (<numeric> in its XML)")
        # a drone's wake acts on the drones below that feel downwash, whatever its own switch
        radius = float(self.param("rotor_radius", 0.0)[0])
        row[K.QX_RADIUS] = radius
        if "downwash_reference" in self.params and radius > 0:
            c1, c2, c3, r_ref, thrust_ref = self.param("downwash_reference")
            scale = radius / r_ref
            row[K.QX_C1] = c1 * self.mass * environment.gravity / thrust_ref
            row[K.QX_C2], row[K.QX_C3] = c2, c3 * scale
        return row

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

    @classmethod
    def batch_commands(cls, vehicles: list) -> RotorCommands:
        return RotorCommands(vehicles)


class RotorCommands:
    """:meth:`Quadrotor.command` for rows of quadrotors at once: rotor speeds (N, 4, rad/s) or
    thrust (N,) and torques (N, 3) through each vehicle's mixer, saturated, into the controls."""

    def __init__(self, vehicles: list):
        self.vehicles = list(vehicles)
        self.mixer = np.stack([v.mixer for v in vehicles])
        self.ctrl = np.concatenate([v.rotor_ctrl for v in vehicles])
        self.top = np.array([v.omega_max ** 2 for v in vehicles])

    def __call__(self, rotor_speeds=None, thrust=None, torque=None) -> None:
        n = len(self.vehicles)
        if rotor_speeds is not None:
            if thrust is not None:
                raise ValueError("give rotor_speeds or thrust + torque, not both")
            w = np.asarray(rotor_speeds, float)
            if w.shape != (n, 4):
                raise ValueError(f"rotor_speeds needs 4 values (rad/s) per vehicle; got shape {w.shape}")
        elif thrust is not None:
            tau = np.zeros((n, 3)) if torque is None else np.asarray(torque, float).reshape(n, 3)
            w = np.empty((n, 4))
            allocation.rotor_speeds(self.mixer, np.asarray(thrust, float).reshape(n), tau, self.top, w)
        else:
            raise ValueError("command needs rotor_speeds or thrust (+ torque)")
        self.vehicles[0].data.ctrl[self.ctrl] = w.ravel()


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
        # ditching: the wreck's buoyancy, drag and damping, and the impacts so far
        self.rotor_ctrl = np.stack([v.rotor_ctrl for v in vehicles])
        self.wreck_volume = np.array([float(v.param("wreck_volume", 0.0)[0]) for v in vehicles])
        self.wreck_height = np.array([float(v.param("wreck_height", 0.1)[0]) for v in vehicles])
        self.water_damping = np.array([float(v.param("water_damping", 0.0)[0]) for v in vehicles])
        self.water_angular = np.array([float(v.param("water_angular_damping", 0.0)[0]) for v in vehicles])
        self.mass = np.array([v.mass for v in vehicles])
        self.inertia = np.stack([v.model.body_inertia[v.body_id] for v in vehicles])
        self.dt = float(vehicles[0].model.opt.timestep)
        self.crashed = np.zeros(len(vehicles), np.uint8)  # 1 once ditched (written natively too)
        self.impact_time = np.full(len(vehicles), np.nan)  # s
        self.impact_velocity = np.zeros((len(vehicles), 3))  # m/s, world
        self._reported = np.zeros(len(vehicles), bool)
        self.rotor_pos = np.stack([v.rotor_pos for v in vehicles])  # (n, 4, 3) m, body
        self.rotor_axes = np.stack([v.rotor_axes for v in vehicles])
        self.k_f = np.array([v.k_f for v in vehicles])
        self.fx = np.zeros((len(vehicles), kernels.N_QX))
        for i, v in enumerate(vehicles):
            self.fx[i] = v.effect_row(environment)


    def wrench(self, d, t, pos, R, v_world, omega_body) -> np.ndarray:
        """Body-frame wrench (n, 6) about each body origin (N, N m)."""
        new = (pos[:, 2] < 0.0) & (self.crashed == 0)
        if new.any():
            self.crashed[new] = 1
            self.impact_time[new] = t
            self.impact_velocity[new] = v_world[new]
        omega = d.act[self.rotor_act]
        crashed = self.crashed.astype(bool)
        if crashed.any():
            d.ctrl[self.rotor_ctrl[crashed]] = 0.0  # rotors off, whatever is commanded
            omega = np.where(crashed[:, None], 0.0, omega)
        wind = self.env.wind.velocity_at(pos, t)
        v_rel = np.einsum("nji,nj->ni", R, v_world - wind)
        w = aerodynamics.rotor_wrench(self.B, omega)
        w += aerodynamics.airframe_drag(v_rel, omega_body, omega.sum(1), self.rotor_axis,
                                        self.c_rotor, self.drag_area, self.angular_drag,
                                        self.env.air_density)
        if crashed.any():
            w += self._wreck(pos, R, v_world, omega_body) * crashed[:, None]
        return w

    def _wreck(self, pos, R, v_world, omega_body) -> np.ndarray:
        """Buoyancy, water drag and damping (body wrench, n x 6) of ditched vehicles. Each drag
        force is capped at m |v| / dt per axis, so an explicit step cannot reverse the motion."""
        rho, g = self.env.water_density, self.env.gravity
        h = self.wreck_height
        f = np.clip((0.5 * h - pos[:, 2]) / h, 0.0, 1.0)  # submerged fraction of the slab
        up_body = R[:, 2, :]  # world z in body coordinates
        v = np.einsum("nji,nj->ni", R, v_world)  # body velocity (still water)
        drag = -(0.5 * rho * self.drag_area * np.abs(v) + self.water_damping[:, None]) * v
        drag = np.sign(drag) * np.minimum(np.abs(drag), self.mass[:, None] * np.abs(v) / self.dt)
        tau = -self.water_angular[:, None] * omega_body
        tau = np.sign(tau) * np.minimum(np.abs(tau), self.inertia * np.abs(omega_body) / self.dt)
        force = (rho * g * self.wreck_volume * f)[:, None] * up_body + f[:, None] * drag
        return np.concatenate([force, f[:, None] * tau], axis=1)

    def save(self):
        """The ditching state (to replay a block of steps)."""
        return self.crashed.copy(), self.impact_time.copy(), self.impact_velocity.copy()

    def restore(self, saved) -> None:
        self.crashed[:], self.impact_time[:], self.impact_velocity[:] = saved

    def episode_state(self):
        """The ditching state and which impacts were reported (a checkpoint)."""
        return self.save(), self._reported.copy()

    def set_episode_state(self, state) -> None:
        saved, reported = state
        self.restore(saved)
        self._reported[:] = reported

    def rewind(self) -> None:
        """No drone ditched, no impact reported (a new episode)."""
        self.crashed[:], self.impact_time[:], self.impact_velocity[:] = 0, np.nan, 0.0
        self._reported[:] = False

    def new_impacts(self) -> list[tuple[int, float, np.ndarray]]:
        """(vehicle index in the group, time s, world velocity m/s) of impacts not yet reported."""
        fresh = np.nonzero((self.crashed != 0) & ~self._reported)[0]
        self._reported[fresh] = True
        return [(int(i), float(self.impact_time[i]), self.impact_velocity[i].copy()) for i in fresh]
