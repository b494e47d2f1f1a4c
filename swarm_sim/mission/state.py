"""The mission of one episode: the targets, a coverage grid per sensor, the looks' tallies, and
what the hub has learnt. The runner feeds it each look and, after each hub tick, the hub's
contact book; it turns both into events, series (sampled with the run) and the summary.

A contact is *of* a target when it lies within ``association_radius`` m of a target of its
domain (the nearest), else it is a false contact; a target is *found* when the hub learns of a
contact of it. Ground truth is used only here, to score, never by the vehicles.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.mission.coverage import CoverageGrid

DOMAINS = ("surface", "seabed")


class Mission:
    def __init__(self, cfg, targets: list, sensors: list[tuple[str, str, str]]):
        """sensors: (vehicle id, sensor kind, domain) of every mission sensor."""
        self.cfg, self.targets, self.hub = cfg, targets, cfg.hub
        self.grids = {(vid, kind): CoverageGrid(cfg.area, cfg.cell) for vid, kind, _ in sensors}
        self.domain_of = {(vid, kind): dom for vid, kind, dom in sensors}
        self.tally = {key: {"looks": 0, "detections": 0, "false_detections": 0, "contacts": 0,
                            "false_contacts": 0} for key in self.grids}
        self.found: dict[str, dict | None] = {t.name: None for t in targets}
        self.detected: dict[str, float] = {}  # target -> first contact of it confirmed (s)
        self.confirmed: list = []  # (contact, its target's name or None) as the sensors confirm them
        self.at_hub: dict = {}  # contact key -> what the hub made of it

    # -- scoring --------------------------------------------------------------------------------
    def associate(self, contact) -> tuple[str | None, float]:
        """The nearest target of the contact's domain within the association radius (its name,
        distance m), or (None, distance to the nearest)."""
        best, dist = None, np.inf
        p = np.asarray(contact.position)
        for t in self.targets:
            if t.kind == contact.domain:
                d = float(np.linalg.norm((p - t.position)[:2]))
                if d < dist:
                    best, dist = t.name, d
        return (best, dist) if dist <= self.cfg.association_radius else (None, dist)

    def look(self, look) -> list[tuple[str, np.ndarray, str]]:
        """Account for one look; returns its events (text, position, level)."""
        key = (look.vehicle, look.sensor)
        grid, tally = self.grids[key], self.tally[key]
        if look.footprint is not None:
            grid.mark_polygon(look.t, look.footprint)
        if look.points is not None:
            grid.mark_points(look.t, look.points)
        tally["looks"] += 1
        tally["detections"] += len(look.truth)
        tally["false_detections"] += sum(1 for x in look.truth if x is None)
        events = []
        for c in look.contacts:
            name, d = self.associate(c)
            self.confirmed.append((c, name))
            tally["contacts"] += 1
            if name is None:
                tally["false_contacts"] += 1
                what, level = f"no target within {self.cfg.association_radius:g} m: a false contact", "WARN"
            else:
                self.detected.setdefault(name, c.t)
                what, level = f"{name}, {d:.1f} m off", "INFO"
            events.append((f"{c.origin} {c.sensor} contact {c.number} at ({c.position[0]:.1f}, "
                           f"{c.position[1]:.1f}, {c.position[2]:.1f}) m at t = {c.t:.1f} s ({what})",
                           np.asarray(c.position), level))
        return events

    def learn(self, t: float, book) -> list[tuple[str, np.ndarray, str]]:
        """What the hub's contact book holds that it did not at its last tick; returns events."""
        events = []
        for key, (c, t_known) in book.known.items():
            if key in self.at_hub:
                continue
            name, d = self.associate(c)
            self.at_hub[key] = {"origin": c.origin, "number": c.number, "sensor": c.sensor,
                                "domain": c.domain, "position": list(c.position), "confirmed": c.t,
                                "at_hub": t_known, "target": name, "error": d}
            if name is not None and self.found[name] is None:
                self.found[name] = {"time": t_known, "by": c.origin, "sensor": c.sensor,
                                    "confirmed": c.t, "latency": t_known - c.t, "error": d}
                n = sum(f is not None for f in self.found.values())
                events.append((f"{self.hub} learns of {c.origin}'s contact {c.number}: {name} found "
                               f"({d:.1f} m off, {t_known - c.t:.1f} s after it was confirmed) at "
                               f"t = {t_known:.1f} s; {n} of {len(self.found)} found",
                               np.asarray(c.position), "INFO"))
        return events

    # -- outputs --------------------------------------------------------------------------------
    def coverage(self, domain: str) -> float:
        grids = [g for k, g in self.grids.items() if self.domain_of[k] == domain]
        if not grids:
            return np.nan
        return float(np.isfinite(CoverageGrid.union(grids)).mean())

    def series(self) -> dict[str, float]:
        """The values sampled into the time series (keys below ``mission/``)."""
        n = sum(f is not None for f in self.found.values())
        out = {"targets_found": float(n), "targets_found_fraction": n / max(len(self.found), 1),
               "contacts_at_hub": float(len(self.at_hub)),
               "false_contacts": float(sum(v["target"] is None for v in self.at_hub.values()))}
        for dom in DOMAINS:
            out[f"coverage_{dom}"] = self.coverage(dom)
        for (vid, kind), g in self.grids.items():
            out[f"coverage/{vid}/{kind}"] = g.fraction()
        return out

    def maps(self) -> dict[str, np.ndarray]:
        """Per domain the time each cell was first seen (s, NaN never), rows along y."""
        out = {}
        for dom in DOMAINS:
            grids = [g for k, g in self.grids.items() if self.domain_of[k] == dom]
            if grids:
                out[dom] = CoverageGrid.union(grids)
        return out

    def summary(self) -> dict:
        found = [f["time"] for f in self.found.values() if f is not None]
        all_found = max(found) if found and len(found) == len(self.found) else None
        return {
            "hub": self.hub, "area": [list(c) for c in self.cfg.area], "cell": self.cfg.cell,
            "n_targets": len(self.targets), "targets_found": len(found),
            "time_all_found": all_found,  # s: the last target's finding (None: not all found)
            "targets": [{"name": t.name, "kind": t.kind, "position": t.position.tolist(),
                         "detected": self.detected.get(t.name), "found": self.found[t.name]}
                        for t in self.targets],
            "contacts_at_hub": len(self.at_hub),
            "false_contacts_at_hub": sum(v["target"] is None for v in self.at_hub.values()),
            "contacts": list(self.at_hub.values()),
            "coverage": {dom: self.coverage(dom) for dom in DOMAINS},
            "sensors": {f"{vid}/{kind}": {**self.tally[(vid, kind)], "coverage": g.fraction()}
                        for (vid, kind), g in self.grids.items()},
        }
