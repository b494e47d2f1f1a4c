"""The mission's targets: placed by the scenario or drawn from its seed, on the water (z = 0) or
resting on the charted seabed; spheres in the MuJoCo world (seabed ones in geom group 0, so the
sonars' rays meet them; surface ones visual only), none of them colliding."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TARGET_STREAM = 0x7A56  # the targets' own generator stream: drawing them leaves the others' as they were


@dataclass
class MissionTarget:
    name: str
    kind: str  # surface or seabed
    position: np.ndarray  # m, ENU: the sphere's centre
    radius: float  # m


def place_targets(cfg, chart, seed: int) -> list[MissionTarget]:
    """The placed targets, then the random ones (uniform in the area, rejection-sampled to keep
    ``min_separation`` m from every other target), from ``default_rng([seed, TARGET_STREAM])``."""
    out = [_target(t.name, t.kind, t.pos, t.radius, chart) for t in cfg.targets]
    r = cfg.random_targets
    if r is None:
        return out
    rng = np.random.default_rng([seed, TARGET_STREAM])
    (x0, y0), (x1, y1) = r.area or cfg.area
    for kind, count in (("surface", r.surface), ("seabed", r.seabed)):
        for k in range(count):
            for _ in range(1000):
                xy = rng.uniform([x0, y0], [x1, y1])
                if all(np.hypot(*(xy - o.position[:2])) >= r.min_separation for o in out):
                    break
            else:
                raise ValueError(f"cannot place {count} {kind} targets {r.min_separation:g} m apart "
                                 "in the area: give fewer or a smaller min_separation")
            out.append(_target(f"{kind}{k + 1}", kind, xy, r.radius, chart))
    return out


def _target(name, kind, xy, radius, chart) -> MissionTarget:
    z = 0.0 if kind == "surface" else float(chart.height(xy[0], xy[1])) + radius
    return MissionTarget(name, kind, np.array([xy[0], xy[1], z], float), float(radius))


class TargetScenery:
    """The targets' geoms, added to the world's MJCF (``add_to``) and moved for a new draw in a
    rewound world (``place``)."""

    COLORS = {"surface": [1.0, 0.45, 0.0, 1.0], "seabed": [0.95, 0.85, 0.1, 1.0]}

    def __init__(self, targets: list[MissionTarget]):
        self.targets = targets

    def add_to(self, root) -> None:
        for t in self.targets:
            root.worldbody.add("geom", name=f"target_{t.name}", type="sphere", size=[t.radius],
                               pos=t.position.tolist(), rgba=self.COLORS[t.kind], contype=0,
                               conaffinity=0, group=0 if t.kind == "seabed" else 2)

    def place(self, model) -> None:
        import mujoco

        for t in self.targets:
            gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"target_{t.name}")
            model.geom_pos[gid] = t.position
