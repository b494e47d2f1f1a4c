"""Frames of a world from MuJoCo's offscreen renderer (headless with MUJOCO_GL=egl), a camera
following one vehicle."""

from __future__ import annotations

import numpy as np


class Frames:
    def __init__(self, world, follow: str, width: int = 640, height: int = 480,
                 distance: float | None = None):
        import mujoco

        self.world = world
        self.renderer = mujoco.Renderer(world.model, height, width)
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        self.camera.trackbodyid = world.vehicles[follow].body_id
        self.camera.distance = distance or 12.0  # m
        self.camera.elevation = -25.0
        self.camera.azimuth = 135.0

    def render(self) -> np.ndarray:
        """An RGB frame (height, width, 3), uint8."""
        self.renderer.update_scene(self.world.data, camera=self.camera)
        return self.renderer.render()

    def close(self) -> None:
        self.renderer.close()


class FramesOf:
    """An environment's frames, made on first use: ``frame()`` (None unless rgb_array)."""

    def __init__(self, episode, follow: str, render_mode: str | None, size: tuple[int, int]):
        self.episode, self.follow, self.render_mode, self.size = episode, follow, render_mode, size
        self._frames = None

    def frame(self):
        if self.render_mode != "rgb_array":
            return None
        if self._frames is None:
            self._frames = Frames(self.episode.runner.world, self.follow, *self.size)
        return self._frames.render()

    def close(self) -> None:
        if self._frames is not None:
            self._frames.close()
            self._frames = None
