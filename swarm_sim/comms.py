"""The communication graph: who hears whom, with delay and packet loss.

Each vehicle broadcasts its observed state at its control ticks (at most once per ``interval``
s, like an acoustic modem's time slots); a message on edge sender -> receiver is dropped with
probability ``loss`` (drawn from the run's generator) or delivered ``delay`` s later, plus
range / ``sound_speed`` for acoustic links (the range between the true positions at sending). A
receiver keeps the newest delivered message of each neighbour.
"""

from __future__ import annotations

import heapq
import itertools

import numpy as np

from swarm_sim.api import Message


def edges_for(config, ids: list[str], leader: str | None) -> list[tuple[str, str]]:
    """Directed edges (sender, receiver) of a named topology or an explicit list."""
    t = config.topology
    if t == "edges":
        return [tuple(e) for e in config.edges]
    if t == "complete":
        return [(a, b) for a in ids for b in ids if a != b]
    if t == "star":
        hub = config.hub or leader or ids[0]
        out = [(hub, b) for b in ids if b != hub]
        return out if config.directed else out + [(b, a) for a, b in out]
    order = config.order or ids
    pairs = list(zip(order, order[1:]))
    if t == "ring" and len(order) > 2:
        pairs.append((order[-1], order[0]))
    return pairs if config.directed else pairs + [(b, a) for a, b in pairs]


class CommGraph:
    def __init__(self, config, ids: list[str], leader: str | None, rng: np.random.Generator):
        self.delay, self.loss, self.rng = config.delay, config.loss, rng
        self.sound_speed, self.interval = config.sound_speed, config.interval
        self._last_sent: dict[str, float] = {}
        self.edges = edges_for(config, ids, leader)
        self.receivers = {vid: [b for a, b in self.edges if a == vid] for vid in ids}
        self.inbox: dict[str, dict[str, Message]] = {vid: {} for vid in ids}
        self._queue: list = []
        self._count = itertools.count()
        self.sent = self.dropped = 0

    def due(self, sender: str, t: float) -> bool:
        """Whether ``sender`` may broadcast at time t (s) under the modem interval."""
        last = self._last_sent.get(sender)
        return last is None or t - last >= self.interval - 1e-9

    def broadcast(self, msg: Message, positions: dict | None = None) -> None:
        """Send msg to the sender's receivers; positions (id -> true position, m) give the
        acoustic travel time when ``sound_speed`` is set. Skipped if the interval has not passed."""
        if not self.due(msg.sender, msg.t_sent):
            return
        self._last_sent[msg.sender] = msg.t_sent
        for receiver in self.receivers[msg.sender]:
            self.sent += 1
            if self.loss and self.rng.random() < self.loss:
                self.dropped += 1
                continue
            delay = self.delay
            if self.sound_speed and positions is not None:
                delay += float(np.linalg.norm(positions[receiver] - positions[msg.sender])) / self.sound_speed
            heapq.heappush(self._queue, (msg.t_sent + delay, next(self._count), receiver, msg))

    def deliver(self, t: float) -> None:
        """Move every message due by time t (s) into its receiver's inbox."""
        while self._queue and self._queue[0][0] <= t + 1e-12:
            _, _, receiver, msg = heapq.heappop(self._queue)
            box = self.inbox[receiver]
            old = box.get(msg.sender)
            if old is None or old.t_sent <= msg.t_sent:
                box[msg.sender] = msg
