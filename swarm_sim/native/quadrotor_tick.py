"""One control tick of a group of quadrotors flown by the cascaded PID (``quadrotor_pid``), in
compiled code, called by MuJoCo's control callback (:mod:`swarm_sim.native.control`) or by the
runner at its own instants.

A tick does what the Python path's instant does for the group, in the same order and with the
same compiled functions, so its results are the Python path's bit for bit: the navigation
measurement (:mod:`swarm_sim.native.tick_common`), the targets the runner tabulated ahead from
each member's path, the law (:func:`swarm_sim.controllers.quadrotor_cascade.cascade_rows`,
Mellinger & Kumar 2011, eq. 6-8), the rotor speeds (the vehicles' mixers on max(T, 0) and the
torques, or the law's nominal mixer), written into ``ctrl``. The messages' fields, the
commands and the signals go into ring buffers the runner drains at its next wake-up.
"""

from __future__ import annotations

import functools

from numba import carray, cfunc, njit, types

from swarm_sim.controllers.quadrotor_cascade import cascade_rows, mixed_speeds
from swarm_sim.native import allocation
from swarm_sim.native import radio as R
from swarm_sim.native import tick_common as T
from swarm_sim.native.step import _f64, _i64, _u8

C_NQUAD, C_OUTPUT = T.C_LAW, T.C_LAW + 1  # the law's counts: quadrotors in the world, output
OUTPUT_WRENCH, OUTPUT_ROTOR_SPEEDS = 0, 1
OWN = ("mass", "gravity", "kp", "kd", "ki", "lim", "zone", "i_lim", "a_max", "by_reference",
       "inertia", "k_att", "k_rate", "max_rate", "i_pos", "yaw_hold", "mixer", "top", "omega_max",
       "ctrl_index", "crashed", "quad_row", "out_thrust", "out_torque", "out_speeds")
ORDER = T.order(OWN)
(MASS, GRAVITY, KP, KD, KI, LIM, ZONE, I_LIM, A_MAX, BY_REFERENCE, INERTIA, K_ATT, K_RATE,
 MAX_RATE, I_POS, YAW_HOLD, MIXER, TOP, OMEGA_MAX, CTRL_INDEX, CRASHED, QUAD_ROW, OUT_THRUST,
 OUT_TORQUE, OUT_SPEEDS) = range(T.LAW, T.LAW + len(OWN))


@njit(cache=True)
def cascade_act(h, k):
    """The act phase of tick k from its targets: the cascade, the rotor speeds, ``ctrl`` (a
    tick whose own arrays start with :data:`OWN` calls it too)."""
    n, cap = h[T.C_N], h[T.C_CAP]
    pos, vel = T.ring(h, T.OUT_POS, 3)[k], T.ring(h, T.OUT_VEL, 3)[k]
    rpy, omega = T.rows(h, T.RPY, 3), T.rows(h, T.OMEGA, 3)
    thrust = carray(_f64(h[OUT_THRUST]), (cap, n))[k]
    torque = T.ring(h, OUT_TORQUE, 3)[k]
    speeds = T.ring(h, OUT_SPEEDS, 4)[k]
    cascade_rows(carray(_f64(h[T.SCALARS]), 2)[0], pos, vel, rpy, omega,
                 carray(_u8(h[T.VALID]), (cap, n))[k], T.ring(h, T.TP, 3)[k], T.ring(h, T.TV, 3)[k],
                 T.ring(h, T.TA, 3)[k], carray(_f64(h[T.TH]), (cap, n))[k],
                 T.column(h, MASS), T.column(h, GRAVITY), T.rows(h, KP, 3), T.rows(h, KD, 3),
                 T.rows(h, KI, 3), T.column(h, LIM), T.column(h, ZONE), T.column(h, I_LIM),
                 T.column(h, A_MAX), carray(_u8(h[BY_REFERENCE]), n), T.rows(h, INERTIA, 3),
                 T.rows(h, K_ATT, 3), T.rows(h, K_RATE, 3), T.rows(h, MAX_RATE, 3),
                 T.rows(h, I_POS, 3), T.column(h, YAW_HOLD), thrust, torque,
                 T.ring(h, T.OUT_SIGNALS, h[T.C_NSIG])[k])
    mixer = carray(_f64(h[MIXER]), (n, 4, 4))
    if h[C_OUTPUT] == OUTPUT_WRENCH:  # the command is max(T, 0) and the torques, mixed by the vehicle
        for i in range(n):
            if thrust[i] < 0.0:
                thrust[i] = 0.0
        allocation.rotor_speeds(mixer, thrust, torque, T.column(h, TOP), speeds)
    else:  # the law's own mixer: the command is the rotor speeds
        mixed_speeds(mixer, thrust, torque, T.column(h, OMEGA_MAX), speeds)
    T.rotors_into_ctrl(h, speeds, carray(_i64(h[CTRL_INDEX]), (n, 4)),
                       carray(_u8(h[CRASHED]), h[C_NQUAD]), carray(_i64(h[QUAD_ROW]), n))


@njit(cache=True)
def _tick(block, t, phase):
    h = T.header(block, len(OWN))
    k = T.phase_row(h, t, phase)  # (the messages carry the navigation fields only)
    if k < 0:
        return
    R.heard_targets(h, k, t)  # followers: their slots from what they heard
    cascade_act(h, k)
    T.done(h, k, t)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t, int64 phase)``: (cfunc, its
    address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64, types.int64), cache=True)
        def quadrotor_tick(block, t, phase):
            _tick(block, t, phase)

    return quadrotor_tick, quadrotor_tick.address
