"""What every vehicle adapter shares: its spec, its place in the compiled model, its state.

An adapter reads its model's named parameters, maps commands in physical units onto its
MuJoCo actuators (whose ``ctrlrange`` saturates and whose filter state is the actuator lag), and
extracts its state. The per-step forces of all vehicles of one family are computed by that
family's group (:class:`swarm_sim.vehicles.quadrotor.QuadrotorGroup`,
:class:`swarm_sim.vehicles.marine.MarineGroup`), vectorised over vehicles.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from swarm_sim import frames
from swarm_sim.effects import Effects
from swarm_sim.native import kinematics


@dataclass
class VehicleSpec:
    """One vehicle of a world.

    id: unique name; the MJCF prefix ``<id>/``, the rerun path and the summary key.
    model: a model folder name (``quadrotor``, ``usv``, ``remus100`` ...).
    pos: initial position of the body origin (m, world ENU). For a surface vessel ``z = None``
        places it at its hydrostatic equilibrium height.
    rpy: initial roll, pitch, yaw (rad, zyx, ENU/FLU).
    vel_body: initial linear velocity (m/s, body FLU); omega_body: angular velocity (rad/s, body).
    overrides: named parameters of this instance (see :func:`swarm_sim.models.apply_overrides`).
    keyframe: name of a model keyframe whose actuator states and controls to start from
        (e.g. ``hover``).
    effects: which switchable effects this vehicle feels (:class:`swarm_sim.effects.Effects`).
    """

    id: str
    model: str
    pos: tuple[float, float, float | None] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    vel_body: tuple[float, float, float] = (0.0, 0.0, 0.0)
    omega_body: tuple[float, float, float] = (0.0, 0.0, 0.0)
    overrides: dict = field(default_factory=dict)
    keyframe: str | None = None
    effects: Effects = field(default_factory=Effects)

    def __post_init__(self):
        if not self.id or "/" in self.id or not self.id.replace("_", "").replace("-", "").isalnum():
            raise ValueError(f"vehicle id {self.id!r}: use letters, digits, '_' or '-' only")


@dataclass
class VehicleState:
    """Kinematic state of one vehicle at ``time`` (s).

    position (m, world ENU, body origin); quat [w, x, y, z] and rotation (body FLU -> world);
    rpy (rad, zyx); vel_world (m/s); vel_body (m/s, FLU); omega_body (rad/s, FLU);
    omega_world (rad/s); depth (m, positive below the surface); ``actuators``: each actuator's
    current (lagged) state in its unit, and ``commands``: its current setpoint (dicts by name).
    """

    time: float
    position: np.ndarray
    quat: np.ndarray
    rotation: np.ndarray
    rpy: np.ndarray
    vel_world: np.ndarray
    vel_body: np.ndarray
    omega_body: np.ndarray
    omega_world: np.ndarray
    depth: float
    actuator_names: list[str]
    actuator_states: np.ndarray  # lagged actuator states, in the actuators' order
    actuator_commands: np.ndarray  # their setpoints

    @property
    def actuators(self) -> dict[str, float]:
        return dict(zip(self.actuator_names, self.actuator_states.tolist()))

    @property
    def commands(self) -> dict[str, float]:
        return dict(zip(self.actuator_names, self.actuator_commands.tolist()))

    @property
    def speed(self) -> float:
        return float(np.linalg.norm(self.vel_world))

    def ned(self) -> dict[str, np.ndarray]:
        """The same state in Fossen's frames: eta = [n, e, d, phi, theta, psi], nu = [u v w p q r]."""
        R = frames.rotmat_enu_flu_to_ned_frd(self.rotation)
        rpy = np.array(frames.rotmat_to_euler(R))
        eta = np.concatenate([frames.enu_to_ned(self.position), rpy])
        nu = np.concatenate([frames.flu_to_frd(self.vel_body), frames.flu_to_frd(self.omega_body)])
        return {"eta": eta, "nu": nu}


class Vehicle:
    """Base adapter. Subclasses set ``family`` and implement ``command``."""

    family: str = ""
    adapter_name: str = ""
    floats = False  # surface craft: z = None starts them at their equilibrium height
    # what the allocation realised of the last wrench command (keyword -> N or N m), if the
    # adapter reports it: a dict, or (keywords, rows (n, k), i) for row i of a batched
    # applier's, made a dict when read (:attr:`achieved`)
    _achieved: dict | tuple | None = None

    @property
    def achieved(self) -> dict | None:
        """What the allocation realised of the last wrench command (keyword -> N or N m), if
        the adapter reports it, else None."""
        a = self._achieved
        if type(a) is tuple:
            keys, rows, i = a
            a = self._achieved = dict(zip(keys, rows[i].tolist()))
        return a

    @achieved.setter
    def achieved(self, value: dict | None) -> None:
        self._achieved = value

    def achieve_row(self, keys: tuple, rows: np.ndarray, i: int) -> None:
        """:attr:`achieved` is row i of ``rows`` (n, len(keys)), in the keywords' order."""
        self._achieved = (keys, rows, i)

    def __init__(self, spec: VehicleSpec, params: dict[str, np.ndarray], texts: dict[str, str],
                 model: mujoco.MjModel, index: int):
        self.spec = spec
        self.id = spec.id
        self.index = index  # position among the world's vehicles
        self.params = params
        self.texts = texts
        self.model = model
        prefix = f"{spec.id}/"
        self.prefix = prefix
        self.body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, prefix)
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix)
        if self.body_id < 0 or jid < 0:
            raise RuntimeError(f"vehicle {spec.id!r}: attachment body or free joint missing")
        self.qpos_adr = int(model.jnt_qposadr[jid])
        self.dof_adr = int(model.jnt_dofadr[jid])
        self._qpos_adr = np.array([self.qpos_adr], np.int64)
        self._dof_adr = np.array([self.dof_adr], np.int64)
        self.mass = float(model.body_subtreemass[self.body_id])
        self.actuator_names: list[str] = []
        self.actuator_ids: list[int] = []
        for i in range(model.nu):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, i)
            if name and name.startswith(prefix):
                self.actuator_names.append(name[len(prefix):])
                self.actuator_ids.append(i)
        self.actuator_ids_arr = np.array(self.actuator_ids, int)
        self.act_adr = np.array([model.actuator_actadr[i] for i in self.actuator_ids], int)
        self.ctrl_range = np.array([model.actuator_ctrlrange[i] for i in self.actuator_ids])
        self._data: mujoco.MjData | None = None

    # -- wiring -----------------------------------------------------------------------------
    def bind(self, world) -> None:
        """Attach to the world whose data this vehicle's commands and state use."""
        self.world = world
        self._data = world.data

    @property
    def data(self) -> mujoco.MjData:
        if self._data is None:
            raise RuntimeError(f"vehicle {self.id!r} is not bound to a world")
        return self._data

    def actuator(self, name: str) -> int:
        """Index (in the compiled model) of this vehicle's actuator ``name``."""
        try:
            return self.actuator_ids[self.actuator_names.index(name)]
        except ValueError:
            raise KeyError(f"vehicle {self.id!r} has no actuator {name!r}; "
                           f"it has {', '.join(self.actuator_names)}") from None

    def site_id(self, name: str) -> int:
        sid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, self.prefix + name)
        if sid < 0:
            raise KeyError(f"vehicle {self.id!r} has no site {name!r}")
        return sid

    def param(self, name: str, default=None) -> np.ndarray:
        if name in self.params:
            return self.params[name]
        if default is not None:
            return np.atleast_1d(np.asarray(default, float))
        raise KeyError(f"model {self.spec.model!r} (vehicle {self.id!r}) lacks parameter {name!r}")

    # -- commands ---------------------------------------------------------------------------
    def set_actuators(self, **values: float) -> None:
        """Set actuator setpoints by name (their units: rad/s, rad); MuJoCo clamps to ctrlrange."""
        for name, value in values.items():
            self.data.ctrl[self.actuator(name)] = float(value)

    def command(self, **kwargs) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    @classmethod
    def batch_commands(cls, vehicles: list) -> OneByOne:
        """What applies a group's command rows to these vehicles of this adapter: called with
        the command keywords as arrays, row i for ``vehicles[i]``. Adapters that can override
        it with one vectorised pass; this one calls each vehicle's :meth:`command`."""
        return OneByOne(vehicles)


    # -- state ------------------------------------------------------------------------------
    def state(self) -> VehicleState:
        out = kinematics.allocate(1)
        d = self.data
        kinematics.states(d.qpos, d.qvel, self._qpos_adr, self._dof_adr, out)
        return self.state_from(out[0])

    def state_from(self, row: np.ndarray, time: float | None = None, act=None,
                   ctrl=None) -> VehicleState:
        """The state of one row of :func:`swarm_sim.native.kinematics.states` (views into it) at
        ``time`` (s), with the model's actuator states ``act`` and controls ``ctrl`` (default:
        the data's now)."""
        d, K = self.data, kinematics
        act = d.act if act is None else act
        ctrl = d.ctrl if ctrl is None else ctrl
        return VehicleState(
            time=float(d.time if time is None else time), position=row[K.POS:K.POS + 3],
            quat=row[K.QUAT:K.QUAT + 4], rotation=row[K.ROT:K.ROT + 9].reshape(3, 3),
            rpy=row[K.RPY:K.RPY + 3], vel_world=row[K.V_WORLD:K.V_WORLD + 3],
            vel_body=row[K.V_BODY:K.V_BODY + 3], omega_body=row[K.W_BODY:K.W_BODY + 3],
            omega_world=row[K.W_WORLD:K.W_WORLD + 3], depth=float(-row[K.POS + 2]),
            actuator_names=self.actuator_names, actuator_states=act[self.act_adr],
            actuator_commands=ctrl[self.actuator_ids_arr])

    def initial_height(self, world) -> float:
        """Height of the body origin when ``pos`` gives ``z = None``; families override."""
        raise ValueError(f"vehicle {self.id!r}: give an initial z; only surface vessels float "
                         "to an equilibrium height")


ADAPTERS: dict[str, type[Vehicle]] = {}


class OneByOne:
    """Command rows applied by each vehicle's own ``command`` (row i to ``vehicles[i]``)."""

    def __init__(self, vehicles: list):
        self.vehicles = list(vehicles)

    def __call__(self, **command) -> None:
        from swarm_sim.api import command_rows

        for vehicle, row in zip(self.vehicles, command_rows(command, len(self.vehicles))):
            vehicle.command(**row)


def register_adapter(cls: type[Vehicle]) -> type[Vehicle]:
    """Class decorator: make an adapter available to models by its ``adapter_name``."""
    ADAPTERS[cls.adapter_name] = cls
    return cls


def achieved_block(vehicles: list) -> dict | None:
    """The vehicles' :attr:`Vehicle.achieved` as keyword -> (N,) in sorted keyword order (as
    :func:`swarm_sim.api.achieved_rows` makes them from the dicts), when they are the rows of
    one batched applier's last command in this order; else None."""
    first = vehicles[0]._achieved
    if type(first) is not tuple:
        return None
    keys, rows, _ = first
    if len(rows) != len(vehicles):
        return None
    for i, v in enumerate(vehicles):
        a = v._achieved
        if type(a) is not tuple or a[1] is not rows or a[2] != i:
            return None
    return {k: rows[:, j].copy() for j, k in sorted(enumerate(keys), key=lambda jk: jk[1])}
