"""One control tick of a group of fully actuated vessels flown by seed 001's law (``ado_fismc``
and ``conventional_smc``: the distributed formation observer and the sliding-mode control with
its disturbance observer), in compiled code, called by MuJoCo's control callback
(:mod:`swarm_sim.native.control`) or by the runner at its own instants.

As the Python path's instant does it (:class:`controllers.ado_fismc.AdoFismcBatch`), with its
compiled functions:

- *observe*: the navigation measurement (:mod:`swarm_sim.native.tick_common`), and each
  member's payload, its estimate of the leader's state xi_i = kappa_hat_i - z_i(t) from its
  observer before this tick (none, NaN, before its observer has started: the law's
  ``broadcast``);
- *act*: what each vessel's allocation achieved of its last command (NaN before the first),
  the estimates its neighbours sent read from compiled radio's tables in the order first heard
  (:mod:`swarm_sim.native.radio`), the leader's state from the member's target where it hears
  the leader, the law's rows (:func:`controllers.ado_kernels.ado_fismc_rows`), then the
  vessels' allocation of [force_x, force_y, torque_z] (:func:`swarm_sim.native.usv_tick.allocate`).
"""

from __future__ import annotations

import functools
import math

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import ado_kernels as K
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native import usv_tick as U
from swarm_sim.native.step import _f64, _i64, _u8

C_NW = T.C_LAW + 2  # neighbours an inbox can hold (the programs' length: ``ops``'s last axis)
PAYLOAD = 3  # xi_i (m, m, rad)
STATUS_STIFF = 5  # cursor status: an observer needed more than its sub-steps (the runner raises)
N_GAINS, N_MODEL = len(K.GAINS), len(K.MODEL)
OWN = U.VESSEL + (
    "gains", "model", "M", "M_inv", "A", "ops", "args", "lens", "constant", "started",
    "kappa_hat", "s", "sigma", "estimate", "integral", "kd_prev", "has_prev", "pi", "pi_applied",
    "saturated", "program_length", "achieved_of", "achieved", "nb_count", "nb_b", "nb_xi",
    "nb_ts", "leader_on", "leader_k", "command", "z", "zdot", "memo_tau", "memo_phi", "memo_n")
ORDER = T.order(OWN)
(GAINS, MODEL, M, M_INV, A, OPS, ARGS, LENS, CONSTANT, STARTED, KAPPA_HAT, S, SIGMA, ESTIMATE,
 INTEGRAL, KD_PREV, HAS_PREV, PI, PI_APPLIED, SATURATED, PROGRAM_LENGTH, ACHIEVED_OF, ACHIEVED,
 NB_COUNT, NB_B, NB_XI, NB_TS, LEADER_ON, LEADER_K, COMMAND, Z, ZDOT, MEMO_TAU, MEMO_PHI,
 MEMO_N) = range(
    T.LAW + len(U.VESSEL), T.LAW + len(OWN))


@njit(cache=True)
def _programs(h):
    n, L = h[T.C_N], carray(_i64(h[PROGRAM_LENGTH]), 1)[0]
    return (carray(_i64(h[OPS]), (n, 3, L)), carray(_f64(h[ARGS]), (n, 3, L)),
            carray(_i64(h[LENS]), (n, 3)), carray(_u8(h[CONSTANT]), (n, 3)))


@njit(cache=True)
def _payload(h, k, t):
    """Each member's xi_i = kappa_hat_i - z_i(t) (NaN before its observer has started)."""
    n = h[T.C_N]
    out = T.payload(h, k)
    ops, args, lens, constant = _programs(h)
    started, kappa_hat = carray(_u8(h[STARTED]), n), T.rows(h, KAPPA_HAT, 3)
    z, zdot = carray(_f64(h[Z]), 3), carray(_f64(h[ZDOT]), 3)
    for i in range(n):
        if not started[i]:
            for c in range(3):
                out[i, c] = math.nan
            continue
        K.offset_at(ops[i], args[i], lens[i], constant[i], t, z, zdot)
        for c in range(3):
            out[i, c] = kappa_hat[i, c] - z[c]


@njit(cache=True)
def _inputs(h, k):
    """What each member achieved of its last command, its neighbours' estimates heard and the
    leader's state where its target gives it."""
    n, cap, W = h[T.C_N], h[T.C_CAP], h[C_NW]
    done = carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)[T.CUR_DONE]
    of, achieved = carray(_i64(h[ACHIEVED_OF]), 3), T.rows(h, ACHIEVED, 3)
    last = T.ring(h, U.OUT_ACHIEVED, h[U.C_NK])[(done - 1) % cap]
    for i in range(n):
        for c in range(3):
            achieved[i, c] = math.nan if done == 0 or of[c] < 0 else last[i, of[c]]
    hr = R.header(h[T.C_RADIO])
    m, nf = hr[R.R_N], hr[R.R_F]
    sent_at, table = carray(_f64(hr[R.SENT_AT]), (m, m)), carray(_f64(hr[R.FIELDS]), (m, m, nf))
    order, n_heard = carray(_i64(hr[R.HEARD_ORDER]), (m, m)), carray(_i64(hr[R.N_HEARD]), m)
    me, gains = carray(_i64(h[T.SENDERS]), n), T.rows(h, GAINS, N_GAINS)
    count, b = carray(_i64(h[NB_COUNT]), n), T.rows(h, NB_B, W)
    xi, ts = carray(_f64(h[NB_XI]), (n, W, 3)), T.rows(h, NB_TS, W)
    for i in range(n):
        r, j = me[i], 0
        for q in range(n_heard[r]):
            s = order[r, q]
            f = table[r, s]
            if math.isnan(f[R.NAV]):  # its message carries no estimate yet
                continue
            b[i, j], ts[i, j] = gains[i, K.G_NEIGHBOUR], sent_at[r, s]
            for c in range(3):
                xi[i, j, c] = f[R.NAV + c]
            j += 1
        count[i] = j
    valid, tp = carray(_u8(h[T.VALID]), (cap, n))[k], T.ring(h, T.TP, 3)[k]
    th = carray(_f64(h[T.TH]), (cap, n))[k]
    on, lk = carray(_u8(h[LEADER_ON]), n), T.rows(h, LEADER_K, 3)
    for i in range(n):
        on[i] = 1 if valid[i] and not math.isnan(th[i]) else 0
        lk[i, 0], lk[i, 1], lk[i, 2] = tp[i, 0], tp[i, 1], th[i] if on[i] else 0.0


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    n, W = h[T.C_N], h[C_NW]
    observed, k = T.phase_rows(h, t, phase)
    if observed >= 0:
        _payload(h, observed, t)
    if k < 0:
        return
    _inputs(h, k)
    ops, args, lens, constant = _programs(h)
    command = T.ring(h, COMMAND, 3)[k]
    stiff = K.ado_fismc_rows(
        carray(_f64(h[T.SCALARS]), 2)[0], t, T.ring(h, T.OUT_POS, 3)[k], T.rows(h, T.RPY, 3)[:, 2],
        T.rows(h, T.VEL_BODY, 3), T.rows(h, T.OMEGA, 3), T.rows(h, ACHIEVED, 3),
        carray(_i64(h[NB_COUNT]), n), T.rows(h, NB_B, W), carray(_f64(h[NB_XI]), (n, W, 3)),
        T.rows(h, NB_TS, W), carray(_u8(h[LEADER_ON]), n), T.rows(h, LEADER_K, 3), ops, args, lens,
        constant, carray(_f64(h[A]), (n, 3, 3)), T.rows(h, GAINS, N_GAINS),
        T.rows(h, MODEL, N_MODEL), carray(_f64(h[M]), (n, 3, 3)), carray(_f64(h[M_INV]), (n, 3, 3)),
        carray(_u8(h[STARTED]), n), T.rows(h, KAPPA_HAT, 3), T.rows(h, S, 1),
        T.rows(h, SIGMA, 3), T.rows(h, ESTIMATE, 3), T.rows(h, INTEGRAL, 3),
        T.rows(h, KD_PREV, 3), carray(_u8(h[HAS_PREV]), n), T.rows(h, PI, 3),
        T.rows(h, PI_APPLIED, 3), carray(_u8(h[SATURATED]), n), T.rows(h, MEMO_TAU, K.MEMO),
        carray(_f64(h[MEMO_PHI]), (n, K.MEMO, 3, 3)), carray(_i64(h[MEMO_N]), (n, 1)), command,
        T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k])
    if stiff >= 0:
        carray(_i64(h[T.CURSOR]), T.CURSOR_SIZE)[T.CUR_STATUS] = STATUS_STIFF
        return
    U.allocate(h, k, command)
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def ado_tick(block, t, phase):
            _tick(block, t, phase)

    return ado_tick, ado_tick.address
