"""Any scenario as a Gymnasium environment: one vehicle is the agent, its controller replaced by
the policy (:mod:`swarm_sim.envs.episode`); actions and observations as in
:mod:`swarm_sim.envs.spaces`; reward and termination as in :mod:`swarm_sim.envs.rewards`."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np

from swarm_sim.envs.episode import Episode
from swarm_sim.envs.render import FramesOf
from swarm_sim.envs.rewards import DefaultReward, terminated


class ScenarioEnv(gym.Env):
    """``ScenarioEnv("seed000_uav_usv_line", agent="usv1")``.

    scenario: a shipped scenario's name, a file or a mapping; agent: the vehicle the policy
    drives; duration: override (s); reward_fn: ``(agent, info, action) -> float`` (default
    :class:`~swarm_sim.envs.rewards.DefaultReward`); max_error: m from its target beyond which the
    episode terminates; obstacle_points: nearest obstacle points in the observation;
    render_mode: ``"rgb_array"`` (MuJoCo's offscreen renderer, a camera following the agent);
    record: a ``.rrd`` path: every episode is recorded to rerun (``<stem>-0000.rrd``, ...)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, scenario, agent: str, duration: float | None = None, reward_fn=None,
                 max_error: float = 100.0, obstacle_points: int = 4, render_mode: str | None = None,
                 record: str | Path | None = None, width: int = 480, height: int = 360):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: 'rgb_array' or None, got {render_mode!r}")
        self.episode = Episode(scenario, [agent], duration, obstacle_points, record)
        self.agent = agent
        self.reward_fn = reward_fn or DefaultReward()
        self.max_error = float(max_error)
        self.render_mode = render_mode
        self._frames = FramesOf(self.episode, agent, render_mode, (width, height))
        amap = self.episode.maps[agent]
        self.action_space = gym.spaces.Box(-1.0, 1.0, (amap.size,), np.float32)
        n = self.episode.obs_size[agent]
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), np.float64)
        rate = 1.0 / (self.episode.plan.vehicles[agent].control_every * self.episode.runner.world.timestep)
        self.metadata = {**self.metadata, "render_fps": rate}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31))
        obs = self.episode.reset(seed)[self.agent]
        return obs, {"t": self.episode.runner.time}

    def step(self, action):
        info = self.episode.step({self.agent: action})
        a = info.actions.get(self.agent)
        reward = self.reward_fn(self.agent, info, a)
        term = terminated(self.agent, info, self.max_error)
        trunc = self.episode.truncated and not term
        if term:
            self.episode.over = True
        extra = {"t": info.t, "error": info.error[self.agent], "min_gap": info.min_gap[self.agent],
                 "min_clearance": info.min_clearance[self.agent]}
        if info.diverged:
            extra["diverged"] = info.diverged
        return self.episode.last_obs[self.agent], float(reward), bool(term), bool(trunc), extra

    def render(self):
        return self._frames.frame()

    def close(self):
        self._frames.close()
        self.episode.close()
