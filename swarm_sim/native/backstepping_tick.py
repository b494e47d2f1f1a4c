"""One control tick of a group of torpedo AUVs flown by seed 003's law (``cascade_backstepping``:
backstepping on the cascade with a nonlinear disturbance observer), in compiled code, called by
MuJoCo's control callback (:mod:`swarm_sim.native.control`) or by the runner at its own
instants.

As the Python path's instant does it
(:class:`swarm_sim.controllers.cascade_backstepping.CascadeBacksteppingBatch`), with its
compiled functions in its order:

- *observe*: the navigation measurement (:mod:`swarm_sim.native.tick_common`), and each
  member's payload, the yaw rate (rad/s) the law kept from its last tick (its ``broadcast``);
- *act*: what each vehicle achieved of its last command (the surge force and yaw moment its
  propeller and rudder gave, NaN before the first), each follower's newest message from its
  leader read from compiled radio's tables (:mod:`swarm_sim.native.radio`), the law's row loop
  (:func:`swarm_sim.controllers.cascade_backstepping.cascade_rows`), then the torpedo mapping
  of [force_x, torque_y, torque_z] onto propeller, stern planes and rudder
  (:func:`swarm_sim.native.auv_tick.drive`).
"""

from __future__ import annotations

import functools
import math

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import cascade_backstepping as CB
from swarm_sim.native import auv_tick as A
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _f64, _i64, _u8

PAYLOAD = 1  # the yaw rate (rad/s)
N_GAINS, N_MSG = len(CB.GAINS), len(CB.MSG)
OWN = A.TORPEDO + ("gains", "offset", "from_leader", "zeta", "started", "prev", "has_prev", "tau",
                   "given", "rate", "law_leader", "achieved", "heard", "msg")
ORDER = T.order(OWN)
(GAINS, OFFSET, FROM_LEADER, ZETA, STARTED, PREV, HAS_PREV, TAU, GIVEN, RATE, LAW_LEADER,
 ACHIEVED, HEARD, MSG) = range(T.LAW + len(A.TORPEDO), T.LAW + len(OWN))
FORCE_X, TORQUE_Z = 0, 2  # of the command ring's and the achieved columns


@njit(cache=True)
def _achieved(h):
    """Each member's achieved surge force and yaw moment of its last tick (NaN: none yet)."""
    n, cap = h[T.C_N], h[T.C_CAP]
    done = carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)[T.CUR_DONE]
    out = T.rows(h, ACHIEVED, 2)
    last = T.ring(h, A.OUT_ACHIEVED, 3)[(done - 1) % cap]
    for i in range(n):
        if done == 0:
            out[i, 0] = out[i, 1] = math.nan
        else:
            out[i, 0], out[i, 1] = last[i, FORCE_X], last[i, TORQUE_Z]


@njit(cache=True)
def _leaders_messages(h):
    """Each follower's newest message from its leader, as cascade_rows reads it (MSG), and
    whether it has heard one."""
    n = h[T.C_N]
    hr = R.header(h[T.C_RADIO])
    m, nf = hr[R.R_N], hr[R.R_F]
    sent_at, table = carray(_f64(hr[R.SENT_AT]), (m, m)), carray(_f64(hr[R.FIELDS]), (m, m, nf))
    seen = carray(_u8(hr[R.HEARD]), (m, m))
    me, lead = carray(_i64(h[T.SENDERS]), n), carray(_i64(h[LAW_LEADER]), n)
    heard, msg = carray(_u8(h[HEARD]), n), T.rows(h, MSG, N_MSG)
    for i in range(n):
        heard[i] = 0
        r, s = me[i], lead[i]
        if s < 0 or seen[r, s] == 0:
            continue
        f = table[r, s]
        heard[i] = 1
        msg[i, 0], msg[i, 1], msg[i, 2], msg[i, 3] = f[0], f[1], f[3], f[4]
        msg[i, 4], msg[i, 5], msg[i, 6] = f[6], f[R.NAV], sent_at[r, s]


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    n, cap = h[T.C_N], h[T.C_CAP]
    observed, k = T.phase_rows(h, t, phase)
    if observed >= 0:  # the payload: the yaw rate of the law's last tick
        rate, out = T.column(h, RATE), T.payload(h, observed)
        for i in range(n):
            out[i, 0] = rate[i]
    if k < 0:
        return
    _achieved(h)
    _leaders_messages(h)
    CB.cascade_rows(carray(_f64(h[T.SCALARS]), 2)[0], t, T.ring(h, T.OUT_POS, 3)[k],
                    T.rows(h, T.RPY, 3), T.rows(h, T.VEL_BODY, 3), T.rows(h, T.OMEGA, 3),
                    T.rows(h, ACHIEVED, 2), carray(_u8(h[FROM_LEADER]), n),
                    carray(_u8(h[HEARD]), n), T.rows(h, MSG, N_MSG),
                    carray(_u8(h[T.VALID]), (cap, n))[k], T.ring(h, T.TP, 3)[k],
                    T.ring(h, T.TV, 3)[k], T.ring(h, T.TA, 3)[k],
                    carray(_f64(h[T.TH]), (cap, n))[k], T.rows(h, OFFSET, 2),
                    T.rows(h, GAINS, N_GAINS), T.rows(h, ZETA, 2), carray(_u8(h[STARTED]), n),
                    T.rows(h, PREV, 2), carray(_u8(h[HAS_PREV]), n), T.rows(h, TAU, 2),
                    T.rows(h, GIVEN, 2), T.column(h, RATE), T.ring(h, A.COMMAND, 3)[k],
                    T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k])
    A.drive(h, k)
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def backstepping_tick(block, t, phase):
            _tick(block, t, phase)

    return backstepping_tick, backstepping_tick.address
