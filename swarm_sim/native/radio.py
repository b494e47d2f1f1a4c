"""Compiled radio (modems with a bit rate and TDMA slots, acoustic links without collisions)
over a *radio block*: sending a
message, delivering the arrivals due, pumping the native control groups' new messages into it,
and a follower's slot from its inbox, callable from MuJoCo's control callback (between two
wake-ups of the runner) and from Python (at its instants) alike.

The rules and the arrays are :mod:`swarm_sim.comms.radio`'s (which builds the block): a network
takes a sender's message when its modem interval has passed; each receiver's copy is lost when
its uniform draw is below the network's loss (the draws read in order from a stream the runner
fills ahead from the comms generator); a kept copy is due ``delay`` s after sending, plus, on
an acoustic network (a ``sound_speed`` c > 0), the travel time d / c over the range d between
the sender's and the receiver's true positions at sending (``qpos`` at their free joints).
The pending arrivals are entries of one pool, in a first-in first-out ring per radio network
(a constant delay keeps them in time order) and in one binary heap keyed on (due, order queued)
for the acoustic ones (their travel times differ per receiver); delivering takes the earliest
of the rings' heads and the heap's top by (due, order queued), the order the comms graph's
queue pops them in, and keeps, per receiver and sender, the newest by send time.

A message is ``R_F`` numbers: the seven navigation fields (position, velocity, heading), then
the payload its sender's law adds (a fixed width per law, zeros past a sender's own), and its
size in bits is per network and sender (``bits``: the encoding's navigation fields and the
sender's payload). A payload whose first number is NaN is none (a law with nothing to add yet):
such a message has the size of the navigation fields alone (``bits_bare``).

Block layout (int64): ``R_COUNTS`` counts, then the addresses of :data:`ARRAYS` in that order.
``state`` is [stream position, stream filled, status, off]; status 1: the stream ran dry (a
bug: the runner fills it for every message until its next wake-up), 2: the heap overflowed (a
bug likewise); off 1: sending does nothing (a block of steps replayed to find a divergence).
``pool`` is [entries pending, entries queued so far, free places, entries in the heap, links
cut]. ``cut`` (network,
sender, receiver) marks the links a fault has cut (a blackout): a message is not sent over
them, and ``blacked_out`` counts the link messages not sent, as the comms graph does.

Event-triggered senders (:mod:`swarm_sim.comms.policy`: the rule of Seyboth, Dimarogonas and
Johansson 2013 with the state predicted from the last message): ``policy`` (n, 5) per sender
[on, threshold, velocity threshold, least interval, longest interval] (NaN: none),
``policy_last`` (K, n, 7) per network the last message it carried [t, position, velocity]
(t = -inf: none yet), ``policy_counts`` (n, 2) [ticks that sent, ticks that sent on none].
"""

from __future__ import annotations

import math

import numpy as np
from numba import carray, njit

from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _f64, _i64, _u8

EPS = 1e-9  # s: modem intervals (the comms graph's tolerance)
DUE = 1e-12  # s: arrival times
R_K, R_N, R_W, R_CAP, R_SCAP, R_F, R_NQ, R_TCAP, R_COUNTS = 0, 1, 2, 3, 4, 5, 6, 7, 8
ARRAYS = ("delay", "loss", "interval", "bits", "last_taken", "receivers", "n_receivers", "links",
          "tx", "totals", "q_float", "q_int", "heap", "free", "pool", "fifo", "ends", "sent_at", "fields",
          "heard", "heard_order", "n_heard", "stream", "state", "sound_speed", "qpos",
          "qpos_adr", "bits_bare", "cut", "blacked_out", "policy", "policy_last", "policy_counts",
          "modem", "slot_offset", "free_at", "waiting", "tx_f", "tx_i", "tx_recv", "tx_lost",
          "tx_free", "late", "airtime", "superseded")
(DELAY, LOSS, INTERVAL, BITS, LAST_TAKEN, RECEIVERS, N_RECEIVERS, LINKS, TX, TOTALS, Q_FLOAT,
 Q_INT, HEAP, FREE, POOL, FIFO, ENDS, SENT_AT, FIELDS, HEARD, HEARD_ORDER, N_HEARD, STREAM,
 STATE, SOUND_SPEED, QPOS, QPOS_ADR, BITS_BARE, CUT, BLACKED_OUT, POLICY, POLICY_LAST,
 POLICY_COUNTS, MODEM, SLOT_OFFSET, FREE_AT, WAITING, TX_F, TX_I, TX_RECV, TX_LOST, TX_FREE, LATE,
 AIRTIME, SUPERSEDED) = range(R_COUNTS, R_COUNTS + len(ARRAYS))
L_SENT, L_BITS_SENT, L_LOST, L_DELIVERED, L_BITS_DELIVERED = range(5)  # links' tables
QF_DUE, QF_SENT, QF_FIELDS = 0, 1, 2  # q_float columns: due, send time, the R_F fields
NAV = 7  # the navigation fields of a message: position (3), velocity (3), heading
RELAYED = 10  # a relayed reference in a hub's payload: position (3), velocity (3), heading, acceleration (3)
QI_ORDER, QI_SENDER, QI_RECEIVER, QI_NETWORK, QI_BITS, QI_TX, QI_SIZE = range(7)  # q_int columns
# a timed network's transmissions (tx_f: start, end; tx_i: sender, network, bits, late, state,
# receivers, entries pending), their states, and a modem's columns (modem: bit rate (0: none),
# TDMA (1/0), slot length)
TF_START, TF_END = range(2)
TI_SENDER, TI_NETWORK, TI_BITS, TI_LATE, TI_STATE, TI_NR, TI_PENDING = range(7)
TX_IDLE, TX_WAITING, TX_SENT, TX_CANCELLED = range(4)
M_RATE, M_TDMA, M_SLOT = range(3)
S_AT, S_FILLED, S_STATUS, S_OFF = range(4)
P_SIZE, P_QUEUED, P_FREE, P_HEAP, P_CUT = range(5)


@njit(cache=True)
def header(address):
    return carray(_i64(address), R_COUNTS + len(ARRAYS))


@njit(cache=True)
def _earlier(qf, qi, a, b):
    """Whether queue entry a is due before entry b: by due time, then by the order queued."""
    return qf[a, QF_DUE] < qf[b, QF_DUE] or (qf[a, QF_DUE] == qf[b, QF_DUE]
                                             and qi[a, QI_ORDER] < qi[b, QI_ORDER])


@njit(cache=True)
def _push(heap, pool, free, qf, qi):
    """Add the entry at place free[pool[P_FREE] - 1] (just filled) to the heap."""
    pool[P_FREE] -= 1
    e = free[pool[P_FREE]]
    j = pool[P_HEAP]
    pool[P_HEAP] += 1
    pool[P_SIZE] += 1
    while j > 0:  # sift up
        parent = (j - 1) // 2
        if not _earlier(qf, qi, e, heap[parent]):
            break
        heap[j] = heap[parent]
        j = parent
    heap[j] = e


@njit(cache=True)
def _pop(heap, pool, free, qf, qi):
    """Take the earliest entry off the heap (its place freed, its contents left for the
    caller to read before the next push)."""
    top = heap[0]
    pool[P_HEAP] -= 1
    pool[P_SIZE] -= 1
    size = pool[P_HEAP]
    if size > 0:
        e, j = heap[size], 0
        while True:  # sift down
            c = 2 * j + 1
            if c >= size:
                break
            if c + 1 < size and _earlier(qf, qi, heap[c + 1], heap[c]):
                c += 1
            if not _earlier(qf, qi, heap[c], e):
                break
            heap[j] = heap[c]
            j = c
        heap[j] = e
    free[pool[P_FREE]] = top
    pool[P_FREE] += 1
    return top


@njit(cache=True)
def distance(ax, ay, az, bx, by, bz):
    """The range (m) between two points, in the comms graph's operations
    (:func:`swarm_sim.comms.medium.distance`)."""
    dx, dy, dz = bx - ax, by - ay, bz - az
    return math.sqrt(dx * dx + dy * dy + dz * dz)


@njit(cache=True)
def _event_due(rule, last, t, fields):
    """Whether an event-triggered sender broadcasts at t (s) on a network whose last message it
    carried is ``last`` [t, p, v]: not before the least interval, at the longest, else when
    its observed position left p + v age by the threshold or its velocity left v by its own."""
    if last[0] == -np.inf:
        return True
    age = t - last[0]
    if age < rule[3] - EPS:
        return False
    if not math.isnan(rule[4]) and age >= rule[4] - EPS:
        return True
    if not math.isnan(rule[1]):
        d0 = (fields[0] - last[1]) - last[4] * age
        d1 = (fields[1] - last[2]) - last[5] * age
        d2 = (fields[2] - last[3]) - last[6] * age
        if d0 * d0 + d1 * d1 + d2 * d2 > rule[1] * rule[1]:
            return True
    if not math.isnan(rule[2]):
        e0, e1, e2 = fields[3] - last[4], fields[4] - last[5], fields[5] - last[6]
        if e0 * e0 + e1 * e1 + e2 * e2 > rule[2] * rule[2]:
            return True
    return False


@njit(cache=True)
def _next_slot(off, interval, t):
    """The start (s) of a sender's first TDMA slot at or after t (``Network.next_slot``)."""
    return off + math.ceil((t - off) / interval - EPS) * interval


@njit(cache=True)
def _commit(hr, x):
    """Timed transmission x has gone out: its link messages and drops counted, its modem busy
    until it ends (``CommGraph._commit``)."""
    K, n, W, tcap = hr[R_K], hr[R_N], hr[R_W], hr[R_TCAP]
    tx_f, tx_i = carray(_f64(hr[TX_F]), (tcap, 2)), carray(_i64(hr[TX_I]), (tcap, 7))
    if tx_i[x, TI_STATE] != TX_WAITING:
        return
    tx_i[x, TI_STATE] = TX_SENT
    s, k, b = tx_i[x, TI_SENDER], tx_i[x, TI_NETWORK], tx_i[x, TI_BITS]
    recv, lost = carray(_i64(hr[TX_RECV]), (tcap, W)), carray(_u8(hr[TX_LOST]), (tcap, W))
    links, tx = carray(_i64(hr[LINKS]), (5, K, n, n)), carray(_i64(hr[TX]), (2, K, n))
    totals = carray(_i64(hr[TOTALS]), (K, 5))
    airtime = carray(_f64(hr[AIRTIME]), (K, n))
    tx[0, k, s] += 1
    tx[1, k, s] += b
    airtime[k, s] += tx_f[x, TF_END] - tx_f[x, TF_START]
    nr = tx_i[x, TI_NR]
    totals[k, 0] += nr
    totals[k, 3] += b
    for j in range(nr):
        r = recv[x, j]
        links[L_SENT, k, r, s] += 1
        links[L_BITS_SENT, k, r, s] += b
        if lost[x, j]:
            links[L_LOST, k, r, s] += 1
            totals[k, 2] += 1
    free_at, waiting = carray(_f64(hr[FREE_AT]), (K, n)), carray(_i64(hr[WAITING]), (K, n))
    free_at[k, s] = max(free_at[k, s], tx_f[x, TF_END])
    if waiting[k, s] == x:
        waiting[k, s] = -1


@njit(cache=True)
def _release(hr, x):
    """Transmission x's place back to the free ones once it is settled and nothing of it is
    pending."""
    tcap = hr[R_TCAP]
    tx_i = carray(_i64(hr[TX_I]), (tcap, 7))
    if tx_i[x, TI_PENDING] == 0 and tx_i[x, TI_STATE] in (TX_SENT, TX_CANCELLED):
        tx_i[x, TI_STATE] = TX_IDLE
        tfree = carray(_i64(hr[TX_FREE]), tcap + 1)
        tfree[1 + tfree[0]] = x
        tfree[0] += 1


@njit(cache=True)
def settle_started(hr, now):
    """Every waiting transmission that started by ``now`` (s) gone out (``statistics`` counts
    them)."""
    K, n = hr[R_K], hr[R_N]
    tx_f = carray(_f64(hr[TX_F]), (hr[R_TCAP], 2))
    waiting = carray(_i64(hr[WAITING]), (K, n))
    for k in range(K):
        for s in range(n):
            x = waiting[k, s]
            if x >= 0 and tx_f[x, TF_START] <= now + EPS:
                _commit(hr, x)
                _release(hr, x)


@njit(cache=True)
def _send_timed(hr, k, s, t, fields, b):
    """Sender s's message at t (s) of b bits on timed network k (a bit rate, TDMA or both): the
    waiting one it replaces settled, its transmission scheduled after its modem's last and at
    its slot, its losses drawn now, the kept copies queued due delay after it ends
    (``CommGraph.broadcast`` with ``Network.schedule``); False if the stream or a table ran
    dry (a bug: the state's status says which)."""
    K, n, W, cap, nf, tcap = hr[R_K], hr[R_N], hr[R_W], hr[R_CAP], hr[R_F], hr[R_TCAP]
    state = carray(_i64(hr[STATE]), 4)
    modem = carray(_f64(hr[MODEM]), (K, 3))
    loss, delay = carray(_f64(hr[LOSS]), K), carray(_f64(hr[DELAY]), K)
    receivers, nrec = carray(_i64(hr[RECEIVERS]), (K, n, W)), carray(_i64(hr[N_RECEIVERS]), (K, n))
    cut, pool = carray(_u8(hr[CUT]), (K, n, n)), carray(_i64(hr[POOL]), 5)
    free_at, waiting = carray(_f64(hr[FREE_AT]), (K, n)), carray(_i64(hr[WAITING]), (K, n))
    tx_f, tx_i = carray(_f64(hr[TX_F]), (tcap, 2)), carray(_i64(hr[TX_I]), (tcap, 7))
    recv, lost = carray(_i64(hr[TX_RECV]), (tcap, W)), carray(_u8(hr[TX_LOST]), (tcap, W))
    tfree = carray(_i64(hr[TX_FREE]), tcap + 1)
    stream = carray(_f64(hr[STREAM]), hr[R_SCAP])
    superseded = carray(_i64(hr[SUPERSEDED]), (K, n))
    w = waiting[k, s]  # the message waiting for the modem or the slot: gone out, or replaced
    if w >= 0:
        if tx_f[w, TF_START] <= t + EPS:
            _commit(hr, w)
        else:
            tx_i[w, TI_STATE] = TX_CANCELLED
            superseded[k, s] += 1
            waiting[k, s] = -1
        _release(hr, w)
    air = b / modem[k, M_RATE] if modem[k, M_RATE] > 0.0 else 0.0
    start = max(t, free_at[k, s])
    if modem[k, M_TDMA] != 0.0:
        off = carray(_f64(hr[SLOT_OFFSET]), (K, n))[k, s]
        own = _next_slot(off, carray(_f64(hr[INTERVAL]), K)[k], t)
        start = _next_slot(off, carray(_f64(hr[INTERVAL]), K)[k], start)
        late = start > own + EPS or air > modem[k, M_SLOT] + EPS
    else:
        late = start > t + EPS
    if tfree[0] == 0:
        state[S_STATUS] = 2
        return False
    tfree[0] -= 1
    x = tfree[1 + tfree[0]]
    tx_f[x, TF_START], tx_f[x, TF_END] = start, start + air
    tx_i[x, TI_SENDER], tx_i[x, TI_NETWORK], tx_i[x, TI_BITS] = s, k, b
    tx_i[x, TI_LATE], tx_i[x, TI_STATE], tx_i[x, TI_PENDING] = 1 if late else 0, TX_WAITING, 0
    nr = 0
    for j in range(nrec[k, s]):
        r = receivers[k, s, j]
        if pool[P_CUT] != 0 and cut[k, s, r]:
            continue
        recv[x, nr], lost[x, nr] = r, 0
        if loss[k] > 0.0:
            if state[S_AT] >= state[S_FILLED]:
                state[S_STATUS] = 1
                return False
            u = stream[state[S_AT]]
            state[S_AT] += 1
            lost[x, nr] = 1 if u < loss[k] else 0
        nr += 1
    tx_i[x, TI_NR] = nr
    if start <= t + EPS:
        _commit(hr, x)
    else:
        waiting[k, s] = x
    qf, qi = carray(_f64(hr[Q_FLOAT]), (cap, 2 + nf)), carray(_i64(hr[Q_INT]), (cap, QI_SIZE))
    heap, free = carray(_i64(hr[HEAP]), cap), carray(_i64(hr[FREE]), cap)
    due = start + delay[k] + air
    for j in range(nr):
        if lost[x, j]:
            continue
        if pool[P_FREE] == 0:
            state[S_STATUS] = 2
            return False
        e = free[pool[P_FREE] - 1]
        qf[e, QF_DUE], qf[e, QF_SENT] = due, t
        for c in range(nf):
            qf[e, QF_FIELDS + c] = fields[c]
        qi[e, QI_ORDER], qi[e, QI_SENDER], qi[e, QI_RECEIVER], qi[e, QI_NETWORK] = (
            pool[P_QUEUED], s, recv[x, j], k)
        qi[e, QI_BITS], qi[e, QI_TX] = b, x
        pool[P_QUEUED] += 1
        tx_i[x, TI_PENDING] += 1
        _push(heap, pool, free, qf, qi)
    _release(hr, x)
    return True


@njit(cache=True)
def send(hr, s, t, fields):
    """Sender s's message at t (s) with its R_F fields, to each network that takes it."""
    K, n, W, cap, nf = hr[R_K], hr[R_N], hr[R_W], hr[R_CAP], hr[R_F]
    state = carray(_i64(hr[STATE]), 4)
    if state[S_OFF] != 0:
        return
    loss, delay = carray(_f64(hr[LOSS]), K), carray(_f64(hr[DELAY]), K)
    interval, bits = carray(_f64(hr[INTERVAL]), K), carray(_i64(hr[BITS]), (K, n))
    if nf > NAV and math.isnan(fields[NAV]):  # no payload
        bits = carray(_i64(hr[BITS_BARE]), (K, n))
    c_sound = carray(_f64(hr[SOUND_SPEED]), K)
    last = carray(_f64(hr[LAST_TAKEN]), (K, n))
    receivers, nrec = carray(_i64(hr[RECEIVERS]), (K, n, W)), carray(_i64(hr[N_RECEIVERS]), (K, n))
    links, tx = carray(_i64(hr[LINKS]), (5, K, n, n)), carray(_i64(hr[TX]), (2, K, n))
    totals = carray(_i64(hr[TOTALS]), (K, 5))
    qf, qi = carray(_f64(hr[Q_FLOAT]), (cap, 2 + nf)), carray(_i64(hr[Q_INT]), (cap, QI_SIZE))
    heap, free = carray(_i64(hr[HEAP]), cap), carray(_i64(hr[FREE]), cap)
    pool = carray(_i64(hr[POOL]), 5)
    fifo, ends = carray(_i64(hr[FIFO]), (K, cap)), carray(_i64(hr[ENDS]), (K, 2))
    qpos, adr = carray(_f64(hr[QPOS]), hr[R_NQ]), carray(_i64(hr[QPOS_ADR]), n)
    stream = carray(_f64(hr[STREAM]), hr[R_SCAP])
    cut, blacked = carray(_u8(hr[CUT]), (K, n, n)), carray(_i64(hr[BLACKED_OUT]), 1)
    rule = carray(_f64(hr[POLICY]), (n, 5))[s]
    p_last = carray(_f64(hr[POLICY_LAST]), (K, n, 7))
    on_events = rule[0] != 0.0
    due_any = took_any = False
    modem = carray(_f64(hr[MODEM]), (K, 3))
    for k in range(K):
        nr = nrec[k, s]
        if nr == 0:
            continue
        if on_events:
            if not _event_due(rule, p_last[k, s], t, fields):
                continue
            due_any = True
        timed = modem[k, M_RATE] > 0.0 or modem[k, M_TDMA] != 0.0
        if modem[k, M_TDMA] == 0.0:  # (with TDMA every message is taken: it waits for its slot)
            if t - last[k, s] < interval[k] - EPS:
                continue
            last[k, s] = t
        if on_events:  # what this network's receivers now predict from
            took_any = True
            p_last[k, s, 0] = t
            for c in range(6):
                p_last[k, s, 1 + c] = fields[c]
        live = nr
        if pool[P_CUT] != 0:
            for j in range(nr):
                live -= cut[k, s, receivers[k, s, j]]
            blacked[0] += nr - live
            if live == 0:  # every link cut: nothing goes out
                continue
        if timed:
            if not _send_timed(hr, k, s, t, fields, bits[k, s]):
                return
            continue
        tx[0, k, s] += 1
        tx[1, k, s] += bits[k, s]
        totals[k, 0] += live
        totals[k, 3] += bits[k, s]
        for j in range(nr):
            r = receivers[k, s, j]
            if pool[P_CUT] != 0 and cut[k, s, r]:
                continue
            links[L_SENT, k, r, s] += 1
            links[L_BITS_SENT, k, r, s] += bits[k, s]
            if loss[k] > 0.0:
                if state[S_AT] >= state[S_FILLED]:
                    state[S_STATUS] = 1
                    return
                u = stream[state[S_AT]]
                state[S_AT] += 1
                if u < loss[k]:
                    links[L_LOST, k, r, s] += 1
                    totals[k, 2] += 1
                    continue
            if pool[P_FREE] == 0:
                state[S_STATUS] = 2
                return
            lag = delay[k]
            if c_sound[k] > 0.0:  # acoustic: the travel time between the true positions now
                a, b = adr[s], adr[r]
                lag = lag + distance(qpos[a], qpos[a + 1], qpos[a + 2], qpos[b], qpos[b + 1],
                                     qpos[b + 2]) / c_sound[k]
            e = free[pool[P_FREE] - 1]
            qf[e, QF_DUE] = t + lag
            qf[e, QF_SENT] = t
            for c in range(nf):
                qf[e, QF_FIELDS + c] = fields[c]
            qi[e, QI_ORDER], qi[e, QI_SENDER], qi[e, QI_RECEIVER], qi[e, QI_NETWORK] = (
                pool[P_QUEUED], s, r, k)
            qi[e, QI_BITS], qi[e, QI_TX] = bits[k, s], -1
            pool[P_QUEUED] += 1
            if c_sound[k] > 0.0:
                _push(heap, pool, free, qf, qi)
            else:  # at the tail of the network's ring: due after everything in it
                pool[P_FREE] -= 1
                pool[P_SIZE] += 1
                fifo[k, ends[k, 1] % cap] = e
                ends[k, 1] += 1
    if on_events:  # the tick sent on some network, or on none
        counts = carray(_i64(hr[POLICY_COUNTS]), (n, 2))
        counts[s, 0 if due_any and took_any else 1] += 1


@njit(cache=True)
def deliver(hr, t):
    """The arrivals due by t (s), in (due, order queued): each counted, and kept by its
    receiver where it is not older than what that receiver has of its sender."""
    K, n, cap, nf = hr[R_K], hr[R_N], hr[R_CAP], hr[R_F]
    pool = carray(_i64(hr[POOL]), 5)
    if pool[P_SIZE] == 0:
        return
    qf, qi = carray(_f64(hr[Q_FLOAT]), (cap, 2 + nf)), carray(_i64(hr[Q_INT]), (cap, QI_SIZE))
    heap, free = carray(_i64(hr[HEAP]), cap), carray(_i64(hr[FREE]), cap)
    fifo, ends = carray(_i64(hr[FIFO]), (K, cap)), carray(_i64(hr[ENDS]), (K, 2))
    links, totals = carray(_i64(hr[LINKS]), (5, K, n, n)), carray(_i64(hr[TOTALS]), (K, 5))
    sent_at, table = carray(_f64(hr[SENT_AT]), (n, n)), carray(_f64(hr[FIELDS]), (n, n, nf))
    heard, order = carray(_u8(hr[HEARD]), (n, n)), carray(_i64(hr[HEARD_ORDER]), (n, n))
    n_heard = carray(_i64(hr[N_HEARD]), n)
    while pool[P_SIZE] > 0:
        e, ring = -1, -1  # the earliest due entry: a ring's head or the heap's top
        if pool[P_HEAP] > 0 and qf[heap[0], QF_DUE] <= t + DUE:
            e = heap[0]
        for k in range(K):
            if ends[k, 0] == ends[k, 1]:
                continue
            head = fifo[k, ends[k, 0] % cap]
            if qf[head, QF_DUE] <= t + DUE and (e < 0 or _earlier(qf, qi, head, e)):
                e, ring = head, k
        if e < 0:
            return
        if ring < 0:
            _pop(heap, pool, free, qf, qi)
        else:
            ends[ring, 0] += 1
            pool[P_SIZE] -= 1
            free[pool[P_FREE]] = e
            pool[P_FREE] += 1
        r, s, k = qi[e, QI_RECEIVER], qi[e, QI_SENDER], qi[e, QI_NETWORK]
        x = qi[e, QI_TX]
        if x >= 0:  # a timed network's: skipped if replaced before it went out, else it went out
            tx_i = carray(_i64(hr[TX_I]), (hr[R_TCAP], 7))
            tx_i[x, TI_PENDING] -= 1
            if tx_i[x, TI_STATE] == TX_CANCELLED:
                _release(hr, x)
                continue
            _commit(hr, x)
            if tx_i[x, TI_LATE]:
                carray(_i64(hr[LATE]), (K, n, n))[k, r, s] += 1
                totals[k, 4] += 1
            _release(hr, x)
        links[L_DELIVERED, k, r, s] += 1
        links[L_BITS_DELIVERED, k, r, s] += qi[e, QI_BITS]
        totals[k, 1] += 1
        sent = qf[e, QF_SENT]
        if sent_at[r, s] <= sent:
            if heard[r, s] == 0:
                heard[r, s] = 1
                order[r, n_heard[r]] = s
                n_heard[r] += 1
            sent_at[r, s] = sent
            for c in range(nf):
                table[r, s, c] = qf[e, QF_FIELDS + c]


@njit(cache=True)
def pump(hr, control):
    """The messages of the native groups' ticks observed and not yet sent (``control``: the
    control block's header, :mod:`swarm_sim.native.control`), sent in the order the Python path
    sends them: by tick time, then by vehicle (world row) across the groups; whether any was
    sent.
    Delivering is the caller's: MuJoCo's callback delivers at the start of every step (and
    after sending, what a network without delay has due at once), the runner after this."""
    ng = control[T.CB_GROUPS]
    waiting = False  # most steps: no tick, nothing to send (and nothing more due)
    for g in range(ng):
        h = carray(_i64(control[T.CB_FIRST + 2 * g + 1]), T.LAW)
        cur = carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)
        waiting = waiting or cur[T.CUR_RADIO] < cur[T.CUR_OBSERVED]
    if not waiting:
        return False
    heads = np.empty((ng, 2), np.int64)  # per group: the next tick to send, the next member
    for g in range(ng):
        h = carray(_i64(control[T.CB_FIRST + 2 * g + 1]), T.LAW)
        heads[g, 0] = carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)[T.CUR_RADIO]
        heads[g, 1] = 0
    fields = np.zeros(hr[R_F])
    while True:
        best, best_t, best_row = -1, 0.0, 0
        for g in range(ng):
            h = carray(_i64(control[T.CB_FIRST + 2 * g + 1]), T.LAW)
            cur = carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)
            if heads[g, 0] >= cur[T.CUR_OBSERVED]:
                continue
            tick_t = carray(_f64(h[T.OUT_T]), h[T.C_CAP])[heads[g, 0] % h[T.C_CAP]]
            row = carray(_i64(h[T.WORLD_ROWS]), h[T.C_N])[heads[g, 1]]
            if best < 0 or tick_t < best_t or (tick_t == best_t and row < best_row):
                best, best_t, best_row = g, tick_t, row
        if best < 0:
            break
        h = carray(_i64(control[T.CB_FIRST + 2 * best + 1]), T.LAW)
        n, cap = h[T.C_N], h[T.C_CAP]
        k, i = heads[best, 0] % cap, heads[best, 1]
        pos, vel = T.ring(h, T.OUT_POS, 3)[k, i], T.ring(h, T.OUT_VEL, 3)[k, i]
        for c in range(3):
            fields[c], fields[3 + c] = pos[c], vel[c]
        fields[6] = carray(_f64(h[T.OUT_HEADING]), (cap, n))[k, i]
        width = h[T.C_PAYLOAD]
        if width:
            extra = T.payload(h, k)[i]
            for c in range(width):
                fields[NAV + c] = extra[c]
        for c in range(NAV + width, hr[R_F]):  # past the sender's own payload
            fields[c] = 0.0
        send(hr, carray(_i64(h[T.SENDERS]), n)[i], best_t, fields)
        heads[best, 1] += 1
        if heads[best, 1] == n:
            heads[best, 0] += 1
            heads[best, 1] = 0
    for g in range(ng):
        h = carray(_i64(control[T.CB_FIRST + 2 * g + 1]), T.LAW)
        carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)[T.CUR_RADIO] = heads[g, 0]
    return True


@njit(cache=True)
def pump_at(radio_address, control_address):
    """:func:`pump` from Python: the blocks by their addresses."""
    pump(header(radio_address), carray(_i64(control_address), T.CB_SIZE))


@njit(cache=True)
def send_at(radio_address, s, t, fields):
    """:func:`send` from Python: sender s's message at t (s) with its fields (R_F,)."""
    send(header(radio_address), s, t, fields)


@njit(cache=True)
def send_many_at(radio_address, senders, t, fields):
    """:func:`send` of several messages at t (s) in order: senders (m,), fields (m, R_F)."""
    h = header(radio_address)
    for k in range(len(senders)):
        send(h, senders[k], t, fields[k])


@njit(cache=True)
def settle_started_at(radio_address, now):
    """:func:`settle_started` from Python."""
    settle_started(header(radio_address), now)


@njit(cache=True)
def deliver_at(radio_address, t):
    """:func:`deliver` from Python."""
    deliver(header(radio_address), t)


MOVING_SPEED = 0.3  # m/s: the formation frame follows the leader's course above this (here and
# in swarm_sim.runtime.targets, which takes it from here)


@njit(cache=True)
def leader_slot(px, py, pz, vx, vy, vz, yaw, dt, d, dd, mode):
    """A formation slot from a leader's position p (m), velocity v (m/s) and yaw (rad) of dt s
    ago: its position p + v dt + R d and velocity v + R dd, R the rotation by the leader's
    heading (its course atan2(v_y, v_x) when it moves faster than MOVING_SPEED, else its yaw)
    in the leader's heading frame (mode 2; the slot then has no heading: NaN), the identity in
    the world frame (mode 1; the slot keeps the leader's heading). The one slot function of the
    ticks' heard slots and the samples' true ones: (x, y, z, vx, vy, vz, heading)."""
    heading = math.atan2(vy, vx) if math.sqrt(vx * vx + vy * vy) > MOVING_SPEED else yaw
    d0, d1, d2, e0, e1, e2 = d[0], d[1], d[2], dd[0], dd[1], dd[2]
    if mode == 2:
        c, s = math.cos(heading), math.sin(heading)
        d0, d1 = c * d0 - s * d1, s * d0 + c * d1
        e0, e1 = c * e0 - s * e1, s * e0 + c * e1
        heading = np.nan
    return (px + vx * dt + d0, py + vy * dt + d1, pz + vz * dt + d2, vx + e0, vy + e1, vz + e2,
            heading)


@njit(cache=True)
def heard_slots(hr, receivers, leaders, modes, t, valid, tp, tv, ta, th):
    """Each follower's formation slot at t (s) from its leader's newest message in its inbox
    (members whose ``modes`` is 0 keep their own targets), dead-reckoned over the message's
    age (:func:`leader_slot`, the offset and its rate given in ``tp``, ``tv`` as tabulated for
    t). Nothing heard: not valid (hold)."""
    n = hr[R_N]
    sent_at, table = carray(_f64(hr[SENT_AT]), (n, n)), carray(_f64(hr[FIELDS]), (n, n, hr[R_F]))
    heard = carray(_u8(hr[HEARD]), (n, n))
    for i in range(len(modes)):
        if modes[i] == 0:
            continue
        r, lead = receivers[i], leaders[i]
        if heard[r, lead] == 0:
            valid[i] = 0
            for c in range(3):
                tp[i, c] = tv[i, c] = ta[i, c] = 0.0
            th[i] = np.nan
            continue
        f = table[r, lead]
        x, y, z, vx, vy, vz, heading = leader_slot(f[0], f[1], f[2], f[3], f[4], f[5], f[6],
                                                   t - sent_at[r, lead], tp[i], tv[i], modes[i])
        tp[i, 0], tp[i, 1], tp[i, 2], tv[i, 0], tv[i, 1], tv[i, 2] = x, y, z, vx, vy, vz
        th[i] = heading
        for c in range(3):
            ta[i, c] = 0.0
        valid[i] = 1


@njit(cache=True)
def heard_targets(h, k, t):
    """A tick's followers' targets (ring row k of the group block ``h``) from their inboxes at
    t (s), where the group's block has a radio (:func:`heard_slots`)."""
    if h[T.C_RADIO] == 0:
        return
    n, cap = h[T.C_N], h[T.C_CAP]
    heard_slots(header(h[T.C_RADIO]), carray(_i64(h[T.SENDERS]), n), carray(_i64(h[T.LEADERS]), n),
                carray(_i64(h[T.SLOT_MODES]), n), t, carray(_u8(h[T.VALID]), (cap, n))[k],
                T.ring(h, T.TP, 3)[k], T.ring(h, T.TV, 3)[k], T.ring(h, T.TA, 3)[k],
                carray(_f64(h[T.TH]), (cap, n))[k])
