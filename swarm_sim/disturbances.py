"""External disturbance wrenches for all vehicles at once, evaluated inside the physics step.

constant: F; sinusoidal: F sin(2 pi t / period + phase); random: piecewise constant over
``interval`` s, each interval's sample drawn from a generator seeded by (scenario seed, index of
the disturbance, index of the interval), so any evaluation order (RK4 sub-steps included) gives
the same forces. Uniform in [-F, F] per component (numpy's ``default_rng([seed, k, interval])``
stream, compiled: :mod:`swarm_sim.compiled_random`), or normal with standard deviation F.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.compiled_random import uniform_into, uniform_keys_into, words


class Disturbances:
    def __init__(self, configs, ids: list[str], seed: int):
        self.n = len(ids)
        self.items = []
        for k, c in enumerate(configs):
            mask = np.array([c.vehicles == "all" or vid in c.vehicles for vid in ids], float)
            self.items.append((k, c, mask[:, None], np.array([*c.force, *c.torque], float)))
        self.seed = seed
        self._cache: dict = {}

    def __bool__(self) -> bool:
        return bool(self.items)

    def _random(self, k, c, idx):
        key = (k, idx)
        if key not in self._cache:
            shape = (self.n, 6)
            if c.distribution == "uniform":  # numpy's default_rng([seed, k, idx]).uniform, compiled
                draw = np.empty(shape)
                uniform_into(words((self.seed, k, idx)), -1.0, 1.0, draw)
            else:
                draw = np.random.default_rng([self.seed, k, idx]).normal(0, 1, shape)
            if len(self._cache) > 4096:
                self._cache.clear()
            self._cache[key] = draw
        return self._cache[key]

    def draws_into(self, k: int, first: int, out: np.ndarray) -> None:
        """The unit draws (before the amplitude) of disturbance ``k``'s intervals ``first``,
        ``first + 1``, ... into out (count, N, 6), the same numbers as :meth:`_random` gives
        one interval at a time."""
        c = self.items[k][1]
        if c.distribution == "uniform":
            uniform_keys_into(words((self.seed, k)), first, -1.0, 1.0, out)
        else:
            for j in range(len(out)):
                out[j] = self._random(k, c, first + j)

    def rows(self, times) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`__call__` at several times (s) at once, the same operations element by
        element: body wrenches (T, N, 6), world forces (T, N, 3)."""
        times = np.asarray(times, float)
        body, world = np.zeros((len(times), self.n, 6)), np.zeros((len(times), self.n, 3))
        for k, c, mask, amp in self.items:
            on = ~((times < c.start) | ((times > c.end) if c.end is not None else False))
            if not on.any():
                continue
            if c.type == "constant":
                w = np.broadcast_to(amp, (len(times), 1, 6))
            elif c.type == "sinusoidal":
                phase = np.sin(2 * np.pi * times / c.period + np.deg2rad(c.phase_deg))
                w = (amp[None, :] * phase[:, None])[:, None, :]
            else:
                w = np.stack([amp * self._random(k, c, int((t - c.start) // c.interval)) if live
                              else np.zeros((self.n, 6)) for t, live in zip(times.tolist(), on)])
            w = np.where(on[:, None, None], w * mask, 0.0)
            if c.frame == "world":
                world += w[:, :, :3]
                body[:, :, 3:] += w[:, :, 3:]
            else:
                body += w
        return body, world

    def __call__(self, t: float):
        """(body wrench (N, 6) in N and N m, world force (N, 3) in N) at time t."""
        body = np.zeros((self.n, 6))
        world = np.zeros((self.n, 3))
        for k, c, mask, amp in self.items:
            if t < c.start or (c.end is not None and t > c.end):
                continue
            if c.type == "constant":
                w = np.broadcast_to(amp, (self.n, 6))
            elif c.type == "sinusoidal":
                w = np.broadcast_to(amp * np.sin(2 * np.pi * t / c.period + np.deg2rad(c.phase_deg)),
                                    (self.n, 6))
            else:
                w = amp * self._random(k, c, int((t - c.start) // c.interval))
            w = w * mask
            if c.frame == "world":
                world += w[:, :3]
                body[:, 3:] += w[:, 3:]
            else:
                body += w
        return body, world
