"""One look of a mission sensor: what it covered and what it detected."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Look:
    """At time t (s), vehicle ``vehicle``'s ``sensor`` (camera, survey_sonar) looked at its
    ``domain`` (surface, seabed): ``footprint`` the polygon it saw (k, 2; a camera) or ``points``
    the places it ensonified (k, 2; a sonar's returns), m, ENU; ``detections`` (k, 3) where it
    reports something (its own navigation error included) and ``truth`` what each one really is
    (a target's name, or None: a false alarm); ``contacts`` the contacts it confirmed."""

    t: float
    vehicle: str
    sensor: str
    domain: str
    footprint: np.ndarray | None = None
    points: np.ndarray | None = None
    detections: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    truth: list = field(default_factory=list)
    contacts: list = field(default_factory=list)
