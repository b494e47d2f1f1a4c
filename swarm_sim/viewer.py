"""A scenario live in MuJoCo's viewer (``swarm-sim view``): the controllers in the loop, at real
time or a multiple of it; space pauses and resumes, the right arrow steps one instant while
paused. The viewer is ``mujoco.viewer.launch_passive`` (it needs a display)."""

from __future__ import annotations

import threading
import time


class Pacer:
    """Runs a Runner against the wall clock at ``speed`` times real time, one instant at a time,
    showing each on a viewer with ``is_running()``, ``sync()`` and ``lock()`` (mujoco's passive
    viewer, or a stand-in)."""

    SPACE, RIGHT = 32, 262  # GLFW key codes

    def __init__(self, runner, speed: float = 1.0):
        if not speed > 0:
            raise ValueError(f"speed must be positive, got {speed}")
        self.runner, self.speed = runner, float(speed)
        self.paused, self._step_once = False, False

    def key(self, keycode: int) -> None:
        if keycode == self.SPACE:
            self.paused = not self.paused
        elif keycode == self.RIGHT and self.paused:
            self._step_once = True

    def run(self, viewer, clock=time.perf_counter, sleep=time.sleep) -> int:
        """Step until the run is done or the viewer closes; returns the instants stepped."""
        r = self.runner
        steps, wall0, sim0 = 0, clock(), r.time
        while viewer.is_running() and not r.done:
            if self.paused and not self._step_once:
                sleep(0.01)
                wall0, sim0 = clock(), r.time  # resume from here without catching up
                continue
            self._step_once = False
            with viewer.lock():
                r.step()
            steps += 1
            viewer.sync()
            ahead = (r.time - sim0) / self.speed - (clock() - wall0)
            if ahead > 0:
                sleep(ahead)
        return steps


REFRESH_HZ = 60.0  # the viewer is shown the world at least this often (simulated time)


def view(scenario, speed: float = 1.0, duration: float | None = None, seed: int | None = None) -> int:
    import mujoco.viewer

    from swarm_sim.runtime import prepare
    from swarm_sim.runtime.loop import Runner

    runner = Runner(prepare(scenario, seed=seed, duration=duration), frame_rate=REFRESH_HZ)
    runner.reset()
    pacer = Pacer(runner, speed)
    before = set(threading.enumerate())
    with mujoco.viewer.launch_passive(runner.world.model, runner.world.data,
                                      key_callback=pacer.key) as viewer:
        steps = pacer.run(viewer)
    # the viewer's window is destroyed by its own thread after close(): a process that exits
    # before that thread has finished crashes in GLFW (seen: SIGSEGV on MuJoCo 4.0.1 under Xvfb)
    for thread in set(threading.enumerate()) - before:
        thread.join(timeout=10.0)
    return steps
