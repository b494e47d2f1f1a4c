"""Native control groups: a control group whose whole tick runs in compiled code inside MuJoCo's
step, so that the runner wakes only where Python is needed.

A group qualifies (:func:`why_not_native` says why one does not) when its law has a compiled
tick (today ``quadrotor_pid``, ``usv_los_pid``, ``auv_los_pid``, seed 000's
``adaptive_fixed_time``, seed 001's ``ado_fismc`` and ``conventional_smc``, seed 003's
``cascade_backstepping`` and seed 004's ``pigeon_swarm`` and its potential-field baseline:
the ``*_tick`` modules of :mod:`swarm_sim.native`) and nothing of its tick needs Python: every
member's target is a function of time alone (its own reference, a formation slot on the
scenario's reference, or none) or a formation slot from its leader's state as heard (a
*follower*: then only where the run's comms are compiled radio and every sender native; so
too a law that reads its inbox itself or adds a payload to its messages), its navigation
sensor has no delay, it has no sonar or map unless its law's tick reads the map (a proximity
sensor only for a law whose tick senses it, among spheres and cylinders), where the comms
stay on the Python graph it sends neither over a network whose links need the true positions
at sending (acoustic travel, range, collisions) nor on events, the scenario's
faults (if any)
only change the world's model or cut links (a thruster's thrust, a stuck fin, a blackout over
compiled radio: the runner wakes at their instants, and at every instant from a fault's time
until its condition holds), and the world steps with
the native passive step under an integrator that calls the control callback once per step (not
RK4).

In a mission the comms stay on the Python graph (the contact books ride its messages): a native
member's camera looks where the runner wakes (the plan's instants of the sensor), from the error
of its newest tick's observation; its messages, put on the graph at the next wake-up with their
send times, carry its book as it stood between the wake-ups; and the runner wakes at the
member's first tick after a message that brings its book contacts it does not know has arrived,
where its book learns them as the Python path's does at every tick (:meth:`Runner._book_wake`).

A tick runs as the Python path's instant does, in two phases (:mod:`swarm_sim.native.tick_common`):
every due group observes (its messages written), the messages go on the air and what is due is
delivered, then every due group acts; so a follower hears its leader's message of the same
instant where a network has no delay, as the Python path's vehicles do.

With compiled radio (:mod:`swarm_sim.comms.radio`), MuJoCo's callback delivers what is due,
runs the ticks and puts their messages on the air at every step, so followers hear their leader
between two wake-ups as the Python path's instants would.

The runner then wakes only for its other tasks (Python controllers, sonars, and the samples
unless the callback takes them too: :mod:`swarm_sim.runtime.samples`) and for a service wake-up
at least every ``CAPACITY // 2`` ticks. At each wake-up it *drains* the ticks
done since the last one (their messages go to the Python comms in time order, with their
send times, where the radio is not compiled; their commands to the command observers in
one batch; the newest signals to the agents) and
*prepares* the inputs of the ticks until the next one: each member's navigation noise drawn
from its own sensor's generator in the order the Python path draws it, and its target from its
path at each tick's exact ``d->time`` (a follower's formation offset there; its slot comes
from its inbox inside the tick: :func:`swarm_sim.native.radio.heard_slots`). A tick due at a
wake-up is run by the runner itself at the member's place in vehicle order, as the Python path
does. The runs are the Python path's bit for bit (tested), only faster, but a follower's: its
slot's heading is the C library's atan2 of the heard velocity, where the Python path's is
numpy's, and the two differ in the last bit for some arguments (10^-14 m over a run, tested).
"""

from __future__ import annotations

import numpy as np

from swarm_sim.api import BatchController, Target
from swarm_sim.comms.radio import MIN_DELAY, why_not_compiled
from swarm_sim.controllers import (
    adaptive_fixed_time,
    ado_fismc,
    ado_kernels,
    cascade_backstepping,
    los_pid,
    pigeon_kernels,
    pigeon_swarm,
    quadrotor_cascade,
    virtual_school,
)
from swarm_sim.controllers import school_kernels as SK
from swarm_sim.native import (
    ado_tick,
    aft_tick,
    auv_tick,
    backstepping_tick,
    cached_njit,
    pigeon_tick,
    potential_tick,
    quadrotor_tick,
    school_tick,
    usv_tick,
)
from swarm_sim.native import control as native_control
from swarm_sim.native import kinematics as K
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as TC
from swarm_sim.native.proximity import obstacle_table
from swarm_sim.references import (
    CirclePath,
    LinearSystemPath,
    LinePath,
    PointPath,
    SegmentsPath,
    WaypointPath,
)
from swarm_sim.runtime.faults import native_through
from swarm_sim.runtime.schedule import Schedule, Task
from swarm_sim.runtime.targets import FormationSlot, RelayedPath, time_only
from swarm_sim.vehicles.marine import TorpedoAUV, TorpedoCommands

CAPACITY = 1024  # ticks each ring buffer holds; the runner drains every CAPACITY // 2 ticks or sooner
PREPARE_AHEAD = CAPACITY // 4  # ticks prepared at once (with at most CAPACITY // 2 undrained)
COMMAND_BATCH = CAPACITY // 8  # ticks whose commands go to the observers together (or the run's end)


def heard_slot(agent, comms) -> bool:
    """Whether the agent's target is a formation slot from its leader's state as heard (what a
    native tick computes from compiled radio's inbox tables)."""
    target = agent.target
    return (isinstance(target, FormationSlot) and target.mode == "state"
            and target.f.leader in comms.index)


def why_not_native(group, runner, followers: bool = False) -> str | None:
    """None if ``group`` (a ControlGroup of ``runner``) can tick natively, else why not; with
    ``followers``, members whose targets are slots from what they hear count as able to (the
    run's comms decide: :meth:`NativeLoop.build`)."""
    law, world, sc = group.law, runner.world, runner.plan.scenario
    kind = native_kind(law)
    if kind is None:
        return f"law {type(law).__name__} has no compiled tick yet"
    if type(law).broadcast is not BatchController.broadcast and not kind.payload_width:
        return "the law adds to its messages"
    if world.native is None or world.physics_options.integrator == "rk4":
        return "the world does not step with the native passive step once per step"
    if sc.faults and not native_through(sc.faults):
        return "faults other than thrusters, stuck fins, blackouts and lost sonars run in Python"
    comms = runner.comms
    for agent in group.agents:
        if agent.target is not None and not time_only(agent.target) and not (
                followers and heard_slot(agent, comms)) and not (
                kind.hears_relays and isinstance(agent.target, RelayedPath)):
            return f"{agent.id}'s target depends on what it hears"
        if agent.sensor.delay > 0:
            return f"{agent.id}'s navigation sensor is delayed"
        if ((agent.sonar or agent.grid) and not kind.maps) or (
                agent.proximity and not kind.senses_proximity):
            return f"{agent.id} senses more than its navigation state"
        if (agent.detectors or agent.book) and (kind.payload_width or agent.relays or kind.maps):
            return f"{agent.id} looks for a mission's targets and its messages carry more"
        if agent.relays:
            why = why_not_relayed(agent, kind, comms)
            if why is not None:
                return why
    return kind.why_not(group)


def radio_compiles(runner, native_ids: set[str]) -> bool:
    """Whether the run's comms go by compiled radio with these vehicles' laws native: not in a
    mission (its contact books ride the Python graph's messages)."""
    return runner.mission is None and why_not_compiled(runner.comms, native_ids) is None


def sends_where_python_must(ids, comms) -> bool:
    """Whether one of these vehicles sends where the Python graph must see its message at its
    sending instant: on a network whose links need the true positions then (acoustic travel,
    range, collisions), or on events (its rule decides as it goes)."""
    return any(v in comms.policies for v in ids) or any(
        (net.sound_speed or net.ranged or net.interferes) and any(net.receivers[v] for v in ids)
        for net in comms.networks)


RELAYED_PATHS = (LinePath, CirclePath, WaypointPath, SegmentsPath, LinearSystemPath)


def why_not_relayed(agent, kind, comms) -> str | None:
    """None if a native group can carry the references ``agent`` relays as its messages'
    payload (paths tabulated ahead, each with a heading), else why not."""
    if kind.payload_width:
        return f"{agent.id} relays references and its law adds to its messages"
    if comms.policies:
        return f"{agent.id} relays references and the event-triggered rule reads them"
    for vid, path in agent.relays.items():
        if not (isinstance(path, RELAYED_PATHS) or isinstance(path, PointPath)
                and path.heading is not None):
            return f"{agent.id} relays {vid}'s reference, a path tabulated in Python"
    return None


def native_kind(law):
    """The native group class for a law, or None (a law without a compiled tick)."""
    return {quadrotor_cascade.QuadrotorCascadePIDBatch: NativeQuadrotorGroup,
            los_pid.USVLineOfSightPIDBatch: NativeUSVGroup,
            adaptive_fixed_time.AdaptiveFixedTimeUSVBatch: NativeAdaptiveFixedTimeGroup,
            los_pid.AUVLineOfSightPIDBatch: NativeAUVGroup,
            cascade_backstepping.CascadeBacksteppingBatch: NativeBacksteppingGroup,
            pigeon_swarm.PigeonSwarmBatch: NativePigeonGroup,
            pigeon_swarm.PotentialFieldPIDBatch: NativePotentialGroup,
            virtual_school.VirtualSchoolBatch: NativeSchoolGroup,
            ado_fismc.AdoFismcBatch: NativeAdoFismcGroup,
            ado_fismc.ConventionalSmcBatch: NativeAdoFismcGroup}.get(type(law))


class NativeGroup:
    """The compiled ticks of one control group (row i: ``group.agents[i]``): its inputs
    prepared ahead and its outputs drained, in ring buffers of :data:`CAPACITY` ticks. A law's
    subclass names its tick, its own arrays and what its commands and signals are."""

    tick_module = None  # the law's tick (swarm_sim.native.*_tick)
    signal_names: tuple[str, ...] = ()  # the columns of the law's signals
    state_names: tuple[str, ...] = ()  # the law's arrays a tick changes (its integrators)
    payload_width = 0  # the numbers the law adds to each message (decode_payload: their dict)
    reads_inbox = False  # whether the law reads its inbox itself (then only from compiled radio)
    senses_proximity = False  # whether the tick senses its members' proximity sensors
    hears_relays = False  # whether the tick reads its members' targets relayed by a hub
    maps = False  # whether the tick reads its members' obstacle maps (sonars and grids)
    regrown = False  # whether the arrays its block points at grew (the block is to be made again)

    def __init__(self, group, every: int, comms):
        self.group, self.every = group, int(every)
        index = comms.index
        self.senders = np.array([index[v] for v in group.ids], np.int64)  # in the comms' order
        # followers (heard_slot): their leader's index and frame (2: the leader's heading, 1:
        # the world); 0 for a member on its own path
        heard = [heard_slot(a, comms) for a in group.agents]
        self.leaders = np.array([index[a.target.f.leader] if h else -1
                                 for a, h in zip(group.agents, heard)], np.int64)
        self.slot_modes = np.array([(2 if a.target.f.cfg.frame == "leader_heading" else 1) if h else 0
                                    for a, h in zip(group.agents, heard)], np.int64)
        self._constant_offsets: dict[int, tuple] = {}  # a follower's offsets, if they are constant
        n, cap = len(group.agents), CAPACITY
        self.n, self.cap = n, cap
        self.cursor = np.zeros(TC.CURSOR_SIZE, np.int64)  # tick_common's CUR_* fields
        self.tick_time = np.full(cap, np.nan)
        self.noise = np.zeros((cap, n, 4, 3))
        self.valid = np.zeros((cap, n), np.uint8)
        self.tp, self.tv, self.ta = (np.zeros((cap, n, 3)) for _ in range(3))
        self.th = np.full((cap, n), np.nan)
        self.out_t = np.full(cap, np.nan)
        self.table = np.zeros((n, K.WIDTH))  # the members' true states at the newest tick measured
        self.out_pos, self.out_vel = np.zeros((cap, n, 3)), np.zeros((cap, n, 3))
        self.out_heading = np.zeros((cap, n))
        self.out_signals = np.zeros((cap, n, len(self.signal_names)))
        self.out_payload = np.zeros((cap, n, max(self.payload_width, 1)))
        self.relays = [list(a.relays.items()) for a in group.agents]  # hubs: (vehicle, path)
        if any(self.relays):  # their references are the messages' payload, tabulated ahead
            self.payload_width = R.RELAYED * max(len(r) for r in self.relays)
            self.out_payload = np.full((cap, n, self.payload_width), np.nan)
        self.next_prepare = 0  # the step of the next tick whose inputs are to be prepared
        self.sent = 0  # ticks whose messages went to the comms
        self.taken = 0  # ticks whose commands went to the observers
        self.signalled = 0  # ticks done when the agents last took the newest signals
        self._block = None

    @classmethod
    def why_not(cls, group) -> str | None:
        """What of the group's vehicles keeps it in Python (beyond the common rules)."""
        return None

    def uses_target(self, i: int) -> bool:
        """Whether the law reads member i's target (one it ignores is not prepared)."""
        return True

    @staticmethod
    def decode_payload(values) -> dict:  # pragma: no cover - a law with a payload's
        """The payload dict of a message's ``payload_width`` numbers (as the law's
        ``broadcast`` gives it)."""
        raise NotImplementedError

    def member_payloads(self) -> dict:
        """Member id -> (width, decode) of what its messages carry: a hub's relayed references
        (as :meth:`Agent.message` puts them), else the law's payload."""
        out = {}
        for agent, relays in zip(self.group.agents, self.relays):
            if relays:
                out[agent.id] = (self.payload_width, ReferencesDecoder([v for v, _ in relays]))
            elif self.payload_width and not any(self.relays):
                out[agent.id] = (self.payload_width, self.decode_payload)
        return out

    def own_arrays(self, world) -> tuple[dict, dict]:  # pragma: no cover - each law's
        """The law's arrays (name -> array) and its counts (slot -> value)."""
        raise NotImplementedError

    def state(self) -> list[np.ndarray]:
        """The arrays a tick changes beside the cursor (the law's integrators, or the group's
        own where the law has no such array)."""
        law = self.group.law
        return [getattr(law, name) if hasattr(law, name) else getattr(self, name)
                for name in self.state_names]

    def commands(self, rows) -> dict:  # pragma: no cover - each law's
        """The commands of ring rows ``rows``: keyword -> (T, N) or (T, N, k)."""
        raise NotImplementedError

    def newest_signals(self, row: int) -> dict:
        """The signals (name -> (N,)) of the tick at ring row ``row``."""
        newest = self.out_signals[row].copy()  # one copy; the columns are its views
        return {name: newest[:, j] for j, name in enumerate(self.signal_names)}

    def signal_rows(self, done) -> dict:
        """The signals (name -> (T, N)) of the newest tick when the group had done ``done``
        (T,) ticks (NaN where it had done none)."""
        rows = (done - 1) % self.cap
        values = self.out_signals[rows]  # (T, N, S), a copy
        values[done == 0] = np.nan
        return {name: values[:, :, j] for j, name in enumerate(self.signal_names)}

    def after_drain(self, row: int) -> None:
        """What the vehicles keep of the newest tick (ring row ``row``)."""

    # -- the compiled side -----------------------------------------------------------------------
    @property
    def followers(self) -> bool:
        """Whether some member's target is a slot from what it hears."""
        return bool(self.slot_modes.any())

    @property
    def needs_radio(self) -> bool:
        """Whether the group ticks natively only with compiled radio: its members hear inside
        the step (followers, a law reading its inbox) or its messages carry a payload."""
        return self.followers or self.reads_inbox or self.payload_width > 0

    def block(self, world, radio: int = 0) -> native_control.GroupBlock:
        """The tick's block over this group's arrays and ``world``'s MuJoCo data (made anew for
        each world: a checkpoint's group meets a rebuilt world); ``radio``: the address of the
        compiled radio's block (0: the comms run in Python)."""
        g, law, d, m = self.group, self.group.law, world.data, world.model
        nav, n, f = g.navigation, self.n, np.ascontiguousarray
        arrays = {
            "cursor": self.cursor, "scalars": f([law.dt, m.opt.timestep], float),
            "qpos": d.qpos, "qvel": d.qvel, "ctrl": d.ctrl,
            "qpos_adr": f(world._qpos_adr[g.rows], np.int64), "dof_adr": f(world._dof_adr[g.rows], np.int64),
            "table": self.table, "bias": f(nav.bias, float),
            "heading_bias": f(nav.heading_bias, float),
            "tick_time": self.tick_time, "noise": self.noise, "valid": self.valid, "tp": self.tp,
            "tv": self.tv, "ta": self.ta, "th": self.th,
            "rpy": np.zeros((n, 3)), "vel_body": np.zeros((n, 3)), "omega": np.zeros((n, 3)),
            "out_t": self.out_t, "out_pos": self.out_pos, "out_vel": self.out_vel,
            "out_heading": self.out_heading, "out_signals": self.out_signals,
            "senders": self.senders, "world_rows": f(g.rows, np.int64), "leaders": self.leaders,
            "slot_modes": self.slot_modes, "out_payload": self.out_payload,
        }
        own, law_counts = self.own_arrays(world)
        for name in self.state_names:
            a = own[name]
            if not (a.flags.c_contiguous and a.dtype in (np.float64, np.uint8)):
                raise RuntimeError(f"native control: the law's {name} must be a contiguous array "
                                   "of floats or flags")
        arrays.update(own)
        counts = np.zeros(TC.COUNTS, np.int64)
        counts[[TC.C_N, TC.C_EVERY, TC.C_CAP, TC.C_NQ, TC.C_NV, TC.C_NU, TC.C_NSIG, TC.C_RADIO,
                TC.C_PAYLOAD]] = (n, self.every, self.cap, m.nq, m.nv, m.nu,
                                  len(self.signal_names), radio, self.payload_width)
        for slot, value in law_counts.items():
            counts[slot] = value
        self._block = native_control.GroupBlock(counts, arrays, self.tick_module.ORDER)
        return self._block

    @property
    def function(self) -> int:
        """The address of the compiled tick."""
        return self.tick_module.tick()[1]

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_block"] = None  # addresses of this process: made again for the world it meets
        return state

    def save(self):
        """What a replayed block of steps must start from again (see ``World._replay``)."""
        return [self.cursor.copy()] + [a.copy() for a in self.state()]

    def restore(self, saved) -> None:
        for target, value in zip([self.cursor] + self.state(), saved):
            target[:] = value

    def check(self) -> None:
        status = int(self.cursor[TC.CUR_STATUS])
        if status:
            why = {1: "no inputs were prepared", 2: "the prepared time is not the physics' time",
                   3: "a due step was missed",
                   4: "a proximity sensor's noise draws ran dry",
                   5: "a formation observer needed more sub-steps than it has (stiff)"}.get(
                       status, f"status {status}")
            raise RuntimeError(f"native control of {', '.join(self.group.ids)}: {why} (a bug)")

    # -- the runner's side -----------------------------------------------------------------------
    def prepare(self, step: int, t: float, timestep: float, last: int) -> None:
        """The inputs of the ticks at steps up to ``last``, from now (``step`` at time t, s): the
        time each tick will see (d->time advances by repeated addition of the timestep), each
        noisy member's navigation noise (its sensor's generator, one draw per tick, in order) and
        each member's target from its path at that time."""
        first = max(self.next_prepare, -(-step // self.every) * self.every)
        steps = range(first, last + 1, self.every)
        if not len(steps):
            return
        cur, cap = self.cursor, self.cap
        if cur[TC.CUR_PREPARED] + len(steps) - min(self.sent, self.taken) > cap:
            raise RuntimeError("native control: more ticks prepared than the buffers hold (a bug)")
        times = tick_times(step, t, timestep, first, len(steps), self.every)
        rows = (cur[TC.CUR_PREPARED] + np.arange(len(steps))) % cap
        self.tick_time[rows] = times
        flat = self.noise.reshape(cap, self.n, 12)
        for i, rng, (sd, at) in self.group.navigation._noisy:
            flat[rows[:, None], i, at[None, :]] = sd * rng.standard_normal((len(rows), len(sd)))
        for i, relays in enumerate(self.relays):  # a hub's references at its ticks' times
            for j, (_, path) in enumerate(relays):
                p, v, a, heading = path.rows(times)
                at = R.RELAYED * j
                self.out_payload[rows, i, at:at + 3], self.out_payload[rows, i, at + 3:at + 6] = p, v
                self.out_payload[rows, i, at + 6] = heading
                self.out_payload[rows, i, at + 7:at + 10] = a
        for i, agent in enumerate(self.group.agents):
            if self.slot_modes[i]:  # a follower: its offsets here, its slot from its inbox
                self._offsets(agent, i, rows, times)
                continue
            if not self.uses_target(i):
                self.valid[rows, i] = 0
                self.th[rows, i] = np.nan
                continue
            many = getattr(agent.target, "rows", lambda _: None)(times)
            if many is not None:  # a target that gives many times at once (the same numbers)
                self.valid[rows, i] = 1
                self.tp[rows, i], self.tv[rows, i], self.ta[rows, i], self.th[rows, i] = many
                continue
            for k, tt in zip(rows.tolist(), times.tolist()):
                target = agent.target(tt, {}) if agent.target is not None else None
                if target is None:
                    self.valid[k, i] = 0
                    self.tp[k, i] = self.tv[k, i] = self.ta[k, i] = 0.0
                    self.th[k, i] = np.nan
                    continue
                self.valid[k, i] = 1
                self.tp[k, i], self.tv[k, i], self.ta[k, i] = target.position, target.velocity, \
                    target.acceleration
                self.th[k, i] = np.nan if target.heading is None else target.heading
        cur[TC.CUR_PREPARED] += len(steps)
        self.next_prepare = steps[-1] + self.every

    def _offsets(self, agent, i: int, rows, times) -> None:
        """A follower's formation offset and its rate at each tick's time (m, m/s), in tp and tv
        (the tick turns them by the heard leader's heading)."""
        f = agent.target.f
        constant = self._constant_offsets.get(i)
        if constant is None and all(e.constant for e in f.offsets[agent.id]):
            constant = self._constant_offsets[i] = f.offset_and_rate(agent.id, 0.0)
        if constant is not None:
            self.tp[rows, i], self.tv[rows, i] = constant
        else:  # expressions of t: called at each tick's time, all the times at once
            self.tp[rows, i], self.tv[rows, i] = f.offsets_and_rates(agent.id, times.tolist())
        self.valid[rows, i] = 0
        self.ta[rows, i] = 0.0
        self.th[rows, i] = np.nan

    def observe_now(self, t: float) -> None:
        """The observe phase of the tick due at t (s), run by the runner (once: a second call
        does nothing)."""
        self._run_phase(t, TC.OBSERVE)

    def act_now(self, t: float) -> None:
        """The act phase of the tick observed at t (s), run by the runner (once likewise)."""
        self._run_phase(t, TC.ACT)

    def _run_phase(self, t: float, phase: int) -> None:
        self.cursor[TC.CUR_BY_RUNNER] = 1
        self.tick_module.tick()[0].ctypes(self._block.address, t, phase)
        self.cursor[TC.CUR_BY_RUNNER] = 0
        self.check()

    def pending_messages(self):
        """The messages of the ticks observed and not yet sent, tick by tick in member order:
        times (M,), senders (M,: the comms' indices), world rows (M,), fields (M, 7: position,
        velocity, heading)."""
        return _gather_messages(self.sent, int(self.cursor[TC.CUR_OBSERVED]), self.out_t,
                                self.out_pos, self.out_vel, self.out_heading, self.senders,
                                self.group.rows)

    def newest_message(self, i: int):
        """Member i's message of the newest tick observed: (position, velocity, heading)."""
        row = (int(self.cursor[TC.CUR_OBSERVED]) - 1) % self.cap
        return self.out_pos[row, i].copy(), self.out_vel[row, i].copy(), float(self.out_heading[row, i])

    def nav_error(self, i: int) -> np.ndarray:
        """Member i's newest observed position less its true one then (m), as the Python path's
        group leaves it on the agent (a mission sensor's error)."""
        row = (int(self.cursor[TC.CUR_OBSERVED]) - 1) % self.cap
        return self.out_pos[row, i] - self.table[i, K.POS:K.POS + 3]

    def mark_sent(self) -> None:
        self.sent = int(self.cursor[TC.CUR_OBSERVED])

    def take_newest(self):
        """The newest tick's signals (name -> (N,)), if a tick was done since the last call
        (else None), and what the vehicles keep of it (:meth:`after_drain`)."""
        done = int(self.cursor[TC.CUR_DONE])
        if done == self.signalled:
            return None
        self.signalled = done
        row = (done - 1) % self.cap
        self.after_drain(row)
        return self.newest_signals(row)

    def take_commands(self, least: int = 1):
        """(times (T,), command keyword -> (T, N) or (T, N, k)) of the ticks done since the last
        call, if there are at least ``least`` of them; else (None, None)."""
        done = int(self.cursor[TC.CUR_DONE])
        if done - self.taken < max(least, 1):
            return None, None
        rows = np.arange(self.taken, done) % self.cap
        self.taken = done
        return self.out_t[rows].copy(), self.commands(rows)


class NativeQuadrotorGroup(NativeGroup):
    """``quadrotor_pid`` (:mod:`swarm_sim.native.quadrotor_tick`): thrust and torques mixed by
    the vehicles, or the law's rotor speeds."""

    tick_module = quadrotor_tick
    signal_names = quadrotor_cascade.SIGNALS
    state_names = ("i_pos", "yaw_hold")

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        n, cap = self.n, self.cap
        self.out_thrust, self.out_torque = np.zeros((cap, n)), np.zeros((cap, n, 3))
        self.out_speeds = np.zeros((cap, n, 4))

    def own_arrays(self, world):
        QT = quadrotor_tick  # (a tick whose arrays start with this one's uses these too)
        g, law = self.group, self.group.law
        p, f = law.p, np.ascontiguousarray
        vehicles = [a.vehicle for a in g.agents]
        quads = list(world.quadrotors.vehicles)
        mixer = law.mixer if law.output == "rotor_speeds" else np.stack([v.mixer for v in vehicles])
        arrays = {
            "mass": f(p["mass"], float), "gravity": f(p["gravity"], float), "kp": f(law.kp, float),
            "kd": f(law.kd, float), "ki": f(law.ki, float), "lim": f(p["max_speed_error"], float),
            "zone": f(p["i_zone"], float), "i_lim": f(p["i_limit"], float), "a_max": f(law.a_max, float),
            "by_reference": f(law.by_reference, np.uint8), "inertia": f(p["inertia"], float),
            "k_att": f(p["k_att"], float), "k_rate": f(p["k_rate"], float),
            "max_rate": f(p["max_rate"], float), "i_pos": law.i_pos, "yaw_hold": law.yaw_hold,
            "mixer": f(mixer, float), "top": f([v.omega_max ** 2 for v in vehicles], float),
            "omega_max": f(p["omega_max"], float),
            "ctrl_index": f([v.rotor_ctrl for v in vehicles], np.int64),
            "crashed": world.quadrotors.crashed,
            "quad_row": f([quads.index(v) for v in vehicles], np.int64),
            "out_thrust": self.out_thrust, "out_torque": self.out_torque, "out_speeds": self.out_speeds,
        }
        output = QT.OUTPUT_ROTOR_SPEEDS if law.output == "rotor_speeds" else QT.OUTPUT_WRENCH
        return arrays, {QT.C_NQUAD: len(quads), QT.C_OUTPUT: output}

    def commands(self, rows):
        if self.group.law.output == "rotor_speeds":
            return {"rotor_speeds": self.out_speeds[rows]}
        return {"thrust": self.out_thrust[rows], "torque": self.out_torque[rows]}

    def newest_signals(self, row):
        signals = super().newest_signals(row)
        if self.group.law.output == "rotor_speeds":
            speeds = self.out_speeds[row].copy()
            signals.update({f"rotor_{k}": speeds[:, k] for k in range(4)})
        return signals

    def signal_rows(self, done):
        signals = super().signal_rows(done)
        if self.group.law.output == "rotor_speeds":
            speeds = self.out_speeds[(done - 1) % self.cap]
            speeds[done == 0] = np.nan
            signals.update({f"rotor_{k}": speeds[:, :, k] for k in range(4)})
        return signals


class AchievingGroup(NativeGroup):
    """A native group whose vehicles' adapters report what their last command achieved (the
    force and moments the thrusts or fins give): its command ring and names, and the achieved
    values kept by each vehicle after a drain, as its adapter leaves them. A subclass gives
    ``command_columns`` (the ring (cap, n, C) and its columns' names) and ``achieved_names``."""

    command_names: tuple[str, ...] = ()

    def command_columns(self) -> tuple[np.ndarray, list[str]]:  # pragma: no cover - each law's
        raise NotImplementedError

    def commands(self, rows):
        ring, columns = self.command_columns()
        out = ring[rows]
        return {name: out[:, :, columns.index(name)] for name in self.command_names}

    def after_drain(self, row: int) -> None:
        for i, agent in enumerate(self.group.agents):
            agent.vehicle.achieved = dict(zip(self.achieved_names, self.out_achieved[row, i].tolist()))


class NativeVesselGroup(AchievingGroup):
    """A law commanding the surge force and yaw moment of vessels that share one allocation
    (:func:`swarm_sim.native.usv_tick.allocate`: to their propellers, as the adapter would):
    the allocation's arrays, the wrench the thrusts achieve."""

    command_names = ("force_x", "torque_z")

    @classmethod
    def why_not(cls, group) -> str | None:
        applier = group.appliers[0][1] if len(group.appliers) == 1 else None
        if not hasattr(applier, "sets"):
            return "its vessels are not commanded by one allocation of one adapter"
        if len(applier.by_inflow) or len(applier.sets) != 1:
            return "its vessels do not share one allocation without propeller inflow"
        if not set(applier.keys) <= {"force_x", "force_y", "torque_z"}:
            return f"its vessels' wrench components {applier.keys} are not the law's"
        return None

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        self.achieved_names = group.appliers[0][1].keys
        self.out_achieved = np.zeros((self.cap, self.n, len(self.achieved_names)))

    def vessel_arrays(self) -> tuple[dict, dict]:
        """The allocation's arrays (usv_tick.VESSEL) and counts."""
        f, columns = np.ascontiguousarray, self.command_columns()[1]
        rows, (B, pinv, k_pos, k_neg, lo, hi, t_lo, t_hi), ctrl_ids = self.group.appliers[0][1].sets[0]
        if not np.array_equal(rows, np.arange(self.n)):
            raise RuntimeError("native control: the allocation's rows are not the group's (a bug)")
        k, m = B.shape
        arrays = {
            "wrench_of": f([columns.index(c) if c in columns else -1 for c in self.achieved_names],
                           np.int64),
            "B": f(B, float), "pinv": f(pinv, float), "t_lo": f(t_lo, float), "t_hi": f(t_hi, float),
            "k_pos": f(k_pos, float), "k_neg": f(k_neg, float), "n_lo": f(lo, float),
            "n_hi": f(hi, float), "ctrl_index": f(ctrl_ids, np.int64),
            "wrench": np.zeros((self.n, k)), "thrusts": np.zeros((self.n, m)),
            "speeds": np.zeros((self.n, m)), "out_achieved": self.out_achieved,
        }
        return arrays, {usv_tick.C_NK: k, usv_tick.C_NM: m}


class NativeUSVGroup(NativeVesselGroup):
    """``usv_los_pid`` (:mod:`swarm_sim.native.usv_tick`): the surge force and yaw moment of
    the law's columns, allocated to the vessels' propellers."""

    tick_module = usv_tick
    signal_names = los_pid.OUT
    state_names = ("i_speed", "i_heading", "heading_hold")

    def command_columns(self):
        return self.out_signals, list(los_pid.OUT)

    def own_arrays(self, world):
        law, f = self.group.law, np.ascontiguousarray
        arrays, counts = self.vessel_arrays()
        arrays.update({"gains": f(law.gains, float), "i_speed": law.i_speed,
                       "i_heading": law.i_heading, "heading_hold": law.heading_hold})
        return arrays, counts


class NativeAUVGroup(AchievingGroup):
    """``auv_los_pid`` (:mod:`swarm_sim.native.auv_tick`): the surge force and the pitch and yaw
    moments mapped onto each AUV's propeller, stern planes and rudder, as its adapter does."""

    tick_module = auv_tick
    signal_names = los_pid.OUT + los_pid.DEPTH_OUT
    state_names = ("i_speed", "i_heading", "heading_hold")
    command_names = achieved_names = ("force_x", "torque_y", "torque_z")

    @classmethod
    def why_not(cls, group) -> str | None:
        applier = group.appliers[0][1] if len(group.appliers) == 1 else None
        if not isinstance(applier, TorpedoCommands):
            return "its vehicles are not torpedo AUVs of one adapter"
        if applier.slow:
            return "a propeller sees the inflow (its thrust is Python's)"
        return None

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        self.command = np.zeros((self.cap, self.n, 3))
        self.out_achieved = np.zeros((self.cap, self.n, 3))

    def command_columns(self):
        return self.command, list(self.command_names)

    def own_arrays(self, world):
        law, f = self.group.law, np.ascontiguousarray
        arrays, counts = self.torpedo_arrays(world)
        arrays.update({"gains": f(law.gains, float), "i_speed": law.i_speed,
                       "i_heading": law.i_heading, "heading_hold": law.heading_hold,
                       "depth_gains": f(law.depth_gains, float)})
        return arrays, counts

    def torpedo_arrays(self, world) -> tuple[dict, dict]:
        """The torpedo mapping's arrays (auv_tick.TORPEDO) and counts."""
        f, n = np.ascontiguousarray, self.n
        applier = self.group.appliers[0][1]
        current = world.environment.current
        depths, velocities = current._table if current._table is not None else (np.zeros(0), np.zeros((0, 3)))
        arrays = {
            "kt_pos": f(applier.propellers["kT_pos"], float),
            "kt_neg": f(applier.propellers["kT_neg"], float),
            "lo": f(applier.lo, float), "hi": f(applier.hi, float),
            "fin_moment": f(applier.fin_moment, float), "ctrl_index": f(applier.ctrl, np.int64),
            "min_fin_speed": np.array([TorpedoAUV.MIN_FIN_SPEED], float),
            "current_uniform": f(current._uniform, float),
            "current_depths": f(depths if len(depths) else np.zeros(1), float),
            "current_velocities": f(velocities if len(depths) else np.zeros((1, 3)), float),
            "surge": np.zeros(n), "current": np.zeros(3), "command": self.command,
            "setpoints": np.zeros((n, 3)), "out_achieved": self.out_achieved,
        }
        return arrays, {auv_tick.C_NDEPTHS: len(depths)}


class NativeBacksteppingGroup(NativeAUVGroup):
    """``cascade_backstepping``, seed 003's law (:mod:`swarm_sim.native.backstepping_tick`):
    each follower's newest message from its leader read from compiled radio's inbox (the
    leader's yaw rate its payload), the law's rows with their disturbance observers, the
    torpedo mapping of its AUV sibling."""

    tick_module = backstepping_tick
    signal_names = cascade_backstepping.SIGNALS
    state_names = ("zeta", "started", "prev", "has_prev", "tau", "given", "rate")
    payload_width = backstepping_tick.PAYLOAD
    reads_inbox = True

    @staticmethod
    def decode_payload(values) -> dict:
        return {cascade_backstepping.PAYLOAD_KEY: float(values[0])}

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        self.law_leader = np.array([comms.index.get(name, -1) if name else -1
                                    for name in group.law.leaders], np.int64)

    def own_arrays(self, world):
        law, f, n = self.group.law, np.ascontiguousarray, self.n
        arrays, counts = self.torpedo_arrays(world)
        flags = {name: getattr(law, name).view(np.uint8) for name in ("started", "has_prev")}
        arrays.update(flags)
        arrays.update({
            "gains": f(law.gains, float), "offset": f(law.offset, float),
            "from_leader": f(law.from_leader, np.uint8), "zeta": law.zeta, "prev": law.prev,
            "tau": law.tau, "given": law.given, "rate": law.rate, "law_leader": self.law_leader,
            "achieved": np.zeros((n, 2)), "heard": np.zeros(n, np.uint8),
            "msg": np.zeros((n, len(cascade_backstepping.MSG))),
        })
        return arrays, counts


class NativeAdoFismcGroup(NativeVesselGroup):
    """``ado_fismc`` and ``conventional_smc``, seed 001's laws (:mod:`swarm_sim.native.ado_tick`):
    each vessel's formation observer from its neighbours' estimates in compiled radio's inbox
    (its own estimate its payload), the leader's state from its target where it hears the
    leader, the sliding-mode rows with the disturbance observer, the force and moment
    allocated to its thrusters."""

    tick_module = ado_tick
    signal_names = ado_kernels.SIGNALS
    state_names = ("started", "kappa_hat", "s", "sigma", "estimate", "integral", "kd_prev",
                   "has_prev", "pi", "pi_applied", "saturated")
    command_names = ado_fismc.AdoFismcBatch.outputs
    payload_width = ado_tick.PAYLOAD
    reads_inbox = True

    @staticmethod
    def decode_payload(values) -> dict:
        values = np.asarray(values, float)
        return {} if np.isnan(values[0]) else {ado_fismc.PAYLOAD_KEY: values[:3].copy()}

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        self.command = np.zeros((self.cap, self.n, 3))
        self.heard_most = len(comms.ids)  # the senders an inbox can hold

    def uses_target(self, i: int) -> bool:
        return self.group.law.gains[i, ado_kernels.G_LEADER] > 0  # it hears the leader

    def command_columns(self):
        return self.command, list(self.command_names)

    def own_arrays(self, world):
        law, f, n, W = self.group.law, np.ascontiguousarray, self.n, self.heard_most
        arrays, counts = self.vessel_arrays()
        arrays.update({name: getattr(law, name) for name in self.state_names})
        arrays.update({
            "gains": f(law.gains, float), "model": f(law.coefficients, float), "M": law.M,
            "M_inv": law.M_inv, "A": f(law.A, float), "ops": law.ops, "args": law.args,
            "lens": law.lens, "constant": law.constant,
            "program_length": np.array([law.ops.shape[2]], np.int64),
            "achieved_of": np.array([self.achieved_names.index(k) if k in self.achieved_names else -1
                                     for k in self.command_names], np.int64),
            "achieved": np.zeros((n, 3)), "nb_count": np.zeros(n, np.int64),
            "nb_b": np.zeros((n, W)), "nb_xi": np.zeros((n, W, 3)), "nb_ts": np.zeros((n, W)),
            "leader_on": np.zeros(n, np.uint8), "leader_k": np.zeros((n, 3)),
            "command": self.command, "z": np.zeros(3), "zdot": np.zeros(3),
            "memo_tau": law.memo_tau, "memo_phi": law.memo_phi, "memo_n": law.memo_n,
        })
        counts[ado_tick.C_NW] = W
        return arrays, counts


class NativeAdaptiveFixedTimeGroup(NativeVesselGroup):
    """``adaptive_fixed_time``, seed 000's law (:mod:`swarm_sim.native.aft_tick`): each vessel's
    virtual leader from its leader's message in compiled radio's inbox (or its target), the
    law's rows, its force and moment allocated to the propellers."""

    tick_module = aft_tick
    signal_names = adaptive_fixed_time.SIGNALS
    state_names = ("l",)

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        law, index = group.law, comms.index
        self.on_board = np.ascontiguousarray(law.on_board, np.uint8)
        self.leader_of = np.array([index.get(c["leader"], -1) if on else -1
                                   for c, on in zip(law.params, law.on_board)], np.int64)
        self.out_command = np.zeros((self.cap, self.n, 2))

    @property
    def needs_radio(self) -> bool:
        return super().needs_radio or bool(self.on_board.any())

    def command_columns(self):
        return self.out_command, list(self.command_names)

    def own_arrays(self, world):
        law, n, f = self.group.law, self.n, np.ascontiguousarray
        arrays, counts = self.vessel_arrays()
        arrays.update({"on_board": self.on_board, "gains": f(law.gains, float), "l": law.l,
                       "leader_of": self.leader_of, "heard": np.zeros(n, np.uint8),
                       "m_pos": np.zeros((n, 3)), "m_vel": np.zeros((n, 3)),
                       "m_heading": np.zeros(n), "age": np.zeros(n),
                       "out_command": self.out_command})
        return arrays, counts


class SensingGroup(NativeGroup):
    """A native group whose tick senses its members' proximity sensors
    (:func:`swarm_sim.native.proximity.sense`): the sensing arrays its block starts with, and
    each noisy sensor's standard normal draws filled ahead from its generator (three per point
    found, obstacles' then vehicles', as the sensor draws them), enough for every tick the
    buffers can hold."""

    senses_proximity = True

    @classmethod
    def why_not(cls, group) -> str | None:
        sensors = [a.proximity for a in group.agents if a.proximity is not None]
        if sensors and obstacle_table(sensors[0].obstacles) is None:
            return "an obstacle's distance is not compiled (spheres and cylinders are)"
        return None

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        sensors = [a.proximity for a in group.agents]
        first = next((x for x in sensors if x is not None), None)
        points = (len(first.obstacles) + len(first.others.radii) - 1) if first is not None else 0
        self.noise_per_tick = 3 * points
        self.prox_noise = np.array([x.noise if x is not None else 0.0 for x in sensors], float)
        width = CAPACITY * self.noise_per_tick + 4096 if self.prox_noise.any() else 1
        self.noise_stream = np.zeros((self.n, width))
        self.noise_cursor = np.zeros((self.n, 3))  # next draw, draws filled, the stream's width
        self.noise_cursor[:, 2] = width

    def sensing_arrays(self, world) -> dict:
        """The arrays of swarm_sim.native.proximity.SENSING."""
        f, n, nw = np.ascontiguousarray, self.n, len(world.vehicles)
        sensors = [a.proximity for a in self.group.agents]
        first = next((s for s in sensors if s is not None), None)
        table = obstacle_table(first.obstacles) if first is not None else np.zeros((0, 7))
        radii = first.others.radii if first is not None else np.zeros(nw)
        return {
            "sense_counts": np.array([len(table), nw], np.int64),
            "has_prox": f([s is not None for s in sensors], np.uint8),
            "prox_range": f([s.range if s is not None else 0.0 for s in sensors], float),
            "obstacles": f(table if len(table) else np.zeros((1, 7)), float),
            "world_adr": f(world._qpos_adr, np.int64), "radii": f(radii, float),
            "everyone": np.zeros((nw, 3)), "points": np.zeros((n, max(len(table), 1), 3)),
            "counts": np.zeros(n, np.int64), "near": np.zeros((n, nw, 3)),
            "near_counts": np.zeros(n, np.int64), "prox_noise": self.prox_noise,
            "noise_stream": self.noise_stream, "noise_cursor": self.noise_cursor,
        }

    def prepare(self, step: int, t: float, timestep: float, last: int) -> None:
        super().prepare(step, t, timestep, last)
        if not self.prox_noise.any():
            return
        waiting = int(self.cursor[TC.CUR_PREPARED] - self.cursor[TC.CUR_DONE])
        need = waiting * self.noise_per_tick
        width = self.noise_stream.shape[1]
        for i in np.flatnonzero(self.prox_noise):
            at, filled = int(self.noise_cursor[i, 0]), int(self.noise_cursor[i, 1])
            if filled - at >= need:
                continue
            left = filled - at  # the draws not yet used first, then the generator's next ones
            self.noise_stream[i, :left] = self.noise_stream[i, at:filled].copy()
            self.noise_stream[i, left:] = self.group.agents[i].proximity.rng.standard_normal(width - left)
            self.noise_cursor[i, :2] = 0, width


class NativePigeonGroup(SensingGroup):
    """``pigeon_swarm``, seed 004's law (:mod:`swarm_sim.native.pigeon_tick`): its members'
    proximity sensors, their inboxes and the law's payload (acceleration, offset, the leader's
    acceleration as estimated) compiled; the rotor speeds through the law's own mixer."""

    tick_module = pigeon_tick
    signal_names = pigeon_kernels.SIGNALS + ("obstacles_near", "vehicles_near")
    state_names = ("acc", "nb_filtered", "leader_acc", "k_hat", "z0", "z1", "noise_cursor")
    payload_width = pigeon_tick.PAYLOAD
    reads_inbox = True

    @staticmethod
    def decode_payload(values) -> dict:
        v = np.asarray(values, float).tolist()
        return {pigeon_swarm.PAYLOAD_KEY: {"acc": v[0:3], "offset": v[3:6], "leader_acc": v[6:9]}}

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        self.out_speeds = np.zeros((self.cap, self.n, 4))
        index = comms.index
        self.law_leader = np.array([index.get(c["leader"], -1) if c["leader"] else -1
                                    for c in group.law.params], np.int64)
        self.heard_most = len(comms.ids)  # the senders an inbox can hold

    def own_arrays(self, world):
        PT, g, law, f = self.tick_module, self.group, self.group.law, np.ascontiguousarray
        n, comms_n = self.n, self.heard_most
        vehicles = [a.vehicle for a in g.agents]
        quads = list(world.quadrotors.vehicles)
        arrays = self.sensing_arrays(world)
        arrays.update({
            "leader_row": f(law.leader_row, np.uint8), "gains": f(law.gains, float),
            "offset": f(law.p["offset"], float), "inertia": f(law.p["inertia"], float),
            "mixer": f(law.mixer, float), "acc": law.acc, "nb_filtered": law.nb_filtered,
            "leader_acc": law.leader_acc, "k_hat": law.k_hat, "z0": law.z0, "z1": law.z1,
            "law_leader": self.law_leader,
            "m_pos": np.zeros((n, comms_n, 3)), "m_vel": np.zeros((n, comms_n, 3)),
            "m_acc": np.zeros((n, comms_n, 3)), "m_off": np.zeros((n, comms_n, 3)),
            "m_est": np.zeros((n, comms_n, 3)), "m_weight": np.zeros((n, comms_n)),
            "m_lead": np.zeros((n, comms_n), np.uint8), "m_count": np.zeros(n, np.int64),
            "hears_leader": np.zeros(n, np.uint8),
            "ctrl_index": f([v.rotor_ctrl for v in vehicles], np.int64),
            "crashed": world.quadrotors.crashed,
            "quad_row": f([quads.index(v) for v in vehicles], np.int64),
            "out_speeds": self.out_speeds,
        })
        return arrays, {PT.C_NQUAD: len(quads)}

    def commands(self, rows):
        return {"rotor_speeds": self.out_speeds[rows]}


class NativePotentialGroup(SensingGroup, NativeQuadrotorGroup):
    """``quadrotor_pid_potential``, seed 004's baseline (:mod:`swarm_sim.native.potential_tick`):
    the cascade of ``quadrotor_pid`` on targets pushed by what the proximity sensors find."""

    tick_module = potential_tick
    signal_names = quadrotor_cascade.SIGNALS + ("attitude_error", "obstacles_near", "vehicles_near")
    state_names = NativeQuadrotorGroup.state_names + ("noise_cursor",)

    def own_arrays(self, world):
        arrays, counts = NativeQuadrotorGroup.own_arrays(self, world)
        arrays.update(self.sensing_arrays(world))
        arrays["potential_gains"] = np.ascontiguousarray(self.group.law.potential_gains, float)
        return arrays, counts


class ReferencesDecoder:
    """The payload dict of a hub's message from its numbers: the references it relays (vehicle
    id -> Target: position, velocity, heading, acceleration), in its relays' order."""

    def __init__(self, ids: list[str]):
        self.ids = list(ids)

    def __call__(self, values) -> dict:
        w, refs = R.RELAYED, {}
        for j, vid in enumerate(self.ids):
            f = values[w * j:w * (j + 1)]
            refs[vid] = Target(f[0:3].copy(), f[3:6].copy(), float(f[6]), f[7:10].copy())
        return {"references": refs}


class NativeSchoolGroup(AchievingGroup):
    """``remus_virtual_school``, seed 002's law (:mod:`swarm_sim.native.school_tick`): each AUV's
    virtual leader from its hub's newest message in compiled radio's inbox, the occupied cells
    of its map near it (a table the runner writes after each ping: :meth:`map_changed`), the
    law's row loop, the thrust with the fin angles onto its actuators."""

    tick_module = school_tick
    signal_names = SK.SIGNALS + ("occupied_cells_near",)
    state_names = ()
    command_names = ("force_x", "stern", "rudder")
    achieved_names = ("force_x",)
    reads_inbox = True
    hears_relays = True
    maps = True
    CELLS = 2048  # cells a member's table holds to start with (it grows with its map)

    @classmethod
    def why_not(cls, group) -> str | None:
        why = NativeAUVGroup.why_not(group)
        if why is not None:
            return why
        for agent in group.agents:
            if agent.grid is None:
                return f"{agent.id} has no obstacle map"
            if agent.target is not None and not isinstance(agent.target, RelayedPath):
                return f"{agent.id}'s target is not relayed by a hub"
        return None

    def __init__(self, group, every: int, comms):
        super().__init__(group, every, comms)
        n, cap = self.n, self.cap
        self.command = np.zeros((cap, n, 3))
        self.out_achieved = np.zeros((cap, n, 1))
        self.hub = np.array([comms.index[a.target.hub] if isinstance(a.target, RelayedPath)
                             and a.target.hub in comms.index else -1 for a in group.agents], np.int64)
        self.relay_at = np.full(n, -1, np.int64)  # where the hub's payload has each member's
        self.cells = np.full((n, self.CELLS, 3), np.nan)
        self.cell_count = np.zeros(n, np.int64)
        self.query_r2 = np.array([a.query_radius * a.query_radius for a in group.agents], float)

    def relayed_by(self, hubs: dict) -> None:
        """Each member's place among its hub's relayed references (hub id -> their ids)."""
        for i, agent in enumerate(self.group.agents):
            ids = hubs.get(agent.target.hub, []) if isinstance(agent.target, RelayedPath) else []
            self.relay_at[i] = ids.index(agent.id) if agent.id in ids else -1

    def map_changed(self, agent) -> None:
        """Member ``agent``'s occupied cells, as its map now has them, into its table."""
        i = self.group.agents.index(agent)
        centres = agent.grid.occupied()
        k = len(centres)
        if k > self.cells.shape[1]:
            cells = np.full((self.n, max(k, 2 * self.cells.shape[1]), 3), np.nan)
            cells[:, :self.cells.shape[1]] = self.cells
            self.cells, self.regrown = cells, True
        self.cells[i, :k] = centres
        self.cell_count[i] = k

    def uses_target(self, i: int) -> bool:
        return False  # the tick reads each target from the hub's message

    def state(self) -> list[np.ndarray]:
        law = self.group.law
        return [law.W["ul"], law.W["q"], law.W["r"], law.prev, law.rate, law.fins]

    def command_columns(self):
        return self.command, list(self.command_names)

    def own_arrays(self, world):
        law, f, n = self.group.law, np.ascontiguousarray, self.n
        applier = self.group.appliers[0][1]
        arrays = {
            "kt_pos": f(applier.propellers["kT_pos"], float),
            "kt_neg": f(applier.propellers["kT_neg"], float),
            "lo": f(applier.lo, float), "hi": f(applier.hi, float),
            "ctrl_index": f(applier.ctrl, np.int64), "command": self.command,
            "setpoints": np.zeros((n, 3)), "out_achieved": self.out_achieved,
            "gains": law.gains, "model": f(law.model, float),
            "W_ul": law.W["ul"], "W_q": law.W["q"], "W_r": law.W["r"],
            "W0_ul": f(law.W0["ul"], float), "W0_q": f(law.W0["q"], float),
            "W0_r": f(law.W0["r"], float), "prev": law.prev, "rate": law.rate, "fins": law.fins,
            "hub": self.hub, "relay_at": self.relay_at, "go": np.zeros(n, np.uint8),
            "target_p": np.zeros((n, 3)), "target_v": np.zeros((n, 3)), "cells": self.cells,
            "cell_count": self.cell_count, "query_r2": self.query_r2,
            "near": np.full(self.cells.shape, np.nan), "law_out": np.zeros((n, 3)),
            "law_signals": np.zeros((n, len(self.signal_names))),
        }
        return arrays, {school_tick.C_CELLS: self.cells.shape[1]}


class NativeLoop:
    """A runner's native groups: the control block MuJoCo's callback finds, the schedule of
    the runner's wake-ups, and the drains and preparations at each wake-up."""

    def __init__(self, groups: list[NativeGroup]):
        self.groups = groups
        self.control = None
        self.sampler = None  # the run's SampleRing, while the callback takes the samples

    @classmethod
    def build(cls, runner) -> NativeLoop | None:
        comms = runner.comms
        chosen = []
        for group in runner.groups:
            if why_not_native(group, runner, followers=True) is None:
                every = runner.plan.vehicles[group.ids[0]].control_every
                chosen.append(native_kind(group.law)(group, every, comms))
        # followers read their inboxes inside the step, and a payload lives only in the compiled
        # inbox tables: such groups only with compiled radio; so too every group's messages
        # over an acoustic network (their travel times from the true positions at sending),
        # where a blackout cuts links (compiled radio cuts them at the instants they are sent)
        # and where vehicles broadcast on events (their rule runs in compiled radio's send)
        hubs = {a.id: list(a.relays) for a in runner.agents.values() if a.relays}
        for g in chosen:
            if isinstance(g, NativeSchoolGroup):
                g.relayed_by(hubs)
        ids = {v for g in chosen for v in g.group.ids}
        cuts = any(c.type == "comms_blackout" for c in runner.plan.scenario.faults)
        if not radio_compiles(runner, ids):  # the Python graph takes their messages at wake-ups
            chosen = [g for g in chosen
                      if not (g.needs_radio or cuts or sends_where_python_must(g.group.ids, comms))]
        return cls(chosen) if chosen else None

    def payloads(self) -> dict:
        """Sender id -> (width, decode) of what each native member adds to its messages."""
        return {vid: p for g in self.groups for vid, p in g.member_payloads().items()}

    @property
    def ids(self) -> set[str]:
        return {vid for g in self.groups for vid in g.group.ids}

    def wake_schedule(self, plan, frames=(), samples: int = 0) -> Schedule:
        """The plan's tasks less the native groups' control ticks, plus a service wake-up at
        least every CAPACITY // 2 ticks of each group (and every k steps of ``frames``);
        ``samples``: the callback takes the samples into a ring of this many, so they are no
        wake-ups either, only a service one every ``samples // 2`` of them."""
        ids = self.ids
        tasks = [t for t in plan.schedule.tasks if not (t.kind == "control" and t.vehicle in ids)
                 and not (samples and t.kind == "sample")]
        tasks += [Task("service", None, (CAPACITY // 2) * g.every) for g in self.groups]
        if samples:
            tasks.append(Task("service", None, (samples // 2) * plan.sample_every))
        tasks += [Task("frame", None, k) for k in frames]
        return Schedule(tasks)

    def attach(self, world, radio=None) -> None:
        """The groups' ticks into ``world``'s control block (MuJoCo then calls them), with the
        compiled radio (:class:`swarm_sim.comms.radio.CompiledRadio`) if the comms have one."""
        for g in self.groups:
            for agent in g.group.agents:
                agent.native = g
        self.radio = radio
        if radio is not None:
            radio.bind(world)
        address = radio.address if radio is not None else 0
        # two phases only where a message can be due at the step it is sent
        split = radio is not None and bool((radio.delay < MIN_DELAY).any())
        self.control = native_control.ControlBlock(
            world.data, [(g.function, g.block(world, address)) for g in self.groups], address,
            split)
        self.control.attach()
        world.control = self

    def stepping(self, on: bool) -> None:
        """The world steps now (True) or has stopped (False): MuJoCo's callback runs the
        ticks only in between."""
        self.control.stepping(on)

    def pump(self, t: float) -> None:
        """Compiled radio: the messages of ticks the runner ran, on the air; then what is due by
        t (s) delivered."""
        self.radio.pump(self.control.address, t)

    def detach(self, world) -> None:
        if self.control is not None:
            self.control.detach()
        if getattr(world, "control", None) is self:
            world.control = None

    def take_samples(self, ring) -> None:
        """The callback takes the run's samples into ``ring`` (a SampleRing), or none (None)."""
        self.sampler = ring
        self.control.take_samples(ring.address if ring is not None else 0)

    def __getstate__(self):
        return {"groups": self.groups, "control": None, "radio": None, "sampler": None}

    def save(self):
        return [g.save() for g in self.groups], \
            self.sampler.save() if self.sampler is not None else None

    def restore(self, saved) -> None:
        """The groups (and the samples' cursor) as saved, for a block of steps stepped again to
        name a divergence: the radio then sends nothing more (its counts keep the block's first
        pass)."""
        groups, sampler = saved
        for g, s in zip(self.groups, groups):
            g.restore(s)
        if sampler is not None:
            self.sampler.restore(sampler)
        if self.radio is not None:
            self.radio.replaying(True)

    def check(self) -> None:
        for g in self.groups:
            g.check()
        if self.radio is not None:
            self.radio.check()
        if self.sampler is not None:
            self.sampler.check()

    def prepare(self, step: int, t: float, timestep: float, last: int) -> None:
        """Each group's ticks up to step ``last`` prepared; a group that needs some prepares
        PREPARE_AHEAD ticks at once (its noise streams and paths give the same numbers whenever
        they are drawn), so most wake-ups prepare nothing."""
        prepared = False
        for g in self.groups:
            if g.next_prepare <= last:
                g.prepare(step, t, timestep, max(last, step + PREPARE_AHEAD * g.every))
                prepared = True
        if prepared and self.radio is not None:  # room and draws for every prepared message
            messages = np.zeros(len(self.radio.ids), np.int64)
            for g in self.groups:
                cur = g.cursor
                messages[g.senders] += cur[TC.CUR_PREPARED] - cur[TC.CUR_RADIO]
            self.radio.reserve(messages)

    def pending_messages(self):
        """The messages of the ticks done since the last wake-up, in the Python path's order
        (time, then vehicle order): senders (M,: the comms' indices), times (M,), fields (M, 7)."""
        if len(self.groups) == 1:
            times, senders, _, fields = self.groups[0].pending_messages()
            return senders, times, fields
        parts = [g.pending_messages() for g in self.groups]
        times, senders, where, fields = (np.concatenate([p[j] for p in parts]) for j in range(4))
        order = np.lexsort((where, times))
        return senders[order], times[order], fields[order]


@cached_njit
def _gather_messages(first, done, out_t, out_pos, out_vel, out_heading, senders, rows):  # pragma: no cover
    """The ring rows of ticks ``first`` .. ``done - 1`` as messages, tick by tick in member
    order: times, senders, world rows, fields (position, velocity, heading)."""
    cap, n = out_pos.shape[0], out_pos.shape[1]
    m = (done - first) * n
    times, who, where = np.empty(m), np.empty(m, np.int64), np.empty(m, np.int64)
    fields = np.empty((m, 7))
    j = 0
    for tick in range(first, done):
        row = tick % cap
        for i in range(n):
            times[j], who[j], where[j] = out_t[row], senders[i], rows[i]
            fields[j, :3] = out_pos[row, i]
            fields[j, 3:6] = out_vel[row, i]
            fields[j, 6] = out_heading[row, i]
            j += 1
    return times, who, where, fields


@cached_njit
def tick_times(step, t, timestep, first, count, every):  # pragma: no cover - compiled
    """The times (s) MuJoCo's d->time will show at steps first, first + every, ... (count of
    them) from ``t`` at ``step``: the timestep added once per step, as mj_step adds it."""
    times = np.empty(count)
    s, tt = step, t
    for j in range(count):
        target = first + j * every
        while s < target:
            tt += timestep
            s += 1
        times[j] = tt
    return times
