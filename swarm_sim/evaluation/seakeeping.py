"""Seakeeping measurements: a floating vessel's heave response in regular waves."""

from __future__ import annotations

import numpy as np

from swarm_sim.physics.environment import Environment
from swarm_sim.physics.waves import WaveField
from swarm_sim.vehicles.base import VehicleSpec
from swarm_sim.world import World


def heave_response(period: float, heading_deg: float, model: str = "usv", height: float = 0.02,
                   cycles: int = 20) -> tuple[float, float]:
    """The heave RAO |z| / |eta| of a freely floating ``model`` at the origin in a regular wave of
    ``height`` m and ``period`` s travelling to ``heading_deg``, and the phase of z against the
    elevation at the origin (deg): least-squares fits of both over the second half of
    max(cycles periods, 10 s), sampled 20 times a period."""
    field = WaveField.from_spectrum("regular", height, period, np.deg2rad(heading_deg))
    world = World([VehicleSpec("b", model, pos=(0, 0, None))], Environment(waves=field))
    n = max(int(round(period / world.timestep / 20)), 1)
    t, z = [], []
    end = max(cycles * period, 10.0)
    while world.time < end:
        world.step(n)
        t.append(world.time)
        z.append(world.state("b").position[2])
    t, z = np.array(t), np.array(z)
    keep = t > end / 2
    w = 2 * np.pi / period
    A = np.c_[np.cos(w * t[keep]), np.sin(w * t[keep]), np.ones(keep.sum())]
    cz = np.linalg.lstsq(A, z[keep], rcond=None)[0]
    eta = np.array([field.elevation(0.0, 0.0, ti) for ti in t[keep]])
    ce = np.linalg.lstsq(A, eta, rcond=None)[0]
    ratio = (cz[0] - 1j * cz[1]) / (ce[0] - 1j * ce[1])
    return float(abs(ratio)), float(np.degrees(np.angle(ratio)))
