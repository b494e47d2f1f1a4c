"""The controller interface and registry.

A controller is a plain class: ``reset()``, and ``step(t, obs, neighbours, target) -> command``,
where the command is a dict of the vehicle adapter's keyword arguments in physical units
(``{"thrust": 14.7, "torque": (0, 0, 0)}``, ``{"force_x": 60.0, "torque_z": 2.0}`` ...). It keeps
its own state and exposes the signals worth plotting in ``self.signals`` (name -> float).
Controllers work in the world ENU / body FLU frames of the observations unless their paper says
otherwise, converting with :mod:`swarm_sim.frames` at their boundary. They never import MuJoCo.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Observation:
    """What a vehicle's sensors report at time t (s): ENU position (m), world velocity (m/s),
    zyx roll/pitch/yaw (rad), body FLU velocity (m/s) and rates (rad/s)."""

    t: float
    position: np.ndarray
    velocity: np.ndarray
    rpy: np.ndarray
    vel_body: np.ndarray
    omega_body: np.ndarray
    # centres (k, 3) of the occupied cells of the vehicle's own obstacle map near it (world ENU,
    # m), for vehicles with a sonar and an occupancy grid; None for the others
    obstacles: np.ndarray | None = None

    @property
    def heading(self) -> float:
        return float(self.rpy[2])


@dataclass
class Message:
    """What a vehicle broadcasts (its own observation) and a neighbour receives; a hub adds the
    references it relays in ``payload`` (``{"references": {vehicle id: Target}}``)."""

    sender: str
    t_sent: float
    position: np.ndarray
    velocity: np.ndarray
    heading: float
    payload: dict = field(default_factory=dict)


@dataclass
class Target:
    """Where a vehicle should be: position (m), velocity (m/s), optional heading (rad, ENU)."""

    position: np.ndarray
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    heading: float | None = None
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))


class Controller:
    """Base class: parameters by name with defaults, a fixed control period ``dt`` (s)."""

    defaults: dict = {}

    def __init__(self, vehicle_id: str, params: dict | None = None, dt: float = 0.02):
        unknown = set(params or {}) - set(self.defaults)
        if unknown:
            raise ValueError(f"controller {type(self).__name__} for {vehicle_id!r}: unknown "
                             f"parameter(s) {', '.join(sorted(unknown))}; known: "
                             f"{', '.join(sorted(self.defaults))}")
        self.vehicle_id = vehicle_id
        self.p = {**self.defaults, **(params or {})}
        self.dt = float(dt)
        self.signals: dict[str, float] = {}
        self.reset()

    def reset(self) -> None:  # pragma: no cover - subclasses keep state
        pass

    def step(self, t: float, obs: Observation, neighbours: dict[str, Message],
             target: Target | None) -> dict:  # pragma: no cover - abstract
        raise NotImplementedError


CONTROLLERS: dict[str, type[Controller]] = {}


def register(name: str):
    """Class decorator: make a controller available to scenarios as ``controller.type: name``."""

    def deco(cls):
        cls.type_name = name
        CONTROLLERS[name] = cls
        return cls

    return deco


def make(name: str, vehicle_id: str, params: dict, dt: float) -> Controller:
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; available: {', '.join(sorted(CONTROLLERS))}")
    return CONTROLLERS[name](vehicle_id, params, dt)


def wrap(a: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return float(np.pi - np.mod(np.pi - a, 2 * np.pi))
