"""The default reward and termination of an agent at an environment step.

reward = -error - effort_weight * mean(action^2) - collision_penalty * (collided)

error: the agent's distance (m) to its formation slot, or to its own path (0 if it has neither:
then give your own reward); action: the normalised actuator command; collided: a gap below zero
to another vehicle or an obstacle, or a drone in the water. An episode terminates for the agent on
a collision, a divergence, or an error beyond ``max_error`` (it left the area); it is truncated at
the scenario's duration.

A reward of your own: ``reward_fn(agent_id, info, action) -> float``, ``info`` the step's
:class:`swarm_sim.envs.episode.StepInfo` (time, errors, gaps, clearances, crashes, divergence).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class DefaultReward:
    effort_weight: float = 0.01
    collision_penalty: float = 100.0

    def __call__(self, agent: str, info, action) -> float:
        err = info.error.get(agent, math.nan)
        r = -(0.0 if math.isnan(err) else err)
        if action is not None:
            r -= self.effort_weight * float(np.mean(np.square(action)))
        if collided(agent, info):
            r -= self.collision_penalty
        return float(r)


def collided(agent: str, info) -> bool:
    return (info.min_gap.get(agent, math.inf) < 0.0 or info.min_clearance.get(agent, math.inf) < 0.0
            or info.crashed.get(agent, False))


def terminated(agent: str, info, max_error: float) -> bool:
    err = info.error.get(agent, math.nan)
    return bool(info.diverged or collided(agent, info) or (not math.isnan(err) and err > max_error))
