"""From detections to contacts, and from contacts to the hub.

:class:`Clusterer`: a sensor's detections accumulate in clusters (a detection joins the nearest
cluster whose centroid lies within ``radius`` m, or starts one); a cluster holding at least
``min_points`` detections from at least ``min_looks`` different looks (frames, pings) becomes a
contact at its centroid. Later detections within ``radius`` of a contact are absorbed by it
(no second contact of one object); clusters not fed for ``window`` s are forgotten, so scattered
false alarms rarely add up.

:class:`ContactBook`: the contacts a vehicle knows, its own and those heard from neighbours;
every broadcast carries them all (a lost message is made good by the next one), so contacts
travel hop by hop to the hub over the comms graph with its delays and losses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Contact:
    """Contact ``number`` of vehicle ``origin``'s ``sensor``, confirmed at time t (s), at
    ``position`` (m, ENU), in its ``domain`` (surface, seabed)."""

    origin: str
    number: int
    t: float
    position: tuple[float, float, float]
    domain: str
    sensor: str

    @property
    def key(self) -> tuple[str, int]:
        return self.origin, self.number


class Clusterer:
    def __init__(self, radius: float, min_points: int, min_looks: int, window: float):
        self.radius, self.min_points, self.min_looks, self.window = radius, min_points, min_looks, window
        self.clusters: list[dict] = []  # sum (3,), n, looks (set), last (s)
        self.confirmed: list[np.ndarray] = []

    def add(self, t: float, look: int, points: np.ndarray) -> list[np.ndarray]:
        """Feed one look's detections (k, 3); returns the centroids of the clusters confirmed."""
        self.clusters = [c for c in self.clusters if t - c["last"] <= self.window]
        new = []
        for p in np.asarray(points, float).reshape(-1, 3):
            if any(np.linalg.norm(p - q) <= self.radius for q in self.confirmed):
                continue
            best, dist = None, self.radius
            for c in self.clusters:
                d = float(np.linalg.norm(p - c["sum"] / c["n"]))
                if d <= dist:
                    best, dist = c, d
            if best is None:
                best = {"sum": np.zeros(3), "n": 0, "looks": set(), "last": t}
                self.clusters.append(best)
            best["sum"] += p
            best["n"] += 1
            best["looks"].add(look)
            best["last"] = t
            if best["n"] >= self.min_points and len(best["looks"]) >= self.min_looks:
                centroid = best["sum"] / best["n"]
                self.clusters = [c for c in self.clusters if c is not best]
                self.confirmed.append(centroid)
                new.append(centroid)
        return new


class ContactBook:
    def __init__(self, owner: str):
        self.owner = owner
        self.known: dict[tuple[str, int], tuple[Contact, float]] = {}  # key -> (contact, t learnt)
        self._own = 0

    def confirm(self, t: float, position, domain: str, sensor: str) -> Contact:
        """A contact of this vehicle's own, known from t (s)."""
        self._own += 1
        c = Contact(self.owner, self._own, float(t), tuple(float(x) for x in position), domain, sensor)
        self.known[c.key] = (c, float(t))
        return c

    def merge(self, inbox: dict, t: float) -> list[Contact]:
        """Learn the contacts the delivered messages carry; returns those new to this vehicle."""
        new = []
        for msg in inbox.values():
            for c in msg.payload.get("contacts", ()):
                if c.key not in self.known:
                    self.known[c.key] = (c, float(t))
                    new.append(c)
        return new

    def news_in(self, msg) -> bool:
        """Whether the message carries a contact this book does not know."""
        known = self.known
        return any(c.key not in known for c in msg.payload.get("contacts", ()))

    def payload(self) -> tuple[Contact, ...]:
        return tuple(c for c, _ in self.known.values())
