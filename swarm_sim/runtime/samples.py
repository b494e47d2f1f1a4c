"""The run's samples: taken by compiled code into a ring of preallocated columns
(:mod:`swarm_sim.native.sampler`: inside MuJoCo's step between two wake-ups of the runner, or
by the runner at its own instants), then handed to the observers a block at a time as
:class:`Samples`, with what the metrics need computed over the whole block.

- :class:`SampleRing`: the ring and its compiled block; :meth:`SampleRing.drain` gives the rows
  taken since the last drain.
- :class:`SampleMaker`: a block of rows as :class:`Samples`: the true formation slots
  (:func:`swarm_sim.native.radio.leader_slot`, the ticks' own slot function, from the leader's
  true state), the formation, heading and tracking errors, the gaps between vehicles, the
  clearances to obstacles, the disturbances, the signals, the comms' counts.
- :class:`Samples`: T samples as arrays (row j at time ``t[j]``); :meth:`Samples.snapshot`
  gives one as the :class:`Snapshot` observers with a per-sample hook see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from swarm_sim.native import cached_njit
from swarm_sim.native import control as native_control
from swarm_sim.native import kinematics as K
from swarm_sim.native import sampler as S
from swarm_sim.native.layout import contact_layout
from swarm_sim.native.radio import leader_slot
from swarm_sim.runtime.targets import FormationSlotRows
from swarm_sim.world import to_body

CAPACITY = 256  # samples the ring holds; the runner drains it every CAPACITY // 2 or sooner


@dataclass
class Snapshot:
    """One sample at t (s), as a per-sample observer sees it: true states, slots (m) and errors
    (m), surface gaps between vehicles (N, N), clearances to each obstacle (N,), contacts with
    other vehicles' hulls, and each vehicle's signals at t (name -> value)."""

    t: float
    states: dict
    positions: np.ndarray
    slots: dict[str, np.ndarray]
    formation_error: dict[str, float]
    heading_error: dict[str, float]  # rad, to the slot's heading where it has one
    tracking_error: dict[str, float]
    gaps: np.ndarray
    clearance: dict[str, np.ndarray]
    contacts: np.ndarray  # per vehicle: contacts with other vehicles' hulls
    signals: dict[str, dict[str, float]] = field(default_factory=dict)


@dataclass
class Samples:
    """T samples in world order of the vehicles (row j at ``t[j]`` s): the kinematic rows (T, N,
    31; :mod:`swarm_sim.native.kinematics`' columns), the controls (T, nu) and actuator states
    (T, na), ditched (T, N: 1.0 once in the water), contacts with other vehicles' hulls (T, N),
    true slots (T, N, 3: NaN where a vehicle has none) and their headings (T, N: NaN without),
    formation, heading (rad) and tracking errors (T, N: NaN where they do not apply), gaps
    (T, N, N), clearances (name -> (T, N)), disturbances (T, N, 6: body frame, N and N m), per
    network its counts so far (name -> (T, 5): the comms' SERIES), per vehicle its signals (name
    -> a number held over the block or a (T,) array: NaN where nothing was reported) and the
    mission's series (name -> value, held over the block)."""

    t: np.ndarray
    table: np.ndarray
    ctrl: np.ndarray
    act: np.ndarray
    crashed: np.ndarray
    contacts: np.ndarray
    slots: np.ndarray
    slot_heading: np.ndarray
    formation_error: np.ndarray
    heading_error: np.ndarray
    tracking_error: np.ndarray
    gaps: np.ndarray
    clearance: dict
    disturbance: np.ndarray
    comms: dict
    signals: dict
    mission: dict
    maker: SampleMaker = field(repr=False)

    def __len__(self) -> int:
        return len(self.t)

    @property
    def positions(self) -> np.ndarray:
        """(T, N, 3) m."""
        return self.table[:, :, K.POS:K.POS + 3]

    def signal(self, vid: str, name: str, j: int) -> float:
        """Vehicle ``vid``'s signal ``name`` at row j (NaN where it has none)."""
        v = self.signals[vid].get(name, math.nan)
        return float(v[j]) if isinstance(v, np.ndarray) else float(v)

    def snapshot(self, j: int) -> Snapshot:
        """Row j as a :class:`Snapshot`."""
        mk, t = self.maker, float(self.t[j])
        table, ctrl, act = self.table[j], self.ctrl[j], self.act[j]
        states = {v.id: v.state_from(table[i], t, act, ctrl) for i, v in enumerate(mk.vehicles)}
        slots, ferr, herr, track = {}, {}, {}, {}
        for i in mk.slot_rows:
            vid = mk.ids[i]
            slots[vid] = self.slots[j, i]
            ferr[vid] = float(self.formation_error[j, i])
            if self.slot_heading[j, i] == self.slot_heading[j, i]:
                herr[vid] = float(self.heading_error[j, i])
        for i, _ in mk.tracks:
            track[mk.ids[i]] = float(self.tracking_error[j, i])
        signals = {vid: {k: (float(v[j]) if isinstance(v, np.ndarray) else v)
                         for k, v in sig.items()} for vid, sig in self.signals.items()}
        signals = {vid: {k: v for k, v in sig.items() if v == v} for vid, sig in signals.items()}
        return Snapshot(t, states, self.positions[j], slots, ferr, herr, track, self.gaps[j],
                        {k: c[j] for k, c in self.clearance.items()}, self.contacts[j], signals)


class SampleRing:
    """The preallocated columns the compiled sampler writes (:mod:`swarm_sim.native.sampler`)
    and its block over one world's data; ``groups``: the world's native control groups (their
    ticks done at each sample say which of their signals it sees)."""

    def __init__(self, world, comms, groups, every: int, capacity: int = CAPACITY):
        m, d = world.model, world.data
        n, nu, na, k, ng = len(world.vehicles), m.nu, m.na, len(comms.networks), len(groups)
        self.n, self.every, self.cap, self.groups = n, int(every), int(capacity), list(groups)
        cap = self.cap
        self.cursor = np.zeros(S.CURSOR_SIZE, np.int64)
        self.held_crashed, self.held_contacts = np.zeros(n), np.zeros(n)
        self.out_t = np.full(cap, np.nan)
        self.out_table = np.zeros((cap, n, K.WIDTH))
        self.out_ctrl, self.out_act = np.zeros((cap, max(nu, 1))), np.zeros((cap, max(na, 1)))
        self.out_crashed, self.out_contacts = np.zeros((cap, n)), np.zeros((cap, n))
        self.out_comms = np.zeros((cap, max(k, 1), S.COMMS))
        self.out_done = np.zeros((cap, max(ng, 1)), np.int64)
        self.drained = 0
        owner = np.full(m.nbody, -1, np.int64)
        for v in world._vlist:
            owner[v.body_id] = v.index
        quads = world.quadrotors
        f = np.ascontiguousarray
        crashed = quads.crashed if quads is not None else np.zeros(1, np.uint8)
        where = contact_layout()
        arrays = {
            "cursor": self.cursor, "scalars": np.array([m.opt.timestep]), "qpos": d.qpos,
            "qvel": d.qvel, "ctrl": d.ctrl if nu else np.zeros(1), "act": d.act if na else np.zeros(1),
            "qpos_adr": f(world._qpos_adr, np.int64), "dof_adr": f(world._dof_adr, np.int64),
            "geom_vehicle": f(owner[m.body_rootid[m.geom_bodyid]], np.int64), "crashed": crashed,
            "quad_rows": f(quads.index if quads is not None else [0], np.int64),
            "rotor_ctrl": f(quads.rotor_ctrl if quads is not None else np.zeros((1, 4)), np.int64),
            "group_cursors": np.array([g.cursor.ctypes.data for g in groups] or [0], np.int64),
            "held_crashed": self.held_crashed, "held_contacts": self.held_contacts,
            "out_t": self.out_t, "out_table": self.out_table, "out_ctrl": self.out_ctrl,
            "out_act": self.out_act, "out_crashed": self.out_crashed,
            "out_contacts": self.out_contacts, "out_comms": self.out_comms, "out_done": self.out_done,
        }
        radio = comms.radio.address if comms.radio is not None else 0
        counts = [n, m.nq, m.nv, nu, na, k, cap, self.every, ng,
                  len(quads.vehicles) if quads is not None else 0, m.ngeom, where.data_ncon,
                  where.data_contact, where.size, where.geom, d._address, radio]
        self.block = native_control.GroupBlock(counts, arrays, S.ARRAYS)
        self.address = self.block.address
        self._python_comms = comms if radio == 0 and k else None

    def start(self, step: int) -> None:
        """The first sample the callback takes is the first due at or after ``step``."""
        self.cursor[S.CUR_NEXT] = -(-step // self.every) * self.every
        self.cursor[S.CUR_HELD] = -1

    def take_now(self, t: float, step: int) -> int:
        """The runner's sample at its instant (t s, step ``step``); returns its ring row."""
        k = _now(self.block.header, t, step)
        comms = self._python_comms
        if comms is not None:  # counts kept by the Python graph
            for j, counts in enumerate(comms.series().values()):
                self.out_comms[k, j] = [counts[key] for key in comms.SERIES]
        return k

    def waiting_rows(self, skip: int = 0) -> np.ndarray:
        """The ring rows of the samples waiting to be drained, but the first ``skip``."""
        return np.arange(self.drained + skip, int(self.cursor[S.CUR_TAKEN])) % self.cap

    def drain(self, until: float = np.inf):
        """The ring rows of the samples taken since the last drain (an index array; only those
        at or before ``until`` s), or None."""
        taken, k = int(self.cursor[S.CUR_TAKEN]), self.drained
        if until == np.inf:
            k = taken
        while k < taken and self.out_t[k % self.cap] <= until:
            k += 1
        if k == self.drained:
            return None
        rows = np.arange(self.drained, k) % self.cap
        self.drained = k
        return rows

    @property
    def waiting(self) -> int:
        return int(self.cursor[S.CUR_TAKEN]) - self.drained

    def save(self):
        return self.cursor.copy(), self.held_crashed.copy(), self.held_contacts.copy()

    def restore(self, saved) -> None:
        self.cursor[:], self.held_crashed[:], self.held_contacts[:] = saved

    def check(self) -> None:
        if self.cursor[S.CUR_STATUS]:
            raise RuntimeError("compiled samples: no contacts were held for a sample (a bug)")
        if self.waiting > self.cap:
            raise RuntimeError("compiled samples: the ring overflowed (a bug)")


@cached_njit
def _now(header, t, step):  # pragma: no cover - compiled
    return S.now(header, t, step)


class SampleMaker:
    """Blocks of ring rows as :class:`Samples` for one runner's world and plan."""

    def __init__(self, runner):
        p, world = runner.plan, runner.world
        self.world, self.plan, self.runner = world, p, runner
        self.vehicles = list(world._vlist)
        self.ids = [v.id for v in self.vehicles]
        if self.ids != list(p.ids):
            raise RuntimeError("samples: the world's vehicles are not in the plan's order (a bug)")
        index = {vid: i for i, vid in enumerate(self.ids)}
        self.radii = np.asarray(runner.radii, float)
        self.floats = np.array([runner.agents[v].vehicle.floats for v in self.ids], bool)
        self.slot_rows = [index[v] for v in p.slots]
        sources = list(p.slots.values())
        self.rows = FormationSlotRows(sources) if FormationSlotRows.applies(sources) else None
        leader = p.formation.leader if p.formation is not None else None
        self.leader = index.get(leader) if leader else None
        self.tracks = [(index[v], path) for v, path in p.paths.items() if v not in p.slots]
        self.obstacles = list(p.obstacles)
        self.networks = list(runner.comms.series())
        self._by_hand, self._by_hand_set = None, -1  # the disturbances set by hand, for a block
        self._slot_index = np.array(self.slot_rows, np.int64)
        self._track_index = np.array([i for i, _ in self.tracks], np.int64)
        self._no_leader = np.zeros((CAPACITY, K.WIDTH))
        self._no_offsets = np.zeros((CAPACITY, 1, 3))

    # -- the block ------------------------------------------------------------------------------
    def signals_of(self, ring: SampleRing, rows) -> dict:
        """The signals of ring ``rows`` as they are now (vehicle id -> name -> a number held
        over the rows, or a (T,) array), kept for samples that go to the observers later: a
        Python vehicle's as its law left them, a native member's from its group's ring (which
        later ticks overwrite)."""
        out = {vid: dict(agent.signals) for vid, agent in self.runner.agents.items()
               if agent.native is None}
        agents = self.runner.agents
        for g, group in enumerate(ring.groups):
            per = group.signal_rows(ring.out_done[rows, g])
            for i, vid in enumerate(group.group.ids):
                out[vid] = own = {name: a[:, i] for name, a in per.items()}
                sensed = agents[vid].sensor_signals
                if sensed:  # its sonar's or mission sensor's, held since its last ping or look
                    for name, value in sensed.items():
                        own.setdefault(name, value)
        return out

    def make(self, ring: SampleRing, rows: np.ndarray, held: list | None = None) -> Samples:
        """The block of ring ``rows``; ``held``: their signals as kept when they were taken
        (segments (rows, :meth:`signals_of`) in order; default: as they are now)."""
        t, table = ring.out_t[rows], ring.out_table[rows]
        slots, heading, ferr, herr, terr, gaps, clearance = self.metrics(t, table)
        runner = self.runner
        return Samples(
            t, table, ring.out_ctrl[rows], ring.out_act[rows], ring.out_crashed[rows],
            ring.out_contacts[rows], slots, heading, ferr, herr, terr, gaps, clearance,
            self._disturbances(t, table),
            {net: ring.out_comms[rows, j] for j, net in enumerate(self.networks)},
            self._signals(ring, rows, held),
            runner.mission.series() if runner.mission is not None else {},
            self)

    def metrics(self, t: np.ndarray, table: np.ndarray) -> tuple:
        """What the run's metrics take of the kinematic rows (T, N, 31) at times t (T,) s: the
        slots (T, N, 3) and their headings (T, N), the formation, heading and tracking errors
        (T, N), the surface gaps (T, N, N) and the clearances (obstacle name -> (T, N)), m and
        rad, NaN where they do not apply (:class:`Samples`)."""
        n_t, n = table.shape[:2]
        slots, heading = np.full((n_t, n, 3), np.nan), np.full((n_t, n), np.nan)
        leader, d, dd, mode = self._slot_inputs(t, table, slots, heading)
        ferr, herr, terr, gaps = _derive(table, leader, d, dd, mode, self._slot_index, slots,
                                         heading, self.floats, self.radii, self._targets(t),
                                         self._track_index)
        pos = table[:, :, K.POS:K.POS + 3]
        clearance = {o.name: _distances(o, pos) - self.radii for o in self.obstacles}
        return slots, heading, ferr, herr, terr, gaps, clearance

    def _slot_inputs(self, t, table, slots, heading):
        """What the compiled slots need: the leader's kinematic rows (T, 31), the offsets and
        their rates (T, n, 3) and the frame (1: world, 2: the leader's heading; 0: none, the
        slots then written here, row by row, by each source's ``true_slot``)."""
        n_t = len(t)
        none = (self._no_leader[:n_t], self._no_offsets[:, :0], self._no_offsets[:, :0], 0)
        if not self.slot_rows:
            return none
        if self.rows is not None and self.leader is not None:
            d, dd = self.rows.offsets_at(t)
            return np.ascontiguousarray(table[:, self.leader]), d, dd, self.rows.frame_mode
        sources = []
        for i, source in zip(self.slot_rows, self.plan.slots.values()):
            many = source.true_slots(t)  # all the times at once where the source can
            if many is None:
                sources.append((i, source))
                continue
            slots[:, i], heading[:, i] = many
        for j, tt in enumerate(t.tolist()):
            if not sources:
                break
            leader = (self.vehicles[self.leader].state_from(table[j, self.leader], tt)
                      if self.leader is not None else None)
            for i, source in sources:
                slot = source.true_slot(tt, leader)
                slots[j, i] = slot.position
                if slot.heading is not None:
                    heading[j, i] = slot.heading
        return none

    def _targets(self, t):
        """(T, m, 3) m: the m tracking vehicles' own paths at each sample's time."""
        out = np.empty((len(t), len(self.tracks), 3))
        for a, (_, path) in enumerate(self.tracks):
            rows_of = getattr(path, "rows", None)
            if rows_of is not None:
                out[:, a] = rows_of(t)[0]
            else:
                out[:, a] = [path(tt).position for tt in t.tolist()]
        return out

    def _disturbances(self, t, table):
        """(T, N, 6) the external disturbance on each vehicle (``World.disturbance_wrenches``)."""
        w = self.world
        n_t, n = table.shape[:2]
        if w.disturbances is None and self._by_hand_set == w.disturbances_set:
            return self._by_hand[:n_t]
        if w.disturbances is None and not w.disturbance_world.any():
            self._by_hand_set = w.disturbances_set  # (until they are set again)
            self._by_hand = np.repeat(w.disturbance_body[None], CAPACITY, axis=0)
            return self._by_hand[:n_t]
        if w.disturbances is not None:  # all the times at once, as World.disturbance_wrenches
            body, world = w.disturbances.rows(t)
            body = w.disturbance_body[None] + body
            world = w.disturbance_world[None] + world
            turned = world.any(axis=(1, 2))  # the times with a force in the world frame
            if turned.any():
                rotations = table[turned, :, K.ROT:K.ROT + 9].reshape(-1, n, 3, 3)
                body[turned, :, :3] += to_body(rotations, world[turned])
            return body
        out = np.empty((n_t, n, 6))
        for j, tt in enumerate(t.tolist()):
            rotations = table[j, :, K.ROT:K.ROT + 9].reshape(n, 3, 3)
            out[j] = w.disturbance_wrenches(tt, rotations)
        return out

    def _signals(self, ring: SampleRing, rows, held) -> dict:
        """Per vehicle its signals, as kept (``held``) or as they are now."""
        if held is None:
            return self.signals_of(ring, rows)
        if len(held) == 1:
            return held[0][1]
        out = {}
        for vid in held[0][1]:
            parts = [(n, sig[vid]) for n, sig in held]
            names = dict.fromkeys(k for _, sig in parts for k in sig)
            out[vid] = {k: np.concatenate([_column(sig.get(k, np.nan), n) for n, sig in parts])
                        for k in names}
        return out


class HeldSignals:
    """The signals of the samples waiting to go to the observers, in segments of consecutive
    rows (n, signals) as :meth:`SampleMaker.signals_of` kept them."""

    def __init__(self):
        self.segments: list = []
        self.rows = 0

    def add(self, n: int, signals: dict) -> None:
        if n > 0:
            self.segments.append((n, signals))
            self.rows += n

    def take(self, k: int) -> list | None:
        """The segments of the first k rows (the last one cut where it has more), or None if
        none are held."""
        if not self.segments:
            return None
        out, left = [], k
        while left > 0 and self.segments:
            n, sig = self.segments.pop(0)
            if n > left:  # cut: its first rows go, the rest stays first
                self.segments.insert(0, (n - left, _rows(sig, slice(left, None))))
                n, sig = left, _rows(sig, slice(None, left))
            out.append((n, sig))
            left -= n
        self.rows -= k - left
        return out


def _rows(signals: dict, rows: slice) -> dict:
    """The signals (vehicle -> name -> number or array) of some of their rows."""
    return {v: {name: (x[rows] if isinstance(x, np.ndarray) else x) for name, x in d.items()}
            for v, d in signals.items()}


def _column(x, n: int) -> np.ndarray:
    """A signal over n rows: its (n,) array, or a number held over them."""
    return x if isinstance(x, np.ndarray) else np.full(n, float(x))


def _distances(obstacle, pos) -> np.ndarray:
    """(T, N) m: the distance of each position (T, N, 3) to an obstacle."""
    n_t, n = pos.shape[:2]
    return np.asarray(obstacle.distance(pos.reshape(-1, 3))).reshape(n_t, n)


@cached_njit
def _derive(table, leader, d, dd, mode, slot_rows, slots, heading, floats, radii, targets,
            track_rows):  # pragma: no cover - compiled
    """What the metrics need of a block of T kinematic rows (T, N, 31), row by row:

    - the followers' slots (``slot_rows``) from the leader's true rows (T, 31) with their
      offsets d and rates dd (T, n, 3): :func:`swarm_sim.native.radio.leader_slot` with no
      age (``mode`` 1: world frame, 2: the leader's heading; 0: ``slots`` and ``heading`` are
      given);
    - each follower's distance to its slot (m; horizontal for a surface vessel, which cannot
      leave z = 0) and its yaw's error to the slot's heading wrapped to (-pi, pi] (rad, as
      ``swarm_sim.api.wrap``; NaN where the slot has none);
    - each tracking vehicle's (``track_rows``) distance to its path's point ``targets`` (T, m,
      3);
    - the surface gaps between all vehicles, |p_i - p_j| - r_i - r_j (inf on the diagonal).

    Returns the formation, heading and tracking errors (T, N: NaN where they do not apply) and
    the gaps (T, N, N)."""
    n_t, n = table.shape[0], table.shape[1]
    ferr, herr = np.full((n_t, n), np.nan), np.full((n_t, n), np.nan)
    terr, gaps = np.full((n_t, n), np.nan), np.empty((n_t, n, n))
    two_pi = 2.0 * math.pi
    for j in range(n_t):
        row = table[j]
        if mode != 0:
            L = leader[j]
            for a in range(slot_rows.shape[0]):
                x, y, z, _, _, _, h = leader_slot(
                    L[K.POS], L[K.POS + 1], L[K.POS + 2], L[K.V_WORLD], L[K.V_WORLD + 1],
                    L[K.V_WORLD + 2], L[K.RPY + 2], 0.0, d[j, a], dd[j, a], mode)
                i = slot_rows[a]
                slots[j, i, 0], slots[j, i, 1], slots[j, i, 2] = x, y, z
                heading[j, i] = h
        for a in range(slot_rows.shape[0]):
            i = slot_rows[a]
            s = slots[j, i]
            dx, dy = s[0] - row[i, K.POS], s[1] - row[i, K.POS + 1]
            dz = 0.0 if floats[i] else s[2] - row[i, K.POS + 2]
            ferr[j, i] = math.sqrt(dx * dx + dy * dy + dz * dz)
            h = heading[j, i]
            if h == h:
                herr[j, i] = math.pi - (math.pi - (row[i, K.RPY + 2] - h)) % two_pi
        for a in range(track_rows.shape[0]):
            i = track_rows[a]
            dx = targets[j, a, 0] - row[i, K.POS]
            dy = targets[j, a, 1] - row[i, K.POS + 1]
            dz = targets[j, a, 2] - row[i, K.POS + 2]
            terr[j, i] = math.sqrt(dx * dx + dy * dy + dz * dz)
        for a in range(n):
            gaps[j, a, a] = np.inf
            for b in range(a + 1, n):
                dx = row[a, K.POS] - row[b, K.POS]
                dy = row[a, K.POS + 1] - row[b, K.POS + 1]
                dz = row[a, K.POS + 2] - row[b, K.POS + 2]
                gaps[j, a, b] = gaps[j, b, a] = math.sqrt(dx * dx + dy * dy + dz * dz) - radii[a] - radii[b]
    return ferr, herr, terr, gaps
