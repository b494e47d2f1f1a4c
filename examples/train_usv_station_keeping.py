"""Learn to hold a USV on station in a current, without a deep-learning framework.

The task is ``swarm_sim/UsvStation-v0`` (scenario ``usv_station_keeping``: an Otter-class USV
8 m from its point in a 0.3 m/s current; reward: minus the distance to the point, a little
effort). The policy is linear in six features read from the documented observation layout
(the point's position in the body frame, surge and sway speed, yaw rate, and the sine of the
heading error), with the two propeller commands out through tanh: 14 weights. It is trained by
the cross-entropy method (Rubinstein and Kroese 2004): sample weights from a Gaussian, run an
episode with each, refit the Gaussian to the best few, repeat.

    python examples/train_usv_station_keeping.py [--iterations 10] [--population 16] [--seconds 30]

prints the return of the mean policy after each iteration: on the machine that wrote this it rose
from -1165 (the policy that does nothing drifts with the current) to -590 in ten iterations
(about 2 m from the point on average), in 28 s.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("MUJOCO_GL", "disable")

import numpy as np  # noqa: E402

from swarm_sim.envs import ScenarioEnv  # noqa: E402


def features(obs: np.ndarray) -> np.ndarray:
    """Six features from the observation (swarm_sim.envs.spaces layout) and a constant."""
    yaw = obs[8]
    c, s = np.cos(yaw), np.sin(yaw)
    dx, dy = obs[15], obs[16]  # the point - position, world
    forward, left = c * dx + s * dy, -s * dx + c * dy  # ... in the body frame
    return np.array([forward, left, obs[9], obs[10], obs[14], obs[21], 1.0]) / \
        np.array([10.0, 10.0, 1.0, 1.0, 0.5, 1.0, 1.0])


def policy(weights: np.ndarray, obs: np.ndarray) -> np.ndarray:
    return np.tanh(weights.reshape(2, -1) @ features(obs))


def episode_return(env: ScenarioEnv, weights: np.ndarray, seed: int) -> float:
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        obs, reward, term, trunc, _ = env.step(policy(weights, obs))
        total += reward
        done = term or trunc
    return total


def train(iterations: int = 10, population: int = 16, elite: int = 4, seconds: float = 30.0,
          seed: int = 0) -> list[float]:
    """The mean policy's return (over two evaluation seeds) before training and after each
    iteration."""
    env = ScenarioEnv("usv_station_keeping", agent="usv1", duration=seconds)
    rng = np.random.default_rng(seed)
    n = 2 * 7
    mean, std = np.zeros(n), np.full(n, 1.0)

    def evaluate(w):
        return float(np.mean([episode_return(env, w, s) for s in (1000, 1001)]))

    history = [evaluate(mean)]
    for it in range(iterations):
        samples = mean + std * rng.standard_normal((population, n))
        returns = np.array([episode_return(env, w, seed=it * population + k) for k, w in enumerate(samples)])
        best = samples[np.argsort(returns)[-elite:]]
        mean, std = best.mean(0), best.std(0) + 0.05
        history.append(evaluate(mean))
    env.close()
    return history


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--iterations", type=int, default=10)
    p.add_argument("--population", type=int, default=16)
    p.add_argument("--seconds", type=float, default=30.0)
    args = p.parse_args(argv)
    history = train(args.iterations, args.population, seconds=args.seconds)
    for i, r in enumerate(history):
        print(f"iteration {i:2d}: return of the mean policy {r:9.1f}")


if __name__ == "__main__":
    main()
