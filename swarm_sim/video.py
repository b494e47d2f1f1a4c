"""A scenario rendered offscreen to a video (``swarm-sim render``): the controllers in the loop
as in ``swarm-sim run``, MuJoCo's renderer (headless with MUJOCO_GL=egl or osmesa) at a fixed
frame rate of simulated time, written with imageio's ffmpeg.

Cameras: ``chase`` follows the formation leader (or the first vehicle) from behind and above;
``top`` looks straight down on the course's centre; ``free`` a fixed oblique view of the course.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

# nothing here imports MuJoCo at module level: it reads MUJOCO_GL once, at its first import, and
# the command line imports this module (for its defaults) before it chooses a GL back end

CAMERAS = ("chase", "top", "free")
DEFAULT_WIDTH, DEFAULT_HEIGHT = 960, 540  # pixels (the command's and the function's defaults)


def camera(kind: str, plan, world):
    """An MjvCamera of this kind for the world."""
    import mujoco

    from swarm_sim.runtime.build import course_extent

    if kind not in CAMERAS:
        raise ValueError(f"camera: one of {', '.join(CAMERAS)}, got {kind!r}")
    cam = mujoco.MjvCamera()
    center, span = course_extent(plan, world)
    if kind == "chase":
        form = plan.formation
        follow = form.leader if form is not None and form.leader else plan.ids[0]
        cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        cam.trackbodyid = world.vehicles[follow].body_id
        cam.distance, cam.elevation, cam.azimuth = min(max(0.2 * span, 12.0), 60.0), -25.0, 200.0
    else:
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = center
        cam.distance = 1.1 * span if kind == "top" else 0.9 * span
        cam.elevation, cam.azimuth = (-89.9, 90.0) if kind == "top" else (-30.0, 225.0)
    return cam


class RenderingUnavailable(RuntimeError):
    """This machine cannot render offscreen (no OpenGL back end for MUJOCO_GL)."""


def gl_available():
    """MuJoCo with a working offscreen GL context (the module), or :class:`RenderingUnavailable`
    saying what to install."""
    try:
        import mujoco

        context = mujoco.GLContext(16, 16)
        context.make_current()
        context.free()
        return mujoco
    except Exception as exc:  # no GL back end: the machine's setup, not a bug
        raise RenderingUnavailable(
            f"offscreen rendering needs OpenGL through MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r} "
            f"({type(exc).__name__}: {exc}); install EGL (Debian: libegl1) or OSMesa (libosmesa6) "
            "and set MUJOCO_GL=egl or osmesa") from exc


def fit_framebuffer(model, width: int, height: int) -> None:
    """Grow the model's offscreen framebuffer (``visual/global`` offwidth, offheight; 640 x 480
    unless the MJCF says otherwise) to hold a frame of width x height pixels. Rendering only:
    the physics does not read it."""
    vis = model.vis.global_
    vis.offwidth, vis.offheight = max(vis.offwidth, int(width)), max(vis.offheight, int(height))


def render(scenario, out: str | Path, camera_kind: str = "chase", duration: float | None = None,
           fps: float = 25.0, width: int = DEFAULT_WIDTH, height: int = DEFAULT_HEIGHT,
           seed: int | None = None,
           progress=None) -> dict:
    """Run the scenario and write a video of it; returns {"frames", "path", "mean", "std"} (the
    frames' pixel statistics, to tell a blank video)."""
    import imageio.v2 as imageio

    mujoco = gl_available()
    from swarm_sim.runtime import prepare
    from swarm_sim.runtime.loop import Runner

    plan = prepare(scenario, seed=seed, duration=duration)
    runner = Runner(plan, frame_rate=fps)  # an instant at least every frame
    runner.reset()
    world = runner.world
    cam = camera(camera_kind, plan, world)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fit_framebuffer(world.model, width, height)
    renderer = mujoco.Renderer(world.model, height, width)
    stats = []
    next_frame, n = 0.0, 0
    try:
        with imageio.get_writer(out, fps=fps, codec="libx264", quality=7, macro_block_size=2) as writer:
            while not runner.done:
                if runner.time >= next_frame - 1e-9:
                    renderer.update_scene(world.data, camera=cam)
                    frame = renderer.render()
                    writer.append_data(frame)
                    stats.append((float(frame.mean()), float(frame.std())))
                    n += 1
                    next_frame = n / fps
                    if progress is not None:
                        progress(runner.time)
                runner.step()
    finally:
        renderer.close()
        world.close()
    s = np.array(stats)
    return {"frames": n, "path": out, "mean": s[:, 0], "std": s[:, 1]}
