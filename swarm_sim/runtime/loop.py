"""The step-wise runner, in the shape of dm_control's ``Environment``: ``reset(seed)``,
``step()``, ``run()``.

One :meth:`Runner.step` is one scheduled instant: sonars due ping (into their grids), a
mission's cameras and multibeams due look (their contacts into the vehicles' books, the look
into the mission's coverage), vehicles due observe themselves and broadcast, due messages are
delivered, due controllers command their vehicles (held until their next tick: zero-order hold),
a sample is taken if due (or, between the runner's instants, by MuJoCo's callback:
:mod:`swarm_sim.runtime.samples`); then the world advances to the next instant at which
anything is due. Observers (time series, encounters, command statistics, the rerun recording)
hang on the hooks ``start``, ``ping``, ``look``, ``command``, ``sample`` / ``sample_many``,
``event`` and ``finish``; the runner knows nothing of files or YAML.

:meth:`Runner.run` turns every way a run can end into a status, and the outputs so far are kept:
``ok``, ``diverged`` (the message names the vehicle and the last good time), ``interrupted``
(:meth:`request_stop`, e.g. from a signal handler, honoured at the next instant) and ``error``
(an exception that is not the user's: the traceback is kept in :attr:`RunResult.traceback`).
"""

from __future__ import annotations

import gc
import time
import traceback
from dataclasses import dataclass, field

import numpy as np

from swarm_sim.api import BatchController, Controller, Message, Observation, RowView
from swarm_sim.native import kinematics as K
from swarm_sim.runtime.agent import CommandAppliers
from swarm_sim.runtime.build import DETECTOR_KINDS, Plan, instantiate
from swarm_sim.runtime.fault_watch import ConditionWatch
from swarm_sim.runtime.faults import Faults, fault_observation, fault_rows
from swarm_sim.runtime.native_groups import COMMAND_BATCH, NativeLoop, tick_times
from swarm_sim.runtime.observers import hears_commands, takes_sample_blocks, takes_samples
from swarm_sim.runtime.samples import HeldSignals, SampleMaker, SampleRing, Snapshot  # noqa: F401
from swarm_sim.sensors.navigation import NavigationGroup
from swarm_sim.world import SimulationDiverged

DEFERRED = 64  # samples waiting (within Runner.run) go to the observers together


@dataclass
class RunResult:
    status: str  # ok, checks_failed, diverged, interrupted, error
    summary: dict
    timeseries: dict = field(repr=False, default_factory=dict)
    traceback: str | None = None
    out_dir: object = None  # the run folder, if one was written
    runner: object = field(repr=False, default=None)  # the Runner, to inspect the final state

    EXIT_CODES = {"ok": 0, "checks_failed": 1, "diverged": 3, "error": 4, "interrupted": 130}

    @property
    def exit_code(self) -> int:
        return self.EXIT_CODES[self.status]


class Runner:
    def __init__(self, plan: Plan, observers=(), batch: bool = True, per_vehicle=(),
                 native: bool = True, frame_rate: float | None = None):
        """batch: laws with a batched form run once per tick for their group
        (:mod:`swarm_sim.runtime.groups`); per_vehicle: vehicle ids kept on their own
        per-vehicle controller even so (a learning environment's agents); native: groups whose
        tick is compiled run it inside MuJoCo's step (:mod:`swarm_sim.runtime.native_groups`;
        False runs every law from Python, with the same results bit for bit); frame_rate (Hz):
        :meth:`step` also returns at least this often in simulated time (a video's frames, a
        viewer's refresh), where native groups would let it go further."""
        self.plan = plan
        self.observers = list(observers)
        self.batch, self.per_vehicle = bool(batch), frozenset(per_vehicle)
        self.native = bool(native)
        self.native_loop = None  # the groups ticking inside MuJoCo's step, if any
        self._wake = plan.schedule  # the instants at which the runner itself is needed
        self.frame_rate = frame_rate
        self._also_every: float | None = None  # s: a period at which the runner wakes too
        self.world = None
        self.agents: dict = {}
        self.groups: list = []
        self._ring = None  # the samples' ring (swarm_sim.runtime.samples), made for each world
        self._maker = None  # what turns its rows into the observers' Samples
        self._samples_inside = False  # whether MuJoCo's callback takes the samples
        self._defer = False  # whether the runner's own samples wait to go out in blocks
        self._held = HeldSignals()  # the signals of the samples waiting, as they were
        self._dispatching = False
        self.comms = None
        self.mission = None  # a search mission's state (swarm_sim.mission.state.Mission)
        self.events: list[tuple[float, str]] = []
        self.crashes: dict[str, dict] = {}  # vehicle id -> impact time (s), speed (m/s)
        self.faults = None  # the scenario's faults (swarm_sim.runtime.faults), if it has any
        self.seed = plan.seed
        self.radii = np.array([v.radius for v in plan.scenario.vehicles.values()])  # m
        self._stop: str | None = None
        self._step = 0
        self._finished = False

    # -- episode --------------------------------------------------------------------------------
    def reset(self, seed: int | None = None, reuse_world: bool = False) -> None:
        """Build a fresh episode (world, agents, comms) with this seed (default: the plan's).
        reuse_world: rewind the compiled world to its initial state instead of compiling it
        again (the same episode, bit for bit; much cheaper for short episodes)."""
        self.seed = self.plan.seed if seed is None else int(seed)
        if self.faults is not None and self.world is not None:
            self.faults.restore(self.world)  # the model as compiled, for a reused world
        keep = self.world if reuse_world else None
        if self.native_loop is not None and self.world is not None:
            self.native_loop.detach(self.world)
        if self.world is not None and keep is None:
            self.world.close()
        self.world, self.agents, self.comms, self.mission, self.groups = instantiate(
            self.plan, self.seed, keep, self.batch, self.per_vehicle)
        self.faults = Faults(self.plan, self.world) if self.plan.scenario.faults else None
        self.events, self.crashes = [], {}
        self._step, self._finished = 0, False  # a stop requested meanwhile still holds
        self.native_loop = NativeLoop.build(self) if self.native else None
        if self.native_loop is not None and self.mission is None:  # (books ride the graph)
            self.comms.compile_radio(self.native_loop.ids, self.native_loop.payloads())
        elif self.native and self.mission is None:  # Python senders on compiled radio
            self.comms.compile_radio(set(), python_ids=plain_senders(self.agents))
        self._attach_native()
        self.observers = self.observers  # of them, those that take commands (appended ones too)
        for o in self.observers:
            o.start(self)

    @property
    def observers(self) -> list:
        return self._observers

    @observers.setter
    def observers(self, observers) -> None:
        """The observers, and of them those that take commands (the others are not called per
        tick); whether the samples can be taken inside MuJoCo's step depends on them too."""
        self._observers = list(observers)
        self._command_observers = [o for o in self._observers if hears_commands(o)]
        self._sample_observers = [o for o in self._observers if takes_samples(o)]
        if getattr(self, "_ring", None) is not None:  # (a world is built)
            self._plan_wakes()

    def _attach_again(self) -> None:
        """The native groups' blocks made again over arrays that grew (a map's cells)."""
        loop = self.native_loop
        loop.detach(self.world)
        for g in loop.groups:
            g.regrown = False
        loop.attach(self.world, self.comms.radio)  # (each group's block made again)
        loop.take_samples(self._ring if self._samples_inside else None)

    def _attach_native(self) -> None:
        """The samples' ring, the native groups' ticks into the world's control block, and the
        runner's wake-ups."""
        loop = self.native_loop
        self._watch = None  # the faults' conditions MuJoCo's callback looks at, if any
        if loop is not None:
            loop.attach(self.world, self.comms.radio)
            if self.comms.radio is not None and self.faults is not None:
                watch = ConditionWatch(self.faults, self.plan, self.world, self.comms.radio)
                if watch:
                    loop.control.watch(watch.address)
                    self._watch = watch
        elif self.comms.radio is not None:  # Python senders: the true positions for acoustic links
            self.comms.radio.bind(self.world)
        self._one_each = np.ones(len(self.comms.ids), np.int64)
        for g in self.groups:  # the members' indices in the comms, in member order
            g.senders = np.array([self.comms.index[v] for v in g.ids], np.int64)
        self._solo = _solo_navigation(self.world, self.agents)
        self._any_alone = any(a.group is None and a.native is None for a in self.agents.values())
        self._books = {self.comms.index[a.id]: a for a in self.agents.values()
                       if a.native is not None and a.book is not None}  # (merged at wake-ups)
        self._solo_appliers = CommandAppliers()
        self._ring = SampleRing(self.world, self.comms, loop.groups if loop is not None else [],
                                self.plan.sample_every)
        self._ring.start(self._step)
        self._maker = SampleMaker(self)
        self._scratch = None  # a ring of one for snapshot()
        self._plan_wakes()
        self._warm_samples()

    def _plan_wakes(self) -> None:
        """The runner's wake-ups: the plan's instants, less the native groups' ticks and, where
        MuJoCo's callback can take them, the samples. It can where a native group ticks, the
        comms are compiled radio (or silent: the Python graph counts only at the runner's
        instants) and every observer takes its samples in blocks (one with a per-sample hook
        may look at the runner, which is then at another time)."""
        loop, comms = self.native_loop, self.comms
        if loop is None:  # the plan's instants; those of samples alone only if observed
            unobserved = not (self._sample_observers or self.faults is not None or self.frame_rate
                              or self._also_every)
            self._wake = self.plan.schedule.without("sample") if unobserved else self.plan.schedule
            return
        self._samples_inside = bool(
            (comms.radio is not None or comms.silent)
            and all(takes_sample_blocks(o) for o in self._observers))
        loop.take_samples(self._ring if self._samples_inside else None)
        dt = self.plan.scenario.physics.timestep
        frames = [max(1, int(1.0 / (self.frame_rate * dt)))] if self.frame_rate else []
        if self._also_every:
            frames.append(max(1, int(round(self._also_every / dt))))
        self._wake = loop.wake_schedule(self.plan, frames,
                                        self._ring.cap if self._samples_inside else 0)

    def wake_every(self, seconds: float | None) -> None:
        """Wake (return from :meth:`step`) at least at every multiple of this period of
        simulated time too (s; None: only where something is due), e.g. for checkpoints at
        their times where native groups would let the runner sleep past them."""
        self._also_every = seconds
        if self._ring is not None:
            self._plan_wakes()

    _EPISODE = ("agents", "groups", "comms", "mission", "events", "crashes", "faults", "_step",
                "_finished", "native_loop")

    def episode_state(self) -> dict:
        """The episode beside the world (agents, control groups, comms, mission, events,
        crashes, step counter), by reference: what a checkpoint pickles
        (:mod:`swarm_sim.runtime.checkpoint`)."""
        return {k: getattr(self, k) for k in self._EPISODE}

    def set_episode_state(self, state: dict) -> None:
        for k in self._EPISODE:
            setattr(self, k, state.get(k))
        if self.faults is not None:  # the started faults' changes to the rebuilt model
            self.faults.reapply(self)
        self._attach_native()  # the rebuilt world's control block over the saved groups

    @property
    def time(self) -> float:
        return self.world.time

    @property
    def done(self) -> bool:
        """Whether the last instant (t = duration) has been handled."""
        return self._finished

    def request_stop(self, reason: str = "interrupted") -> None:
        """Stop at the next instant (safe to call from a signal handler)."""
        self._stop = reason

    @property
    def stop_requested(self) -> bool:
        """Whether a stop was asked for (the run then ends between two instants)."""
        return self._stop is not None

    def step(self) -> None:
        """Handle the instant due now, then advance the world to the next one; at the last
        instant (t = duration) only handle it and set :attr:`done`."""
        self.begin_instant()
        self.end_instant()

    def begin_instant(self) -> list:
        """The first half of :meth:`step`: sonars due ping, the vehicles due to act observe
        themselves and broadcast, due messages are delivered; returns the agents due to act
        (their observations in :attr:`pending_observations`, their inboxes in the comms)."""
        if self._finished:
            raise RuntimeError("the run is over: reset() starts a new episode")
        p, step = self.plan, self._step
        t = self.world.time
        if self.native_loop is not None:  # the ticks since the last instant: their messages
            self._send_native_messages(t)
            self.native_loop.prepare(step, t, self.world.timestep, step)
        faults = self.faults
        if faults is not None:
            faults.update(self, t)
        for task in p.schedule.due(step, "sonar"):
            if faults is not None and faults.quiet(task.vehicle, "sonar"):
                continue  # a failed sonar pings no more: its grid keeps what it had
            agent = self.agents[task.vehicle]
            ping = agent.ping(t)
            if agent.native is not None:  # its tick reads the map's cells from a table
                agent.native.map_changed(agent)
            for o in self.observers:
                o.ping(self, agent, t, ping)
        if self.native_loop is not None and any(g.regrown for g in self.native_loop.groups):
            self._attach_again()
        for kind in DETECTOR_KINDS:
            for task in p.schedule.due(step, kind):
                agent = self.agents[task.vehicle]
                if agent.native is not None:  # its last tick's observation less the truth then
                    agent.nav_error = agent.native.nav_error(agent.row)
                look = agent.look(kind, t, self.world.state(agent.id))
                for text, pos, level in self.mission.look(look):
                    self.emit_event(t, text, pos, level)
                for o in self.observers:
                    o.look(self, agent, t, look)
        self._due = [self.agents[task.vehicle] for task in p.schedule.due(step, "control")]
        if self._due:
            self.pending_observations = self._observe(t, self._due)
        else:  # a sample or a sonar alone: what is due by now is in the inboxes (and counted)
            self.pending_observations = {}
            self.comms.deliver(t)
        return self._due

    @property
    def at_last_instant(self) -> bool:
        return self._step >= self.plan.total_steps

    def end_instant(self) -> None:
        """The second half of :meth:`step`: the due controllers act, a sample is taken if due,
        the world advances to the next instant (or the run is done)."""
        p, world, step = self.plan, self.world, self._step
        t = world.time
        if self._due:
            self._act(t, self._due, self.pending_observations)
        if self.native_loop is not None:
            self._take_native_commands(every_tick=step >= p.total_steps)
        if step % p.sample_every == 0 and (self._sample_observers or self.native_loop is not None):
            self._sample(t, step)
        if step >= p.total_steps:
            self._finished = True
            return
        # a stop asked for now is honoured at the instant the Python path would take next
        schedule = self._wake if self._stop is None else p.schedule
        nxt = schedule.next_step(step, p.total_steps)
        if self.faults is not None and schedule is not p.schedule:  # a fault's instant
            change = self.faults.next_change(p, step)
            nxt = nxt if change is None else min(nxt, change)
        if self._books and schedule is not p.schedule:  # a book learns at a tick of its own
            nxt = self._book_wake(step, t, nxt)
        if self.native_loop is not None:  # the inputs of the ticks MuJoCo runs until then
            self.native_loop.prepare(step, t, world.timestep, nxt)
        if self._watch is not None:  # the faults not started yet, looked at after this instant
            self._watch.arm(step)
        try:
            world.step(nxt - step)
        finally:  # samples and impacts up to a divergence are reported too
            self._after_steps()
        if self.native_loop is not None:
            self.native_loop.check()
        self._step = nxt

    def _book_wake(self, step: int, t: float, nxt: int) -> int:
        """Where the runner is to wake (a step before ``nxt``, or ``nxt``) for a native
        vehicle's contact book to learn contacts it does not know at the tick the Python path's
        would (its first tick at or after their message's arrival; its messages carry the book
        as it stands between wake-ups): that vehicle's next tick where such a message has been
        delivered, else the first tick at or after the earliest such arrival of the vehicles'
        common rate (the first step there where their rates differ: the arrival then wakes the
        runner, and the vehicle's next tick after it)."""
        inbox, wakes = self.comms.inbox, [nxt]
        for agent in self._books.values():  # delivered, not learnt yet
            if any(agent.book.news_in(m) for m in inbox[agent.id].values()):
                wakes.append(self._tick_at(step, t, agent.native.every, t, nxt))
        news = self.comms.next_news(self._books, lambda msg, agent: agent.book.news_in(msg))
        if news is not None:  # on its way
            rates = {agent.native.every for agent in self._books.values()}
            wakes.append(self._tick_at(step, t, rates.pop() if len(rates) == 1 else 1, news[0], nxt))
        return min(wakes)

    def _tick_at(self, step: int, t: float, every: int, when: float, nxt: int) -> int:
        """The first step after ``step`` (now, t s) of a tick every ``every`` steps whose time
        is at or after ``when`` (s, with the deliveries' tolerance), or ``nxt`` if that is
        sooner."""
        first = (step // every + 1) * every
        if first >= nxt:
            return nxt
        dt = self.world.timestep
        count = min(int((when - t) / (dt * every)) + 3, (nxt - first) // every + 1)
        times = tick_times(step, t, dt, first, count, every)
        late_enough = np.flatnonzero(times + 1e-12 >= when)  # (an earlier wake changes nothing)
        return min(nxt, first + every * (int(late_enough[0]) if len(late_enough) else count - 1))

    def _send_native_messages(self, t: float) -> None:
        """The messages of the native ticks done since the last instant (now t, s), to the comms
        in the Python path's order, with their send times."""
        loop, comms = self.native_loop, self.comms
        if comms.radio is not None:  # compiled: what MuJoCo's callback has not sent yet
            loop.pump(t)
            for group in loop.groups:
                group.mark_sent()
            return
        senders, times, fields = loop.pending_messages()
        for group in loop.groups:
            group.mark_sent()
        if not len(times):
            return
        ids = comms.ids  # navigation and a book: a native law adds no payload (why_not_native)
        books = {}  # a book as it stood at each of these messages (it changes only at wake-ups)
        for s, agent in self._books.items():
            if agent.book.known:
                books[s] = {"contacts": agent.book.payload()}
        comms.broadcast_many([Message(ids[v], t, f[:3], f[3:6], h, books.get(v, {})) for v, t, f, h in
                              zip(senders.tolist(), times.tolist(), fields, fields[:, 6].tolist())])
        comms.deliver(t)  # the same inboxes and counts as a delivery after each of their instants

    def _take_native_commands(self, every_tick: bool = False) -> None:
        """The native ticks' newest signals to the agents; their commands to the command
        observers, one batch per group once COMMAND_BATCH ticks are waiting (``every_tick``:
        whatever is waiting, at the run's end)."""
        for group in self.native_loop.groups:
            signals = group.take_newest()
            if signals is not None:
                for i, agent in enumerate(group.group.agents):
                    agent.take_group_signals(signals, i)
            times, command = group.take_commands(1 if every_tick else COMMAND_BATCH)
            if times is not None:
                for o in self._command_observers:
                    o.group_commands(self, group.group.ids, times, command)

    def _after_steps(self) -> None:
        """After a block of steps: the samples MuJoCo's callback took in it (sent on now, or
        kept with the Python vehicles' signals, which did not change in it, to go with the
        next ones), the impacts among them at their times."""
        if self._samples_inside and self._defer:  # their signals now, before the rings turn over
            rows = self._ring.waiting_rows(skip=self._held.rows)
            self._held.add(len(rows), self._maker.signals_of(self._ring, rows))
        started = self._watch.started() if self._watch is not None else None
        if started:
            self._start_and_report(started)
        else:
            for vid, t_hit, v in self._impacts():  # (each after the samples before it)
                self._report_impact(vid, t_hit, v)
        if self._samples_inside and (not self._defer or self._held.rows >= DEFERRED):
            self._dispatch_samples()

    def _start_and_report(self, started: list) -> None:
        """The faults MuJoCo's callback started in the last steps ((time s, fault, position)
        each) and the impacts there, in time order; a fault started at an instant before an
        impact in the step from it (the Python path starts it, then steps)."""
        hits = [(t_hit, 1, vid, v) for vid, t_hit, v in self._impacts()]
        for t_at, kind, what, where in sorted([(t, 0, f, p) for t, f, p in started] + hits,
                                              key=lambda e: e[:2]):
            if kind == 1:
                self._report_impact(what, t_at, where)
            else:
                self.faults.start_at(self, what, t_at, where)

    def _impacts(self) -> list:
        """(vehicle id, time s, velocity m/s) of the aerial vehicles that reached the water in
        the last steps, in time order."""
        return sorted(self.world.new_impacts(), key=lambda hit: hit[1])

    def _report_impact(self, vid: str, t: float, v) -> None:
        """An aerial vehicle reached the water: an event at the impact time, kept for the
        summary; the vehicle has ditched (rotors off, floating) and the run goes on."""
        speed = float(np.linalg.norm(v))
        self.crashes[vid] = {"time": t, "speed": speed, "velocity": v.tolist()}
        pos = self.world.state(vid).position
        self.emit_event(t, f"{vid} hit the water at {speed:.1f} m/s at t = {t:.2f} s: ditched, "
                        "rotors off", pos, "WARN")

    def _observe(self, t: float, due: list) -> dict:
        """The due agents observe themselves and broadcast, in vehicle order (a control group
        observes all its members where its first comes), then the due messages are delivered.
        Returns the per-vehicle observations; the groups' are kept for :meth:`_act`."""
        world, comms = self.world, self.comms
        solo = [a for a in due if a.id in self._solo[0]] if self._solo[0] else []
        if len(solo) < 2:  # one alone observes itself (the same numbers, fewer calls)
            solo = []
        table = world.state_table() if self.groups or comms.acoustic or solo else None
        true_pos = ({vid: row[:3] for vid, row in zip(world.vehicles, table)}  # m, world order
                    if comms.acoustic else None)
        obs, batches = ({}, {}) if not solo else (self._observe_solo(t, solo, table), {})
        sends = self._sends = [] if comms.radio is not None and comms.radio.python_senders else None
        if sends is not None:
            comms.radio.reserve(self._one_each)  # room for a message from every vehicle
        in_blocks = set()  # the groups whose messages went as a block of rows
        if sends is not None and solo and len(solo) == len(due) and self.faults is None:
            sends.append(self._solo_sends)  # every due vehicle's law per vehicle: one block
            due = ()
        j, n_due = 0, len(due)
        while j < n_due:
            agent = due[j]
            j += 1
            group = agent.group
            if agent.native is not None:  # its tick runs compiled, here at its place in order
                agent.native.observe_now(t)
                if comms.radio is None:
                    self._broadcast(agent, t, *agent.native.newest_message(agent.row), true_pos)
                continue
            if group is None:
                o = obs.get(agent.id)
                if o is None:
                    obs[agent.id] = o = agent.observe(world.state(agent.id))
                if self.faults is not None:
                    fault_observation(self, agent.id, t, o)
                self._broadcast(agent, t, o.position, o.velocity, o.heading, true_pos)
                continue
            batch = batches.get(id(group))
            if batch is None:
                batch = batches[id(group)] = group.observe(t, table)
                if self.faults is not None:
                    fault_rows(self, t, batch)
                if sends is not None and due[j - 1:j - 1 + len(group.agents)] == group.agents:
                    sends.append((group.senders, batch.position, batch.velocity, batch.rpy[:, 2]))
                    in_blocks.add(id(group))  # its members in a row: their messages at once
                    j += len(group.agents) - 1
                    continue
            if id(group) in in_blocks:
                continue
            i = agent.row
            self._broadcast(agent, t, batch.position[i], batch.velocity[i], float(batch.rpy[i, 2]),
                            true_pos)
        if sends is not None:  # the Python senders' messages on the air, in their order
            comms.radio.send_many(t, sends)
        if self.native_loop is not None:  # the messages of the ticks run here
            if comms.radio is not None:  # every sender is native: on the air in their order
                self._send_native_messages(t)
            else:  # (broadcast above, at their place)
                for native in self.native_loop.groups:
                    native.mark_sent()
        comms.deliver(t)
        self._batches = batches
        return obs

    def _observe_solo(self, t: float, agents: list, table: np.ndarray) -> dict:
        """The observations of per-vehicle laws' vehicles without a sensor delay, measured
        together from the world's kinematic table, as :meth:`Agent.observe` gives each (bit
        for bit; their sensors' own generators draw as they would)."""
        members, navigation, rows = self._solo
        at = [members[a.id] for a in agents]
        pos, vel, rpy, vel_body, w = navigation.measure(t, table[rows[at]], at)
        true = table[rows[at], K.POS:K.POS + 3]
        error = pos - true
        out = {}
        for k, agent in enumerate(agents):
            o = Observation(t, pos[k], vel[k], rpy[k], vel_body[k], w[k])
            agent.nav_error = error[k]
            o.obstacles, o.vehicles_near, o.achieved = agent.surroundings(true[k], pos[k])
            out[agent.id] = o
        if self.comms.radio is not None:  # their messages as one block, should they all send
            index = self.comms.index
            self._solo_sends = (np.array([index[a.id] for a in agents], np.int64), pos, vel,
                                rpy[:, 2])
        return out

    def _broadcast(self, agent, t: float, position, velocity, heading: float, true_pos) -> None:
        """The agent's message at t (s) to the comms, every tick or when its event-triggered
        policy says so (:mod:`swarm_sim.comms.policy`)."""
        radio = self.comms.radio
        if radio is not None:  # compiled: Python senders through it, native ones inside the step
            if radio.python_senders:  # sent together at the end of the instant's observe
                self._sends.append((self.comms.index[agent.id], position, velocity, heading))
            return
        policy = self.comms.policies.get(agent.id)
        if policy is None:
            self.comms.broadcast(agent.message(t, position, velocity, heading), true_pos)
            return
        refs = agent.relayed(t)
        known = len(agent.book.known) if agent.book is not None else 0
        due = policy.due(t, position, velocity, refs, known, self.comms.talks_on(agent.id))
        if due:
            msg = agent.message(t, position, velocity, heading, refs)
            policy.sent(t, position, velocity, refs, known, self.comms.broadcast(msg, true_pos, due))

    def _act(self, t: float, due: list, obs: dict) -> None:
        """The due agents act in vehicle order; a control group acts whole where its first
        member comes (its members are due together: one period, the same first tick)."""
        inbox = self.comms.inbox
        alone = ([a.id for a in due if a.group is None and a.native is None]
                 if self._any_alone else [])
        boxes = dict(zip(alone, inbox.each_box(alone))) if alone else {}  # read at once, when read
        acted: set = set()
        decided = []  # the per-vehicle laws' (agent, command), applied together below
        told = 0  # how many of them the command observers have heard
        j, n_due, learns = 0, len(due), self.mission is not None
        while j < n_due:
            agent = due[j]
            j += 1
            group = agent.group
            if agent.native is not None:
                if agent.book is not None:  # what it heard, before its law acts (Agent.prepare)
                    agent.book.merge(inbox[agent.id], t)
                agent.native.act_now(t)  # its compiled tick's act phase, at its place in order
                if learns:
                    self._learn(t, agent)
                continue
            if group is None:
                command = agent.decide(t, obs[agent.id], boxes[agent.id])
                if command is not None:
                    decided.append((agent, command))
            elif id(group) not in acted:
                acted.add(id(group))
                command = group.act(t, self._batches[id(group)], inbox)
                told = self._tell_commands(t, decided, told)  # the observers hear vehicle order
                for o in self._command_observers:
                    o.group_command(self, group.ids, t, command)
                if not learns and due[j - 1:j - 1 + len(group.agents)] == group.agents:
                    j += len(group.agents) - 1  # its members in a row: all acted
                    continue
            if learns:
                self._learn(t, agent)
        if decided:
            self._solo_appliers.apply([(a.vehicle, c) for a, c in decided])
            self._tell_commands(t, decided, told)
        if self.faults is not None and self.faults.rate_limits:
            self.faults.after_act(self.world, t, {a.id for a in due})

    def _tell_commands(self, t: float, decided: list, told: int) -> int:
        """The per-vehicle laws' commands decided since the first ``told`` to the command
        observers in one call; returns how many they have heard."""
        if len(decided) > told and self._command_observers:
            pairs = [(a.id, c) for a, c in decided[told:]]
            for o in self._command_observers:
                o.commands(self, t, pairs)
        return len(decided)

    def _learn(self, t: float, agent) -> None:
        """After the mission's hub has acted at t (s): what its book holds anew, as events."""
        if agent.id == self.mission.hub:
            for text, pos, level in self.mission.learn(t, agent.book):
                self.emit_event(t, text, pos, level)

    # -- samples and events ---------------------------------------------------------------------
    def snapshot(self, t: float | None = None) -> Snapshot:
        """The sample the runner would take now (t: the world's time, s), as a Snapshot; taken
        apart from the run's own samples (nothing is recorded)."""
        row = self._scratch_now()
        return self._maker.make(self._scratch, np.array([row])).snapshot(0)

    def _scratch_now(self) -> int:
        """The row of the scratch ring (apart from the run's samples) holding the state now."""
        if self._scratch is None:
            self._scratch = SampleRing(self.world, self.comms, [], self.plan.sample_every, 2)
        row = self._scratch.take_now(self.world.time, self._step)
        self._scratch.drain()
        return row

    def metrics_now(self) -> tuple[dict, np.ndarray, dict]:
        """What :meth:`snapshot` gives of the metrics now, and only that: (vehicle id -> its
        formation error, else its tracking error (m), for the vehicles that have one; the
        surface gaps (N, N) m; obstacle name -> clearances (N,) m)."""
        row = self._scratch_now()
        ring, mk, at = self._scratch, self._maker, slice(row, row + 1)
        _, _, ferr, _, terr, gaps, clearance = mk.metrics(ring.out_t[at], ring.out_table[at])
        errors = {mk.ids[i]: float(terr[0, i]) for i, _ in mk.tracks}
        errors.update({mk.ids[i]: float(ferr[0, i]) for i in mk.slot_rows})
        return errors, gaps[0], {k: c[0] for k, c in clearance.items()}

    def _warm_samples(self) -> None:
        """The samples' compiled code loaded now, for one sample and for a block (not in the
        run's first ones)."""
        self.snapshot()
        self._scratch.take_now(self.world.time, self._step)
        self._scratch.take_now(self.world.time, self._step)
        self._maker.make(self._scratch, self._scratch.drain())

    def _sample(self, t: float, step: int) -> None:
        """The runner's own sample at its instant (t s, step ``step``), to the observers with
        any taken inside the step before it; within :meth:`run`, where every observer takes
        blocks (and no mission runs), the samples wait until DEFERRED of them go together (each
        with the Python vehicles' signals as they were: they change at the next tick)."""
        row = self._ring.take_now(t, step)
        if not self._defer:
            self._dispatch_samples()
            return
        self._held.add(1, self._maker.signals_of(self._ring, np.array([row])))
        if self._held.rows >= DEFERRED:
            self.flush_samples()

    def flush_samples(self, until: float = np.inf) -> None:
        """The samples taken so far (at or before ``until`` s) to the observers: before an event
        (of ``until`` s), a checkpoint, the end; not from within a block being sent."""
        if not self._dispatching:
            self._dispatch_samples(until)

    def _dispatch_samples(self, until: float = np.inf) -> None:
        """The samples taken since the last dispatch (those at or before ``until`` s) to the
        observers in one block."""
        ring = self._ring
        rows = ring.drain(until)
        if rows is None:
            return
        held = self._held.take(len(rows))
        if not self._sample_observers:
            return
        samples = self._maker.make(ring, rows, held)
        self._dispatching = True
        try:
            for o in self._sample_observers:
                o.sample_many(self, samples)
        finally:
            self._dispatching = False

    def emit_event(self, t: float, text: str, position, level: str = "INFO") -> None:
        """An event (an encounter, a divergence): kept for the summary, sent to the observers
        after the samples taken at or before its time t (s)."""
        self.flush_samples(t)
        self.events.append((t, text))
        for o in self.observers:
            o.event(self, t, text, position, level)

    # -- the whole run --------------------------------------------------------------------------
    def run(self, progress=None, after_step=None) -> tuple[str, str, str | None, float]:
        """Step to the end (reset first if needed); returns (status, message, traceback, wall s).
        ``progress(sim_seconds)`` is called as the run advances, ``after_step(runner)`` between
        two instants (where a checkpoint is whole). Observers are finished in every case, so
        what was computed is kept."""
        if self.world is None:
            self.reset()
        status, message, tb = "ok", "", None
        # what exists now (the world, the plan, the episode) lives as long as the run: kept out of
        # the collector's full passes, which would rescan it every time (tens of ms a pass)
        gc.freeze()
        wall0 = time.perf_counter()
        self._defer = (self.mission is None
                       and all(takes_sample_blocks(o) for o in self._observers))
        try:
            while not self._finished:
                if self._stop is not None:
                    status, message = "interrupted", f"{self._stop} at t = {self.time:.3f} s"
                    break
                before = self.time
                self.step()
                if progress is not None:
                    progress(self.time - before)
                if after_step is not None and not self._finished:
                    after_step(self)
            self.flush_samples()
        except SimulationDiverged as exc:
            status, message = "diverged", str(exc)
            self.emit_event(self.time, message, np.zeros(3), "ERROR")
        except KeyboardInterrupt:
            status, message = "interrupted", f"interrupted at t = {self.time:.3f} s"
        except Exception as exc:  # not the user's: report it, keep the outputs
            status, message = "error", f"{type(exc).__name__}: {exc} (at t = {self.time:.3f} s)"
            tb = traceback.format_exc()
        finally:
            gc.unfreeze()
            self._defer = False
        wall = time.perf_counter() - wall0
        try:
            self.flush_samples()  # (those of a run that ended early)
        except Exception as exc:  # a bug: said so, and the outputs so far still written
            if status != "error":
                status, message = "error", f"{type(exc).__name__}: {exc} (at t = {self.time:.3f} s)"
            tb = (tb or "") + traceback.format_exc()
        if self.native_loop is not None and not self._finished:
            try:  # the ticks of an unfinished block of steps are counted too
                self._send_native_messages(self.time)
                self._take_native_commands(every_tick=True)
            except Exception as exc:  # a bug: said so, and the outputs so far still written
                status, message = "error", f"{message}; draining the native ticks: {exc}".lstrip("; ")
                tb = (tb or "") + traceback.format_exc()
        for o in self.observers:
            o.finish(self, status, message)
        return status, message, tb, wall

    @property
    def steps_done(self) -> int:
        return self._step


def _solo_navigation(world, agents: dict) -> tuple:
    """The navigation sensors of the vehicles whose laws run per vehicle in Python (no group,
    no compiled tick) and whose sensors have no delay, as one NavigationGroup: (vehicle id ->
    member index, the group, each member's row in the world's table)."""
    solo = [a for a in agents.values() if a.group is None and a.native is None
            and a.sensor is not None and a.sensor.delay <= 0]
    members = {a.id: k for k, a in enumerate(solo)}
    navigation = NavigationGroup([a.sensor for a in solo]) if solo else None
    return members, navigation, np.array([world.vehicle(a.id).index for a in solo], np.int64)


def plain_senders(agents: dict) -> set[str]:
    """The vehicles whose messages are their navigation fields alone: no law that adds to them,
    nothing relayed, no contacts (what compiled radio carries from Python senders)."""
    out = set()
    for vid, agent in agents.items():
        law = agent.controller
        if isinstance(law, RowView):
            law = law.law
        base = BatchController.broadcast if isinstance(law, BatchController) else Controller.broadcast
        if law is not None and type(law).broadcast is not base:
            continue
        if agent.group is not None and type(agent.group.law).broadcast is not BatchController.broadcast:
            continue
        if agent.relays or agent.book is not None:
            continue
        out.add(vid)
    return out
