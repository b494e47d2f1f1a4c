"""Faults' conditions looked at inside MuJoCo's step: a comms blackout that starts where its
vehicle is (``when: {below_depth: ..., inside: ...}``) starts at the first of the Python path's
instants at or after its time where the condition holds, between two wake-ups of the runner.

The Python path looks at a condition at every instant (:meth:`swarm_sim.runtime.faults.Faults.update`):
a runner whose ticks run natively would have to wake at each of them until the condition held
(a drone's 250 Hz instants while it flies, in seed 004's silent wreck). Here MuJoCo's control
callback (:mod:`swarm_sim.native.control`) looks instead, before the step's ticks send, at each
step that is one of the plan's instants (its tasks' periods), from the vehicle's true position
in ``qpos`` (what the runner's world state reads): where it holds, the fault's links are cut in
compiled radio's table at once (its ticks' messages of that instant are not sent over them, as
on the Python path) and the onset's time and position are kept for the runner, which starts
the fault in Python at its next wake-up (its event at the onset's time, the same links cut).

Block layout (int64): :data:`COUNTS` counts, then the addresses of :data:`ARRAYS`: ``periods``
(P,) the plan's task periods in steps; ``adr`` (W,) each watched vehicle's ``qpos`` address;
``from_step`` (W,) the first step it is looked at (-1: not armed: started, or not yet armed);
``onset`` (W,) the step it held at (-1: not yet); ``floats`` (W, 6) [time, below_depth,
x_min, y_min, x_max, y_max] (NaN: no such key); ``out`` (W, 4) the onset's time and position;
``masks`` (W, K, n, n) the links each cuts; ``scalars`` [timestep s].
"""

from __future__ import annotations

import math

from numba import carray, njit

from swarm_sim.native import radio as R
from swarm_sim.native.step import _f64, _i64, _u8

W_COUNT, W_PERIODS, W_NQ, W_K, W_N, COUNTS = range(6)
ARRAYS = ("periods", "qpos", "adr", "from_step", "onset", "floats", "out", "masks", "scalars")
(PERIODS, QPOS, ADR, FROM_STEP, ONSET, FLOATS, OUT, MASKS, SCALARS) = range(COUNTS, COUNTS + len(ARRAYS))
F_AT, F_DEPTH, F_X0, F_Y0, F_X1, F_Y1, F_SIZE = range(7)
EPS = 1e-9  # s: the Python path's tolerance on a fault's time


@njit(cache=True)
def header(address):
    return carray(_i64(address), COUNTS + len(ARRAYS))


@njit(cache=True)
def holds(floats, x, y, z):
    """Whether a position (m) meets a condition's keys (every key given)."""
    if not math.isnan(floats[F_DEPTH]) and not z < -floats[F_DEPTH]:
        return False
    if not math.isnan(floats[F_X0]):
        if not (floats[F_X0] <= x <= floats[F_X1] and floats[F_Y0] <= y <= floats[F_Y1]):
            return False
    return True


@njit(cache=True)
def look(hw, t, hr):
    """At the step at time t (s): each armed condition looked at if the step is an instant of
    the plan; one that holds cuts its links in the radio block ``hr`` and keeps its onset."""
    nw, npd, K, n = hw[W_COUNT], hw[W_PERIODS], hw[W_K], hw[W_N]
    step = int(math.floor(t / carray(_f64(hw[SCALARS]), 1)[0] + 0.5))
    periods = carray(_i64(hw[PERIODS]), npd)
    instant = False
    for j in range(npd):
        if step % periods[j] == 0:
            instant = True
            break
    if not instant:
        return
    qpos, adr = carray(_f64(hw[QPOS]), hw[W_NQ]), carray(_i64(hw[ADR]), nw)
    from_step, onset = carray(_i64(hw[FROM_STEP]), nw), carray(_i64(hw[ONSET]), nw)
    floats, out = carray(_f64(hw[FLOATS]), (nw, F_SIZE)), carray(_f64(hw[OUT]), (nw, 4))
    masks = carray(_u8(hw[MASKS]), (nw, K, n, n))
    for w in range(nw):
        if from_step[w] < 0 or step < from_step[w] or onset[w] >= 0 or t < floats[w, F_AT] - EPS:
            continue
        a = adr[w]
        if not holds(floats[w], qpos[a], qpos[a + 1], qpos[a + 2]):
            continue
        onset[w] = step
        out[w, 0], out[w, 1], out[w, 2], out[w, 3] = t, qpos[a], qpos[a + 1], qpos[a + 2]
        cut = carray(_u8(hr[R.CUT]), (K, n, n))
        pool = carray(_i64(hr[R.POOL]), 5)
        total = 0
        for k in range(K):
            for s in range(n):
                for r in range(n):
                    if masks[w, k, s, r]:
                        cut[k, s, r] = 1
                    total += cut[k, s, r]
        pool[R.P_CUT] = total
