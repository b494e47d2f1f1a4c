"""One control tick of a group of two-propeller (or fully actuated) surface vessels steered by
LOS guidance and the speed/heading PID (``usv_los_pid``), in compiled code, called by MuJoCo's
control callback (:mod:`swarm_sim.native.control`) or by the runner at its own instants.

As the Python path does it, with its compiled functions in its order (so bit for bit): the
navigation measurement (:mod:`swarm_sim.native.tick_common`), the targets tabulated ahead from
each member's path, the law (:func:`swarm_sim.controllers.los_pid.los_rows`: Fossen 2021,
Sec. 12.4 lookahead LOS and the PID with model feedforward), then the vessels' allocation of
the wrench [force_x, (force_y = 0,) torque_z] to propeller speeds
(:func:`swarm_sim.native.allocation.speeds`: the saturating least squares of each vessel's
thrusters) into ``ctrl``. The law's columns (its signals and commands) and the wrench the
thrusts achieve go into ring buffers the runner drains at its next wake-up.
"""

from __future__ import annotations

import functools

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import los_pid
from swarm_sim.native import allocation
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _f64, _i64, _u8

C_NK, C_NM = T.C_LAW, T.C_LAW + 1  # wrench components, thrusters per vessel
# every vessel law's tick starts its own arrays with these (the allocation's), so one function
# allocates for all of them (swarm_sim.native.aft_tick too)
VESSEL = ("wrench_of", "B", "pinv", "t_lo", "t_hi", "k_pos", "k_neg", "n_lo", "n_hi", "ctrl_index",
          "wrench", "thrusts", "speeds", "out_achieved")
(WRENCH_OF, B, PINV, T_LO, T_HI, K_POS, K_NEG, N_LO, N_HI, CTRL_INDEX, WRENCH, THRUSTS, SPEEDS,
 OUT_ACHIEVED) = range(T.LAW, T.LAW + len(VESSEL))
N_GAINS = len(los_pid.GAINS)
OWN = VESSEL + ("gains", "i_speed", "i_heading", "heading_hold")
ORDER = T.order(OWN)
GAINS, I_SPEED, I_HEADING, HEADING_HOLD = range(T.LAW + len(VESSEL), T.LAW + len(OWN))


@njit(cache=True)
def allocate(h, k, command):
    """The vessels' wrench [force_x, (force_y = 0,) torque_z] from the command's columns
    (``wrench_of``: the command column of each component, -1: zero) to propeller speeds
    (:func:`swarm_sim.native.allocation.speeds`) into ``ctrl``; the wrench the thrusts achieve
    into ring row k."""
    n, nk, nm = h[T.C_N], h[C_NK], h[C_NM]
    wrench = T.rows(h, WRENCH, nk)
    of = carray(_i64(h[WRENCH_OF]), nk)
    for i in range(n):
        for c in range(nk):
            wrench[i, c] = command[i, of[c]] if of[c] >= 0 else 0.0
    speeds = T.rows(h, SPEEDS, nm)
    allocation.speeds(carray(_f64(h[B]), (nk, nm)), carray(_f64(h[PINV]), (1 << nm, nm, nk)),
                      carray(_f64(h[T_LO]), nm), carray(_f64(h[T_HI]), nm),
                      carray(_f64(h[K_POS]), nm), carray(_f64(h[K_NEG]), nm),
                      carray(_f64(h[N_LO]), nm), carray(_f64(h[N_HI]), nm), wrench,
                      T.rows(h, THRUSTS, nm), speeds, T.ring(h, OUT_ACHIEVED, nk)[k])
    ctrl = carray(_f64(h[T.CTRL]), h[T.C_NU])
    index = carray(_i64(h[CTRL_INDEX]), (n, nm))
    for i in range(n):
        for j in range(nm):
            ctrl[index[i, j]] = speeds[i, j]


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    k = T.phase_row(h, t, phase)  # (the messages carry the navigation fields only)
    if k < 0:
        return
    n, cap = h[T.C_N], h[T.C_CAP]
    R.heard_targets(h, k, t)  # followers: their slots from what they heard
    rpy, vel_body, omega = T.rows(h, T.RPY, 3), T.rows(h, T.VEL_BODY, 3), T.rows(h, T.OMEGA, 3)
    out = T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k]
    los_pid.los_rows(carray(_f64(h[T.SCALARS]), 2)[0], T.ring(h, T.OUT_POS, 3)[k], rpy[:, 2],
             vel_body[:, 0], omega[:, 2], carray(_u8(h[T.VALID]), (cap, n))[k],
             T.ring(h, T.TP, 3)[k], T.ring(h, T.TV, 3)[k], carray(_f64(h[T.TH]), (cap, n))[k],
             T.rows(h, GAINS, N_GAINS), T.column(h, I_SPEED), T.column(h, I_HEADING),
             T.column(h, HEADING_HOLD), out)
    allocate(h, k, out)  # the law's columns: its signals hold the command's force and torque
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def usv_tick(block, t, phase):
            _tick(block, t, phase)

    return usv_tick, usv_tick.address
