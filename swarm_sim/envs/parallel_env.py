"""Any scenario as a PettingZoo ``ParallelEnv``: a chosen subset of its vehicles are the agents
(drones, vessels and AUVs together, each with its own spaces), the rest runs as scenarioed.

One step runs to the next instant at which any agent is due to act: agents with different
control rates (a drone at 250 Hz, a vessel at 10 Hz) are all stepped then; an agent not due at a
step keeps its command (its action is ignored) and sees its observation of its last tick
(``infos[agent]["due"]`` says which)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from swarm_sim.envs.episode import Episode
from swarm_sim.envs.render import FramesOf
from swarm_sim.envs.rewards import DefaultReward, terminated


class ScenarioParallelEnv(ParallelEnv):
    """``ScenarioParallelEnv("default", agents=["uav", "usv1", "usv2"])``; the other arguments as
    :class:`swarm_sim.envs.ScenarioEnv`'s."""

    metadata = {"render_modes": ["rgb_array"], "name": "swarm_sim_parallel_v0"}

    def __init__(self, scenario, agents: list[str] | None = None, duration: float | None = None,
                 reward_fn=None, max_error: float = 100.0, obstacle_points: int = 4,
                 render_mode: str | None = None, record: str | Path | None = None,
                 width: int = 480, height: int = 360):
        self.episode = Episode(scenario, agents, duration, obstacle_points, record)
        chosen = self.episode.agents
        self.possible_agents = list(chosen)
        self.agents: list[str] = []
        self.reward_fn = reward_fn or DefaultReward()
        self.max_error = float(max_error)
        self.render_mode = render_mode
        self._frames = FramesOf(self.episode, self.possible_agents[0], render_mode, (width, height))
        self._rng = np.random.default_rng()
        ep = self.episode
        self._observation_spaces = {a: spaces.Box(-np.inf, np.inf, (ep.obs_size[a],), np.float64)
                                    for a in chosen}
        self._action_spaces = {a: spaces.Box(-1.0, 1.0, (ep.maps[a].size,), np.float32) for a in chosen}

    def observation_space(self, agent):
        return self._observation_spaces[agent]

    def action_space(self, agent):
        return self._action_spaces[agent]

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        episode_seed = int(seed) if seed is not None else int(self._rng.integers(2**31))
        obs = self.episode.reset(episode_seed)
        self.agents = list(self.possible_agents)
        due = set(self.episode.due)
        return ({a: obs[a] for a in self.agents},
                {a: {"t": self.episode.runner.time, "due": a in due} for a in self.agents})

    def step(self, actions: dict):
        ep = self.episode
        info = ep.step({a: actions[a] for a in self.agents if a in actions})
        due = set(ep.due)
        obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        for a in self.agents:
            obs[a] = ep.last_obs[a]
            rewards[a] = float(self.reward_fn(a, info, info.actions.get(a)))
            terms[a] = terminated(a, info, self.max_error)
            truncs[a] = bool(ep.truncated and not terms[a])
            infos[a] = {"t": info.t, "due": a in due, "error": info.error[a], "min_gap": info.min_gap[a],
                        "min_clearance": info.min_clearance[a]}
        if any(terms.values()):  # one vehicle's collision or divergence ends the shared world's episode
            ep.over = True
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        if ep.over and self.agents:
            for a in self.agents:
                truncs[a] = truncs[a] or not terms[a]
            self.agents = []
        return obs, rewards, terms, truncs, infos

    def render(self):
        return self._frames.frame()

    def close(self):
        self._frames.close()
        self.episode.close()
