"""The comms compiled: the comms of a run whose every sender is a compiled (native) control
group, or whose every sender is a Python vehicle with nothing to add to its navigation fields,
and whose every network has no range and no collisions (plain radio, modems with a bit
rate and TDMA slots, acoustic links with their travel times), as arrays and compiled loops
instead of queue entries and Message objects.

The rules are :class:`~swarm_sim.comms.graph.CommGraph`'s for such networks, step for step:
a sender's message is taken by each network whose modem ``interval`` has passed since the last
message it took; each receiver's copy is lost with the network's ``loss`` probability (one
uniform draw per receiver from the run's comms generator, in the order the broadcasts made
them); a kept copy reaches the inbox ``delay`` s after it was sent, plus on an acoustic network
the range between the true positions at sending over the speed of sound; a receiver keeps, per
sender, the newest delivered message by send time (of equal ones the last delivered). The
pending arrivals are a ring per radio network (a constant delay keeps each in time order) and
one heap for the acoustic ones, merged on delivery by (due time, order queued) as the graph's
queue is. The compiled loops are
:mod:`swarm_sim.native.radio`'s, over a block of this object's arrays, so MuJoCo's control
callback sends and delivers between the runner's wake-ups (the losses' uniform draws taken in
order from a stream filled ahead from the comms generator). The inbox tables are receiver x
sender arrays: the newest message's send time, its seven navigation fields (position m,
velocity m/s, heading rad) and the numbers its sender's law adds (a fixed width per law, with
a function that makes them the law's payload dict again), and the senders in the order first
heard; a receiver's inbox dict of Messages is made from them when it is read. A message's size
is its sender's: the navigation fields and the payload under each network's encoding
(:func:`~swarm_sim.comms.encoding.message_bytes` of the payload the law would send). The
counts are the networks' own :class:`~swarm_sim.comms.counts.LinkCounts` tables, written in
place.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence

import numpy as np

from swarm_sim.api import Message
from swarm_sim.comms.encoding import message_bytes
from swarm_sim.native import cached_njit
from swarm_sim.native import radio as R

FIELDS = R.NAV  # position (3), velocity (3), heading
MIN_DELAY = 1e-9  # s: a network with a shorter delay delivers a message at the step it is sent
STREAM_BLOCK = 4096  # uniform draws taken from the comms generator at a time (the same sequence)


def why_not_compiled(graph, native_ids: set[str], python_ids: set[str] = frozenset()) -> str | None:
    """None if ``graph``'s comms can run compiled with these vehicles' laws native, else why;
    or, with no law native, with these vehicles sending from Python (``python_ids``: those
    whose messages carry the navigation fields alone). Native and Python senders together stay
    on the graph (the order of their messages within an instant is the graph's)."""
    if graph.silent:
        return "nobody sends"
    if native_ids and python_ids:
        return "native and Python senders together"
    senders = native_ids or python_ids
    for net in graph.networks:
        if not net.compiles:
            return f"network {net.name} has a range, or collisions (acoustic with a bit rate)"
        talkers = [v for v, rs in net.receivers.items() if rs and v not in senders]
        if talkers:
            return f"{talkers[0]} sends on {net.name} {'from Python' if native_ids else 'a payload'}"
    return None


def _or_nan(x) -> float:
    return np.nan if x is None else float(x)


class InboxRows(Sequence):
    """Some receivers' inboxes (``CompiledRadio.inboxes``) read from the tables when first
    indexed: a list of dicts sender id -> newest Message to the law that reads them."""

    __slots__ = ("_radio", "_receivers", "_boxes", "__weakref__")

    def __init__(self, radio, receivers):
        self._radio, self._receivers, self._boxes = radio, list(receivers), None

    def read(self) -> list[dict[str, Message]]:
        if self._boxes is None:
            self._boxes = self._radio.inboxes(self._receivers)
        return self._boxes

    def __getitem__(self, i):
        return self.read()[i]

    def __len__(self) -> int:
        return len(self._receivers)

    def __iter__(self):
        return iter(self.read())

    def __repr__(self) -> str:
        return repr(self.read())


class LazyInbox(dict):
    """One receiver's inbox of :class:`InboxRows` (sender id -> newest Message), a dict filled
    when it is first looked at: a per-vehicle law that never reads its neighbours costs no
    inbox. Every dict method fills it first; a copy or a pickle of it is a plain dict. It is a
    fresh object at each tick, the law's own to keep or change, and what it holds is the
    tables as they were at its tick (the rows are read before the tables next change). Only
    C code that reads a dict's storage without its methods (``json``'s encoder, ``dict.items(box)``
    called on the base class) sees it empty before it is read."""

    __slots__ = ("_rows", "_k")

    def __init__(self, rows: InboxRows, k: int):
        super().__init__()
        self._rows, self._k = rows, k

    def _fill(self) -> None:
        rows, self._rows = self._rows, None
        dict.update(self, rows[self._k])

    def __reduce_ex__(self, protocol):
        return dict, (dict(self.items()),)

    def __reduce__(self):
        return self.__reduce_ex__(2)


def _filling(name: str):
    base = getattr(dict, name)

    def method(self, *args, **kwargs):
        if self._rows is not None:
            self._fill()
        return base(self, *args, **kwargs)

    method.__name__ = method.__qualname__ = name
    method.__doc__ = base.__doc__
    return method


for _name in ("__getitem__", "__contains__", "__iter__", "__len__", "__repr__", "__eq__", "__ne__",
              "__or__", "__ror__", "__ior__", "__reversed__", "__setitem__", "__delitem__",
              "__sizeof__", "get", "keys", "values", "items", "copy", "pop", "popitem",
              "setdefault", "update", "clear"):
    setattr(LazyInbox, _name, _filling(_name))


class CompiledRadio:
    """The pending arrivals, inbox tables and counts of a graph's networks, and the
    block of their addresses the compiled loops work on. ``payloads``: sender id -> (width,
    decode) of what its law adds to its messages, ``decode(values)`` the payload dict of
    ``width`` numbers."""

    def __init__(self, graph, payloads: dict | None = None, python_senders: bool = False):
        nets, n = graph.networks, len(graph.ids)
        K = len(nets)
        self.python_senders = python_senders  # the senders are Python vehicles (:meth:`send`)
        self.ids, self.rng = graph.ids, graph.rng
        self.decoders = {graph.index[v]: (width, decode) for v, (width, decode) in (payloads or {}).items()}
        self.width = FIELDS + max([0] + [w for w, _ in self.decoders.values()])
        self.delay = np.array([net.delay for net in nets], float)
        self.loss = np.array([net.loss for net in nets], float)
        self.interval = np.array([net.interval for net in nets], float)
        self.bits = np.array([[8 * self._bytes(s, net.encoding) for s in range(n)] for net in nets],
                             np.int64)
        self.bits_bare = np.array([[8 * self._bytes(s, net.encoding, bare=True) for s in range(n)]
                                   for net in nets], np.int64)  # a message without its payload
        self.last_taken = np.full((K, n), -np.inf)  # s: each modem's last message taken
        width = max([1] + [len(rs) for net in nets for rs in net.receivers.values()])
        self.receivers = np.full((K, n, width), -1, np.int64)  # (network, sender): receivers
        self.n_receivers = np.zeros((K, n), np.int64)
        for k, net in enumerate(nets):
            for s, vid in enumerate(self.ids):
                rs = [graph.index[r] for r in net.receivers[vid]]
                self.receivers[k, s, :len(rs)] = rs
                self.n_receivers[k, s] = len(rs)
        # counts: the networks' LinkCounts tables are views of these
        self.counts = [net.counts for net in nets]
        self.links = np.zeros((5, K, n, n), np.int64)  # sent, bits sent, lost, delivered, bits
        self.tx = np.zeros((2, K, n), np.int64)  # transmissions, bits transmitted
        self.late = np.zeros((K, n, n), np.int64)  # link messages delivered late
        self.airtime = np.zeros((K, n))  # s on the air per modem
        self.superseded = np.zeros((K, n), np.int64)  # messages replaced before they went out
        self._view_counts()
        self.totals = np.zeros((K, 5), np.int64)  # sent, delivered, dropped, bits transmitted, late
        # the pending arrivals: entries of one pool, in a ring per radio network and in one heap
        # keyed on (due, order queued) for the acoustic ones
        self.cap = 64
        self.q_float = np.zeros((self.cap, 2 + self.width))  # due, send time, fields
        self.q_int = np.zeros((self.cap, R.QI_SIZE), np.int64)  # order queued, sender, receiver, network
        self.heap = np.zeros(self.cap, np.int64)  # acoustic entries' places in heap order
        self.fifo = np.zeros((K, self.cap), np.int64)  # radio entries' places, per network in order
        self.ends = np.zeros((K, 2), np.int64)  # each ring's head and tail (counters)
        self.free = np.arange(self.cap)[::-1].copy()  # free places (a stack)
        # entries pending, queued so far, free places, in the heap, links cut
        self.pool = np.array([0, 0, self.cap, 0, 0], np.int64)
        # acoustic networks: sound speed (m/s; 0 for radio), the true positions at their free
        # joints (the world's qpos, bound when the loop attaches to it)
        self.sound_speed = np.array([net.sound_speed or 0.0 for net in nets], float)
        self.qpos, self.qpos_adr = np.zeros(3), np.zeros(n, np.int64)
        self.net_names = [net.name for net in nets]
        self.cut = np.zeros((K, n, n), np.uint8)  # (network, sender, receiver): links a fault cut
        self.blacked_out = np.zeros(1, np.int64)  # link messages not sent over them
        # event-triggered senders: their rules, each network's last message, their counts
        self.policy = np.full((n, 5), np.nan)
        self.policy[:, 0] = 0.0
        for vid, p in graph.policies.items():
            self.policy[graph.index[vid]] = (1.0, _or_nan(p.threshold), _or_nan(p.velocity_threshold),
                                             p.min_interval, _or_nan(p.max_interval))
        self.policy_last = np.zeros((K, n, 7))
        self.policy_last[:, :, 0] = -np.inf
        self.policy_counts = np.zeros((n, 2), np.int64)
        # timed networks (a bit rate, TDMA): each modem's rate, slots and state, and the
        # transmissions not yet settled (waiting for their modem or slot, or with copies pending)
        self.modem = np.array([[net.bit_rate or 0.0, float(net.tdma), net.slot] for net in nets], float)
        self.slot_offset = np.array([[net.slot_offset.get(v, 0.0) for v in self.ids] for net in nets],
                                    float).reshape(K, n)
        self.free_at = np.zeros((K, n))  # s: when each modem finishes its last transmission
        self.waiting = np.full((K, n), -1, np.int64)  # each modem's transmission not started
        self._new_transmissions(self.cap + K * n)
        # the inbox tables (the graph's own send times and heard flags)
        self.sent_at, self.heard = graph.sent_at, graph.heard
        self.fields = np.zeros((n, n, self.width))
        self.heard_order = np.zeros((n, n), np.int64)
        self.n_heard = np.zeros(n, np.int64)
        self.stream = np.zeros(256)  # uniform draws, filled ahead from the comms generator
        self.state = np.zeros(4, np.int64)  # stream position, stream filled, status, off
        self._header = np.zeros(R.R_COUNTS + len(R.ARRAYS), np.int64)
        self.address = int(self._header.ctypes.data)
        self._write_header()
        self._open_rows = None  # a weak reference to the last InboxRows handed out
        self._fields = np.full(self.width, np.nan)  # one Python sender's message (no payload)
        self._forget_messages()

    def _new_transmissions(self, tcap: int, keep: int = 0) -> None:
        """The transmissions' tables with room for ``tcap`` (the first ``keep`` kept)."""
        W = self.receivers.shape[2]
        old = (self.tx_f, self.tx_i, self.tx_recv, self.tx_lost, self.tx_free) if keep else None
        self.tx_f, self.tx_i = np.zeros((tcap, 2)), np.zeros((tcap, 7), np.int64)
        self.tx_recv, self.tx_lost = np.zeros((tcap, W), np.int64), np.zeros((tcap, W), np.uint8)
        self.tx_free = np.zeros(tcap + 1, np.int64)  # [free places, the places (a stack)]
        if old is None:
            self.tx_free[0] = tcap
            self.tx_free[1:] = np.arange(tcap)[::-1]
            return
        f, i, r, lost, free = old
        self.tx_f[:keep], self.tx_i[:keep], self.tx_recv[:keep], self.tx_lost[:keep] = f, i, r, lost
        n_free = int(free[0])
        self.tx_free[1:1 + n_free] = free[1:1 + n_free]
        self.tx_free[1 + n_free:1 + n_free + tcap - keep] = np.arange(tcap - 1, keep - 1, -1)
        self.tx_free[0] = n_free + tcap - keep

    def _bytes(self, s: int, encoding, bare: bool = False) -> int:
        """Sender s's message size (bytes) under ``encoding`` (``bare``: without a payload)."""
        width, decode = self.decoders.get(s, (0, None))
        payload = decode(np.zeros(width)) if decode is not None and not bare else {}
        return message_bytes(Message(self.ids[s], 0.0, np.zeros(3), np.zeros(3), 0.0, payload), encoding)

    def _forget_messages(self) -> None:
        """The Messages read from the inbox tables (receiver x sender) and the send times they
        were made for: a cache, made again from the tables."""
        n = len(self.ids)
        self.newest = np.full((n, n), None, object)
        self._seen = np.full((n, n), -np.inf)

    # -- the block -------------------------------------------------------------------------------
    def _view_counts(self) -> None:
        for k, c in enumerate(self.counts):
            c.sent, c.bits_sent, c.delivered, c.bits_delivered = (
                self.links[R.L_SENT, k], self.links[R.L_BITS_SENT, k],
                self.links[R.L_DELIVERED, k], self.links[R.L_BITS_DELIVERED, k])
            c.dropped["loss"] = self.links[R.L_LOST, k]
            c.transmissions, c.bits_transmitted = self.tx[0, k], self.tx[1, k]
            c.late, c.airtime, c.superseded = self.late[k], self.airtime[k], self.superseded[k]

    def _write_header(self) -> None:
        """The block: the counts, then each array's address (rewritten in place when an array
        is replaced, so the control block's pointer to it stays good)."""
        h = self._header
        h[[R.R_K, R.R_N, R.R_W, R.R_CAP, R.R_SCAP, R.R_F, R.R_NQ, R.R_TCAP]] = (
            len(self.delay), len(self.ids), self.receivers.shape[2], self.cap, len(self.stream),
            self.width, len(self.qpos), len(self.tx_f))
        for j, name in enumerate(R.ARRAYS):
            a = self.heard.view(np.uint8) if name == "heard" else getattr(self, name)
            if not a.flags.c_contiguous:
                raise RuntimeError(f"compiled radio: {name} must be contiguous (a bug)")
            h[R.R_COUNTS + j] = a.ctypes.data

    def block(self, blocked: set) -> None:
        """The links cut (the comms graph's ``blocked``: (network or None, sender or None,
        receiver or None) triples, None for any)."""
        self.cut[:] = self.cuts(blocked)
        self.pool[R.P_CUT] = int(self.cut.sum())

    def cuts(self, blocked: set) -> np.ndarray:
        """The (network, sender, receiver) flags of the links ``blocked`` cuts (as :meth:`block`
        takes it)."""
        cut = np.zeros_like(self.cut)
        for net, sender, receiver in blocked:
            ks = [k for k, name in enumerate(self.net_names) if net is None or name == net]
            ss = [self.ids.index(sender)] if sender is not None else range(len(self.ids))
            rs = [self.ids.index(receiver)] if receiver is not None else range(len(self.ids))
            cut[np.ix_(ks, list(ss), list(rs))] = 1
        return cut

    def bind(self, world) -> None:
        """Read the true positions (acoustic travel times) from ``world``'s MuJoCo data."""
        rows = [world.vehicle(v).index for v in self.ids]
        self.qpos = world.data.qpos
        self.qpos_adr = np.ascontiguousarray(world._qpos_adr[rows], np.int64)
        self._write_header()

    def __getstate__(self):
        state = dict(self.__dict__)
        del state["_header"], state["address"]  # addresses of this process
        state["_open_rows"] = None
        for cache in ("newest", "_seen"):
            del state[cache]
        state["qpos"] = np.zeros(3)  # the world's: bound again to the world it meets
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._forget_messages()
        self._view_counts()  # pickling copies the views: the counts read these arrays again
        self._header = np.zeros(R.R_COUNTS + len(R.ARRAYS), np.int64)
        self.address = int(self._header.ctypes.data)
        self._write_header()

    # -- between two wake-ups ---------------------------------------------------------------------
    def reserve(self, messages: np.ndarray) -> None:
        """Room for ``messages`` (n,: how many each vehicle may send until the next wake-up):
        the rings' places for their kept copies and the stream's draws for their losses."""
        copies = self.n_receivers @ messages  # (K,): link messages per network at most
        need = int(self.pool[R.P_SIZE] + copies.sum())
        if need > self.cap:
            self._grow(need)
        draws = int(copies @ (self.loss > 0))
        at, filled = int(self.state[R.S_AT]), int(self.state[R.S_FILLED])
        if draws > filled - at:  # the draws left first, then the generator's next ones in order
            self._refill(at, filled, max(draws - (filled - at), STREAM_BLOCK))

    def _refill(self, at: int, filled: int, more: int) -> None:
        left = filled - at
        if left + more > len(self.stream):
            stream = np.zeros(left + more)
            stream[:left] = self.stream[at:filled]
            self.stream = stream
            self._write_header()
        else:
            self.stream[:left] = self.stream[at:filled].copy()
        self.stream[left:left + more] = self.rng.random(more)
        self.state[R.S_AT], self.state[R.S_FILLED] = 0, left + more

    def _grow(self, need: int) -> None:
        """Room for ``need`` pending arrivals: the entries keep their places, the new places
        are free."""
        cap = self.cap
        while cap < need:
            cap *= 2
        qf, qi = np.zeros((cap, self.q_float.shape[1])), np.zeros((cap, R.QI_SIZE), np.int64)
        qf[:self.cap], qi[:self.cap] = self.q_float, self.q_int
        heap, free = np.zeros(cap, np.int64), np.zeros(cap, np.int64)
        heap[:self.cap] = self.heap
        fifo = np.zeros((len(self.delay), cap), np.int64)  # each ring from its head, in order
        for k, (head, tail) in enumerate(self.ends.tolist()):
            fifo[k, :tail - head] = self.fifo[k, np.arange(head, tail) % self.cap]
            self.ends[k] = 0, tail - head
        n_free = int(self.pool[R.P_FREE])
        free[:n_free] = self.free[:n_free]
        free[n_free:n_free + cap - self.cap] = np.arange(cap - 1, self.cap - 1, -1)
        self.pool[R.P_FREE] = n_free + cap - self.cap
        self.q_float, self.q_int, self.heap, self.free, self.fifo, self.cap = qf, qi, heap, free, fifo, cap
        K, n = self.n_receivers.shape
        self._new_transmissions(cap + K * n, keep=len(self.tx_f))
        self._write_header()

    def send_many(self, t: float, messages: list) -> None:
        """Python senders' messages at t (s) in their order: their navigation fields alone, by
        the compiled rules (modem interval, event-triggered rule, losses, travel times), as
        MuJoCo's callback sends a native tick's; room for them is :meth:`reserve`'s. Each
        (sender, position m, velocity m/s, heading rad), or (senders (m,), positions (m, 3),
        velocities (m, 3), headings (m,)) for m messages in a row."""
        if not messages:
            return
        if len(messages) == 1 and not isinstance(messages[0][0], np.ndarray):  # one: no arrays made
            s, position, velocity, heading = messages[0]
            f = self._fields
            f[0:3], f[3:6], f[6] = position, velocity, heading
            R.send_at(self.address, s, t, f)
            return
        sizes = [len(m[0]) if isinstance(m[0], np.ndarray) else 1 for m in messages]
        f = np.full((sum(sizes), self.width), np.nan)
        senders = np.empty(len(f), np.int64)
        k = 0
        for m, (who, position, velocity, heading) in zip(sizes, messages):
            senders[k:k + m] = who
            f[k:k + m, 0:3] = position
            f[k:k + m, 3:6] = velocity
            f[k:k + m, 6] = heading
            k += m
        R.send_many_at(self.address, senders, t, f)

    def pump(self, control_address: int, t: float) -> None:
        """The native ticks' messages not yet sent, on the air; then what is due by t (s), so
        the ticks the runner runs at t hear what arrived by t (as the callback's do)."""
        self._close_rows()
        R.pump_at(self.address, control_address)
        R.deliver_at(self.address, t)
        self.check()

    def deliver(self, t: float) -> None:
        """Every arrival due by t (s) into its receiver's inbox tables."""
        self._close_rows()
        R.deliver_at(self.address, t)

    def check(self) -> None:
        status = int(self.state[R.S_STATUS])
        if status:
            why = {1: "its stream of draws ran dry", 2: "its heap of arrivals overflowed"}.get(status, status)
            raise RuntimeError(f"compiled radio: {why} (a bug)")

    def replaying(self, on: bool) -> None:
        """While a block of steps is stepped again (to name a divergence), send nothing more."""
        self.state[R.S_OFF] = int(on)

    def sync_policies(self, policies: dict) -> None:
        """The event-triggered senders' counts (ticks that sent, and that sent on none) from the
        compiled ones."""
        for vid, p in policies.items():
            p.events, p.held = (int(x) for x in self.policy_counts[self.ids.index(vid)])

    def sync(self) -> None:
        """The networks' running totals (what the time series sample) from the compiled ones."""
        for c, (sent, delivered, dropped, bits, late) in zip(self.counts, self.totals.tolist()):
            c.n_sent, c.n_delivered, c.n_dropped, c.n_bits, c.n_late = sent, delivered, dropped, bits, late

    def settle(self, now: float) -> None:
        """Every transmission waiting for its modem or slot that started by ``now`` (s) counted
        as gone out (what the graph's statistics count)."""
        R.settle_started_at(self.address, now)

    def inbox(self, r: int) -> dict[str, Message]:
        """Receiver r's inbox: sender id -> its newest Message, in the order first heard (a
        fresh dict, of Messages kept since the tables last changed)."""
        return self.inboxes([r])[0]

    def inbox_rows(self, receivers: list[int]) -> InboxRows:
        """:meth:`inboxes` read when first indexed (a law that reads no inbox costs nothing),
        as the tables are now: read before the tables next change if still unread."""
        rows = InboxRows(self, receivers)
        self._open_rows = weakref.ref(rows)
        return rows

    def _close_rows(self) -> None:
        """The inbox rows still open and unread, read now: the tables are about to change."""
        rows = self._open_rows() if self._open_rows is not None else None
        if rows is not None:
            rows.read()
        self._open_rows = None

    def inboxes(self, receivers: list[int]) -> list[dict[str, Message]]:
        """:meth:`inbox` of each of these receivers."""
        self._refresh()
        ids, newest, order, n_heard = self.ids, self.newest, self.heard_order, self.n_heard.tolist()
        out = []
        for r in receivers:
            row = newest[r]
            out.append({ids[s]: row[s] for s in order[r, :n_heard[r]].tolist()})
        return out

    def _refresh(self) -> None:
        """The newest Message of every (receiver, sender) whose send time in the tables has
        changed since they were last read: each message made once for all its receivers (one
        object, as the comms graph shares it)."""
        r, s, t, first = _changed_pairs(self.sent_at, self._seen)
        if not len(r):
            return
        starts = np.flatnonzero(first)
        made = np.empty(len(starts), object)
        rows = self.fields[r[starts], s[starts]]  # (M, R_F), a copy: the messages' own numbers
        made[:] = [self._message(f, j, when, heading) for f, j, when, heading in
                   zip(rows, s[starts].tolist(), t[starts].tolist(), rows[:, 6].tolist())]
        self.newest[r, s] = made[np.cumsum(first) - 1]

    def _message(self, f: np.ndarray, s: int, t: float, heading: float) -> Message:
        """Sender s's message sent at t (s) with this heading (rad) from its fields f (R_F,), a
        row of its own (the message's position and velocity are views of it)."""
        width, decode = self.decoders.get(s, (0, None))
        payload = (decode(f[FIELDS:FIELDS + width].copy())
                   if decode is not None and not np.isnan(f[FIELDS]) else {})
        return Message(self.ids[s], t, f[:3], f[3:6], heading, payload)


@cached_njit
def _changed_pairs(sent_at, seen):  # pragma: no cover - compiled
    """The (receiver, sender) pairs whose newest send time (s) differs from ``seen`` (updated
    to it): receivers, senders, times, ordered by sender then time (numpy's
    ``lexsort((t, s))`` of the pairs in row order), and whether each starts a new message."""
    n_r, n_s = sent_at.shape
    m = 0
    for i in range(n_r):
        for j in range(n_s):
            if sent_at[i, j] != seen[i, j]:
                m += 1
    r, s, t = np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m)
    k = 0
    for i in range(n_r):
        for j in range(n_s):
            if sent_at[i, j] != seen[i, j]:
                r[k], s[k], t[k] = i, j, sent_at[i, j]
                seen[i, j] = sent_at[i, j]
                k += 1
    by_t = np.argsort(t, kind="mergesort")  # stable sorts: by time, then by sender
    order = by_t[np.argsort(s[by_t], kind="mergesort")]
    r, s, t = r[order], s[order], t[order]
    first = np.ones(m, np.bool_)
    for k in range(1, m):
        first[k] = s[k] != s[k - 1] or t[k] != t[k - 1]
    return r, s, t, first
