"""Scalar helpers for the laws' compiled row loops (numba): what ``swarm_sim.api.wrap`` and
``min(max(x, lo), hi)`` are in Python, bit for bit."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def wrap(a: float) -> float:
    """Angle wrapped to (-pi, pi] (rad), with Python's floored float modulo."""
    return math.pi - (math.pi - a) % (2 * math.pi)


@njit(cache=True)
def clamp(x: float, lo: float, hi: float) -> float:
    """x limited to [lo, hi]."""
    return min(max(x, lo), hi)
