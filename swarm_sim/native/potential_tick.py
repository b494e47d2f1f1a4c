"""One control tick of a group of quadrotors flown by seed 004's baseline, the cascaded PID with
a potential field (``quadrotor_pid_potential``), in compiled code, called by MuJoCo's control
callback (:mod:`swarm_sim.native.control`) or by the runner at its own instants.

As the Python path's instant does it (:class:`swarm_sim.controllers.pigeon_swarm.PotentialFieldPIDBatch`),
with its compiled functions in its order: the navigation measurement, the targets (a
follower's slot from its inbox), the proximity sensors (:func:`swarm_sim.native.proximity.sense`),
the targets' accelerations pushed by the sensed obstacles and neighbours
(:func:`swarm_sim.controllers.pigeon_kernels.potential_rows`), then the cascade and the rotor
speeds into ``ctrl`` (:func:`swarm_sim.native.quadrotor_tick.cascade_act`) and the attitude
error signal (:func:`~swarm_sim.controllers.pigeon_kernels.attitude_errors`).
"""

from __future__ import annotations

import functools

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import pigeon_kernels as K
from swarm_sim.controllers.quadrotor_cascade import SIGNALS
from swarm_sim.native import proximity as P
from swarm_sim.native import quadrotor_tick as Q
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _u8

OWN = Q.OWN + P.SENSING + ("potential_gains",)
ORDER = T.order(OWN)
SENSING = T.LAW + len(Q.OWN)  # the slot of the first sensing array
POTENTIAL_GAINS = SENSING + len(P.SENSING)
N_SIGNALS = len(SIGNALS)  # the cascade's; then attitude_error, obstacles_near, vehicles_near
ROLL_CMD, PITCH_CMD, YAW_CMD = (SIGNALS.index(k) for k in ("roll_cmd", "pitch_cmd", "yaw_cmd"))


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    k = T.phase_row(h, t, phase)  # (the messages carry the navigation fields only)
    if k < 0:
        return
    n, cap = h[T.C_N], h[T.C_CAP]
    R.heard_targets(h, k, t)  # followers: their slots from what they heard
    P.sense(h, k, N_SIGNALS + 1, SENSING)
    points, counts, near, near_counts = P.sensed(h, SENSING)
    ta = T.ring(h, T.TA, 3)[k]  # pushed in place: the cascade reads it next
    K.potential_rows(points, counts, near, near_counts, T.ring(h, T.OUT_POS, 3)[k],
                     carray(_u8(h[T.VALID]), (cap, n))[k], ta.copy(),
                     T.rows(h, POTENTIAL_GAINS, len(K.POTENTIAL_GAINS)), ta)
    Q.cascade_act(h, k)
    sig = T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k]
    K.attitude_errors(sig[:, ROLL_CMD], sig[:, PITCH_CMD], sig[:, YAW_CMD], T.rows(h, T.RPY, 3),
                      sig[:, N_SIGNALS])
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def potential_tick(block, t, phase):
            _tick(block, t, phase)

    return potential_tick, potential_tick.address
