"""Learning environments: any scenario as a Gymnasium environment (one vehicle the agent) or a
PettingZoo parallel environment (several, of any vehicle types). docs/learning.md.

    import gymnasium as gym
    import swarm_sim.envs  # registers the ids below
    env = gym.make("swarm_sim/UsvStation-v0")
    env = swarm_sim.envs.ScenarioEnv("seed000_uav_usv_line", agent="usv1")
    penv = swarm_sim.envs.ScenarioParallelEnv("default", agents=["uav", "usv1", "usv2"])
"""

from __future__ import annotations

import gymnasium as gym

from swarm_sim.envs.gym_env import ScenarioEnv
from swarm_sim.envs.parallel_env import ScenarioParallelEnv

__all__ = ["ENV_IDS", "ScenarioEnv", "ScenarioParallelEnv"]

# id -> (scenario, agent, duration s or None)
ENV_IDS = {
    "swarm_sim/UsvStation-v0": ("usv_station_keeping", "usv1", None),
    "swarm_sim/Seed000-v0": ("seed000_uav_usv_line", "usv1", None),
    "swarm_sim/QuadrotorWing-v0": ("quadrotor_circle_wind", "wing", None),
    "swarm_sim/RemusFollower-v0": ("remus_pair_seamount", "follower", None),
}

for _id, (_scenario, _agent, _duration) in ENV_IDS.items():
    if _id not in gym.registry:
        gym.register(_id, entry_point="swarm_sim.envs:ScenarioEnv",
                     kwargs={"scenario": _scenario, "agent": _agent, "duration": _duration})
