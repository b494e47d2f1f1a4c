"""Learning-environment speed: environment steps per second of the Gymnasium environment with
one USV agent (``usv_station_keeping``, 10 Hz) and of the PettingZoo parallel environment with
five agents (``seed000_uav_usv_line``: a drone at 250 Hz and four USVs at 10 Hz), random actions,
with and without rendering a 320 x 240 frame each step (MuJoCo's offscreen renderer; skipped
without EGL); and the cost of ``reset`` (the world rewound) against compiling it again.

    python benchmarks/bench_envs.py [--steps 2000]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402


def _steps_per_second(make, steps: int, render: bool) -> float:
    env = make(render)
    rng = np.random.default_rng(0)
    multi = hasattr(env, "possible_agents")
    env.reset(seed=0)
    n, t0 = 0, time.perf_counter()
    while n < steps:
        if multi:
            actions = {a: rng.uniform(-1, 1, env.action_space(a).shape) for a in env.agents}
            _, _, terms, truncs, _ = env.step(actions)
            done = not env.agents
        else:
            _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, env.action_space.shape))
            done = term or trunc
        if render:
            env.render()
        n += 1
        if done:
            env.reset(seed=n)
    rate = n / (time.perf_counter() - t0)
    env.close()
    return rate


def measure(steps: int) -> list[dict]:
    from swarm_sim.envs import ScenarioEnv, ScenarioParallelEnv

    def one(render):
        return ScenarioEnv("usv_station_keeping", agent="usv1",
                           render_mode="rgb_array" if render else None, width=320, height=240)

    def five(render):
        return ScenarioParallelEnv("seed000_uav_usv_line", render_mode="rgb_array" if render else None,
                                   width=320, height=240)

    rendering = _can_render()
    rows = []
    for label, make in (("Gymnasium, 1 USV agent (usv_station_keeping)", one),
                        ("PettingZoo parallel, 5 agents (seed000_uav_usv_line)", five)):
        row = {"env": label, "steps_per_s": _steps_per_second(make, steps, False)}
        row["rendered_steps_per_s"] = _steps_per_second(make, steps // 4, True) if rendering else None
        rows.append(row)
    env = one(False)
    t0 = time.perf_counter()
    for k in range(20):
        env.reset(seed=k)
    rewind = (time.perf_counter() - t0) / 20
    t0 = time.perf_counter()
    for k in range(5):
        env.episode.runner.reset(k)  # the world compiled again
    rebuild = (time.perf_counter() - t0) / 5
    env.close()
    rows.append({"env": "reset: rewind / compile again (usv_station_keeping)", "rewind_s": rewind,
                 "rebuild_s": rebuild})
    return rows


def _can_render() -> bool:
    """Whether this process can render (MuJoCo picks its OpenGL back end once, at import)."""
    code = ("import mujoco; m = mujoco.MjModel.from_xml_string('<mujoco/>'); "
            "mujoco.Renderer(m, 8, 8)")
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    return (env["MUJOCO_GL"] != "disable"
            and subprocess.run([sys.executable, "-c", code], capture_output=True, env=env).returncode == 0)


def measure_in_subprocess(steps: int) -> list[dict]:
    """:func:`measure` in a fresh process with MUJOCO_GL=egl (for callers that run headless
    with rendering disabled, as benchmarks/report.py does)."""
    out = subprocess.run([sys.executable, __file__, "--steps", str(steps), "--json"], capture_output=True,
                         text=True, env={**os.environ, "MUJOCO_GL": "egl"}, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def table_rows(rows: list[dict]) -> list[str]:
    out = []
    for r in rows:
        if "rewind_s" in r:
            out.append(f"| {r['env']} | {r['rewind_s'] * 1e3:.2f} ms / {r['rebuild_s'] * 1e3:.0f} ms | |")
        else:
            rendered = "no EGL" if r["rendered_steps_per_s"] is None else f"{r['rendered_steps_per_s']:.0f}"
            out.append(f"| {r['env']} | {r['steps_per_s']:.0f} | {rendered} |")
    return out


def main(argv=None) -> list[dict]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--json", action="store_true", help="print the rows as one JSON line")
    args = p.parse_args(argv)
    rows = measure(args.steps)
    if args.json:
        print(json.dumps(rows))
        return rows
    print("| environment | steps per second | with a frame each step |")
    print("|---|---:|---:|")
    print("\n".join(table_rows(rows)))
    return rows


if __name__ == "__main__":
    main()
