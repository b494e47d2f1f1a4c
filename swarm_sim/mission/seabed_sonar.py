"""A downward multibeam echosounder: one fan of ``beams`` beams across the track, spread evenly
over ``swath_deg`` about straight down, cast against the terrain and the seabed targets like the
forward-looking sonar (:class:`swarm_sim.sensors.sonar.Sonar`: the same ray casts, range noise and
dropouts). Every return ensonifies its place on the seabed (coverage); a return standing more
than ``min_height`` m above the charted seabed (:class:`swarm_sim.mission.chart.Chart`) is a
detection, as an object proud of the seabed stands out of the bathymetry in a survey's
residuals. The seabed itself gives such returns only through range noise (with 5 cm of noise,
a 0.4 m threshold is eight standard deviations): the rule separates targets from terrain as far
as the chart is right.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.mission.looks import Look
from swarm_sim.sensors.sonar import Sonar


def swath_directions(swath_deg: float, beams: int) -> np.ndarray:
    """Unit beam directions (n, 3) in the mount frame (x forward, y left, z up): a fan in the
    y-z plane from -swath/2 (to the right) to +swath/2 (to the left) about -z."""
    a = np.deg2rad(np.linspace(-swath_deg / 2, swath_deg / 2, beams))
    return np.column_stack([np.zeros_like(a), np.sin(a), -np.cos(a)])


class SurveySonar:
    domain = "seabed"

    def __init__(self, cfg, world, vehicle_id: str, rng: np.random.Generator, chart, targets: list):
        self.cfg, self.vehicle_id, self.chart = cfg, vehicle_id, chart
        self.sonar = Sonar(cfg, world, vehicle_id, rng, local=swath_directions(cfg.swath_deg, cfg.beams))
        self.targets = [t for t in targets if t.kind == "seabed"]

    def look(self, t: float, position, rotation, nav_error) -> Look:
        """One ping at time t (s) (the pose comes from MjData); nav_error (3,) m: the AUV's
        estimate less its true position."""
        ping = self.sonar.ping(t)
        hits = ping.hits
        look = Look(t, self.vehicle_id, "survey_sonar", self.domain, points=hits[:, :2])
        if len(hits):
            proud = hits[:, 2] - self.chart.height(hits[:, 0], hits[:, 1]) > self.cfg.min_height
            standing = hits[proud]
            if len(standing):
                look.detections = standing + np.asarray(nav_error, float)
                look.truth = [self._which(p) for p in standing]
        return look

    def _which(self, point) -> str | None:
        """The target whose sphere the return lies on (within 0.1 m), or None."""
        for tg in self.targets:
            if np.linalg.norm(point - tg.position) <= tg.radius + 0.1 + 3 * self.cfg.range_noise:
                return tg.name
        return None
