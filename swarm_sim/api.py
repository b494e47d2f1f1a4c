"""What a controller sees and returns: the only part of swarm-sim a controller imports.

A controller is a plain class: ``reset()``, and ``step(t, obs, neighbours, target) -> command``,
where the command is a dict of the vehicle adapter's keyword arguments in physical units
(``{"thrust": 14.7, "torque": (0, 0, 0)}``, ``{"force_x": 60.0, "torque_z": 2.0}`` ...). It keeps
its own state and exposes the signals worth plotting in ``self.signals`` (name -> float).
Controllers work in the world ENU / body FLU frames of the observations unless their paper says
otherwise, converting with :mod:`swarm_sim.frames` at their boundary. Nothing here imports MuJoCo.

Parameters are typed by their defaults (a float default takes a finite number, a list default a
list of the same length and element types, a bool a bool, a string a string); ``param_types``
gives the type where a default cannot (``None``, a fixed set of strings), ``bounds`` the allowed
closed ranges. A scenario's ``controller.params`` are checked against them when the run is built,
so a wrong type, an unknown name or a value out of range is an input error, not a crash mid-run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Annotated, Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, Strict, ValidationError, create_model

__all__ = ["BatchController", "CONTROLLERS", "Controller", "Message", "Number", "Observation",
           "ObservationBatch", "ParameterError", "RowView", "Target", "TargetBatch", "command_rows",
           "register", "signal_rows", "wrap"]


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
    # obstacle points near the vehicle (k, 3), world ENU, m: the centres of the occupied cells
    # of its own obstacle map (a sonar and an occupancy grid), or the closest surface point of
    # each obstacle within a proximity sensor's range; None for vehicles with neither
    obstacles: np.ndarray | None = None
    # the near side of other vehicles within a proximity sensor's range (k, 3), world ENU, m
    vehicles_near: np.ndarray | None = None
    # what the vehicle's thrust allocation realised of the last command, in the command's
    # keywords and units (N, N m; steady-state thrust, before the thrusters' lag), for vehicles
    # whose allocation reports it: a controller's anti-windup and disturbance observer need it
    achieved: dict | None = None

    @property
    def heading(self) -> float:
        return float(self.rpy[2])


@dataclass
class Message:
    """What a vehicle broadcasts (its own observation) and a neighbour receives; a hub adds the
    references it relays in ``payload`` (``{"references": {vehicle id: Target}}``) and the
    controller what its :meth:`Controller.broadcast` returns (e.g. an observer's estimate)."""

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


@dataclass
class ObservationBatch:
    """The observations of a group of vehicles at tick t (s), one row per vehicle in ``ids``:
    the fields of :class:`Observation` stacked, (N, 3) each. ``obstacles`` and
    ``vehicles_near`` are (N, K, 3) padded with NaN rows (K the largest count of the group) or
    None; ``achieved`` maps each command keyword to (N,) (NaN where a vehicle reports none).
    ``measured`` (N,) is when each row was measured (s): t itself unless a sensor is delayed
    (an :class:`Observation`'s ``t``), so a message's age at row i is measured[i] - t_sent."""

    t: float
    ids: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    rpy: np.ndarray
    vel_body: np.ndarray
    omega_body: np.ndarray
    obstacles: np.ndarray | None = None
    vehicles_near: np.ndarray | None = None
    achieved: dict | None = None
    measured: np.ndarray | None = None

    def __post_init__(self):
        if self.measured is None:
            self.measured = np.full(len(self.ids), float(self.t))

    @property
    def heading(self) -> np.ndarray:
        return self.rpy[:, 2]

    @classmethod
    def stack(cls, ids, observations: list[Observation]) -> ObservationBatch:
        """The batch of per-vehicle observations (the same t)."""
        def rows(name):
            return np.array([getattr(o, name) for o in observations], float).reshape(-1, 3)

        return cls(float(observations[0].t), tuple(ids), rows("position"), rows("velocity"),
                   rows("rpy"), rows("vel_body"), rows("omega_body"),
                   padded([o.obstacles for o in observations]),
                   padded([o.vehicles_near for o in observations]),
                   achieved_rows([o.achieved for o in observations]),
                   np.array([o.t for o in observations], float))


def achieved_rows(achieved: list) -> dict | None:
    """Per-vehicle ``achieved`` dicts (or None) as keyword -> (N,), NaN where one lacks it;
    None if no vehicle reports any."""
    if all(a is None for a in achieved):
        return None
    keys = sorted({k for a in achieved if a for k in a})
    return {k: np.array([(a or {}).get(k, np.nan) for a in achieved]) for k in keys}


def padded(points: list) -> np.ndarray | None:
    """(N, K, 3) of per-vehicle point sets (k_i, 3) or None, padded with NaN rows."""
    if all(p is None for p in points):
        return None
    k = max((len(p) for p in points if p is not None), default=0)
    out = np.full((len(points), k, 3), np.nan)
    for i, p in enumerate(points):
        if p is not None and len(p):
            out[i, :len(p)] = p
    return out


@dataclass
class TargetBatch:
    """Where each vehicle of a group should be: ``valid`` (N,) False where it has no target;
    position (N, 3, m), velocity (N, 3, m/s), acceleration (N, 3, m/s^2), heading (N,, rad,
    NaN where the target has none). Rows without a target are zeros (heading NaN)."""

    valid: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    heading: np.ndarray
    acceleration: np.ndarray

    @classmethod
    def stack(cls, targets: list[Target | None]) -> TargetBatch:
        n = len(targets)
        out = cls(np.zeros(n, bool), np.zeros((n, 3)), np.zeros((n, 3)), np.full(n, np.nan),
                  np.zeros((n, 3)))
        for i, tg in enumerate(targets):
            if tg is None:
                continue
            out.valid[i] = True
            out.position[i], out.velocity[i] = tg.position, tg.velocity
            out.acceleration[i] = tg.acceleration
            if tg.heading is not None:
                out.heading[i] = tg.heading
        return out


class ParameterError(ValueError):
    """A controller parameter that does not fit its declaration; ``name`` is the parameter."""

    def __init__(self, name: str, message: str):
        self.name, self.message = name, message
        super().__init__(f"{name}: {message}" if name else message)


Number = Annotated[float, Strict()]  # a parameter type: int or float, never a bool or a string


def _type_of(default: Any):
    """The parameter type a default implies (fixed-length tuples for lists)."""
    if isinstance(default, bool):
        return Annotated[bool, Strict()]
    if isinstance(default, int):
        return Annotated[int, Strict()]
    if isinstance(default, float):
        return Number
    if isinstance(default, str):
        return Annotated[str, Strict()]
    if isinstance(default, (list, tuple)) and default:
        return tuple[tuple(_type_of(x) for x in default)]
    raise TypeError(f"cannot infer a parameter type from the default {default!r}; "
                    "declare it in param_types")


class Parameterised:
    """Typed parameters by name with defaults, shared by :class:`Controller` and
    :class:`BatchController`.

    Subclasses set ``defaults`` (name -> value), optionally ``param_types`` (name -> type, for
    defaults of None or a fixed set of strings via ``typing.Literal``) and ``bounds``
    (name -> (low, high), either None; checked on every element of a list), and ``outputs``: the
    command keywords ``step`` returns (override :meth:`command_keywords` if they depend on the
    parameters)."""

    defaults: ClassVar[dict] = {}
    param_types: ClassVar[dict] = {}
    bounds: ClassVar[dict] = {}
    outputs: ClassVar[tuple[str, ...]] = ()
    type_name: ClassVar[str] = ""

    @classmethod
    def params_model(cls) -> type[BaseModel]:
        """The pydantic model of this controller's parameters (built once per class)."""
        if cls.__dict__.get("_params_model") is None:
            fields = {}
            for name, default in cls.defaults.items():
                typ = cls.param_types.get(name) or _type_of(default)
                fields[name] = (typ, Field(default))
            cls._params_model = create_model(
                f"{cls.__name__}Params", __config__=ConfigDict(extra="forbid", allow_inf_nan=False,
                                                                 validate_default=True),
                **fields)
        return cls._params_model

    @classmethod
    def check_params(cls, params: dict) -> dict:
        """The full parameter set (defaults filled in), or :class:`ParameterError`."""
        unknown = sorted(set(params) - set(cls.defaults))
        if unknown:
            raise ParameterError(unknown[0], f"unknown parameter of {cls.type_name or cls.__name__}; "
                                 f"known: {', '.join(sorted(cls.defaults))}")
        try:
            values = cls.params_model().model_validate(params).model_dump()
        except ValidationError as exc:
            err = exc.errors()[0]
            loc = [str(p) for p in err["loc"]]
            default = cls.defaults.get(loc[0])
            if err["type"] in ("missing", "too_long") and len(loc) > 1:
                raise ParameterError(loc[0], f"expected {len(default)} values like the default "
                                     f"{default!r}") from None
            got = err.get("input")
            shown = repr(got) if not isinstance(got, (dict, list)) else type(got).__name__
            raise ParameterError(".".join(loc), f"{err['msg']} (got {shown}; default "
                                 f"{default!r})") from None
        for name, (lo, hi) in cls.bounds.items():
            x = values[name]
            if x is None:
                continue
            flat = np.ravel(np.asarray(x, float))
            if (lo is not None and np.any(flat < lo)) or (hi is not None and np.any(flat > hi)):
                rng = f"[{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}]"
                raise ParameterError(name, f"{x!r} is outside the allowed range {rng}")
        return cls.validate_params(values)

    @classmethod
    def validate_params(cls, p: dict) -> dict:
        """Cross-parameter checks of a subclass (raise :class:`ParameterError`); returns p."""
        return p

    @classmethod
    def command_keywords(cls, params: dict) -> set[str]:
        """The command keywords ``step`` returns with these (checked) parameters."""
        return set(cls.outputs)



class Controller(Parameterised):
    """A per-vehicle law: typed parameters (:class:`Parameterised`), a fixed control period
    ``dt`` (s), ``step`` for one vehicle at a tick."""

    def __init__(self, vehicle_id: str, params: dict | None = None, dt: float = 0.02):
        self.vehicle_id = vehicle_id
        self.p = self.check_params(params or {})
        self.dt = float(dt)
        self.signals: dict[str, float] = {}
        self.reset()

    def reset(self) -> None:  # pragma: no cover - subclasses keep state
        pass

    def step(self, t: float, obs: Observation, neighbours: dict[str, Message],
             target: Target | None) -> dict:  # pragma: no cover - abstract
        raise NotImplementedError

    def broadcast(self, t: float) -> dict:
        """What this controller adds to its vehicle's message at time t (s), e.g. an observer's
        state for its neighbours (``Message.payload``); called before :meth:`step` at a tick."""
        return {}


class BatchController(Parameterised):
    """A law for a group of vehicles of one controller type and rate, evaluated once per tick
    for all of them in arrays: row i of every input and output is vehicle ``ids[i]``.

    Parameters are checked per vehicle as a :class:`Controller`'s are and kept as rows:
    ``self.p[name]`` is (N,) for a number, (N, n) for a list of n, a list for strings and None.
    ``step(t, obs, inbox, targets)`` takes an :class:`ObservationBatch`, the group's inboxes (a
    list of each vehicle's newest message per sender) and a :class:`TargetBatch`, and returns
    the command keywords as (N,) arrays; ``self.signals`` maps names to (N,) arrays, NaN where a
    vehicle reports nothing at this tick."""

    def __init__(self, ids, params: list[dict], dt: float = 0.02):
        self.ids = tuple(ids)
        checked = [self.check_params(p or {}) for p in params]
        self.params = checked
        self.p = {k: _rows([c[k] for c in checked]) for k in self.defaults}
        self.dt = float(dt)
        self.signals: dict[str, np.ndarray] = {}
        self.reset()

    def reset(self) -> None:  # pragma: no cover - subclasses keep state
        pass

    def step(self, t: float, obs: ObservationBatch, inbox: list[dict[str, Message]],
             targets: TargetBatch) -> dict[str, np.ndarray]:  # pragma: no cover - abstract
        raise NotImplementedError

    def broadcast(self, t: float) -> list[dict]:
        """What each vehicle's law adds to its message at time t (s), one dict per row."""
        return [{} for _ in self.ids]


def command_rows(command: dict, n: int) -> list[dict]:
    """A batched law's command (keyword -> (N,) or (N, k) array) as one dict per row: floats,
    and tuples of floats for vector keywords."""
    rows = [{} for _ in range(n)]
    for key, value in command.items():
        value = np.asarray(value, float)
        items = value.tolist()
        if value.ndim == 1:
            for row, x in zip(rows, items):
                row[key] = x
        else:
            for row, x in zip(rows, items):
                row[key] = tuple(x)
    return rows


def signal_rows(signals: dict, n: int) -> list[dict]:
    """A batched law's signals (name -> (N,), NaN where a vehicle reports none) per row."""
    rows = [{} for _ in range(n)]
    for name, value in signals.items():
        for row, x in zip(rows, np.asarray(value, float).tolist()):
            if x == x:  # not NaN
                row[name] = x
    return rows


class RowView(Controller):
    """A per-vehicle :class:`Controller` that is row 0 of a batch of one of its ``batched``
    law: one implementation serves both paths. The parameters' declaration is the batched
    law's; a subclass names it (``batched = MyLawBatch``) and is registered as usual."""

    batched: ClassVar[type[BatchController]]

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        b = cls.__dict__.get("batched")
        if b is not None:
            cls.defaults, cls.param_types, cls.bounds, cls.outputs = (
                b.defaults, b.param_types, b.bounds, b.outputs)
            cls.command_keywords, cls.validate_params = b.command_keywords, b.validate_params

    def reset(self) -> None:
        self.law = self.batched((self.vehicle_id,), [self.p], self.dt)

    def step(self, t, obs, neighbours, target) -> dict:
        out = self.law.step(t, ObservationBatch.stack((self.vehicle_id,), [obs]), [neighbours],
                            TargetBatch.stack([target]))
        self.signals = signal_rows(self.law.signals, 1)[0]
        return command_rows(out, 1)[0]

    def broadcast(self, t: float) -> dict:
        return self.law.broadcast(t)[0]


def _rows(values: list):
    """Per-vehicle parameter values as rows: a float array for numbers and lists of numbers,
    the list itself otherwise (strings, None)."""
    def numeric(v):
        if isinstance(v, (list, tuple)):
            return all(numeric(x) for x in v)
        return isinstance(v, (int, float)) and not isinstance(v, bool)

    return np.array(values, float) if all(numeric(v) for v in values) else list(values)


CONTROLLERS: dict[str, type[Controller]] = {}


def register(name: str):
    """Class decorator: make a controller available to scenarios as ``controller.type: name``."""

    def deco(cls):
        if not (isinstance(cls, type) and issubclass(cls, Controller)):
            raise TypeError(f"register({name!r}): {cls!r} is not a Controller subclass")
        cls.type_name = name
        cls._params_model = None
        CONTROLLERS[name] = cls
        return cls

    return deco


def wrap(a: float) -> float:
    """Angle wrapped to (-pi, pi] (rad), as a float (:func:`swarm_sim.frames.wrap_angle` for one
    angle, in Python's float arithmetic: its modulo has numpy's sign convention)."""
    return math.pi - (math.pi - float(a)) % (2 * math.pi)
