"""Messages of compiled senders in arrays: one *lane* per (network, sender) on a plain radio
network (no bit rate, TDMA, travel time or range), instead of a queue entry and a Message per
message.

A lane holds, in send order, each message's arrival time (s), its place in the graph's queue
order (the ticket a queue entry would have had), its send time, which of the sender's receivers
it reaches (the losses already drawn) and its fields (position, velocity, heading). Its arrivals
increase with its send times (the network's delay is constant), so the messages due by a time
are a prefix of the lane. The graph delivers them with its queue's entries in one order
(arrival, ticket) and makes a Message only for what a receiver keeps (:mod:`.graph`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

FIELDS = 7  # position (3, m), velocity (3, m/s), heading (rad)


@dataclass
class Block:
    """Consecutive messages of one lane: arrival, ticket and send time (m,), reached (m, R)
    over the lane's receivers, fields (m, 7)."""

    arrival: np.ndarray
    ticket: np.ndarray
    t_sent: np.ndarray
    reached: np.ndarray
    fields: np.ndarray

    def split(self, n: int) -> tuple[Block, Block]:
        """The first n messages and the rest."""
        def part(sl):
            return Block(self.arrival[sl], self.ticket[sl], self.t_sent[sl], self.reached[sl],
                         self.fields[sl])
        return part(slice(None, n)), part(slice(n, None))


@dataclass
class Lane:
    network: int  # index in the graph's networks
    sender: int  # vehicle index
    receivers: np.ndarray  # (R,) vehicle indices
    bits: int  # per message, under the network's encoding
    blocks: list = field(default_factory=list)

    def pop_due(self, t: float) -> Block | None:
        """The messages that have arrived by t (s), removed from the lane (None: none)."""
        out = []
        while self.blocks:
            b = self.blocks[0]
            n = int(np.searchsorted(b.arrival, t, side="right"))
            if n == 0:
                break
            if n == len(b.arrival):
                out.append(self.blocks.pop(0))
                continue
            first, self.blocks[0] = b.split(n)
            out.append(first)
            break
        if not out:
            return None
        if len(out) == 1:
            return out[0]
        return Block(*(np.concatenate([getattr(b, f) for b in out])
                       for f in ("arrival", "ticket", "t_sent", "reached", "fields")))
