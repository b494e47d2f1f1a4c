"""What the benchmarks share: the floor model, per-step timing, callback control.

The floor of a world is MuJoCo's own cost for the same bodies and collision geoms: the world's
compiled XML without its actuators and keyframes, stepped by bare ``mj_step`` with no passive
callback. Everything the sandbox adds (the actuator filters, the fluid and rotor forces, the
added mass and its re-factorisation) is measured against it.
"""

from __future__ import annotations

import contextlib
import time

import mujoco
import numpy as np


def floor_model(world) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The world's bodies, joints and geoms without actuators, keyframes or our forces, in the
    world's current pose and velocities."""
    spec = world.spec.copy()
    for element in list(spec.actuators) + list(spec.keys):
        spec.delete(element)
    m = spec.compile()
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = world.data.qpos, world.data.qvel
    return m, d


@contextlib.contextmanager
def no_callback():
    """No passive callback for the block (the native one is restored after)."""
    previous = mujoco.get_mjcb_passive()
    mujoco.set_mjcb_passive(None)
    try:
        yield
    finally:
        mujoco.set_mjcb_passive(previous)


def per_step(step, steps: int, repeats: int = 3) -> float:
    """Best wall time (s) per step of ``step(k)`` advancing k steps, over several repeats."""
    step(min(10, steps))  # warm up
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        step(steps)
        best = min(best, time.perf_counter() - t0)
    return best / steps


def interleaved(steppers: dict, steps: int, repeats: int = 7) -> dict[str, float]:
    """Median wall time (s) per step of each ``step(k)`` in ``steppers``, measured in turns (all
    of them once per repeat), so a change in the machine's load hits every one alike. Ratios of
    the medians are what the benchmarks print."""
    for step in steppers.values():
        step(min(10, steps))  # warm up
    times = {name: [] for name in steppers}
    for _ in range(repeats):
        for name, step in steppers.items():
            t0 = time.perf_counter()
            step(steps)
            times[name].append((time.perf_counter() - t0) / steps)
    return {name: float(np.median(v)) for name, v in times.items()}


def wall(fn, *args, **kwargs) -> float:
    """Wall time (s) of one call."""
    t0 = time.perf_counter()
    fn(*args, **kwargs)
    return time.perf_counter() - t0
