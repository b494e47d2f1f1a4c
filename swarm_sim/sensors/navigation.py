"""A navigation sensor: true state plus Gaussian noise, constant biases and a delay.

Position (m), velocity (m/s), attitude (deg in the config, rad here) and body rates (rad/s) each
get independent zero-mean Gaussian noise of the configured standard deviation, drawn from the
run's random generator; position and heading get constant biases. With ``delay`` > 0 the
observation returned at time t is the newest one measured at or before t - delay (measurements
are taken at the vehicle's control ticks, so the delay resolves to that period); until the
first such measurement exists, the oldest one is returned.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from swarm_sim.api import Observation, wrap


class NavigationSensor:
    def __init__(self, config, rng: np.random.Generator):
        self.cfg = config
        self.rng = rng
        self.bias = np.asarray(config.position_bias, float)
        self.heading_bias = np.deg2rad(config.heading_bias_deg)
        self.att_noise = np.deg2rad(config.attitude_noise_deg)
        self.delay = config.delay
        self._history: deque = deque()

    def observe(self, state) -> Observation:
        """The observation the controller gets now (delayed by ``delay`` s)."""
        obs = self.measure(state)
        if self.delay <= 0:
            return obs
        self._history.append(obs)
        t_wanted = obs.t - self.delay + 1e-9
        while len(self._history) > 1 and self._history[1].t <= t_wanted:
            self._history.popleft()
        return self._history[0]

    def measure(self, state) -> Observation:
        """One noisy, biased measurement of the true state, taken now."""
        c, rng = self.cfg, self.rng
        pos = state.position + self.bias
        vel = state.vel_world.copy()
        rpy = state.rpy.copy()
        rpy[2] += self.heading_bias
        w = state.omega_body.copy()
        if c.position_noise:
            pos = pos + rng.normal(0.0, c.position_noise, 3)
        if c.velocity_noise:
            vel = vel + rng.normal(0.0, c.velocity_noise, 3)
        if self.att_noise:
            rpy = rpy + rng.normal(0.0, self.att_noise, 3)
        if c.rate_noise:
            w = w + rng.normal(0.0, c.rate_noise, 3)
        rpy[2] = wrap(rpy[2])
        vel_body = state.rotation.T @ vel  # the vehicle's own frame: rotation from its AHRS
        return Observation(t=state.time, position=pos, velocity=vel, rpy=rpy, vel_body=vel_body,
                           omega_body=w)
