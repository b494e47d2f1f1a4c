"""The communication graph: who hears whom, with delay and packet loss, over one network or
several (a radio net among the drone and the boats, an acoustic one under water).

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


class Network:
    """One medium's links: its edges, delay, loss, acoustic travel time and modem slots, and the
    messages it sent and dropped."""

    def __init__(self, config, ids: list[str], leader: str | None):
        members = ids if config.members == "all" else [v for v in ids if v in config.members]
        self.name = config.name
        self.delay, self.loss = config.delay, config.loss
        self.sound_speed, self.interval = config.sound_speed, config.interval
        self.edges = edges_for(config, members, leader if leader in members else None)
        self.receivers = {vid: [b for a, b in self.edges if a == vid] for vid in ids}
        self._last_sent: dict[str, float] = {}
        self.sent = self.dropped = 0

    def take_slot(self, sender: str, t: float) -> bool:
        """Whether ``sender`` has receivers here and may broadcast at time t (s) under the modem
        interval; if so, the slot is taken (its next one is ``interval`` s later)."""
        last = self._last_sent.get(sender)
        if not self.receivers[sender] or (last is not None and t - last < self.interval - 1e-9):
            return False
        self._last_sent[sender] = t
        return True


class CommGraph:
    """The networks of a run (one, or several with their own media) and every vehicle's inbox."""

    def __init__(self, config, ids: list[str], leader: str | None, rng: np.random.Generator):
        self.rng = rng
        self.networks = [Network(n, ids, leader) for n in config.all_networks()]
        self.edges = [e for n in self.networks for e in n.edges]
        self.inbox: dict[str, dict[str, Message]] = {vid: {} for vid in ids}
        self._queue: list = []
        self._count = itertools.count()

    @property
    def acoustic(self) -> bool:
        """Whether a network's delay depends on range (it needs the true positions)."""
        return any(n.sound_speed for n in self.networks)

    @property
    def sent(self) -> int:
        return sum(n.sent for n in self.networks)

    @property
    def dropped(self) -> int:
        return sum(n.dropped for n in self.networks)

    def broadcast(self, msg: Message, positions: dict | None = None) -> None:
        """Send msg to the sender's receivers on each network whose modem interval has passed;
        positions (id -> true position, m) give the acoustic travel time where ``sound_speed`` is
        set. Each network draws its losses from the run's one generator, in network order, one
        draw per receiver. The receivers a message reaches with one delay share one queue entry
        (a constant-delay network's: all of them), so the queue holds a few entries per tick
        rather than one per edge; it delivers in the same order as one entry per receiver."""
        for net in self.networks:
            if not net.take_slot(msg.sender, msg.t_sent):
                continue
            receivers = net.receivers[msg.sender]
            net.sent += len(receivers)
            if net.loss:
                kept = self.rng.random(len(receivers)) >= net.loss
                net.dropped += len(receivers) - int(np.count_nonzero(kept))
                receivers = [r for r, k in zip(receivers, kept) if k]
            if not receivers:
                continue
            if net.sound_speed and positions is not None:
                for receiver in receivers:
                    gap = positions[receiver] - positions[msg.sender]
                    delay = net.delay + float(np.linalg.norm(gap)) / net.sound_speed
                    heapq.heappush(self._queue, (msg.t_sent + delay, next(self._count), (receiver,), msg))
            else:
                heapq.heappush(self._queue, (msg.t_sent + net.delay, next(self._count), tuple(receivers),
                                             msg))

    def deliver(self, t: float) -> None:
        """Move every message due by time t (s) into its receivers' inboxes (the newest of each
        sender is kept, whichever network brought it)."""
        queue, inbox = self._queue, self.inbox
        while queue and queue[0][0] <= t + 1e-12:
            _, _, receivers, msg = heapq.heappop(queue)
            sender, sent = msg.sender, msg.t_sent
            for receiver in receivers:
                box = inbox[receiver]
                old = box.get(sender)
                if old is None or old.t_sent <= sent:
                    box[sender] = msg

    def statistics(self) -> dict:
        """Messages sent and dropped, in all and per network."""
        return {"sent": self.sent, "dropped": self.dropped,
                "networks": {n.name: {"sent": n.sent, "dropped": n.dropped} for n in self.networks}}
