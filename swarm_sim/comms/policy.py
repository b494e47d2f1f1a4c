"""When a vehicle broadcasts: at every control tick (periodic, no object), or on an event.

Event-triggered broadcasting (the rule of Seyboth, Dimarogonas & Johansson, "Event-based
broadcasting for multi-agent average consensus", Automatica 49, 2013, with the state predicted
from the last broadcast as in Heemels, Johansson & Tabuada, "An introduction to event-triggered
and self-triggered control", IEEE CDC 2012): a vehicle's receivers predict its position from its
last message, p_k + v_k (t - t_k) (as the laws and the formation slots dead-reckon it), and a
hub's relayed references with their own velocity and acceleration (second order, as the
vehicles following them do). The vehicle broadcasts again when

    ||p(t) - p_k - v_k (t - t_k)|| > threshold   or   ||v(t) - v_k|| > velocity_threshold

for its own observed state or any relayed reference, or when it knows contacts its last message
did not carry (a search mission's book: news no receiver can predict), but not before t_k + min_interval (a
minimum inter-event time, so events cannot accumulate: no Zeno behaviour) and at the latest at
t_k + max_interval (a heartbeat, if given). A message no network takes (a modem interval not
yet passed) is not an event: the vehicle tries again at its next tick.
"""

from __future__ import annotations

import numpy as np

EPS = 1e-9  # s


class EventTriggered:
    """One vehicle's event-triggered broadcasting (:class:`BroadcastConfig` keys, m, m/s, s)."""

    def __init__(self, config):
        self.threshold = config.threshold
        self.velocity_threshold = config.velocity_threshold
        self.min_interval, self.max_interval = config.min_interval, config.max_interval
        self.last = None  # (t_k, position, velocity, references) of the last message sent
        self.contacts = 0  # contacts its last message carried
        self.events = 0  # messages sent
        self.held = 0  # ticks at which it did not broadcast

    def due(self, t: float, position, velocity, references: dict | None, contacts: int = 0) -> bool:
        """Whether the vehicle broadcasts at t (s) with this observed state, these relayed
        references (vehicle id -> Target) and this many contacts in its book."""
        if self.last is None:
            return True
        t0, p0, v0, refs0 = self.last
        age = t - t0
        if age < self.min_interval - EPS:
            return self._hold()
        if self.max_interval is not None and age >= self.max_interval - EPS:
            return True
        if contacts > self.contacts:
            return True
        if self._drifted(position, velocity, p0, v0, None, age):
            return True
        for vid, ref in (references or {}).items():
            old = refs0.get(vid)
            if old is None or self._drifted(np.asarray(ref.position), np.asarray(ref.velocity),
                                            old.position, old.velocity, old.acceleration, age):
                return True
        return self._hold()

    def _drifted(self, p, v, p0, v0, a0, age: float) -> bool:
        """Whether a state (p m, v m/s) has left the prediction from (p0, v0, a0) age s ago."""
        if self.threshold is not None:
            d = p - p0 - v0 * age
            if a0 is not None:
                d = d - 0.5 * a0 * age * age
            if d @ d > self.threshold * self.threshold:
                return True
        if self.velocity_threshold is not None:
            dv = v - v0 if a0 is None else v - v0 - a0 * age
            if dv @ dv > self.velocity_threshold * self.velocity_threshold:
                return True
        return False

    def _hold(self) -> bool:
        self.held += 1
        return False

    def sent(self, t: float, position, velocity, references: dict | None, contacts: int = 0) -> None:
        """The message at t went out: it is what the receivers now predict from."""
        self.last = (t, np.array(position, float), np.array(velocity, float), dict(references or {}))
        self.contacts = contacts
        self.events += 1


def policies(scenario) -> dict:
    """vehicle id -> its EventTriggered policy, for the vehicles that broadcast on events."""
    default = scenario.communication.broadcast
    out = {}
    for vid, v in scenario.vehicles.items():
        cfg = v.broadcast or default
        if cfg.policy == "event_triggered":
            out[vid] = EventTriggered(cfg)
    return out
