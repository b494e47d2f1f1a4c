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
from swarm_sim.native import sensing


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


class NavigationGroup:
    """The navigation sensors of a group of vehicles measured together, in arrays, from rows of
    the world's kinematic table (:func:`swarm_sim.native.kinematics.states`): the same noise,
    biases and delay as each :class:`NavigationSensor`, bit for bit, each vehicle's noise drawn
    from its own sensor's generator (one call per vehicle and tick: its position, velocity,
    attitude and rate noise, those configured, in that order)."""

    def __init__(self, sensors: list[NavigationSensor]):
        self.bias = np.array([s.bias for s in sensors], float).reshape(-1, 3)
        self.heading_bias = np.array([s.heading_bias for s in sensors], float)
        self.scales = []  # per vehicle: the standard deviation of each drawn value, or None
        for s in sensors:
            c = s.cfg
            sigmas = [(c.position_noise, 0), (c.velocity_noise, 1), (s.att_noise, 2), (c.rate_noise, 3)]
            used = [(sd, k) for sd, k in sigmas if sd]
            # the standard deviation of each drawn value and where it goes in the (4 x 3) noise
            self.scales.append((np.repeat([sd for sd, _ in used], 3),
                                np.array([3 * k + c for _, k in used for c in range(3)]))
                               if used else None)
        self._noise = np.zeros((len(sensors), 12))
        self._rngs = [s.rng for s in sensors]
        self._noisy = [(i, s.rng, sc) for i, (s, sc) in enumerate(zip(sensors, self.scales))
                       if sc is not None]
        self.delay = np.array([s.delay for s in sensors], float)
        self._history: deque = deque()  # (t, measured fields) of the delayed sensors

    def measure(self, t: float, rows: np.ndarray, members=None) -> tuple[np.ndarray, ...]:
        """(position, velocity, rpy, vel_body, omega_body), each (N, 3), measured now from the
        table rows (N, 31) of the group's vehicles; ``members``: of these only (their indices,
        in order, and their rows), each member's sensor drawing as it would."""
        if members is None:
            noise, bias, heading_bias, noisy = self._noise, self.bias, self.heading_bias, self._noisy
        else:
            noise, bias, heading_bias = np.zeros((len(members), 12)), self.bias[members], \
                self.heading_bias[members]
            noisy = [(k, self._rngs[i], self.scales[i]) for k, i in enumerate(members)
                     if self.scales[i] is not None]
        n = len(rows)
        for i, rng, (sd, at) in noisy:  # rows without noise stay zero
            noise[i, at] = sd * rng.standard_normal(len(sd))  # == rng.normal(0, sd_k, 3) in turn
        out = tuple(np.empty((n, 3)) for _ in range(5))
        sensing.measure_rows(np.ascontiguousarray(rows), bias, heading_bias, noise.reshape(n, 4, 3),
                             *out)
        return out

    def observe(self, t: float, rows: np.ndarray) -> tuple[tuple[np.ndarray, ...], np.ndarray | None]:
        """The fields the group's controllers get now and when each row was measured (None:
        all now): each row delayed by its sensor's ``delay`` (the newest measurement taken at
        or before t - delay, else the oldest kept)."""
        now = self.measure(t, rows)
        if not self.delay.any():
            return now, None
        history = self._history
        history.append((t, now))
        oldest_wanted = t - self.delay.max() + 1e-9
        while len(history) > 1 and history[1][0] <= oldest_wanted:
            history.popleft()
        times = np.array([h[0] for h in history])
        # per row: the newest kept measurement at or before t - delay (index 0 if none)
        pick = np.maximum(np.searchsorted(times, t - self.delay + 1e-9, side="right") - 1, 0)
        out = tuple(np.empty_like(f) for f in now)
        for k, f in enumerate(out):
            for j, (_, fields) in enumerate(history):
                rows_j = pick == j
                if rows_j.any():
                    f[rows_j] = fields[k][rows_j]
        return out, times[pick]
