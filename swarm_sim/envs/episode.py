"""One scenario as an episode stepped by policies: the chosen vehicles' controllers are replaced
by policy slots, the rest of the scenario (other controllers, comms, sensors, disturbances,
obstacles) runs as in ``swarm-sim run``. Shared by the Gymnasium and the PettingZoo environment.

An environment step runs from one control tick of the agents to the next: the actions are the
commands at this tick (held until the agent's next one, as any controller's), then the world
advances to the next instant at which some agent is due, where the new observations are taken.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from swarm_sim.api import Controller
from swarm_sim.envs.spaces import ActionMap, action_map, observation_size, observation_vector
from swarm_sim.runtime import prepare
from swarm_sim.runtime.loop import Runner
from swarm_sim.world import SimulationDiverged


class PolicySlot(Controller):
    """The controller of a vehicle a policy drives: it returns the command the environment set."""

    def __init__(self, vehicle_id: str, command: dict, dt: float):
        super().__init__(vehicle_id, {}, dt)
        self.command = command

    def step(self, t, obs, neighbours, target) -> dict:
        return self.command


@dataclass
class StepInfo:
    """What the rewards and terminations are computed from, per agent, at the new instant."""

    t: float
    error: dict[str, float]  # m: to the formation slot, or the own path; NaN without either
    min_gap: dict[str, float]  # m: surface gap to the nearest other vehicle
    min_clearance: dict[str, float]  # m: to the nearest obstacle (inf without obstacles)
    crashed: dict[str, bool]  # a drone that hit the water
    actions: dict[str, np.ndarray] = field(default_factory=dict)
    diverged: str | None = None


class Episode:
    def __init__(self, scenario, agents: list[str] | None, duration: float | None = None,
                 obstacle_points: int = 4, record: str | Path | None = None):
        """agents: the vehicles the policies drive (None: every vehicle)."""
        self.plan = prepare(scenario, duration=duration)
        agents = list(self.plan.ids) if agents is None else agents
        unknown = [a for a in agents if a not in self.plan.ids]
        if unknown or not agents:
            raise ValueError(f"agents {unknown or agents}: not vehicles of {self.plan.scenario.name} "
                             f"({', '.join(self.plan.ids)})")
        self.agents = list(agents)
        self.obstacle_points = obstacle_points
        self.record = Path(record) if record is not None else None
        self.episodes = 0
        self.runner = Runner(self.plan, per_vehicle=self.agents)  # the policies replace their laws
        self.runner.reset()  # compiles the world once; later resets rewind it
        world = self.runner.world
        self.maps: dict[str, ActionMap] = {a: action_map(world.vehicles[a]) for a in self.agents}
        self.others = {a: [v for v in self.plan.ids if v != a] for a in self.agents}
        self.obs_size = {a: observation_size(len(self.others[a]), obstacle_points) for a in self.agents}
        self.last_obs = {a: np.zeros(self.obs_size[a]) for a in self.agents}
        self.due: list[str] = []
        self.over = True

    # -- episode ------------------------------------------------------------------------------
    def reset(self, seed: int | None) -> dict[str, np.ndarray]:
        """A fresh episode (the compiled world rewound, not rebuilt); the observations at the
        agents' first control tick."""
        r = self.runner
        self._finish_recording("ok", "")
        r.reset(seed, reuse_world=True)
        if self.record is not None:
            from swarm_sim.runtime.observers import Recording

            path = self.record.with_name(f"{self.record.stem}-{self.episodes:04d}{self.record.suffix}")
            self.recording = Recording(path, f"{self.plan.scenario.name}-env-{self.episodes}", 10.0)
            r.observers = r.observers + [self.recording]
            self.recording.start(r)
        self.episodes += 1
        for a in self.agents:
            dt = self.plan.vehicles[a].control_every * r.world.timestep
            mid = self.maps[a].command(np.zeros(self.maps[a].size))
            r.agents[a].controller = PolicySlot(a, mid, dt)
        self.last_obs = {a: np.zeros(self.obs_size[a]) for a in self.agents}
        self.over = False
        self._advance_to_agents()
        return dict(self.last_obs)

    def step(self, actions: dict) -> StepInfo:
        """Apply the due agents' actions (normalised), run to the next tick of any agent."""
        if self.over:
            raise RuntimeError("the episode is over: reset() first")
        r = self.runner
        normalised = {}
        for a in self.due:
            if a in actions:
                normalised[a] = np.clip(np.asarray(actions[a], float).reshape(-1), -1.0, 1.0)
                r.agents[a].controller.command = self.maps[a].command(normalised[a])
        diverged = None
        try:
            r.end_instant()
            if not r.done:
                self._advance_to_agents()
            if r.at_last_instant and not r.done:  # t = duration: observed, nothing more to act on
                r.end_instant()
        except SimulationDiverged as exc:
            diverged = str(exc)
            self.over = True
        info = self._info(diverged)
        info.actions = normalised
        if r.done or diverged:
            self.over = True
            self._finish_recording("diverged" if diverged else "ok", diverged or "")
        return info

    @property
    def truncated(self) -> bool:
        return self.runner.done

    def _advance_to_agents(self) -> None:
        """Handle instants until one at which an agent is due (its observation taken there)."""
        r = self.runner
        while True:
            due = r.begin_instant()
            mine = [a.id for a in due if a.id in self.maps]
            if mine or r.at_last_instant:
                break
            r.end_instant()
        self.due = mine
        t = r.time
        for a in mine:
            agent, inbox = r.agents[a], r.comms.inbox[a]
            target = agent.target(t, inbox) if agent.target is not None else None
            self.last_obs[a] = observation_vector(r.pending_observations[a], target, inbox,
                                                  self.others[a], self.obstacle_points)

    def _info(self, diverged: str | None) -> StepInfo:
        r = self.runner
        errors, all_gaps, clearance = r.metrics_now()  # as the run's samples have them
        ids = self.plan.ids
        crashed = r.world.crashed()
        err, gap, clear, crash = {}, {}, {}, {}
        for a in self.agents:
            i = ids.index(a)
            err[a] = errors.get(a, float("nan"))
            gaps = np.delete(all_gaps[i], i)
            gap[a] = float(gaps.min()) if gaps.size else float("inf")
            clear[a] = min((float(c[i]) for c in clearance.values()), default=float("inf"))
            crash[a] = bool(crashed[i])
        return StepInfo(r.world.time, err, gap, clear, crash, diverged=diverged)

    def _finish_recording(self, status: str, message: str) -> None:
        rec = getattr(self, "recording", None)
        if rec is not None:
            rec.finish(self.runner, status, message)
            self.runner.observers.remove(rec)
            self.recording = None

    def close(self) -> None:
        self._finish_recording("interrupted", "closed")
        if self.runner.world is not None:
            self.runner.world.close()
