"""One control tick of a group of surface vessels flown by seed 000's adaptive fixed-time
backstepping (``adaptive_fixed_time``), in compiled code, called by MuJoCo's control callback
(:mod:`swarm_sim.native.control`) or by the runner at its own instants.

As the Python path's instant does it
(:class:`swarm_sim.controllers.adaptive_fixed_time.AdaptiveFixedTimeUSVBatch`), with its
compiled functions in its order: the navigation measurement
(:mod:`swarm_sim.native.tick_common`); then each member that places its own virtual leader
reads its leader's newest message from compiled radio's inbox tables (the others take the
targets the runner tabulated), the law's row loop
(:func:`swarm_sim.controllers.adaptive_fixed_time.aft_rows`: eqs. 16, 20, 30 and the update
law on the hand position) and the vessels' allocation of [force_x, torque_z] to their
propellers into ``ctrl`` (:func:`swarm_sim.native.usv_tick.allocate`).
"""

from __future__ import annotations

import functools

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import adaptive_fixed_time as A
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native import usv_tick as U
from swarm_sim.native.step import _f64, _i64, _u8

N_GAINS = len(A.GAINS)
OWN = U.VESSEL + ("on_board", "gains", "l", "leader_of", "heard", "m_pos", "m_vel", "m_heading",
                  "age", "out_command")
ORDER = T.order(OWN)
(ON_BOARD, GAINS, L, LEADER_OF, HEARD, M_POS, M_VEL, M_HEADING, AGE,
 OUT_COMMAND) = range(T.LAW + len(U.VESSEL), T.LAW + len(OWN))


@njit(cache=True)
def _leader_messages(h, t):
    """Each on-board member's leader's newest message heard by t (s): heard, position,
    velocity, heading and age."""
    n = h[T.C_N]
    heard, age = carray(_u8(h[HEARD]), n), T.column(h, AGE)
    m_pos, m_vel, m_heading = T.rows(h, M_POS, 3), T.rows(h, M_VEL, 3), T.column(h, M_HEADING)
    on_board, lead = carray(_u8(h[ON_BOARD]), n), carray(_i64(h[LEADER_OF]), n)
    if h[T.C_RADIO] == 0:
        for i in range(n):
            heard[i] = 0
        return
    hr = R.header(h[T.C_RADIO])
    m, nf = hr[R.R_N], hr[R.R_F]
    sent_at, table = carray(_f64(hr[R.SENT_AT]), (m, m)), carray(_f64(hr[R.FIELDS]), (m, m, nf))
    was_heard = carray(_u8(hr[R.HEARD]), (m, m))
    me = carray(_i64(h[T.SENDERS]), n)
    for i in range(n):
        r, s = me[i], lead[i]
        heard[i] = 1 if on_board[i] and s >= 0 and was_heard[r, s] else 0
        if heard[i]:
            f = table[r, s]
            for c in range(3):
                m_pos[i, c], m_vel[i, c] = f[c], f[3 + c]
            m_heading[i], age[i] = f[6], t - sent_at[r, s]


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    k = T.phase_row(h, t, phase)  # (the messages carry the navigation fields only)
    if k < 0:
        return
    n, cap = h[T.C_N], h[T.C_CAP]
    R.heard_targets(h, k, t)  # members on formation slots: their slots from what they heard
    _leader_messages(h, t)
    command = T.ring(h, OUT_COMMAND, 2)[k]
    A.aft_rows(carray(_f64(h[T.SCALARS]), 2)[0], carray(_u8(h[ON_BOARD]), n),
               T.rows(h, GAINS, N_GAINS), T.ring(h, T.OUT_POS, 3)[k], T.rows(h, T.RPY, 3),
               T.rows(h, T.VEL_BODY, 3), T.rows(h, T.OMEGA, 3),
               carray(_u8(h[T.VALID]), (cap, n))[k], T.ring(h, T.TP, 3)[k], T.ring(h, T.TV, 3)[k],
               carray(_u8(h[HEARD]), n), T.rows(h, M_POS, 3), T.rows(h, M_VEL, 3),
               T.column(h, M_HEADING), T.column(h, AGE), T.rows(h, L, 3),
               T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k], command)
    U.allocate(h, k, command)
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def aft_tick(block, t, phase):
            _tick(block, t, phase)

    return aft_tick, aft_tick.address
