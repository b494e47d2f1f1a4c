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
t_k + max_interval (a heartbeat, if given). The rule is kept per network the vehicle talks on
(each network's receivers predict from the last message it carried): a network that did not
take a message (its modem interval not yet passed) is still due at the next tick.
"""

from __future__ import annotations

import numpy as np

EPS = 1e-9  # s


class EventTriggered:
    """One vehicle's event-triggered broadcasting (:class:`BroadcastConfig` keys, m, m/s, s).
    Each network it talks on keeps its own last message (its receivers predict from what they
    were sent): an event on one network is not one on another whose interval refused it."""

    def __init__(self, config):
        self.threshold = config.threshold
        self.velocity_threshold = config.velocity_threshold
        self.min_interval, self.max_interval = config.min_interval, config.max_interval
        self.last: dict = {}  # network -> (t_k, position, velocity, references, contacts) last sent
        self.events = 0  # ticks at which it sent (on one network or more)
        self.held = 0  # ticks at which it sent on none

    def due(self, t: float, position, velocity, references: dict | None, contacts: int = 0,
            networks=("comms",)) -> list:
        """The networks on which the vehicle broadcasts at t (s) with this observed state, these
        relayed references (vehicle id -> Target) and this many contacts in its book."""
        out = [n for n in networks if self._due(self.last.get(n), t, position, velocity, references,
                                                contacts)]
        if not out:
            self.held += 1
        return out

    def _due(self, last, t, position, velocity, references, contacts) -> bool:
        if last is None:
            return True
        t0, p0, v0, refs0, known = last
        age = t - t0
        if age < self.min_interval - EPS:
            return False
        if self.max_interval is not None and age >= self.max_interval - EPS:
            return True
        if contacts > known:
            return True
        if self._drifted(position, velocity, p0, v0, None, age):
            return True
        for vid, ref in (references or {}).items():
            old = refs0.get(vid)
            if old is None or self._drifted(np.asarray(ref.position), np.asarray(ref.velocity),
                                            old.position, old.velocity, old.acceleration, age):
                return True
        return False

    def _drifted(self, p, v, p0, v0, a0, age: float) -> bool:
        """Whether a state (p m, v m/s) has left the prediction from (p0, v0, a0) age s ago."""
        if self.threshold is not None:
            d = p - p0 - v0 * age
            if a0 is not None:
                d = d - 0.5 * a0 * age * age
            if _square(d) > self.threshold * self.threshold:
                return True
        if self.velocity_threshold is not None:
            dv = v - v0 if a0 is None else v - v0 - a0 * age
            if _square(dv) > self.velocity_threshold * self.velocity_threshold:
                return True
        return False

    def sent(self, t: float, position, velocity, references: dict | None, contacts: int = 0,
             networks=("comms",)) -> None:
        """The message at t went out on these networks: what their receivers now predict from."""
        if not networks:
            self.held += 1
            return
        record = (t, np.array(position, float), np.array(velocity, float), dict(references or {}),
                  contacts)
        for n in networks:
            self.last[n] = record
        self.events += 1


def _square(d) -> float:
    """d^T d of a 3-vector, summed in compiled radio's order (swarm_sim.native.radio)."""
    return float(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])


def policies(scenario) -> dict:
    """vehicle id -> its EventTriggered policy, for the vehicles that broadcast on events."""
    default = scenario.communication.broadcast
    out = {}
    for vid, v in scenario.vehicles.items():
        cfg = v.broadcast or default
        if cfg.policy == "event_triggered":
            out[vid] = EventTriggered(cfg)
    return out
