"""One vehicle of a run: its adapter, navigation sensor, sonar and occupancy grid, controller and
target source, and what it reports (its signals).

At a control tick the agent observes itself (the sensor's noisy, delayed view of the true state,
plus the occupied cells near it if it maps with a sonar), broadcasts that observation (a hub adds
the references it relays), and, once the due messages are delivered, asks its controller for a
command, which the adapter saturates and applies (held until the next tick). A vehicle whose
law is evaluated with others' in one call (a :class:`~swarm_sim.runtime.groups.ControlGroup`)
has no controller of its own: its ``group`` and ``row`` say where its law lives.
"""

from __future__ import annotations

import functools
import inspect

import numpy as np

from swarm_sim.api import Controller, Message, Observation
from swarm_sim.comms.radio import LazyInbox
from swarm_sim.runtime.targets import time_only


class Agent:
    def __init__(self, vehicle_id: str, vehicle, sensor, controller: Controller | None, target,
                 sonar=None, grid=None, query_radius: float | None = None, relays: dict | None = None,
                 proximity=None, detectors: dict | None = None, book=None):
        """target: a target source ``(t, inbox) -> Target | None`` or None; relays: vehicle id ->
        path for the references this vehicle computes and sends (a hub); detectors: a mission's
        sensors, kind -> (sensor, Clusterer); book: the vehicle's ContactBook in a mission."""
        self.id = vehicle_id
        self.vehicle = vehicle
        self.sensor = sensor
        self.controller = controller
        self.target = target
        self.sonar = sonar
        self.grid = grid
        self.query_radius = query_radius
        self.relays = relays or {}
        self.proximity = proximity  # a ProximitySensor: nearby obstacles' closest points
        self.detectors = detectors or {}
        self.book = book
        self.nav_error = np.zeros(3)  # m: the last observation's position less the true one
        self._looks = 0
        self.sensor_signals: dict[str, float] = {}
        self._signals: dict[str, float] = {}  # the controller's and sensors' newest values
        self._pending = None  # a group law's signals not yet read: (arrays, row, sensors')
        self.group = None  # the ControlGroup evaluating this vehicle's law, if any
        self.row = -1  # this vehicle's row in its group
        self.native = None  # the NativeGroup ticking its group inside MuJoCo's step, if any

    @property
    def signals(self) -> dict[str, float]:
        """The law's and the sensors' newest values (name -> float). A group's law leaves its
        signal arrays here at each tick; the row is read out only when someone asks (the
        samples come at a fraction of the ticks)."""
        if self._pending is not None:
            arrays, row, sensors = self._pending
            self._pending = None
            out = {}
            for name, values in arrays.items():
                x = float(values[row])
                if x == x:  # NaN: nothing reported at this tick
                    out[name] = x
            out.update(sensors)
            self._signals = out
        return self._signals

    @signals.setter
    def signals(self, value: dict) -> None:
        self._pending = None
        self._signals = value

    def take_group_signals(self, arrays: dict, row: int) -> None:
        """Row ``row`` of a group law's signal arrays (name -> (N,)), with the sensors' values
        now, as this vehicle's newest signals."""
        self._pending = (arrays, row, dict(self.sensor_signals))

    @property
    def controlled(self) -> bool:
        """Whether a law commands this vehicle (its own controller or its group's)."""
        return self.controller is not None or self.group is not None

    def ping(self, t: float):
        """One sonar ping into the grid; returns the :class:`SonarPing`."""
        ping = self.sonar.ping(t)
        sig = self.sensor_signals
        sig["sonar_returns"] = float(len(ping.hits))
        sig["sonar_min_range"] = float(np.nanmin(ping.ranges)) if len(ping.hits) else np.nan
        if self.grid is not None:
            self.grid.update(ping)
            sig["occupied_cells"] = float(len(self.grid.occupied()))
        return ping

    def look(self, kind: str, t: float, state):
        """One look of the mission sensor ``kind`` from the true state; the detections go to its
        clusterer, whose new contacts enter the vehicle's book (and the returned Look)."""
        sensor, clusterer = self.detectors[kind]
        look = sensor.look(t, state.position, state.rotation, self.nav_error)
        self._looks += 1
        for centroid in clusterer.add(t, self._looks, look.detections):
            look.contacts.append(self.book.confirm(t, centroid, look.domain, kind))
        self.sensor_signals[f"{kind}_contacts"] = float(len(clusterer.confirmed))
        return look

    def cells_near(self, position) -> np.ndarray:
        """Occupied cell centres (k, 3) of the grid within the query radius of position."""
        return self.grid.occupied_near(position, self.query_radius)

    def observe(self, state) -> Observation:
        obs = self.sensor.observe(state)
        self.nav_error = obs.position - state.position
        obs.obstacles, obs.vehicles_near, obs.achieved = self.surroundings(state.position, obs.position)
        return obs

    def surroundings(self, position, estimate, proximity=None):
        """What the vehicle senses beside its navigation state, at its true ``position`` (m),
        placed at its ``estimate``: (obstacle points (k, 3) or None, other vehicles' near
        sides (k, 3) or None, the allocation's achieved command or None). proximity: its
        proximity sensor's (points, vehicles) already sensed (:func:`sense_rows`)."""
        obstacles = near = None
        achieved = dict(self.vehicle.achieved) if self.vehicle.achieved is not None else None
        if self.grid is not None:
            obstacles = self.cells_near(position)
            self.sensor_signals["occupied_cells_near"] = float(len(obstacles))
        if self.proximity is not None:  # measured relative to the vehicle, placed at its estimate
            if proximity is None:
                proximity = (self.proximity.nearest_points(position),
                             self.proximity.nearest_vehicles(position))
            rel, rel_v = proximity[0] - position, proximity[1] - position
            obstacles = estimate[None, :] + rel
            near = estimate[None, :] + rel_v
            self.sensor_signals["obstacles_near"] = float(len(rel))
            self.sensor_signals["vehicles_near"] = float(len(rel_v))
        return obstacles, near, achieved

    def relayed(self, t: float) -> dict | None:
        """The references this vehicle relays at t (s) as a hub (vehicle id -> Target), or None."""
        return {v: path(t) for v, path in self.relays.items()} if self.relays else None

    def message(self, t: float, position, velocity, heading: float, references=None) -> Message:
        """The vehicle's broadcast at t (s): its observed position (m), velocity (m/s) and
        heading (rad), with what its hub relays (``references``, else computed here), its law
        adds and its book knows."""
        if references is None:
            references = self.relayed(t)
        payload = {"references": references} if references else {}
        if self.controller is not None:
            payload.update(self.controller.broadcast(t))
        elif self.group is not None:
            payload.update(self.group.payload(self.row, t))
        if self.book is not None and self.book.known:
            payload["contacts"] = self.book.payload()
        return Message(self.id, t, position, velocity, heading, payload)

    @property
    def prepare_reads_inbox(self) -> bool:
        """Whether :meth:`prepare` reads the inbox (a book, or a target heard over the comms)."""
        if self.book is not None:
            return True
        return self.target is not None and self.controlled and not time_only(self.target)

    def prepare(self, t: float, inbox: dict[str, Message]):
        """Before the law runs at tick t (s): a mission vehicle's book takes in the contacts
        heard; returns the vehicle's target (None without a target source or a law)."""
        if self.book is not None:
            self.book.merge(inbox, t)
        if self.target is None or not self.controlled:
            return None
        return self.target(t, inbox)

    def apply(self, command: dict, signals: dict) -> None:
        """The law's command to the adapter (saturated, held until the next tick) and its
        signals, with the sensors', as this vehicle's newest."""
        self.vehicle.command(**command)
        self.take_signals(signals)

    def take_signals(self, signals: dict) -> None:
        """The law's signals at this tick, with the sensors', as this vehicle's newest."""
        self.signals = dict(signals)
        self.signals.update(self.sensor_signals)

    def act(self, t: float, obs: Observation, inbox: dict[str, Message]) -> dict | None:
        """The own controller's command (applied by the adapter), or None without one."""
        command = self.decide(t, obs, inbox)
        if command is not None:
            self.vehicle.command(**command)
        return command

    def decide(self, t: float, obs: Observation, inbox: dict[str, Message]) -> dict | None:
        """:meth:`act` but for applying the command: the own controller's command at tick t
        (s) with its signals taken, or None without one (the sensors' signals taken)."""
        target = self.prepare(t, inbox)
        if self.controller is None:
            signals = self.signals
            signals.update(self.sensor_signals)
            return None
        # the law's own dict: a fresh one from compiled radio (filled when read), else a copy
        command = self.controller.step(t, obs, inbox if type(inbox) is LazyInbox else dict(inbox),
                                       target)
        self.take_signals(self.controller.signals)
        return command


@functools.cache
def _keywords(adapter: type) -> frozenset:
    """The keywords an adapter's ``command`` takes."""
    return frozenset(list(inspect.signature(adapter.command).parameters)[1:])


class CommandAppliers:
    """The commands of several vehicles' own laws at one tick, applied together: the vehicles
    of one adapter giving the same keywords (numbers each) through the adapter's batched
    applier (``batch_commands``: bit for bit each vehicle's ``command``), the others one by one.
    The appliers are kept per set of vehicles and keywords."""

    def __init__(self):
        self._made: dict = {}

    def apply(self, decided: list) -> None:
        """decided: (vehicle, command keyword -> value) pairs."""
        if len(decided) == 1:
            vehicle, command = decided[0]
            vehicle.command(**command)
            return
        sets: dict = {}
        for vehicle, command in decided:
            if not all(isinstance(v, (float, int)) for v in command.values()):
                vehicle.command(**command)  # vectors: its own command
                continue
            sets.setdefault((type(vehicle), tuple(command)), []).append((vehicle, command))
        for (cls, keys), rows in sets.items():
            if len(rows) == 1 or not set(keys) <= _keywords(cls):  # (its command says what's wrong)
                for vehicle, command in rows:
                    vehicle.command(**command)
                continue
            ids = (keys, *(v.id for v, _ in rows))
            applier = self._made.get(ids)
            if applier is None:
                applier = self._made[ids] = cls.batch_commands([v for v, _ in rows])
            applier(**{k: np.array([c[k] for _, c in rows], float) for k in keys})

