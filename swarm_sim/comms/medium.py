"""One network's medium: its links, when a modem may transmit and for how long, what range does
to a message, and (acoustic) which arrivals overlap at a receiver.

A message of b bits on a modem of bit rate R is on the air for b / R s (its airtime; none
without a ``bit_rate``). A modem transmits one message at a time: a message made while its
modem is still sending waits, and a newer message replaces a waiting one (``superseded``). With
``tdma``, the ``interval`` is a frame split into equal slots, one per sender in member order; a
sender transmits only from the start of its slot, the newest message it has then. Without it,
``interval`` only limits how often a sender transmits. A message is *late* when it waited for
its modem beyond its own slot (or, without slots, beyond the instant it was made), or when its
airtime overran its slot.

Arrival at a receiver r of a transmission started at t0: at its hydrophone (antenna) from
t0 + d / c (acoustic: d the range between the true positions at t0, c the speed of sound;
radio: no travel time) for the airtime; in its inbox ``delay`` s after that (the modem's
processing). Acoustic receivers are half duplex (an arrival while r transmits is lost) and
hear every member's transmissions, addressed to them or not: two arrivals that overlap at r are
both lost.
Loss: ``loss`` within ``reliable_range``, rising linearly to 1 at ``max_range``, nothing beyond.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from swarm_sim.comms.counts import LinkCounts
from swarm_sim.comms.encoding import ENCODINGS
from swarm_sim.comms.topology import edges_for

EPS = 1e-9  # s: times this close are the same instant


def distance(a, b) -> float:
    """The range (m) between points a and b (3,), in the operations of compiled radio's
    (:func:`swarm_sim.native.radio.distance`), so both give the same travel times."""
    dx, dy, dz = float(b[0]) - float(a[0]), float(b[1]) - float(a[1]), float(b[2]) - float(a[2])
    return math.sqrt(dx * dx + dy * dy + dz * dz)


@dataclass
class Transmission:
    """One message on the air: its sender (index), made at ``made``, from ``start`` to ``end``
    (s), its bits; ``arrivals`` (acoustic): when it begins to reach each vehicle's hydrophone
    (s, inf where it is not heard); ``pending`` its undelivered queue entries."""

    sender: int
    made: float
    start: float
    end: float
    bits: int
    late: bool
    receivers: np.ndarray  # the link messages it carries (receiver indices)
    cut: tuple = ()  # (cause, receivers): the link messages loss and range drop
    arrivals: np.ndarray | None = None
    pending: int = 0
    cancelled: bool = False
    counted: bool = False


class Network:
    """One medium's links, modems and counters."""

    def __init__(self, config, ids: list[str], leader: str | None):
        members = ids if config.members == "all" else [v for v in ids if v in config.members]
        self.name = config.name
        self.kind = config.kind
        self.delay, self.loss = config.delay, config.loss
        self.sound_speed, self.interval = config.speed_of_sound, config.interval
        self.bit_rate, self.tdma = config.bit_rate, config.tdma
        self.encoding = ENCODINGS[config.encoding]
        self.reliable_range, self.max_range = config.reliable_range, config.max_range
        self.edges = edges_for(config, members, leader if leader in members else None)
        self.receivers = {vid: [b for a, b in self.edges if a == vid] for vid in ids}
        self.members = np.array([v in members for v in ids], bool)
        senders = [v for v in members if self.receivers[v]]
        self.slot = self.interval / len(senders) if self.tdma and senders else 0.0  # s
        self.slot_offset = {v: k * self.slot for k, v in enumerate(senders)}
        self.counts = LinkCounts(len(ids))
        self._last_sent: dict[str, float] = {}
        self.free = np.zeros(len(ids))  # s: when each modem finishes its last started transmission
        self.waiting: dict[int, Transmission] = {}  # sender -> its transmission not started yet
        self.on_air: list[Transmission] = []  # acoustic: transmissions that may still interfere

    @property
    def timed(self) -> bool:
        """Whether messages wait for a modem or a slot (a bit rate or TDMA)."""
        return self.bit_rate is not None or self.tdma

    @property
    def interferes(self) -> bool:
        """Whether arrivals can collide and receivers be deaf while sending (acoustic, airtime)."""
        return self.kind == "acoustic" and self.bit_rate is not None

    @property
    def ranged(self) -> bool:
        return self.max_range is not None

    @property
    def compiles(self) -> bool:
        """What compiled radio carries (:mod:`swarm_sim.comms.radio`): no range, and no
        collisions or half duplex (an acoustic network with a bit rate): plain radio, modems
        with a bit rate and TDMA slots, acoustic links with their travel times."""
        return not (self.ranged or self.interferes)

    @property
    def plain(self) -> bool:
        """Plain radio: no bit rate, TDMA, acoustic travel time or range."""
        return not (self.timed or self.ranged or self.sound_speed or self.interferes)

    def airtime(self, bits: int) -> float:
        """s on the air for ``bits`` at the modem's bit rate (0 without one)."""
        return bits / self.bit_rate if self.bit_rate else 0.0

    def take_slot(self, sender: str, t: float) -> bool:
        """Whether ``sender`` has receivers here and may broadcast at time t (s) under the modem
        interval; if so, the slot is taken (its next one is ``interval`` s later). With TDMA
        every message is taken (it waits for the sender's slot)."""
        if not self.receivers[sender]:
            return False
        if self.tdma:
            return True
        last = self._last_sent.get(sender)
        if last is not None and t - last < self.interval - EPS:
            return False
        self._last_sent[sender] = t
        return True

    def next_slot(self, sender: str, t: float) -> float:
        """The start (s) of sender's first TDMA slot at or after t."""
        off = self.slot_offset[sender]
        return off + math.ceil((t - off) / self.interval - EPS) * self.interval

    def schedule(self, s: int, sender: str, t: float, bits: int) -> tuple[float, float, bool]:
        """(start, end, late) of a message of ``bits`` made by sender (index s) at t (s): after
        the modem's last started transmission, at the sender's slot with TDMA."""
        air = self.airtime(bits)
        start = max(t, self.free[s])
        if self.tdma:
            own = self.next_slot(sender, t)
            start = self.next_slot(sender, start)
            late = start > own + EPS or air > self.slot + EPS
        else:
            late = start > t + EPS
        return start, start + air, late

    def loss_probability(self, distance: np.ndarray) -> np.ndarray:
        """Per receiver at these ranges (m): ``loss`` within reliable_range, rising linearly to 1
        at max_range."""
        near = self.reliable_range or 0.0
        rise = np.clip((distance - near) / (self.max_range - near), 0.0, 1.0)
        return self.loss + (1.0 - self.loss) * rise

    def interfered(self, tx: Transmission, r: int) -> str | None:
        """Why tx's arrival at receiver r is lost, if it is: 'half_duplex' (r transmitting
        meanwhile) or 'collision' (another arrival at r overlapping it); else None."""
        a0 = tx.arrivals[r]
        a1 = a0 + (tx.end - tx.start)
        for other in self.on_air:
            if other is tx or other.cancelled:
                continue
            if other.sender == r:
                if other.start < a1 - EPS and other.end > a0 + EPS:
                    return "half_duplex"
                continue
            b0 = other.arrivals[r]
            if b0 < a1 - EPS and b0 + (other.end - other.start) > a0 + EPS:
                return "collision"
        return None

    def forget(self, t: float) -> None:
        """Drop from ``on_air`` what can no longer overlap an undelivered arrival at t (s): what
        ended at every vehicle before t and before the start of every transmission still being
        delivered (later transmissions start at t or after)."""
        horizon = min([tx.start for tx in self.on_air if tx.pending > 0 and not tx.cancelled] + [t])
        keep = []
        for tx in self.on_air:
            if tx.cancelled:
                continue
            reach = tx.arrivals[np.isfinite(tx.arrivals)]
            last = max(float(reach.max()) if len(reach) else tx.start, tx.start) + (tx.end - tx.start)
            if last >= horizon - EPS:
                keep.append(tx)
        self.on_air = keep


def slot_misfits(config, ids: list[str], leader: str | None, relays: dict[str, int]) -> list[str]:
    """Why messages cannot fit this network's TDMA slots, one sentence per sender whose smallest
    message (navigation fields, and the references it relays as a hub: ``relays`` id -> count)
    is on the air longer than its slot at the bit rate; empty if they fit."""
    if not (config.tdma and config.bit_rate):
        return []
    members = ids if config.members == "all" else [v for v in ids if v in config.members]
    edges = edges_for(config, members, leader if leader in members else None)
    senders = [v for v in members if any(a == v for a, _ in edges)]
    if not senders:
        return []
    enc = ENCODINGS[config.encoding]
    slot = config.interval / len(senders)
    out = []
    for v in senders:
        n = relays.get(v, 0)
        size = enc.navigation + ((1 + 1 + n * (1 + enc.target(False))) if n else 0)
        air = 8 * size / config.bit_rate
        if air > slot + EPS:
            out.append(f"a message from {v} is at least {size} bytes under '{enc.name}' "
                       f"({8 * size} bits), {air:.3g} s at {config.bit_rate:g} bit/s, longer than "
                       f"its TDMA slot of {slot:.3g} s (the {config.interval:g} s interval over "
                       f"{len(senders)} senders): raise bit_rate or interval, or use a smaller "
                       "encoding")
    return out
