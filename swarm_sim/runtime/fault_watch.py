"""The runner's side of the faults' conditions looked at inside MuJoCo's step
(:mod:`swarm_sim.native.watch`): which faults qualify, their block, arming it before each block
of steps and starting, after it, the faults whose condition held in it.

A fault qualifies when it is a comms blackout over compiled radio whose condition is where its
vehicle is (``below_depth``, ``inside``; a distance to an obstacle stays with the runner, which
then wakes at every instant until it holds): its start changes only the links compiled radio
cuts, which the callback can do at the instant itself.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.native import watch as W
from swarm_sim.runtime.faults import links_of


def watchable(f) -> bool:
    """Whether MuJoCo's callback can look at fault ``f``'s condition and start it."""
    c = f.cfg
    return (c.type == "comms_blackout" and c.when is not None and c.when.near is None
            and c.vehicle is not None and f.onset is None)


class ConditionWatch:
    """The watched faults of a run (their block over ``world``'s ``qpos`` and the cuts of
    ``radio``, a :class:`~swarm_sim.comms.radio.CompiledRadio`), made anew for each world."""

    def __init__(self, faults, plan, world, radio):
        self.items = [f for f in faults.items if watchable(f)]
        n = len(self.items)
        self.periods = np.array(plan.schedule.periods, np.int64)
        self.adr = np.array([world._qpos_adr[world.vehicle(f.cfg.vehicle).index] for f in self.items],
                            np.int64)
        self.from_step = np.full(n, -1, np.int64)
        self.onset = np.full(n, -1, np.int64)
        self.floats = np.full((n, W.F_SIZE), np.nan)
        for w, f in enumerate(self.items):
            cond = f.cfg.when
            self.floats[w, W.F_AT] = f.cfg.at
            if cond.below_depth is not None:
                self.floats[w, W.F_DEPTH] = cond.below_depth
            if cond.inside is not None:
                (x0, y0), (x1, y1) = cond.inside
                self.floats[w, W.F_X0:W.F_Y1 + 1] = (x0, y0, x1, y1)
            f.watched = True
        self.out = np.zeros((n, 4))
        self.masks = np.ascontiguousarray(
            np.stack([radio.cuts(links_of(f.cfg)) for f in self.items]) if n
            else np.zeros((0,) + radio.cut.shape, np.uint8))
        self.scalars = np.array([world.timestep])
        arrays = {"periods": self.periods, "qpos": world.data.qpos, "adr": self.adr,
                  "from_step": self.from_step, "onset": self.onset, "floats": self.floats,
                  "out": self.out, "masks": self.masks, "scalars": self.scalars}
        self._arrays = [arrays[name] for name in W.ARRAYS]  # kept alive with the header
        self.header = np.zeros(W.COUNTS + len(W.ARRAYS), np.int64)
        self.header[:W.COUNTS] = (n, len(self.periods), world.model.nq, radio.cut.shape[0],
                                  radio.cut.shape[1])
        self.header[W.COUNTS:] = [a.ctypes.data for a in self._arrays]
        self.address = int(self.header.ctypes.data)

    def __bool__(self) -> bool:
        return bool(self.items)

    def arm(self, step: int) -> None:
        """Before stepping on from ``step`` (whose instant the runner has looked at itself):
        every fault not started yet is looked at from the next step on."""
        for w, f in enumerate(self.items):
            self.from_step[w] = step + 1 if f.onset is None else -1

    def started(self) -> list:
        """The faults whose condition held in the last steps: (time s, fault, position (3,))
        each, disarmed (the runner starts them)."""
        out = []
        for w in np.flatnonzero(self.onset >= 0).tolist():
            out.append((float(self.out[w, 0]), self.items[w], self.out[w, 1:4].copy()))
            self.onset[w], self.from_step[w] = -1, -1
        return out
