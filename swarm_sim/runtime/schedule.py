"""Periodic tasks on the physics clock: control ticks, sonar pings, samples.

Every task runs every ``every`` physics steps (a rate must be a whole number of steps, checked
when the run is built); between the steps at which any task is due, the world advances in one
``World.step(k)`` call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

_MAX_CYCLE = 100_000  # steps: longer cycles of task periods are not memoised


def whole_steps(rate_hz: float, dt: float) -> int | None:
    """The number of physics steps of dt (s) in one period of rate_hz, or None if not whole."""
    period = 1.0 / rate_hz
    steps = int(round(period / dt))
    if steps < 1 or abs(steps * dt - period) > 1e-6 * period:
        return None
    return steps


@dataclass(frozen=True)
class Task:
    """A periodic task: ``kind`` (control, sonar, sample), the vehicle it belongs to (or None),
    its period in physics steps."""

    kind: str
    vehicle: str | None
    every: int

    def due(self, step: int) -> bool:
        return step % self.every == 0


class Schedule:
    def __init__(self, tasks: list[Task]):
        self.tasks = list(tasks)
        self.periods = sorted({t.every for t in self.tasks})
        self._by_kind: dict[str, list[Task]] = {}
        for t in self.tasks:
            self._by_kind.setdefault(t.kind, []).append(t)
        # what is due and the gap to the next instant repeat with the periods' least common
        # multiple: kept per residue (unless that cycle is too long to be worth it)
        self._cycle = math.lcm(*self.periods) if self.periods else 1
        self._memo: dict[int, tuple[dict[str, list[Task]], int]] = {}
        self._without: dict[str, Schedule] = {}  # kind -> the schedule of the other kinds

    def _pattern(self, step: int) -> tuple[dict[str, list[Task]], int]:
        r = step % self._cycle
        hit = self._memo.get(r)
        if hit is None:
            due = {kind: [t for t in tasks if step % t.every == 0]
                   for kind, tasks in self._by_kind.items()}
            gap = min((step // p + 1) * p for p in self.periods) - step if self.periods else 1
            hit = (due, gap)
            if self._cycle <= _MAX_CYCLE:
                self._memo[r] = hit
        return hit

    def due(self, step: int, kind: str) -> list[Task]:
        """The tasks of this kind due at this step, in the order they were given."""
        return self._pattern(step)[0].get(kind, [])

    def next_step(self, step: int, total: int) -> int:
        """The next step after ``step`` at which a task is due, at most ``total``."""
        return min(total, step + self._pattern(step)[1])

    def without(self, kind: str) -> Schedule:
        """The schedule of the other kinds' tasks (made once per kind)."""
        if kind not in self._without:
            self._without[kind] = Schedule([t for t in self.tasks if t.kind != kind])
        return self._without[kind]

