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
from numba import njit

from swarm_sim.native import control as native_control
from swarm_sim.native import kinematics as K
from swarm_sim.native import sampler as S
from swarm_sim.native.layout import contact_layout
from swarm_sim.native.radio import leader_slot
from swarm_sim.obstacles import Box
from swarm_sim.runtime.targets import FormationSlotRows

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

    def take_now(self, t: float, step: int) -> None:
        """The runner's sample at its instant (t s, step ``step``)."""
        k = _now(self.block.header, t, step)
        comms = self._python_comms
        if comms is not None:  # counts kept by the Python graph
            for j, counts in enumerate(comms.series().values()):
                self.out_comms[k, j] = [counts[key] for key in comms.SERIES]

    def drain(self):
        """The ring rows of the samples taken since the last drain (an index array), or None."""
        taken = int(self.cursor[S.CUR_TAKEN])
        if taken == self.drained:
            return None
        rows = np.arange(self.drained, taken) % self.cap
        self.drained = taken
        return rows

    def drain_before(self, t: float):
        """:meth:`drain` of the samples at or before t (s) only."""
        taken, k = int(self.cursor[S.CUR_TAKEN]), self.drained
        while k < taken and self.out_t[k % self.cap] <= t:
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
        status = int(self.cursor[S.CUR_STATUS])
        if status or self.waiting > self.cap:
            why = {1: "the ring overflowed", 2: "no contacts were held for a sample"}.get(
                status, "the ring overflowed")
            raise RuntimeError(f"compiled samples: {why} (a bug)")


@njit(cache=True)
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
        self._held = None  # the disturbances set by hand, repeated for a block

    # -- the block ------------------------------------------------------------------------------
    def held_signals(self) -> dict:
        """The Python vehicles' signals now (vehicle id -> name -> value), for a sample that
        goes to the observers later."""
        return {vid: dict(agent.signals) for vid, agent in self.runner.agents.items()
                if agent.native is None}

    def make(self, ring: SampleRing, rows: np.ndarray, held: list | None = None) -> Samples:
        """The block of ring ``rows``; ``held``: per row the Python vehicles' signals then
        (:meth:`held_signals`; default: theirs now, for every row)."""
        t, table = ring.out_t[rows], ring.out_table[rows]
        slots, heading = self._slots(t, table)
        ferr, herr = _slot_errors(table, slots, heading, self.floats)
        terr = self._tracking(t, table)
        pos = table[:, :, K.POS:K.POS + 3]
        runner = self.runner
        return Samples(
            t, table, ring.out_ctrl[rows], ring.out_act[rows], ring.out_crashed[rows],
            ring.out_contacts[rows], slots, heading, ferr, herr, terr,
            _gaps(table, self.radii),
            {o.name: _distances(o, pos) - self.radii for o in self.obstacles},
            self._disturbances(t, table),
            {net: ring.out_comms[rows, j] for j, net in enumerate(self.networks)},
            self._signals(ring, rows, held),
            runner.mission.series() if runner.mission is not None else {},
            self)

    def _slots(self, t, table):
        """True slots (T, N, 3) and their headings (T, N) from the leader's true state."""
        n_t, n = table.shape[:2]
        slots, heading = np.full((n_t, n, 3), np.nan), np.full((n_t, n), np.nan)
        if not self.slot_rows:
            return slots, heading
        if self.rows is not None and self.leader is not None:
            f = self.rows
            if f._constant is not None:
                d = np.broadcast_to(f._constant[0], (n_t,) + f._constant[0].shape)
                dd = np.broadcast_to(f._constant[1], d.shape)
            else:
                pairs = [f._offsets(float(tt)) for tt in t]
                d, dd = np.array([a for a, _ in pairs]), np.array([b for _, b in pairs])
            mode = 2 if f.f.cfg.frame == "leader_heading" else 1
            _true_slots(table[:, self.leader], np.ascontiguousarray(d), np.ascontiguousarray(dd),
                        mode, np.array(self.slot_rows, np.int64), slots, heading)
            return slots, heading
        sources = list(self.plan.slots.values())
        for j, tt in enumerate(t.tolist()):
            leader = (self.vehicles[self.leader].state_from(table[j, self.leader], tt)
                      if self.leader is not None else None)
            for i, source in zip(self.slot_rows, sources):
                slot = source.true_slot(tt, leader)
                slots[j, i] = slot.position
                if slot.heading is not None:
                    heading[j, i] = slot.heading
        return slots, heading

    def _tracking(self, t, table):
        """(T, N) m: each vehicle's distance to its own path (NaN for followers and others)."""
        out = np.full(table.shape[:2], np.nan)
        for i, path in self.tracks:
            rows_of = getattr(path, "rows", None)
            if rows_of is not None:
                target = rows_of(t)[0]
            else:
                target = np.array([path(tt).position for tt in t.tolist()])
            _distances_to(table, i, np.ascontiguousarray(target, float), out)
        return out

    def _disturbances(self, t, table):
        """(T, N, 6) the external disturbance on each vehicle (``World.disturbance_wrenches``)."""
        w = self.world
        n_t, n = table.shape[:2]
        if w.disturbances is None and not w.disturbance_world.any():
            held = self._held
            if held is None or held.shape[0] < n_t or not np.array_equal(held[0], w.disturbance_body):
                held = self._held = np.repeat(w.disturbance_body[None], max(n_t, 16), axis=0)
            return held[:n_t]
        out = np.empty((n_t, n, 6))
        for j, tt in enumerate(t.tolist()):
            rotations = table[j, :, K.ROT:K.ROT + 9].reshape(n, 3, 3)
            out[j] = w.disturbance_wrenches(tt, rotations)
        return out

    def _signals(self, ring: SampleRing, rows, held) -> dict:
        """Per vehicle its signals: a native group's member's from its group's tick at each
        sample ((T,) arrays), another's as its law left them (held over the block) or as kept
        at each sample (``held``)."""
        out = {}
        if held is not None and len(held) == 1:
            out.update(held[0])
        elif held is not None:
            for vid in held[0]:
                rows_of = [h[vid] for h in held]
                names = dict.fromkeys(k for r in rows_of for k in r)
                out[vid] = {k: np.array([r.get(k, np.nan) for r in rows_of]) for k in names}
        else:
            for vid, agent in self.runner.agents.items():
                if agent.native is None:
                    out[vid] = agent.signals
        for g, group in enumerate(ring.groups):
            per = group.signal_rows(ring.out_done[rows, g])
            for i, vid in enumerate(group.group.ids):
                out[vid] = {name: a[:, i] for name, a in per.items()}
        return out


def _distances(obstacle, pos) -> np.ndarray:
    """(T, N) m: the distance of each position (T, N, 3) to an obstacle, row by row where
    its distance is not point by point in numpy (a box's matrix product)."""
    n_t, n = pos.shape[:2]
    if isinstance(obstacle, Box):
        return np.array([obstacle.distance(pos[j]) for j in range(n_t)]).reshape(n_t, n)
    return np.asarray(obstacle.distance(pos.reshape(-1, 3))).reshape(n_t, n)


@njit(cache=True)
def _gaps(table, radii):  # pragma: no cover - compiled
    """(T, N, N) m: the surface gaps between all vehicles, |p_i - p_j| - r_i - r_j (inf on the
    diagonal), from the kinematic rows (T, N, 31) and the radii (N,)."""
    n_t, n = table.shape[0], table.shape[1]
    out = np.empty((n_t, n, n))
    for j in range(n_t):
        for a in range(n):
            out[j, a, a] = np.inf
            for b in range(a + 1, n):
                dx = table[j, a, K.POS] - table[j, b, K.POS]
                dy = table[j, a, K.POS + 1] - table[j, b, K.POS + 1]
                dz = table[j, a, K.POS + 2] - table[j, b, K.POS + 2]
                g = math.sqrt(dx * dx + dy * dy + dz * dz) - radii[a] - radii[b]
                out[j, a, b] = out[j, b, a] = g
    return out


@njit(cache=True)
def _distances_to(table, i, target, out):  # pragma: no cover - compiled
    """out[:, i] = |target - p_i| (m) at each of T rows (target (T, 3))."""
    for j in range(table.shape[0]):
        dx = target[j, 0] - table[j, i, K.POS]
        dy = target[j, 1] - table[j, i, K.POS + 1]
        dz = target[j, 2] - table[j, i, K.POS + 2]
        out[j, i] = math.sqrt(dx * dx + dy * dy + dz * dz)


@njit(cache=True)
def _true_slots(leader, d, dd, mode, rows, slots, heading):  # pragma: no cover - compiled
    """Row by row, the followers' slots from the leader's true kinematic rows (T, 31) and
    their offsets d and rates dd (T, n, 3): :func:`swarm_sim.native.radio.leader_slot` with
    no age."""
    for j in range(leader.shape[0]):
        L = leader[j]
        for a in range(rows.shape[0]):
            x, y, z, _, _, _, h = leader_slot(
                L[K.POS], L[K.POS + 1], L[K.POS + 2], L[K.V_WORLD], L[K.V_WORLD + 1],
                L[K.V_WORLD + 2], L[K.RPY + 2], 0.0, d[j, a], dd[j, a], mode)
            i = rows[a]
            slots[j, i, 0], slots[j, i, 1], slots[j, i, 2] = x, y, z
            heading[j, i] = h


@njit(cache=True)
def _slot_errors(table, slots, heading, floats):  # pragma: no cover - compiled
    """(T, N) each the distance to the slot (m; horizontal for a surface vessel, which cannot
    leave z = 0) and the yaw's error to the slot's heading wrapped to (-pi, pi] (rad; NaN
    where the slot has none), as ``swarm_sim.api.wrap``."""
    n_t, n = table.shape[0], table.shape[1]
    ferr, herr = np.full((n_t, n), np.nan), np.full((n_t, n), np.nan)
    two_pi = 2.0 * math.pi
    for j in range(n_t):
        for i in range(n):
            s = slots[j, i]
            if s[0] != s[0]:
                continue
            dx, dy = s[0] - table[j, i, K.POS], s[1] - table[j, i, K.POS + 1]
            dz = 0.0 if floats[i] else s[2] - table[j, i, K.POS + 2]
            ferr[j, i] = math.sqrt(dx * dx + dy * dy + dz * dz)
            h = heading[j, i]
            if h == h:
                a = table[j, i, K.RPY + 2] - h
                herr[j, i] = math.pi - (math.pi - a) % two_pi
    return ferr, herr
