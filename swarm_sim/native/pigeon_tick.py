"""One control tick of a group of quadrotors flown by seed 004's law (``pigeon_swarm``: ACSL +
FTFCP + PHOAP), in compiled code, called by MuJoCo's control callback
(:mod:`swarm_sim.native.control`) or by the runner at its own instants.

As the Python path's instant does it (:class:`swarm_sim.controllers.pigeon_swarm.PigeonSwarmBatch`),
with its compiled functions in its order:

- *observe*: the navigation measurement (:mod:`swarm_sim.native.tick_common`), and the payload
  each member's message carries, from the law's state before this tick (its commanded
  acceleration, its formation offset, its estimate of the leader's acceleration: the law's
  ``broadcast``);
- *act*: the proximity sensors (:mod:`swarm_sim.native.proximity`: the obstacles' closest
  points and the other drones' near sides, sensed at the true position and placed at the
  estimate, with each sensor's noise drawn in the Python sensor's order from a stream filled
  ahead), the inbox read from compiled radio's tables in the order first heard, each
  neighbour's state carried to now over its message's age (p + v a + acc a^2 / 2, v + acc a),
  then the law's row loop (:func:`swarm_sim.controllers.pigeon_kernels.pigeon_rows`) and the
  rotor speeds into ``ctrl``.
"""

from __future__ import annotations

import functools

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import pigeon_kernels as K
from swarm_sim.controllers.pigeon_kernels import pigeon_rows
from swarm_sim.native import proximity as P
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _f64, _i64, _u8

C_NQUAD = T.C_LAW  # quadrotors in the world
PAYLOAD = 9  # acc (3), offset (3), the leader's acceleration as estimated (3)
OWN = P.SENSING + (
    "leader_row", "gains", "offset", "inertia", "mixer", "acc", "nb_filtered", "leader_acc",
    "k_hat", "z0", "z1", "law_leader", "m_pos", "m_vel", "m_acc", "m_off", "m_est", "m_weight",
    "m_lead", "m_count", "hears_leader", "ctrl_index", "crashed", "quad_row", "out_speeds")
ORDER = T.order(OWN)
(LEADER_ROW, GAINS, OFFSET, INERTIA, MIXER, ACC, NB_FILTERED, LEADER_ACC, K_HAT, Z0, Z1,
 LAW_LEADER, M_POS, M_VEL, M_ACC, M_OFF, M_EST, M_WEIGHT, M_LEAD, M_COUNT, HEARS_LEADER,
 CTRL_INDEX, CRASHED, QUAD_ROW, OUT_SPEEDS) = range(T.LAW + len(P.SENSING), T.LAW + len(OWN))
N_GAINS, N_SIGNALS = len(K.GAINS), len(K.SIGNALS)  # the signals: then obstacles_near, vehicles_near


@njit(cache=True)
def _payload(h, k):
    """Each member's message payload of tick k: the law's state before it acts."""
    n = h[T.C_N]
    out = T.payload(h, k)
    leader = carray(_u8(h[LEADER_ROW]), n)
    acc, est, off = T.rows(h, ACC, 3), T.rows(h, LEADER_ACC, 3), T.rows(h, OFFSET, 3)
    for i in range(n):
        for c in range(3):
            out[i, c] = acc[i, c]
            out[i, 3 + c] = off[i, c]
            out[i, 6 + c] = acc[i, c] if leader[i] else est[i, c]


@njit(cache=True)
def _inbox(h, k, t):
    """The messages each member has heard (compiled radio's tables, in the order first heard),
    carried to t (s) over their age, with their weights, leader flags and payloads."""
    n = h[T.C_N]
    hr = R.header(h[T.C_RADIO])
    m, nf = hr[R.R_N], hr[R.R_F]
    sent_at, table = carray(_f64(hr[R.SENT_AT]), (m, m)), carray(_f64(hr[R.FIELDS]), (m, m, nf))
    order, n_heard = carray(_i64(hr[R.HEARD_ORDER]), (m, m)), carray(_i64(hr[R.N_HEARD]), m)
    me, lead_of = carray(_i64(h[T.SENDERS]), n), carray(_i64(h[LAW_LEADER]), n)
    gains = T.rows(h, GAINS, N_GAINS)
    m_pos, m_vel = carray(_f64(h[M_POS]), (n, m, 3)), carray(_f64(h[M_VEL]), (n, m, 3))
    m_acc, m_off = carray(_f64(h[M_ACC]), (n, m, 3)), carray(_f64(h[M_OFF]), (n, m, 3))
    m_est, m_weight = carray(_f64(h[M_EST]), (n, m, 3)), carray(_f64(h[M_WEIGHT]), (n, m))
    m_lead, m_count = carray(_u8(h[M_LEAD]), (n, m)), carray(_i64(h[M_COUNT]), n)
    hears = carray(_u8(h[HEARS_LEADER]), n)
    for i in range(n):
        r = me[i]
        m_count[i] = n_heard[r]
        hears[i] = 0
        for j in range(n_heard[r]):
            s = order[r, j]
            f = table[r, s]
            a = t - sent_at[r, s]
            for c in range(3):
                acc = f[R.NAV + c]
                m_pos[i, j, c] = f[c] + f[3 + c] * a + 0.5 * acc * a * a
                m_vel[i, j, c] = f[3 + c] + acc * a
                m_acc[i, j, c] = acc
                m_off[i, j, c] = f[R.NAV + 3 + c]
                m_est[i, j, c] = f[R.NAV + 6 + c]
            is_leader = s == lead_of[i]
            m_lead[i, j] = 1 if is_leader else 0
            if is_leader:
                hears[i] = 1
            m_weight[i, j] = gains[i, K.LEADER_GAIN] if is_leader else gains[i, K.NEIGHBOUR_GAIN]


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    observed, k = T.phase_rows(h, t, phase)
    if observed >= 0:
        _payload(h, observed)
    if k < 0:
        return
    n, cap = h[T.C_N], h[T.C_CAP]
    m = R.header(h[T.C_RADIO])[R.R_N]
    P.sense(h, k, N_SIGNALS, T.LAW)
    _inbox(h, k, t)
    points, counts, near, near_counts = P.sensed(h, T.LAW)
    speeds = T.ring(h, OUT_SPEEDS, 4)[k]
    pigeon_rows(carray(_f64(h[T.SCALARS]), 2)[0], carray(_u8(h[LEADER_ROW]), n),
                T.rows(h, GAINS, N_GAINS), T.rows(h, OFFSET, 3), T.rows(h, INERTIA, 3),
                carray(_f64(h[MIXER]), (n, 4, 4)), T.ring(h, T.OUT_POS, 3)[k],
                T.ring(h, T.OUT_VEL, 3)[k], T.rows(h, T.RPY, 3), T.rows(h, T.OMEGA, 3),
                carray(_u8(h[T.VALID]), (cap, n))[k], T.ring(h, T.TP, 3)[k],
                T.ring(h, T.TV, 3)[k], T.ring(h, T.TA, 3)[k],
                points, counts, near, near_counts,
                carray(_f64(h[M_POS]), (n, m, 3)), carray(_f64(h[M_VEL]), (n, m, 3)),
                carray(_f64(h[M_ACC]), (n, m, 3)), carray(_f64(h[M_OFF]), (n, m, 3)),
                carray(_f64(h[M_EST]), (n, m, 3)), carray(_f64(h[M_WEIGHT]), (n, m)),
                carray(_u8(h[M_LEAD]), (n, m)), carray(_i64(h[M_COUNT]), n),
                carray(_u8(h[HEARS_LEADER]), n), T.rows(h, ACC, 3), T.rows(h, NB_FILTERED, 3),
                T.rows(h, LEADER_ACC, 3), T.column(h, K_HAT), T.rows(h, Z0, 3), T.rows(h, Z1, 3),
                speeds, T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k])
    T.rotors_into_ctrl(h, speeds, carray(_i64(h[CTRL_INDEX]), (n, 4)),
                       carray(_u8(h[CRASHED]), h[C_NQUAD]), carray(_i64(h[QUAD_ROW]), n))
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address). (Each law's module defines its own: numba files a cached function under its
    module and name, so one factory shared by the laws would cache them over each other.)"""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def pigeon_tick(block, t, phase):
            _tick(block, t, phase)

    return pigeon_tick, pigeon_tick.address
