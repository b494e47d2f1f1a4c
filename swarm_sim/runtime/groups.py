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

from swarm_sim.api import ObservationBatch, TargetBatch, command_rows, signal_rows


def group_key(vehicle_plan) -> tuple | None:
    """(law class, control period in steps, command keywords) for a vehicle whose law has a
    batched form; None for one run per vehicle."""
    cls = vehicle_plan.controller
    if cls is None or getattr(cls, "batched", None) is None:
        return None
    return (cls, vehicle_plan.control_every, tuple(sorted(cls.command_keywords(vehicle_plan.params))))


class ControlGroup:
    """One batched law and the agents it commands (row i is ``agents[i]``)."""

    def __init__(self, agents: list, law):
        self.agents = list(agents)
        self.ids = tuple(a.id for a in self.agents)
        self.law = law
        self._broadcast_at: float | None = None
        self._payloads: list[dict] = []

    def payload(self, index: int, t: float) -> dict:
        """What row ``index``'s law adds to its vehicle's message at t (s); the law's
        ``broadcast`` is called once per tick for the whole group."""
        if self._broadcast_at != t:
            self._broadcast_at, self._payloads = t, self.law.broadcast(t)
        return self._payloads[index]

    def act(self, t: float, observations: dict, inbox: dict) -> list[dict]:
        """Every member's command at tick t (s), applied to its vehicle; returns them in member
        order. observations: vehicle id -> Observation; inbox: vehicle id -> newest messages."""
        agents = self.agents
        boxes = [inbox[a.id] for a in agents]
        targets = [a.prepare(t, box) for a, box in zip(agents, boxes)]
        obs = ObservationBatch.stack(self.ids, [observations[a.id] for a in agents])
        out = self.law.step(t, obs, [dict(b) for b in boxes], TargetBatch.stack(targets))
        n = len(agents)
        commands = command_rows(out, n)
        for agent, command, signals in zip(agents, commands, signal_rows(self.law.signals, n)):
            agent.apply(command, signals)
        return commands
