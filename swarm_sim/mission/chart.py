"""The charted seabed: the height z(x, y) (m, ENU, negative below the water) of the flat seabed
raised by the scenario's terrain (seamounts), as a survey vessel's bathymetric chart gives it."""

from __future__ import annotations

import numpy as np

from swarm_sim.obstacles import Seamount


class Chart:
    def __init__(self, seabed_depth: float | None, obstacles=()):
        self.terrain = [o for o in obstacles if isinstance(o, Seamount)]
        depths = [seabed_depth] if seabed_depth else [o.cfg.base_depth for o in self.terrain]
        self.depth = max(depths) if depths else None  # m: the flat seabed (None: no seabed)

    def height(self, x, y) -> np.ndarray:
        """z of the seabed (m) at x, y (m, arrays of one shape)."""
        if self.depth is None:
            raise ValueError("this world has no seabed")
        x, y = np.asarray(x, float), np.asarray(y, float)
        z = np.full(np.broadcast(x, y).shape, -self.depth)
        for o in self.terrain:
            half = o.half_extent
            inside = (np.abs(x - o.cfg.center[0]) <= half) & (np.abs(y - o.cfg.center[1]) <= half)
            z = np.where(inside, np.maximum(z, o.height_at(x, y)), z)
        return z
