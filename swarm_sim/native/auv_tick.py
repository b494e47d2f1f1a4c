"""One control tick of a group of torpedo AUVs steered by LOS guidance, the speed/heading PID
and the depth loop (``auv_los_pid``), in compiled code, called by MuJoCo's control callback
(:mod:`swarm_sim.native.control`) or by the runner at its own instants.

As the Python path's instant does it, with its compiled functions in its order: the navigation
measurement (:mod:`swarm_sim.native.tick_common`), the targets tabulated ahead (a follower's
slot from its inbox), the law (:func:`swarm_sim.controllers.los_pid.los_rows` and
:func:`~swarm_sim.controllers.los_pid.auv_depth_rows`), then the vehicles' mapping of
[force_x, torque_y, torque_z] onto propeller speed, stern planes and rudder at the surge speed
through the water (:func:`swarm_sim.native.allocation.torpedo_rows`, the current at each
vehicle's depth by the passive step's own function) into ``ctrl``.
"""

from __future__ import annotations

import functools

from numba import carray, cfunc, njit, types

from swarm_sim.controllers import los_pid
from swarm_sim.native import allocation, kinematics
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native.kernels import _current_at
from swarm_sim.native.step import _f64, _i64, _u8

C_NDEPTHS = T.C_LAW  # the current's depth table (0: uniform)
N_GAINS, N_DEPTH = len(los_pid.GAINS), len(los_pid.DEPTH_GAINS)
N_OUT = len(los_pid.OUT)
# the torpedo mapping's arrays, first of every AUV law's own (swarm_sim.native.backstepping_tick
# too): the command ring (force_x, torque_y, torque_z) and what the vehicles achieve
TORPEDO = ("kt_pos", "kt_neg", "lo", "hi", "fin_moment", "ctrl_index", "min_fin_speed",
           "current_uniform", "current_depths", "current_velocities", "surge", "current", "command",
           "setpoints", "out_achieved")
(KT_POS, KT_NEG, LO, HI, FIN_MOMENT, CTRL_INDEX, MIN_FIN_SPEED, CURRENT_UNIFORM, CURRENT_DEPTHS,
 CURRENT_VELOCITIES, SURGE, CURRENT, COMMAND, SETPOINTS, OUT_ACHIEVED) = range(T.LAW, T.LAW + len(TORPEDO))
OWN = TORPEDO + ("gains", "i_speed", "i_heading", "heading_hold", "depth_gains")
ORDER = T.order(OWN)
GAINS, I_SPEED, I_HEADING, HEADING_HOLD, DEPTH_GAINS = range(T.LAW + len(TORPEDO), T.LAW + len(OWN))
FORCE_X, TORQUE_Z = los_pid.OUT.index("force_x"), los_pid.OUT.index("torque_z")


@njit(cache=True)
def _surge_through_water(h):
    """Each member's surge speed relative to the current at its depth (m/s): the first column
    of R^T (v_world - current), from the kinematic rows of the measurement."""
    n, nd = h[T.C_N], h[C_NDEPTHS]
    table = carray(_f64(h[T.TABLE]), (n, kinematics.WIDTH))
    uniform, cur = carray(_f64(h[CURRENT_UNIFORM]), 3), carray(_f64(h[CURRENT]), 3)
    depths = carray(_f64(h[CURRENT_DEPTHS]), max(nd, 1))[:nd]
    velocities = carray(_f64(h[CURRENT_VELOCITIES]), (max(nd, 1), 3))[:nd]
    surge = T.column(h, SURGE)
    K = kinematics
    for i in range(n):
        o = table[i]
        _current_at(-o[K.POS + 2], uniform, depths, velocities, cur)
        r0, r1, r2 = (o[K.V_WORLD] - cur[0], o[K.V_WORLD + 1] - cur[1], o[K.V_WORLD + 2] - cur[2])
        surge[i] = o[K.ROT] * r0 + o[K.ROT + 3] * r1 + o[K.ROT + 6] * r2


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    k = T.phase_row(h, t, phase)  # (the messages carry the navigation fields only)
    if k < 0:
        return
    n, cap = h[T.C_N], h[T.C_CAP]
    R.heard_targets(h, k, t)  # followers: their slots from what they heard
    pos, rpy, omega = T.ring(h, T.OUT_POS, 3)[k], T.rows(h, T.RPY, 3), T.rows(h, T.OMEGA, 3)
    valid, tp = carray(_u8(h[T.VALID]), (cap, n))[k], T.ring(h, T.TP, 3)[k]
    sig = T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k]
    out, depth = sig[:, :N_OUT], sig[:, N_OUT:]
    los_pid.los_rows(carray(_f64(h[T.SCALARS]), 2)[0], pos, rpy[:, 2], T.rows(h, T.VEL_BODY, 3)[:, 0],
                     omega[:, 2], valid, tp, T.ring(h, T.TV, 3)[k], carray(_f64(h[T.TH]), (cap, n))[k],
                     T.rows(h, GAINS, N_GAINS), T.column(h, I_SPEED), T.column(h, I_HEADING),
                     T.column(h, HEADING_HOLD), out)
    los_pid.auv_depth_rows(pos[:, 2], valid, tp[:, 2], rpy[:, 1], omega[:, 1],
                           T.rows(h, DEPTH_GAINS, N_DEPTH), depth)
    command = T.ring(h, COMMAND, 3)[k]  # force_x, torque_y, torque_z
    for i in range(n):
        command[i, 0], command[i, 1], command[i, 2] = out[i, FORCE_X], depth[i, 2], out[i, TORQUE_Z]
    drive(h, k)
    T.done(h, k, t)


@njit(cache=True)
def drive(h, k):
    """Tick k's commands (its ``command`` ring row: force_x N, torque_y and torque_z N m) onto
    each AUV's propeller speed, stern planes and rudder at its surge speed through the water,
    into ``ctrl``; what they achieve into ``out_achieved``."""
    n = h[T.C_N]
    command = T.ring(h, COMMAND, 3)[k]
    _surge_through_water(h)
    setpoints = T.rows(h, SETPOINTS, 3)
    allocation.torpedo_rows(command[:, 0], command[:, 1], command[:, 2], T.column(h, SURGE),
                            T.column(h, KT_POS), T.column(h, KT_NEG), T.rows(h, LO, 3),
                            T.rows(h, HI, 3), T.rows(h, FIN_MOMENT, 2),
                            carray(_f64(h[MIN_FIN_SPEED]), 1)[0], setpoints,
                            T.ring(h, OUT_ACHIEVED, 3)[k])
    ctrl = carray(_f64(h[T.CTRL]), h[T.C_NU])
    index = carray(_i64(h[CTRL_INDEX]), (n, 3))
    for i in range(n):
        for j in range(3):
            ctrl[index[i, j]] = setpoints[i, j]


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def auv_tick(block, t, phase):
            _tick(block, t, phase)

    return auv_tick, auv_tick.address
