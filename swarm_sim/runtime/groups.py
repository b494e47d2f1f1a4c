"""Control groups: the vehicles whose law has a batched form, evaluated in one call per tick.

Vehicles whose controller class names a batched form (``Controller.batched``, a
:class:`~swarm_sim.api.BatchController`) and that share its control period and command keywords
form a group; the group's law is built once with the members' parameters as rows and is called
once per tick with the members' observations, inboxes and targets stacked in member order. A
vehicle whose law has no batched form (a user's ``Controller``, a policy of the learning
environments) keeps its own per-vehicle controller.

The batched laws give the per-vehicle laws' commands to 1e-12 relative (tested on recorded
controller streams), not bit for bit: a run's trajectories agree with the per-vehicle path to
about that over the first seconds and then drift apart as chaotic runs do, so a scenario's
results are those of the batched path (``Runner(plan, batch=False)`` runs the per-vehicle one).
"""

from __future__ import annotations

import numpy as np

from swarm_sim.api import ObservationBatch, TargetBatch, achieved_rows, padded
from swarm_sim.native import kinematics
from swarm_sim.runtime.targets import FormationSlotRows
from swarm_sim.sensors.navigation import NavigationGroup
from swarm_sim.sensors.proximity import sense_rows
from swarm_sim.vehicles.base import achieved_block


def group_key(vehicle_plan) -> tuple | None:
    """(law class, control period in steps, command keywords) for a vehicle whose law has a
    batched form; None for one run per vehicle."""
    cls = vehicle_plan.controller
    if cls is None or getattr(cls, "batched", None) is None:
        return None
    return (cls, vehicle_plan.control_every, tuple(sorted(cls.command_keywords(vehicle_plan.params))))


class ControlGroup:
    """One batched law and the agents it commands (row i is ``agents[i]``), their navigation
    sensors measured together, and ``rows``: the members' rows in the world's vehicle order."""

    def __init__(self, agents: list, law, rows):
        self.agents = list(agents)
        self.ids = tuple(a.id for a in self.agents)
        self.law = law
        self.rows = np.asarray(rows, int)
        self.navigation = NavigationGroup([a.sensor for a in self.agents])
        by_adapter: dict[type, list[int]] = {}
        for i, agent in enumerate(self.agents):
            by_adapter.setdefault(type(agent.vehicle), []).append(i)
        # (member rows, what applies their command rows): one per adapter among the members
        self.appliers = [(np.array(rows, int), cls.batch_commands([self.agents[i].vehicle for i in rows]))
                         for cls, rows in by_adapter.items()]
        self.senders = None  # the members' indices in the comms (set by the runner's comms)
        self._broadcast_at: float | None = None
        self._payloads: list[dict] = []
        self._vehicles = [a.vehicle for a in self.agents]
        self._untargeted = all(a.target is None and a.book is None for a in self.agents)
        self._nones = [None] * len(self.agents)
        self._senses_nothing_else = all(a.grid is None and a.proximity is None for a in self.agents)
        # members whose targets are formation slots from the leader's state: computed as rows
        first = next((a.target for a in self.agents
                      if a.book is None and FormationSlotRows.applies([a.target])), None)
        slotted = [i for i, a in enumerate(self.agents) if first is not None and a.book is None
                   and FormationSlotRows.applies([first, a.target])]
        self.slotted = np.array(slotted, int)
        self.others = {i for i in range(len(self.agents)) if i not in slotted}
        self.slot_rows = FormationSlotRows([self.agents[i].target for i in slotted]) if slotted else None

    def observe(self, t: float, table: np.ndarray) -> ObservationBatch:
        """The members' observations at t (s) from the world's kinematic table (N_world, 31),
        as :meth:`Agent.observe` gives them one by one (bit for bit)."""
        (pos, vel, rpy, vel_body, w), measured = self.navigation.observe(t, table[self.rows])
        true = table[self.rows, kinematics.POS:kinematics.POS + 3]
        if self._senses_nothing_else:  # no grid, no proximity sensor: only the achieved commands
            for agent, error in zip(self.agents, pos - true):
                agent.nav_error = error
            achieved = achieved_block(self._vehicles)
            if achieved is None:
                achieved = achieved_rows([a.vehicle.achieved for a in self.agents])
            return ObservationBatch(t, self.ids, pos, vel, rpy, vel_body, w, None, None, achieved,
                                    measured)
        obstacles, near, achieved = [], [], []
        sensing = [i for i, a in enumerate(self.agents) if a.proximity is not None]
        sensed = dict(zip(sensing, sense_rows([self.agents[i].proximity for i in sensing], true[sensing])))
        for i, agent in enumerate(self.agents):
            agent.nav_error = pos[i] - true[i]
            o, v, a = agent.surroundings(true[i], pos[i], sensed.get(i))
            obstacles.append(o)
            near.append(v)
            achieved.append(a)
        return ObservationBatch(t, self.ids, pos, vel, rpy, vel_body, w, padded(obstacles),
                                padded(near), achieved_rows(achieved), measured)

    def payload(self, index: int, t: float) -> dict:
        """What row ``index``'s law adds to its vehicle's message at t (s); the law's
        ``broadcast`` is called once per tick for the whole group."""
        if self._broadcast_at != t:
            self._broadcast_at, self._payloads = t, self.law.broadcast(t)
        return self._payloads[index]

    def act(self, t: float, obs: ObservationBatch, inbox: dict) -> dict:
        """Every member's command at tick t (s), applied to its vehicle; returns the command
        (keyword -> (N,) or (N, k) rows in member order). inbox: vehicle id -> its newest
        messages."""
        agents = self.agents
        read = getattr(inbox, "boxes", None)
        boxes = read(self.ids) if read is not None else [inbox[a.id] for a in agents]
        if self._untargeted:  # no member has a target or a book: nothing to prepare
            targets = TargetBatch.stack(self._nones)
        elif self.slot_rows is None:
            targets = TargetBatch.stack([a.prepare(t, boxes[i] if a.prepare_reads_inbox else {})
                                         for i, a in enumerate(agents)])
        elif not self.others:  # all formation slots from the leader's state: one pass
            targets = self.slot_rows(t, boxes)
        else:
            targets = TargetBatch.stack([agents[i].prepare(t, boxes[i]) if i in self.others else None
                                         for i in range(len(agents))])
            slots = self.slot_rows(t, [boxes[i] for i in self.slotted])
            for name in ("valid", "position", "velocity", "heading", "acceleration"):
                getattr(targets, name)[self.slotted] = getattr(slots, name)
        out = self.law.step(t, obs, boxes, targets)  # each box a fresh dict, read if indexed
        if len(self.appliers) == 1:
            self.appliers[0][1](**out)
        else:
            for rows, apply in self.appliers:
                apply(**{k: np.asarray(v)[rows] for k, v in out.items()})
        signals = dict(self.law.signals)  # this tick's arrays (the law makes new ones each tick)
        for i, agent in enumerate(agents):
            agent.take_group_signals(signals, i)
        return out
