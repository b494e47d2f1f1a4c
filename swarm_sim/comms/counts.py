"""What one network carried: per link (sender -> receiver) the messages and bits sent,
delivered, dropped (by cause) and late; per sender its transmissions, their bits and airtime.

A message sent to k receivers is one transmission (its bits on the medium once) and k link
messages. Causes of a drop: ``loss`` (the network's loss probability, rising with range where a
``max_range`` is given), ``range`` (beyond ``max_range``), ``collision`` (another transmission
arrived at the receiver while this one did), ``half_duplex`` (the receiver was transmitting).
Not on a link: ``superseded`` (a message made while its modem was busy or before its TDMA slot,
replaced by a newer one before it went out: never transmitted).
"""

from __future__ import annotations

import numpy as np

CAUSES = ("loss", "range", "collision", "half_duplex")
LOG_LIMIT = 4096  # events logged before they are added into the tables anyway


class LinkCounts:
    """Counters of one network over the run's vehicles (receiver x sender tables). What
    happens is logged as it happens (a list append per message) and added into the tables when
    they are read (:meth:`flush`, one vectorised update per kind), so counting costs the
    control loop little."""

    def __init__(self, n: int):
        z = lambda: np.zeros((n, n), np.int64)  # noqa: E731
        self.sent, self.delivered, self.late = z(), z(), z()
        self.bits_sent, self.bits_delivered = z(), z()
        self.dropped = {c: z() for c in CAUSES}
        self.transmissions = np.zeros(n, np.int64)  # per sender
        self.bits_transmitted = np.zeros(n, np.int64)
        self.airtime = np.zeros(n)  # s
        self.superseded = np.zeros(n, np.int64)
        self._sent: list = []  # (sender, receivers, bits, airtime)
        self._drops: list = []  # (cause, sender, receivers)
        self._arrived: list = []  # (receivers, sender, bits, late)
        # running totals over all links, kept as events are logged (what the series sample)
        self.n_sent = self.n_delivered = self.n_dropped = self.n_late = self.n_bits = 0

    def transmitted(self, s: int, receivers: np.ndarray, bits: int, airtime: float) -> None:
        """A transmission of ``bits`` by sender s to its receivers (the link messages sent)."""
        self._sent.append((s, receivers, bits, airtime))
        self.n_sent += len(receivers)
        self.n_bits += bits
        if len(self._sent) > LOG_LIMIT:
            self.flush()

    def drop(self, cause: str, s: int, receivers: np.ndarray) -> None:
        if len(receivers):
            self._drops.append((cause, s, receivers))
            self.n_dropped += len(receivers)

    def arrived(self, receivers: np.ndarray, s: int, bits: int, late: bool) -> None:
        """Link messages of sender s delivered to these receivers."""
        self._arrived.append((receivers, s, bits, late))
        self.n_delivered += len(receivers)
        if late:
            self.n_late += len(receivers)
        if len(self._arrived) > LOG_LIMIT:
            self.flush()

    @property
    def total(self) -> dict:
        """The run so far over all links: messages sent, delivered, dropped and late, bits
        transmitted (without adding the logs into the tables)."""
        return {"sent": self.n_sent, "delivered": self.n_delivered, "dropped": self.n_dropped,
                "late": self.n_late, "bits_transmitted": self.n_bits}

    def flush(self) -> None:
        """Add what was logged into the tables."""
        if self._sent:
            s, rows, bits, cols = _pairs([(e[0], e[1], e[2]) for e in self._sent])
            np.add.at(self.transmissions, [e[0] for e in self._sent], 1)
            np.add.at(self.bits_transmitted, [e[0] for e in self._sent], [e[2] for e in self._sent])
            np.add.at(self.airtime, [e[0] for e in self._sent], [e[3] for e in self._sent])
            np.add.at(self.sent, (rows, cols), 1)
            np.add.at(self.bits_sent, (rows, cols), bits)
            self._sent = []
        for cause in CAUSES:
            mine = [(s, r, 0) for c, s, r in self._drops if c == cause]
            if mine:
                _, rows, _, cols = _pairs(mine)
                np.add.at(self.dropped[cause], (rows, cols), 1)
        self._drops = []
        if self._arrived:
            _, rows, bits, cols = _pairs([(s, r, b) for r, s, b, _ in self._arrived])
            np.add.at(self.delivered, (rows, cols), 1)
            np.add.at(self.bits_delivered, (rows, cols), bits)
            late = [(s, r, 0) for r, s, _, lt in self._arrived if lt]
            if late:
                _, rows, _, cols = _pairs(late)
                np.add.at(self.late, (rows, cols), 1)
            self._arrived = []

    def totals(self) -> dict:
        """Messages and bits over all links (ints)."""
        self.flush()
        dropped = {c: int(a.sum()) for c, a in self.dropped.items()}
        return {"sent": int(self.sent.sum()), "delivered": int(self.delivered.sum()),
                "dropped": sum(dropped.values()), "late": int(self.late.sum()),
                "dropped_by_cause": dropped, "bits_sent": int(self.bits_sent.sum()),
                "bits_delivered": int(self.bits_delivered.sum()),
                "transmissions": int(self.transmissions.sum()),
                "bits_transmitted": int(self.bits_transmitted.sum()),
                "superseded": int(self.superseded.sum())}

    def links(self, ids: list[str], edges: list[tuple[str, str]]) -> dict:
        """Per edge 'sender->receiver': its messages sent, delivered, dropped, late and bits."""
        self.flush()
        index = {v: i for i, v in enumerate(ids)}
        out = {}
        for a, b in edges:
            s, r = index[a], index[b]
            out[f"{a}->{b}"] = {
                "sent": int(self.sent[r, s]), "delivered": int(self.delivered[r, s]),
                "dropped": int(sum(d[r, s] for d in self.dropped.values())),
                "late": int(self.late[r, s]), "bits_sent": int(self.bits_sent[r, s]),
                "bits_delivered": int(self.bits_delivered[r, s])}
        return out


def _pairs(entries: list) -> tuple:
    """(senders, receiver rows, bits, sender columns) of (sender, receivers, bits) entries,
    one element per link message."""
    counts = [len(r) for _, r, _ in entries]
    senders = np.array([s for s, _, _ in entries], np.int64)
    rows = np.concatenate([np.asarray(r, np.int64) for _, r, _ in entries])
    bits = np.repeat(np.array([b for _, _, b in entries], np.int64), counts)
    return senders, rows, bits, np.repeat(senders, counts)
