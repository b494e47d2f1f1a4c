"""Learning environments: Gymnasium's and PettingZoo's own API checkers on scenarios of each
vehicle type, seeded determinism, the rewound world equal to a rebuilt one, actions mapped onto
the actuators' ranges, the observation layout, rewards and terminations, recording, and the
example's learning run improving its return."""

import os
import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

import swarm_sim.envs as envs
from swarm_sim.envs import ScenarioEnv, ScenarioParallelEnv
from swarm_sim.runtime import execute, prepare
from swarm_sim.runtime.loop import Runner
from swarm_sim.runtime.observers import TimeSeries
from tests.scripts import load_script

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("env_id", ["swarm_sim/UsvStation-v0", "swarm_sim/QuadrotorWing-v0",
                                    "swarm_sim/RemusFollower-v0", "swarm_sim/Seed000-v0"])
def test_gymnasium_env_checker_passes(env_id):
    env = gym.make(env_id)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*Box observation space (min|max)imum value")
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


@pytest.mark.parametrize("scenario,agents", [("default", ["uav", "usv1", "usv2"]),
                                             ("remus_pair_seamount", None),
                                             ("seed000_uav_usv_line", None)])
def test_pettingzoo_parallel_api_test_passes(scenario, agents):
    env = ScenarioParallelEnv(scenario, agents=agents, duration=4.0)
    parallel_api_test(env, num_cycles=100)
    spaces = {a: env.action_space(a).shape for a in env.possible_agents}
    if scenario == "default":
        assert spaces == {"uav": (4,), "usv1": (2,), "usv2": (2,)}  # four rotors, two propellers
    env.close()


def _rollout(env, seed, n=40):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for k in range(n):
        out.append(env.step(np.array([0.5, 0.2]) * np.sin(0.1 * k))[0])
    return np.array(out)


def test_reset_with_a_seed_is_deterministic_and_seeds_differ():
    env = ScenarioEnv("usv_station_keeping", agent="usv1")
    a, b, c = _rollout(env, 3), _rollout(env, 3), _rollout(env, 4)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)  # the navigation noise is the seed's
    env.close()


def test_a_rewound_world_runs_the_episode_a_rebuilt_one_runs():
    # reset(reuse_world=True) rewinds the compiled world instead of compiling it again: the same
    # episode bit for bit (random hull forces, sensor noise, lossy links, a drone and four USVs)
    p = prepare("seed000_uav_usv_line_disturbed", duration=6.0)
    rebuilt = execute(p, record=False).timeseries
    runner = Runner(p)
    runner.reset(9)
    while runner.time < 2.0:  # part of another episode first
        runner.step()
    runner.reset(p.seed, reuse_world=True)
    series = TimeSeries()
    runner.observers = [series]
    series.start(runner)
    while not runner.done:
        runner.step()
    rewound = series.arrays()
    assert rewound.keys() == rebuilt.keys()
    for k in rebuilt:
        assert np.array_equal(rebuilt[k], rewound[k], equal_nan=True), k


def test_actions_map_onto_the_actuator_ranges_and_observations_follow_the_layout():
    env = ScenarioEnv("usv_station_keeping", agent="usv1")
    amap = env.episode.maps["usv1"]
    lo, hi = env.episode.runner.world.model.actuator_ctrlrange[[0, 1]].T
    assert amap.command([-1.0, 1.0]) == {"propeller_speeds": [lo[0], hi[1]]}
    np.testing.assert_allclose(amap.normalise(amap.command([0.3, -0.7])), [0.3, -0.7])
    obs, _ = env.reset(seed=0)
    # the USV starts at (-6, -5) heading 30 deg; its point is the origin, heading east
    np.testing.assert_allclose(obs[0:2], [-6.0, -5.0], atol=0.3)  # 0.05 m navigation noise
    np.testing.assert_allclose(obs[15:17], [6.0, 5.0], atol=0.3)
    np.testing.assert_allclose(obs[21:23], [np.sin(-np.pi / 6), np.cos(-np.pi / 6)], atol=0.02)
    obs, reward, term, trunc, info = env.step([1.0, 1.0])
    ctrl = env.episode.runner.world.data.ctrl[[0, 1]]
    np.testing.assert_allclose(ctrl, hi)  # full ahead on both propellers
    assert reward == pytest.approx(-info["error"] - 0.01) and not term and not trunc
    env.close()


def test_an_episode_truncates_at_the_duration_and_a_collision_terminates():
    env = ScenarioEnv("usv_station_keeping", agent="usv1", duration=2.0)
    env.reset(seed=0)
    steps, done = 0, False
    while not done:
        _, _, term, trunc, info = env.step([0.0, 0.0])
        steps, done = steps + 1, term or trunc
    assert trunc and not term and steps == 20 and info["t"] == pytest.approx(2.0)  # 10 Hz
    # two USVs 3 m apart, the agent driven full ahead into the other: a collision ends it
    scenario = {"name": "ram", "duration": 30.0, "vehicles": {
        "a": {"model": "usv", "initial": {"pos": [0, 0, None]}, "radius": 1.1,
              "controller": {"type": "usv_los_pid", "rate": 10}},
        "b": {"model": "usv", "initial": {"pos": [5, 0, None]}, "radius": 1.1}}}
    env = ScenarioEnv(scenario, agent="a")
    env.reset(seed=0)
    for _ in range(300):
        _, reward, term, trunc, info = env.step([1.0, 1.0])
        if term or trunc:
            break
    assert term and info["min_gap"] < 0 and reward < -99


def test_a_reward_of_ones_own_and_a_recording_per_episode(tmp_path):
    seen = []

    def reward(agent, info, action):
        seen.append(info.t)
        return -abs(info.error[agent] - 1.0)

    env = ScenarioEnv("usv_station_keeping", agent="usv1", duration=1.0, reward_fn=reward,
                      record=tmp_path / "ep.rrd")
    for seed in (0, 1):
        env.reset(seed=seed)
        done = False
        while not done:
            _, r, term, trunc, info = env.step([0.1, 0.1])
            assert r == pytest.approx(-abs(info["error"] - 1.0))
            done = term or trunc
    env.close()
    assert len(seen) == 20
    files = sorted(p.name for p in tmp_path.glob("*.rrd"))
    assert files == ["ep-0000.rrd", "ep-0001.rrd"]
    assert all((tmp_path / f).stat().st_size > 1000 for f in files)


def test_rgb_array_frames_headless():
    # MuJoCo's offscreen renderer needs an EGL (or OSMesa) library: skipped where there is none
    code = ("import numpy as np; from swarm_sim.envs import ScenarioEnv\n"
            "e = ScenarioEnv('usv_station_keeping', agent='usv1', render_mode='rgb_array',\n"
            "                width=160, height=120)\n"
            "e.reset(seed=0); e.step(np.zeros(2)); f = e.render()\n"
            "print(f.shape, f.dtype, int(f.std() > 1))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                         env={**os.environ, "MUJOCO_GL": "egl"}, timeout=120)
    if out.returncode != 0:
        pytest.skip(f"no offscreen OpenGL here: {out.stderr.strip().splitlines()[-1][:200]}")
    assert out.stdout.split() == ["(120,", "160,", "3)", "uint8", "1"]


def test_registered_ids_make_their_scenarios():
    for env_id, (scenario, agent, _) in envs.ENV_IDS.items():
        env = gym.make(env_id).unwrapped
        assert env.episode.plan.scenario.name == scenario and env.agent == agent
        env.close()


@pytest.mark.slow
def test_the_example_learns_to_hold_station():
    example = load_script(ROOT / "examples" / "train_usv_station_keeping.py")
    history = example.train(iterations=4, population=10, elite=3, seconds=20.0)
    # the policy that does nothing drifts off with the current; four CEM iterations of ten
    # episodes bring the mean policy markedly closer (measured: -1036, -1176, -633, -722, -623)
    assert history[-1] > 0.8 * history[0] and max(history[1:]) > history[0] + 100
