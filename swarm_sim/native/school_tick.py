"""One control tick of a group of torpedo AUVs flown by seed 002's law (``remus_virtual_school``:
each AUV follows its own virtual leader, relayed by a hub, with the obstacle potential over the
occupied cells of its own sonar-built map), in compiled code, called by MuJoCo's control
callback (:mod:`swarm_sim.native.control`) or by the runner at its own instants.

As the Python path's instant does it
(:class:`swarm_sim.controllers.virtual_school.VirtualSchoolBatch`), with its compiled functions
in its order:

- *observe*: the navigation measurement (:mod:`swarm_sim.native.tick_common`);
- *act*: each member's target, its virtual leader from the hub's newest message in compiled
  radio's tables (:mod:`swarm_sim.native.radio`), the relayed reference carried over the
  message's age dt to second order, p + v dt + a dt^2 / 2 and v + a dt
  (:class:`swarm_sim.runtime.targets.RelayedPath`); the occupied cells of its map within its
  query radius of its true position (the table the runner writes after each ping, in the map's
  order, as :meth:`swarm_sim.occupancy.OccupancyGrid.occupied_near` selects them); the law's
  row loop (:func:`swarm_sim.controllers.school_kernels.school_rows`), then the thrust with the fin
  angles onto propeller, stern planes and rudder
  (:func:`swarm_sim.native.allocation.torpedo_thrust_rows`) into ``ctrl``.
"""

from __future__ import annotations

import functools
import math

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import school_kernels as SK
from swarm_sim.native import allocation, kinematics
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _f64, _i64, _u8

C_CELLS = T.C_LAW  # the cells each member's table holds at most
N_GAINS, N_MODEL, N_SIG = len(SK.GAINS), len(SK.MODEL), len(SK.SIGNALS)
N_DIFF = len(SK.DIFFERENTIATED)
OWN = ("kt_pos", "kt_neg", "lo", "hi", "ctrl_index", "command", "setpoints", "out_achieved",
       "gains", "model", "W_ul", "W_q", "W_r", "W0_ul", "W0_q", "W0_r", "prev", "rate", "fins",
       "hub", "relay_at", "go", "target_p", "target_v", "cells", "cell_count", "query_r2", "near",
       "law_out", "law_signals")
ORDER = T.order(OWN)
(KT_POS, KT_NEG, LO, HI, CTRL_INDEX, COMMAND, SETPOINTS, OUT_ACHIEVED, GAINS, MODEL, W_UL, W_Q,
 W_R, W0_UL, W0_Q, W0_R, PREV, RATE, FINS, HUB, RELAY_AT, GO, TARGET_P, TARGET_V, CELLS,
 CELL_COUNT, QUERY_R2, NEAR, LAW_OUT, LAW_SIGNALS) = range(T.LAW, T.LAW + len(OWN))


@njit(cache=True)
def _relayed_targets(h, t):
    """Each member's virtual leader at t (s) from its hub's newest message (``go`` 0 where
    none was heard), dead-reckoned over the message's age to second order."""
    n = h[T.C_N]
    hr = R.header(h[T.C_RADIO])
    m, nf = hr[R.R_N], hr[R.R_F]
    sent_at, table = carray(_f64(hr[R.SENT_AT]), (m, m)), carray(_f64(hr[R.FIELDS]), (m, m, nf))
    seen = carray(_u8(hr[R.HEARD]), (m, m))
    me, hub, at = carray(_i64(h[T.SENDERS]), n), carray(_i64(h[HUB]), n), carray(_i64(h[RELAY_AT]), n)
    go, tp, tv = carray(_u8(h[GO]), n), T.rows(h, TARGET_P, 3), T.rows(h, TARGET_V, 3)
    for i in range(n):
        go[i] = 0
        r, s = me[i], hub[i]
        if s < 0 or seen[r, s] == 0 or at[i] < 0:
            continue
        ref = table[r, s, R.NAV + R.RELAYED * at[i]:R.NAV + R.RELAYED * (at[i] + 1)]
        if ref[0] != ref[0]:  # the hub's message carried no references
            continue
        go[i] = 1
        dt = t - sent_at[r, s]
        for c in range(3):
            p, v, a = ref[c], ref[3 + c], ref[7 + c]
            tp[i, c] = p + v * dt + 0.5 * a * dt * dt
            tv[i, c] = v + a * dt


@njit(cache=True)
def _cells_near(h):
    """Each member's occupied cells within its query radius of its true position, in its
    map's order ((n, C, 3), NaN rows past its own), and their count (the signals' last
    column)."""
    n, cap = h[T.C_N], h[C_CELLS]
    table = carray(_f64(h[T.TABLE]), (n, kinematics.WIDTH))
    cells, count = carray(_f64(h[CELLS]), (n, cap, 3)), carray(_i64(h[CELL_COUNT]), n)
    r2, near = carray(_f64(h[QUERY_R2]), n), carray(_f64(h[NEAR]), (n, cap, 3))
    for i in range(n):
        px, py, pz = (table[i, kinematics.POS], table[i, kinematics.POS + 1],
                      table[i, kinematics.POS + 2])
        kept = 0
        for k in range(count[i]):
            dx, dy, dz = cells[i, k, 0] - px, cells[i, k, 1] - py, cells[i, k, 2] - pz
            if (dx * dx + dy * dy) + dz * dz < r2[i]:
                near[i, kept, 0], near[i, kept, 1], near[i, kept, 2] = (
                    cells[i, k, 0], cells[i, k, 1], cells[i, k, 2])
                kept += 1
        for k in range(kept, cap):
            near[i, k, 0] = near[i, k, 1] = near[i, k, 2] = math.nan
        carray(_f64(h[LAW_SIGNALS]), (n, N_SIG + 1))[i, N_SIG] = kept  # occupied_cells_near


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    n, cap = h[T.C_N], h[T.C_CAP]
    k = T.phase_row(h, t, phase)
    if k < 0:
        return
    _relayed_targets(h, t)
    _cells_near(h)
    out, signals = T.rows(h, LAW_OUT, 3), carray(_f64(h[LAW_SIGNALS]), (n, N_SIG + 1))
    SK.school_rows(carray(_f64(h[T.SCALARS]), 2)[0], T.rows(h, GAINS, N_GAINS),
                   carray(_f64(h[MODEL]), N_MODEL), T.rows(h, W_UL, SK.N_UL),
                   T.rows(h, W_Q, SK.N_Q), T.rows(h, W_R, SK.N_R), T.rows(h, W0_UL, SK.N_UL),
                   T.rows(h, W0_Q, SK.N_Q), T.rows(h, W0_R, SK.N_R), T.rows(h, PREV, N_DIFF),
                   T.rows(h, RATE, N_DIFF), T.rows(h, FINS, 2), T.ring(h, T.OUT_POS, 3)[k],
                   T.ring(h, T.OUT_VEL, 3)[k], T.rows(h, T.RPY, 3), T.rows(h, T.VEL_BODY, 3),
                   T.rows(h, T.OMEGA, 3), carray(_u8(h[GO]), n), T.rows(h, TARGET_P, 3),
                   T.rows(h, TARGET_V, 3), carray(_f64(h[NEAR]), (n, h[C_CELLS], 3)), out,
                   signals[:, :N_SIG])
    ring_signals = T.ring(h, T.OUT_SIGNALS, N_SIG + 1)[k]
    command = T.ring(h, COMMAND, 3)[k]  # force_x, stern, rudder
    for i in range(n):
        for j in range(N_SIG + 1):
            ring_signals[i, j] = signals[i, j]
        command[i, 0], command[i, 1], command[i, 2] = out[i, 0], out[i, 1], out[i, 2]
    setpoints = T.rows(h, SETPOINTS, 3)
    allocation.torpedo_thrust_rows(out[:, 0], out[:, 1], out[:, 2], carray(_f64(h[KT_POS]), n),
                                   carray(_f64(h[KT_NEG]), n), T.rows(h, LO, 3), T.rows(h, HI, 3),
                                   setpoints, carray(_f64(h[OUT_ACHIEVED]), (cap, n))[k])
    ctrl = carray(_f64(h[T.CTRL]), h[T.C_NU])
    index = carray(_i64(h[CTRL_INDEX]), (n, 3))
    for i in range(n):
        for j in range(3):
            ctrl[index[i, j]] = setpoints[i, j]
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def school_tick(block, t, phase):
            _tick(block, t, phase)

    return school_tick, school_tick.address
