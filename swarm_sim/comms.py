"""The communication graph: who hears whom, with delay and packet loss.

Each vehicle broadcasts its observed state at its control ticks; a message on edge
sender -> receiver is dropped with probability ``loss`` (drawn from the run's generator) or
delivered ``delay`` s later. A receiver keeps the newest delivered message of each neighbour.
"""

from __future__ import annotations

import heapq
import itertools

import numpy as np

from controllers.registry import Message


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
        self.edges = edges_for(config, ids, leader)
        self.receivers = {vid: [b for a, b in self.edges if a == vid] for vid in ids}
        self.inbox: dict[str, dict[str, Message]] = {vid: {} for vid in ids}
        self._queue: list = []
        self._count = itertools.count()
        self.sent = self.dropped = 0

    def broadcast(self, msg: Message) -> None:
        for receiver in self.receivers[msg.sender]:
            self.sent += 1
            if self.loss and self.rng.random() < self.loss:
                self.dropped += 1
                continue
            heapq.heappush(self._queue, (msg.t_sent + self.delay, next(self._count), receiver, msg))

    def deliver(self, t: float) -> None:
        """Move every message due by time t (s) into its receiver's inbox."""
        while self._queue and self._queue[0][0] <= t + 1e-12:
            _, _, receiver, msg = heapq.heappop(self._queue)
            box = self.inbox[receiver]
            old = box.get(msg.sender)
            if old is None or old.t_sent <= msg.t_sent:
                box[msg.sender] = msg
