"""Plain radio compiled: the comms of a run whose every sender is a compiled (native) control
group and whose every network is plain radio (no bit rate, TDMA, travel time or range), as
arrays and compiled loops instead of queue entries and Message objects.

The rules are :class:`~swarm_sim.comms.graph.CommGraph`'s for such networks, step for step:
a sender's message is taken by each network whose modem ``interval`` has passed since the last
message it took; each receiver's copy is lost with the network's ``loss`` probability (one
uniform draw per receiver from the run's comms generator, in the order the broadcasts made
them); a kept copy reaches the inbox ``delay`` s after it was sent; a receiver keeps, per
sender, the newest delivered message by send time (of equal ones the last delivered). The
pending arrivals are one ring per network (a constant delay keeps each in time order), merged
on delivery by (due time, order sent) as the graph's queue is. The inbox tables are receiver x
sender arrays: the newest message's send time and its seven navigation fields (position m,
velocity m/s, heading rad), and the senders in the order first heard; a receiver's inbox dict
of Messages is made from them when it is read. The counts are the networks' own
:class:`~swarm_sim.comms.counts.LinkCounts` tables, written in place.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from swarm_sim.api import Message

EPS = 1e-9  # s: the graph's tolerance on modem intervals
DUE = 1e-12  # s: the graph's tolerance on arrival times
FIELDS = 7  # position (3), velocity (3), heading


def why_not_compiled(graph, native_ids: set[str]) -> str | None:
    """None if ``graph``'s comms can run compiled with these vehicles' laws native, else why."""
    if graph.blocked or graph.policies:
        return "links can be cut or vehicles broadcast on events"
    for net in graph.networks:
        if net.timed or net.ranged or net.sound_speed or net.interferes:
            return f"network {net.name} is not plain radio"
        talkers = [v for v, rs in net.receivers.items() if rs and v not in native_ids]
        if talkers:
            return f"{talkers[0]} sends on {net.name} from Python"
    return None


class CompiledRadio:
    """The pending arrivals, inbox tables and counts of a graph's plain radio networks."""

    def __init__(self, graph):
        nets, n = graph.networks, len(graph.ids)
        K = len(nets)
        self.ids = graph.ids
        self.delay = np.array([net.delay for net in nets], float)
        self.loss = np.array([net.loss for net in nets], float)
        self.interval = np.array([net.interval for net in nets], float)
        self.bits = np.array([8 * net.encoding.navigation for net in nets], np.int64)
        self.last_taken = np.full((K, n), -np.inf)  # s: each modem's last message taken
        width = max([1] + [len(rs) for net in nets for rs in net.receivers.values()])
        self.receivers = np.full((K, n, width), -1, np.int64)  # (network, sender): receivers
        self.n_receivers = np.zeros((K, n), np.int64)
        for k, net in enumerate(nets):
            for s, vid in enumerate(self.ids):
                rs = [graph.index[r] for r in net.receivers[vid]]
                self.receivers[k, s, :len(rs)] = rs
                self.n_receivers[k, s] = len(rs)
        # counts: the networks' LinkCounts tables, stacked and then viewed back by each
        self.counts = [net.counts for net in nets]
        names = ("sent", "bits_sent", "delivered", "bits_delivered")
        self.tables = {name: np.stack([getattr(c, name) for c in self.counts]) for name in names}
        self.tables["lost"] = np.stack([c.dropped["loss"] for c in self.counts])
        self.tables["transmissions"] = np.stack([c.transmissions for c in self.counts])
        self.tables["bits_transmitted"] = np.stack([c.bits_transmitted for c in self.counts])
        self._view_counts()
        self.totals = np.zeros((K, 4), np.int64)  # sent, delivered, dropped, bits transmitted
        # the pending arrivals: one ring per network (head, tail: counters, not wrapped)
        self._rings(64)
        self.order_sent = np.zeros(1, np.int64)
        # the inbox tables (the graph's own send times and heard flags)
        self.sent_at, self.heard = graph.sent_at, graph.heard
        self.fields = np.zeros((n, n, FIELDS))
        self.heard_order = np.zeros((n, n), np.int64)
        self.n_heard = np.zeros(n, np.int64)

    def _view_counts(self) -> None:
        for k, c in enumerate(self.counts):
            for name in ("sent", "bits_sent", "delivered", "bits_delivered", "transmissions",
                         "bits_transmitted"):
                setattr(c, name, self.tables[name][k])
            c.dropped["loss"] = self.tables["lost"][k]

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._view_counts()  # pickling copies the views: the counts read the tables again

    def _rings(self, cap: int, old: dict | None = None) -> None:
        K = len(self.delay)
        ring = {"due": np.zeros((K, cap)), "seq": np.zeros((K, cap), np.int64),
                "sender": np.zeros((K, cap), np.int64), "receiver": np.zeros((K, cap), np.int64),
                "sent": np.zeros((K, cap)), "fields": np.zeros((K, cap, FIELDS))}
        ends = np.zeros((K, 2), np.int64)  # head, tail
        if old is not None:
            for k in range(K):
                head, tail = self.ends[k]
                at = np.arange(head, tail) % self.cap
                for name, a in ring.items():
                    a[k, :len(at)] = old[name][k, at]
                ends[k] = 0, tail - head
        self.ring, self.ends, self.cap = ring, ends, cap

    def send(self, senders: np.ndarray, times: np.ndarray, fields: np.ndarray, rng) -> None:
        """Broadcast M messages, in time order: senders (M,) graph indices, times (M,) s, fields
        (M, 7); the losses drawn from ``rng`` (the comms generator) as broadcasts would draw them."""
        if not len(times):
            return
        taken = _take(senders, times, self.last_taken, self.interval, self.n_receivers)
        links = taken * self.n_receivers[:, senders].T  # (M, K): link messages
        draws = int(links[:, self.loss > 0].sum())
        uniform = rng.random(draws) if draws else np.zeros(0)
        need = links.sum(axis=0) + (self.ends[:, 1] - self.ends[:, 0])
        if need.max() > self.cap:
            cap = self.cap
            while cap < need.max():
                cap *= 2
            self._rings(cap, self.ring)
        t, r = self.tables, self.ring
        _send(senders, times, fields, taken, uniform, self.loss, self.delay, self.bits,
              self.receivers, self.n_receivers, t["sent"], t["bits_sent"], t["lost"],
              t["transmissions"], t["bits_transmitted"], self.totals, r["due"], r["seq"],
              r["sender"], r["receiver"], r["sent"], r["fields"], self.ends, self.order_sent)
        self._sync()

    def deliver(self, t: float) -> None:
        """Every arrival due by t (s) into its receiver's inbox tables."""
        tb, r = self.tables, self.ring
        _deliver(t, r["due"], r["seq"], r["sender"], r["receiver"], r["sent"], r["fields"],
                 self.ends, self.bits, tb["delivered"], tb["bits_delivered"], self.totals,
                 self.sent_at, self.fields, self.heard, self.heard_order, self.n_heard)
        self._sync()

    def _sync(self) -> None:
        """The networks' running totals (what the time series sample) from the compiled ones."""
        for c, (sent, delivered, dropped, bits) in zip(self.counts, self.totals.tolist()):
            c.n_sent, c.n_delivered, c.n_dropped, c.n_bits = sent, delivered, dropped, bits

    def inbox(self, r: int) -> dict[str, Message]:
        """Receiver r's inbox: sender id -> its newest Message, in the order first heard."""
        ids, sent_at, fields = self.ids, self.sent_at[r], self.fields[r]
        out = {}
        for s in self.heard_order[r, :self.n_heard[r]].tolist():
            f = fields[s]
            out[ids[s]] = Message(ids[s], float(sent_at[s]), f[:3].copy(), f[3:6].copy(), float(f[6]))
        return out


@njit(cache=True)
def _take(senders, times, last_taken, interval, n_receivers):  # pragma: no cover - compiled
    """(M, K) 1 where network k takes message m: its sender has receivers there and the
    modem interval has passed since the last message taken (which it then becomes)."""
    M, K = len(senders), len(interval)
    taken = np.zeros((M, K), np.int64)
    for m in range(M):
        s, t = senders[m], times[m]
        for k in range(K):
            if n_receivers[k, s] == 0 or t - last_taken[k, s] < interval[k] - EPS:
                continue
            last_taken[k, s] = t
            taken[m, k] = 1
    return taken


@njit(cache=True)
def _send(senders, times, fields, taken, uniform, loss, delay, bits, receivers, n_receivers,
          sent, bits_sent, lost, transmissions, bits_transmitted, totals, q_due, q_seq,
          q_sender, q_receiver, q_sent, q_fields, ends, order_sent):  # pragma: no cover
    """Each taken (message, network): counted as sent, each receiver's copy lost or queued."""
    cap = q_due.shape[1]
    at = 0
    for m in range(len(senders)):
        s, t = senders[m], times[m]
        for k in range(len(loss)):
            if taken[m, k] == 0:
                continue
            nr = n_receivers[k, s]
            transmissions[k, s] += 1
            bits_transmitted[k, s] += bits[k]
            totals[k, 0] += nr
            totals[k, 3] += bits[k]
            seq = order_sent[0]
            order_sent[0] += 1
            for j in range(nr):
                r = receivers[k, s, j]
                sent[k, r, s] += 1
                bits_sent[k, r, s] += bits[k]
                if loss[k] > 0.0:
                    keep = uniform[at] >= loss[k]
                    at += 1
                    if not keep:
                        lost[k, r, s] += 1
                        totals[k, 2] += 1
                        continue
                i = ends[k, 1] % cap
                ends[k, 1] += 1
                q_due[k, i] = t + delay[k]
                q_seq[k, i] = seq
                q_sender[k, i] = s
                q_receiver[k, i] = r
                q_sent[k, i] = t
                q_fields[k, i] = fields[m]


@njit(cache=True)
def _deliver(t, q_due, q_seq, q_sender, q_receiver, q_sent, q_fields, ends, bits, delivered,
             bits_delivered, totals, sent_at, table, heard, heard_order, n_heard):  # pragma: no cover
    """The arrivals due by t in (due, order sent) over the networks' rings, each counted and
    kept by its receiver where it is not older than what it has."""
    K, cap = q_due.shape
    while True:
        best = -1
        for k in range(K):
            if ends[k, 0] == ends[k, 1]:
                continue
            i = ends[k, 0] % cap
            if q_due[k, i] > t + DUE:
                continue
            if best < 0:
                best = k
                continue
            j = ends[best, 0] % cap
            due, other = q_due[k, i], q_due[best, j]
            if due < other or (due == other and q_seq[k, i] < q_seq[best, j]):
                best = k
        if best < 0:
            return
        k = best
        i = ends[k, 0] % cap
        ends[k, 0] += 1
        r, s = q_receiver[k, i], q_sender[k, i]
        delivered[k, r, s] += 1
        bits_delivered[k, r, s] += bits[k]
        totals[k, 1] += 1
        if sent_at[r, s] <= q_sent[k, i]:
            if not heard[r, s]:
                heard[r, s] = True
                heard_order[r, n_heard[r]] = s
                n_heard[r] += 1
            sent_at[r, s] = q_sent[k, i]
            table[r, s] = q_fields[k, i]
