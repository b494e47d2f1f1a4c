"""The environment the vehicles move in: water and air, currents and wind (world ENU, SI).

Every field is evaluated for all vehicles at once: ``velocity(positions (N, 3), t) -> (N, 3)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swarm_sim.physics.waves import WaveField


@dataclass
class Current:
    """Water current (m/s, world ENU), uniform or varying with depth.

    ``velocity`` is the current at the surface (and everywhere, when no profile is given). With
    ``depths`` (m, positive down, increasing) and ``velocities`` ((K, 3) m/s), the current is
    interpolated linearly in depth and held constant beyond the table.
    The current is irrotational and steady in the hydrodynamics (Fossen 2021, Sec. 10.3); the
    convective term of a depth-varying current is neglected.
    """

    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    depths: list[float] | None = None
    velocities: list[list[float]] | None = None

    def __post_init__(self):
        if (self.depths is None) != (self.velocities is None):
            raise ValueError("current: give both 'depths' and 'velocities', or neither")
        if self.depths is not None:
            d = np.asarray(self.depths, float)
            v = np.asarray(self.velocities, float)
            if d.ndim != 1 or v.shape != (d.size, 3) or np.any(np.diff(d) <= 0):
                raise ValueError("current: 'depths' must increase and 'velocities' be (len(depths), 3)")
            self._table = (d, v)
        else:
            self._table = None
        self._uniform = np.asarray(self.velocity, float)

    def velocity_at(self, positions: np.ndarray, t: float = 0.0) -> np.ndarray:
        """(N, 3) m/s; a uniform current comes back as (1, 3), which broadcasts."""
        if self._table is None:
            return self._uniform[None, :]
        d, v = self._table
        depth = -positions[:, 2]
        return np.stack([np.interp(depth, d, v[:, k]) for k in range(3)], axis=1)


@dataclass
class Wind:
    """Wind (m/s, world ENU), uniform in space: the mean ``velocity`` plus a sinusoidal gust
    ``gust_amplitude sin(2 pi t / gust_period)`` (m/s, s)."""

    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gust_amplitude: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gust_period: float = 10.0

    def __post_init__(self):
        if not self.gust_period > 0:
            raise ValueError("wind.gust_period: expected a positive period (s)")

    def velocity_at(self, positions: np.ndarray, t: float = 0.0) -> np.ndarray:
        """(1, 3) m/s, which broadcasts over vehicles."""
        base = np.asarray(self.velocity, float)[None, :]
        if not any(self.gust_amplitude):
            return base
        return base + np.asarray(self.gust_amplitude, float) * np.sin(2 * np.pi * t / self.gust_period)


@dataclass
class Environment:
    """Fluids and fields: densities (kg/m^3), gravity (m/s^2), current, wind and waves
    (:class:`swarm_sim.physics.waves.WaveField`). A world reads
    them when it is built (its native step keeps a copy)."""

    water_density: float = 1025.0
    air_density: float = 1.225
    gravity: float = 9.81
    current: Current = field(default_factory=Current)
    wind: Wind = field(default_factory=Wind)
    waves: WaveField | None = None  # a sea state (None: calm water)

    def __post_init__(self):
        for name in ("water_density", "air_density", "gravity"):
            if not getattr(self, name) > 0:
                raise ValueError(f"environment.{name}: expected a positive number")
