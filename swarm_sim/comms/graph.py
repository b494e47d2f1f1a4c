"""The communication graph: every vehicle's broadcasts over one network or several (a radio net
among the drone and the boats, an acoustic one under water), and every vehicle's inbox.

Each vehicle broadcasts its observed state at its control ticks, or on events
(:mod:`swarm_sim.comms.policy`); each network takes it under its modem interval or TDMA slot, its
bit rate and its medium's rules (:mod:`swarm_sim.comms.medium`): it is dropped with the
network's loss probability (drawn from the run's generator; rising with range where a
``max_range`` is given) or delivered ``delay`` s after it has arrived: its transmission's start
plus its airtime and, acoustic, range / sound speed (the range between the true positions at
sending); acoustic arrivals can collide and meet a receiver that is transmitting. A receiver keeps the newest
delivered message of each neighbour. Every network counts what each link carried
(:mod:`swarm_sim.comms.counts`), in bits under its encoding (:mod:`swarm_sim.comms.encoding`).

The inboxes are tables, receiver x sender: the newest message's send time, the message, and
when its sender was first heard (a receiver's inbox lists its senders in that order, as a dict
filled as messages arrive would). Delivering a message to its receivers is one vectorised
update of their rows; a receiver's inbox dict is built only when asked for. When every sender
is a compiled control group and no network has a bit rate, TDMA or range,
:mod:`swarm_sim.comms.radio` keeps
all of this in arrays (:meth:`CommGraph.compile_radio`), by the same rules.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Mapping, Sequence

import numpy as np

from swarm_sim.api import Message
from swarm_sim.comms.encoding import message_bytes
from swarm_sim.comms.medium import EPS, Network, Transmission, distance
from swarm_sim.comms.radio import CompiledRadio, InboxRows, LazyInbox, why_not_compiled

ON_AIR_TIDY = 64  # acoustic transmissions kept before the old ones are looked through
SMALL_DELIVERY = 24  # (receiver, message) pairs: fewer are delivered one by one, more in one update


class Inboxes(Mapping):
    """Every vehicle's inbox, read from the comms' tables: ``inboxes[receiver]`` is a fresh
    dict sender -> newest Message, in the order the senders were first heard."""

    def __init__(self, graph: CommGraph):
        self.graph = graph

    def __getitem__(self, receiver: str) -> dict[str, Message]:
        g = self.graph
        r = g.index[receiver]
        if g.radio is not None:
            return g.radio.inbox(r)
        ids, row = g.ids, g.newest[r]
        return {ids[s]: row[s] for s in g.heard_order[r]}

    def boxes(self, receivers: list[str]) -> Sequence[dict[str, Message]]:
        """``[inboxes[r] for r in receivers]``, read at once (from compiled radio, when first
        indexed: :class:`swarm_sim.comms.radio.InboxRows`)."""
        g = self.graph
        if g.radio is not None:
            return g.radio.inbox_rows([g.index[r] for r in receivers])
        return [self[r] for r in receivers]

    def each_box(self, receivers: list[str]) -> list[dict[str, Message]]:
        """:meth:`boxes` as one dict per receiver, each the receiver's own; from compiled radio
        a fresh dict filled when first looked at (:class:`swarm_sim.comms.radio.LazyInbox`),
        all of them read at once then."""
        boxes = self.boxes(receivers)
        if isinstance(boxes, InboxRows):
            return [LazyInbox(boxes, k) for k in range(len(receivers))]
        return boxes

    def __iter__(self):
        return iter(self.graph.ids)

    def __len__(self) -> int:
        return len(self.graph.ids)


class CommGraph:
    """The networks of a run (one, or several with their own media), every vehicle's inbox and
    the event-triggered vehicles' policies (vehicle id -> :class:`EventTriggered`)."""

    def __init__(self, config, ids: list[str], leader: str | None, rng: np.random.Generator,
                 policies: dict | None = None):
        self.rng = rng
        self.networks = [Network(n, ids, leader) for n in config.all_networks()]
        self.edges = [e for n in self.networks for e in n.edges]
        self.ids = list(ids)
        self.index = {vid: i for i, vid in enumerate(self.ids)}
        self.policies = dict(policies or {})
        n = len(self.ids)
        self.sent_at = np.full((n, n), -np.inf)  # s: the newest delivered message's send time
        self.newest = np.full((n, n), None, object)  # receiver x sender: that Message
        self.heard = np.zeros((n, n), bool)  # receiver x sender: heard at least once
        self.heard_order: list[list[int]] = [[] for _ in range(n)]  # senders, first heard first
        self.inbox = Inboxes(self)
        # links a fault has cut: (network name or None for all, sender or None, receiver or None)
        self._blocked: set = set()
        self._blacked_out = 0  # messages not sent over a cut link
        self._receivers = {(k, vid): np.array([self.index[r] for r in rs], np.int64)
                           for k, net in enumerate(self.networks) for vid, rs in net.receivers.items()}
        self._queue: list = []
        self._count = itertools.count()
        self._now = 0.0  # s: the last delivery instant
        self._table = (None, None)  # (the positions mapping given, its (N, 3) array)
        self.radio = None  # the compiled plain radio, when every sender is compiled too

    def compile_radio(self, native_ids: set[str], payloads: dict | None = None,
                      python_ids: set[str] = frozenset()) -> str | None:
        """Carry this graph's messages by compiled plain radio (:mod:`swarm_sim.comms.radio`)
        if it qualifies with these vehicles' laws compiled (``payloads``: what their laws add to
        their messages, :class:`~swarm_sim.comms.radio.CompiledRadio`), or with these vehicles
        sending their navigation fields alone from Python (``python_ids``; they send through
        ``radio.send``); else say why not (and stay)."""
        why = why_not_compiled(self, native_ids, python_ids)
        if why is None:
            self.radio = CompiledRadio(self, payloads, python_senders=not native_ids)
        return why

    @property
    def blocked(self) -> set:
        """The links a fault has cut: (network name or None for all, sender or None, receiver
        or None) triples."""
        return self._blocked

    @blocked.setter
    def blocked(self, links: set) -> None:
        self._blocked = set(links)
        if self.radio is not None:
            self.radio.block(self._blocked)

    @property
    def blacked_out(self) -> int:
        """Link messages not sent over a cut link."""
        return self._blacked_out + (int(self.radio.blacked_out[0]) if self.radio is not None else 0)

    @property
    def acoustic(self) -> bool:
        """Whether a network needs the true positions (acoustic travel time, loss with range)."""
        return any(n.sound_speed or n.ranged for n in self.networks)

    @property
    def sent(self) -> int:
        """Link messages sent, over every network."""
        return sum(n.counts.totals()["sent"] for n in self.networks)

    @property
    def dropped(self) -> int:
        """Link messages dropped (every cause), over every network."""
        return sum(n.counts.totals()["dropped"] for n in self.networks)

    def talks_on(self, sender: str) -> list[str]:
        """The networks on which ``sender`` has receivers."""
        return [n.name for n in self.networks if n.receivers[sender]]

    def broadcast(self, msg: Message, positions=None, networks=None) -> list[str]:
        """Send msg to the sender's receivers on each network (of ``networks``, names; default
        all) that takes it (its modem interval passed, or a TDMA slot to wait for); positions
        (id -> true position, m; a mapping made anew for each instant) give the acoustic
        travel time and the ranges. Each network
        draws its losses from the run's one generator, in network order, one draw per receiver.
        Returns the names of the networks that took it. The receivers a message reaches at one
        instant share one queue entry (a constant-delay network's: all of them); it delivers in
        the same order as one entry per receiver."""
        if self.radio is not None:  # senders of compiled radio send through it
            if self.talks_on(msg.sender):
                raise RuntimeError(f"{msg.sender} broadcasts a Message on compiled radio (a bug)")
            return []
        s, took, bits_of = self.index[msg.sender], [], {}
        for k, net in enumerate(self.networks):
            if networks is not None and net.name not in networks:
                continue
            if not net.take_slot(msg.sender, msg.t_sent):
                continue
            took.append(net.name)
            receivers = self._receivers[k, msg.sender]
            if self.blocked:
                receivers = self._unblocked(net.name, msg.sender, receivers)
            if not len(receivers):
                continue
            enc = net.encoding
            bits = bits_of.get(enc.name)
            if bits is None:
                bits = bits_of[enc.name] = 8 * message_bytes(msg, enc)
            if net.timed:
                self._settle(net, s, msg.t_sent)
                start, end, late = net.schedule(s, msg.sender, msg.t_sent, bits)
            else:
                start, end, late = msg.t_sent, msg.t_sent, False
            tx = Transmission(s, msg.t_sent, start, end, bits, late, receivers)
            kept = self._losses(net, tx, positions)
            if start <= msg.t_sent + EPS:
                self._commit(net, tx)
            else:
                net.waiting[s] = tx
            self._enqueue(k, net, tx, kept, msg, positions)
        return took

    def plain(self, sender: str) -> bool:
        """Whether every network ``sender`` talks on is plain radio: no bit rate, TDMA, travel
        time or range (what :meth:`broadcast_many` takes in bulk)."""
        return all(net.plain for net in self.networks if net.receivers[sender])

    def broadcast_many(self, msgs: list[Message]) -> None:
        """:meth:`broadcast` of each message in turn (in time order), in bulk: the same queue,
        counts, losses (the generator's draws in the same order: one ``random`` call for all)
        and modem intervals. Only for senders on plain networks (:meth:`plain`) with no links
        cut; anything else goes through :meth:`broadcast`."""
        if self.blocked or not all(self.plain(v) for v in {m.sender for m in msgs}):
            for m in msgs:
                self.broadcast(m)
            return
        taken = []  # (message, network index, sender index, receivers) in broadcast's order
        for msg in msgs:
            s = self.index[msg.sender]
            for k, net in enumerate(self.networks):
                if net.take_slot(msg.sender, msg.t_sent):
                    receivers = self._receivers[k, msg.sender]
                    if len(receivers):
                        taken.append((msg, k, s, receivers))
        sizes = [len(r) if self.networks[k].loss else 0 for _, k, _, r in taken]
        draws = self.rng.random(sum(sizes)) if sum(sizes) else None
        at, bits_of = 0, {}
        for (msg, k, s, receivers), size in zip(taken, sizes):
            net = self.networks[k]
            key = (net.encoding.name, id(msg.payload) if msg.payload else None)
            bits = bits_of.get(key)  # (messages sharing a payload are as long)
            if bits is None:
                bits = bits_of[key] = 8 * message_bytes(msg, net.encoding)
            c = net.counts
            c.transmitted(s, receivers, bits, 0.0)
            if size:
                keep = draws[at:at + size] >= net.loss
                at += size
                c.drop("loss", s, receivers[~keep])
                kept = receivers[keep]
            else:
                kept = receivers
            net.free[s] = max(net.free[s], msg.t_sent)
            if len(kept):
                tx = Transmission(s, msg.t_sent, msg.t_sent, msg.t_sent, bits, False, receivers,
                                  pending=1, counted=True)
                heapq.heappush(self._queue, (msg.t_sent + net.delay, next(self._count), kept, msg, k, tx))

    def _losses(self, net: Network, tx: Transmission, positions) -> np.ndarray:
        """The receivers loss and range leave; the others are kept in tx.cut by cause."""
        receivers = tx.receivers
        if net.ranged:
            here = self._positions(positions)
            d = np.linalg.norm(here[receivers] - here[tx.sender], axis=1)
            beyond = d >= net.max_range
            lost = (self.rng.random(len(receivers)) < net.loss_probability(d)) & ~beyond
            tx.cut = (("range", receivers[beyond]), ("loss", receivers[lost]))
            return receivers[~beyond & ~lost]
        if net.loss:
            kept = self.rng.random(len(receivers)) >= net.loss
            tx.cut = (("loss", receivers[~kept]),)
            return receivers[kept]
        return receivers

    def _enqueue(self, k: int, net: Network, tx: Transmission, kept: np.ndarray, msg: Message,
                 positions) -> None:
        """Queue the kept receivers' arrivals: one entry per receiver on an acoustic network
        (each its travel time), one for all on a radio one; keep an interfering transmission."""
        air = tx.end - tx.start
        if net.interferes:
            here = self._positions(positions)
            d = np.linalg.norm(here - here[tx.sender], axis=1)
            tx.arrivals = np.where(net.members, tx.start + d / net.sound_speed, np.inf)  # at the hydrophones
            tx.arrivals[tx.sender] = np.inf
            net.on_air.append(tx)
            if len(net.on_air) > ON_AIR_TIDY:
                net.forget(tx.made)
        if not len(kept):
            return
        if net.sound_speed and positions is not None:
            here = self._positions(positions)
            for r in kept.tolist():
                delay = net.delay + distance(here[tx.sender], here[r]) / net.sound_speed
                tx.pending += 1
                heapq.heappush(self._queue, (tx.start + delay + air, next(self._count),
                                             np.array([r], np.int64), msg, k, tx))
        else:
            tx.pending += 1
            heapq.heappush(self._queue, (tx.start + net.delay + air, next(self._count), kept, msg, k, tx))

    def _positions(self, positions) -> np.ndarray:
        """The true positions (N, 3) in this graph's vehicle order, from a mapping id -> (3,)
        (converted once per mapping) or an array already in that order."""
        if isinstance(positions, np.ndarray):
            return positions
        given, table = self._table
        if given is not positions:
            table = np.array([positions[v] for v in self.ids], float)
            self._table = (positions, table)
        return table

    def _commit(self, net: Network, tx: Transmission) -> None:
        """tx has gone out: count it, its drops, and its modem busy until it ends."""
        if tx.counted:
            return
        tx.counted = True
        c = net.counts
        c.transmitted(tx.sender, tx.receivers, tx.bits, tx.end - tx.start)
        for cause, receivers in tx.cut:
            c.drop(cause, tx.sender, receivers)
        net.free[tx.sender] = max(net.free[tx.sender], tx.end)
        if net.waiting.get(tx.sender) is tx:
            del net.waiting[tx.sender]

    def _settle(self, net: Network, s: int, t: float) -> None:
        """Sender s's waiting transmission at t (s): gone out if it started by t, else replaced
        by the newer message (superseded: never transmitted)."""
        w = net.waiting.get(s)
        if w is None:
            return
        if w.start <= t + EPS:
            self._commit(net, w)
        else:
            w.cancelled = True
            net.counts.superseded[s] += 1
            del net.waiting[s]

    def _arrivals(self, t: float) -> list:
        """The queue entries due by t (s) that reach their receivers, as (due, count, receivers,
        message): cancelled transmissions' entries skipped, interfered arrivals dropped, every
        arrival counted."""
        self._now = t
        queue, due = self._queue, []
        touched = set()
        while queue and queue[0][0] <= t + 1e-12:
            when, count, receivers, msg, k, tx = heapq.heappop(queue)
            tx.pending -= 1
            if tx.cancelled:
                continue
            net = self.networks[k]
            self._commit(net, tx)
            if net.interferes:
                touched.add(k)
                why = net.interfered(tx, int(receivers[0]))
                if why is not None:
                    net.counts.drop(why, tx.sender, receivers)
                    continue
            net.counts.arrived(receivers, tx.sender, tx.bits, tx.late)
            due.append((when, count, receivers, msg))
        for k in touched:
            self.networks[k].forget(t)
        return due

    def next_news(self, receivers: dict, news) -> tuple[float, object] | None:
        """The earliest queued arrival at one of ``receivers`` (comms index -> what it is news
        to) of a message that is news to it (``news(message, what)``): (due time s, what), or
        None. The arrival may still be dropped (a collision): then it brings nothing."""
        best = None
        for when, _, rs, msg, _, tx in self._queue:
            if tx.cancelled or (best is not None and when >= best[0]):
                continue
            for r in rs.tolist():
                what = receivers.get(r)
                if what is not None and news(msg, what):
                    best = (when, what)
                    break
        return best

    def _unblocked(self, network: str, sender: str, receivers: np.ndarray) -> np.ndarray:
        """The receivers a message from sender can still reach on this network."""
        def cut(receiver: str) -> bool:
            return any((net is None or net == network) and (s is None or s == sender)
                       and (r is None or r == receiver) for net, s, r in self.blocked)

        keep = np.array([not cut(self.ids[r]) for r in receivers.tolist()], bool)
        self._blacked_out += int(len(receivers) - np.count_nonzero(keep))
        return receivers[keep] if len(receivers) else receivers

    def deliver(self, t: float) -> None:
        """Move every message due by time t (s) into its receivers' inboxes: per receiver and
        sender the newest by send time is kept (of equal ones the last due, whichever network
        brought it), the same as delivering the due messages one by one in queue order."""
        if self.radio is not None:
            self._now = t
            self.radio.deliver(t)
            return
        due = self._arrivals(t)
        if not due:
            return
        index = self.index
        if sum(len(e[2]) for e in due) <= SMALL_DELIVERY:
            for _, _, receivers, msg in due:
                self._deliver_one(receivers.tolist(), index[msg.sender], msg)
            return
        rows = np.concatenate([e[2] for e in due])
        counts = [len(e[2]) for e in due]
        entry = np.repeat(np.arange(len(due)), counts)
        senders = np.array([index[e[3].sender] for e in due], np.int64)[entry]
        sent = np.array([e[3].t_sent for e in due])[entry]
        pair = rows * len(self.ids) + senders
        if len(due) > 1:  # per pair, the entry a one-by-one delivery would leave: the last of the newest
            order = np.lexsort((np.arange(len(pair)), sent, pair))
            last = np.ones(len(order), bool)
            last[:-1] = pair[order[1:]] != pair[order[:-1]]
            keep = order[last]
        else:
            keep = np.arange(len(pair))
        r, s_, st = rows[keep], senders[keep], sent[keep]
        newer = self.sent_at[r, s_] <= st
        r, s_, st, k = r[newer], s_[newer], st[newer], entry[keep][newer]
        if not len(r):
            return
        fresh = ~self.heard[rows, senders]
        if fresh.any():  # first hearings, in queue order (each pair's first entry)
            _, first = np.unique(pair[fresh], return_index=True)
            for i in np.sort(first).tolist():
                rr, ss = int(rows[fresh][i]), int(senders[fresh][i])
                self.heard_order[rr].append(ss)
            self.heard[rows[fresh], senders[fresh]] = True
        self.sent_at[r, s_] = st
        msgs = np.empty(len(due), object)
        msgs[:] = [e[3] for e in due]
        self.newest[r, s_] = msgs[k]

    def _deliver_one(self, receivers: list[int], s: int, msg: Message) -> None:
        """One message into its receivers' rows (a receiver keeps the newer of what it has)."""
        sent_at, newest, heard = self.sent_at, self.newest, self.heard
        sent = msg.t_sent
        for r in receivers:
            if sent_at[r, s] <= sent:
                if not heard[r, s]:
                    heard[r, s] = True
                    self.heard_order[r].append(s)
                sent_at[r, s] = sent
                newest[r, s] = msg

    SERIES = ("sent", "delivered", "dropped", "late", "bits_transmitted")

    @property
    def silent(self) -> bool:
        """Whether no vehicle has anyone to send to (the counts stay 0 for the whole run)."""
        return not any(rs for net in self.networks for rs in net.receivers.values())

    def series(self) -> dict[str, dict[str, int]]:
        """Per network, the run so far (cumulative): link messages sent, delivered, dropped
        and late, and the bits transmitted (the time series and the recording sample these)."""
        if self.radio is not None:
            self.radio.sync()
        return {n.name: n.counts.total for n in self.networks}

    def statistics(self, duration: float | None = None) -> dict:
        """Link messages sent, delivered, dropped (by cause) and late, their bits, and the
        transmissions, in all and per network (with each link); per second over ``duration``
        (s) where it is given. Transmissions started by the last delivery are counted."""
        if self.radio is not None:
            self.radio.settle(self._now)
        for net in self.networks:
            for w in list(net.waiting.values()):
                if w.start <= self._now + EPS:
                    self._commit(net, w)
        per = {n.name: self._network_statistics(n, duration) for n in self.networks}
        keys = ("sent", "delivered", "dropped", "late", "bits_sent", "bits_delivered",
                "transmissions", "bits_transmitted", "superseded")
        out = {k: sum(p[k] for p in per.values()) for k in keys}
        out["networks"] = per
        if self.blacked_out:  # a fault cut links (the messages not sent over them)
            out["blacked_out"] = self.blacked_out
        if self.policies:
            if self.radio is not None:
                self.radio.sync_policies(self.policies)
            talks = {v for n in self.networks for v, rs in n.receivers.items() if rs}
            out["event_triggered"] = {vid: {"messages": p.events, "held": p.held}
                                      for vid, p in self.policies.items() if vid in talks}
        return out

    def _network_statistics(self, net: Network, duration: float | None) -> dict:
        c = net.counts
        out = c.totals()
        out.update(medium=net.kind, encoding=net.encoding.name, bit_rate=net.bit_rate)
        if duration:
            out["messages_per_second"] = out["transmissions"] / duration
            out["bits_per_second"] = out["bits_transmitted"] / duration
            if net.bit_rate:  # the busiest modem's share of time on the air
                out["busiest_modem_utilisation"] = float(c.airtime.max()) / duration
        out["links"] = c.links(self.ids, net.edges)
        return out
