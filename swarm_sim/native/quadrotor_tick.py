"""One control tick of a group of quadrotors flown by the cascaded PID (``quadrotor_pid``), in
compiled code, called by MuJoCo's control callback (:mod:`swarm_sim.native.control`) or by the
runner at its own instants.

A tick does what the Python path's instant does for the group, in the same order and with the
same compiled functions, so its results are the Python path's bit for bit: the members' states
from ``qpos``/``qvel`` (:func:`swarm_sim.native.kinematics.states`), the navigation measurement
with its biases and the noise the runner drew ahead from each sensor's generator
(:func:`swarm_sim.native.sensing.measure_rows`), the targets the runner tabulated ahead from
each member's path, the law (:func:`swarm_sim.controllers.quadrotor_cascade.cascade_rows`,
Mellinger & Kumar 2011, eq. 6-8), the rotor speeds (the vehicles' mixers, or the law's nominal
one), written into ``ctrl``. What the runner needs afterwards (the messages' fields, the
commands, the signals) goes into ring buffers of ``capacity`` ticks that it drains at its next
wake-up.

Inputs and outputs of tick k live in row ``k % capacity`` of each buffer. ``cursor`` is
[next step due, ticks done, ticks prepared, status, called by the runner (1) or by MuJoCo
(0)]; status 0 is good, 1 no inputs were prepared, 2 the prepared time is not ``d->time``,
3 a due step was missed: the runner raises on any of them (a bug, never a user's error).
"""

from __future__ import annotations

import functools
import math
from collections import namedtuple

from numba import carray, cfunc, njit, types

from swarm_sim.controllers.quadrotor_cascade import cascade_rows, mixed_speeds
from swarm_sim.native import allocation, kinematics, sensing
from swarm_sim.native.step import _f64, _i64, _u8

# counts at the head of the block
C_N, C_EVERY, C_CAP, C_NQ, C_NV, C_NU, C_NQUAD, C_OUTPUT, C_NSIG, COUNTS = range(10)
OUTPUT_WRENCH, OUTPUT_ROTOR_SPEEDS = 0, 1
ORDER = (
    "cursor", "scalars", "qpos", "qvel", "ctrl", "qpos_adr", "dof_adr", "table", "bias",
    "heading_bias", "tick_time", "noise", "valid", "tp", "tv", "ta", "th",
    "mass", "gravity", "kp", "kd", "ki", "lim", "zone", "i_lim", "a_max", "by_reference",
    "inertia", "k_att", "k_rate", "max_rate", "i_pos", "yaw_hold", "mixer", "top", "omega_max",
    "ctrl_index", "crashed", "quad_row", "rpy", "vel_body", "omega",
    "out_t", "out_pos", "out_vel", "out_heading", "out_thrust", "out_torque", "out_speeds",
    "out_signals",
)
A = namedtuple("Slots", ORDER)(*range(COUNTS, COUNTS + len(ORDER)))
CUR_NEXT, CUR_DONE, CUR_PREPARED, CUR_STATUS, CUR_BY_RUNNER = range(5)


@njit(cache=True)
def _tick(block, t):
    h = carray(_i64(block), COUNTS + len(ORDER))
    n, cap = h[C_N], h[C_CAP]
    cur = carray(_i64(h[A.cursor]), 5)
    scalars = carray(_f64(h[A.scalars]), 2)  # law period (s), physics timestep (s)
    s = int(math.floor(t / scalars[1] + 0.5))
    if s < cur[CUR_NEXT] or cur[CUR_STATUS] != 0:
        return
    if s > cur[CUR_NEXT]:
        cur[CUR_STATUS] = 3
        return
    if cur[CUR_DONE] >= cur[CUR_PREPARED]:
        cur[CUR_STATUS] = 1
        return
    k = cur[CUR_DONE] % cap
    if carray(_f64(h[A.tick_time]), cap)[k] != t:
        cur[CUR_STATUS] = 2
        return
    table = carray(_f64(h[A.table]), (n, kinematics.WIDTH))
    kinematics.states(carray(_f64(h[A.qpos]), h[C_NQ]), carray(_f64(h[A.qvel]), h[C_NV]),
                      carray(_i64(h[A.qpos_adr]), n), carray(_i64(h[A.dof_adr]), n), table)
    pos = carray(_f64(h[A.out_pos]), (cap, n, 3))[k]
    vel = carray(_f64(h[A.out_vel]), (cap, n, 3))[k]
    rpy = carray(_f64(h[A.rpy]), (n, 3))
    omega = carray(_f64(h[A.omega]), (n, 3))
    sensing.measure_rows(table, carray(_f64(h[A.bias]), (n, 3)), carray(_f64(h[A.heading_bias]), n),
                         carray(_f64(h[A.noise]), (cap, n, 4, 3))[k], pos, vel, rpy,
                         carray(_f64(h[A.vel_body]), (n, 3)), omega)
    thrust = carray(_f64(h[A.out_thrust]), (cap, n))[k]
    torque = carray(_f64(h[A.out_torque]), (cap, n, 3))[k]
    speeds = carray(_f64(h[A.out_speeds]), (cap, n, 4))[k]
    _law(h, n, cap, k, pos, vel, rpy, omega, scalars[0], thrust, torque,
         carray(_f64(h[A.out_signals]), (cap, n, h[C_NSIG]))[k])
    mixer = carray(_f64(h[A.mixer]), (n, 4, 4))
    if h[C_OUTPUT] == OUTPUT_WRENCH:  # the command is max(T, 0) and the torques, mixed by the vehicle
        for i in range(n):
            if thrust[i] < 0.0:
                thrust[i] = 0.0
        allocation.rotor_speeds(mixer, thrust, torque, carray(_f64(h[A.top]), n), speeds)
    else:  # the law's own mixer: the command is the rotor speeds
        _mixed(mixer, thrust, torque, carray(_f64(h[A.omega_max]), n), speeds)
    ctrl = carray(_f64(h[A.ctrl]), h[C_NU])
    index = carray(_i64(h[A.ctrl_index]), (n, 4))
    crashed = carray(_u8(h[A.crashed]), h[C_NQUAD])
    row = carray(_i64(h[A.quad_row]), n)
    for i in range(n):
        # inside mj_step the passive forces have already switched a ditched drone's rotors off
        # for this step: keep them off, as a command written before the step would have been
        off = cur[CUR_BY_RUNNER] == 0 and crashed[row[i]] != 0
        for r in range(4):
            ctrl[index[i, r]] = 0.0 if off else speeds[i, r]
    heading = carray(_f64(h[A.out_heading]), (cap, n))[k]
    for i in range(n):
        heading[i] = rpy[i, 2]
    carray(_f64(h[A.out_t]), cap)[k] = t
    cur[CUR_NEXT] = s + h[C_EVERY]
    cur[CUR_DONE] += 1


@njit(cache=True)
def _law(h, n, cap, k, pos, vel, rpy, omega, dt, thrust, torque, signals):
    cascade_rows(dt, pos, vel, rpy, omega, carray(_u8(h[A.valid]), (cap, n))[k],
                 carray(_f64(h[A.tp]), (cap, n, 3))[k], carray(_f64(h[A.tv]), (cap, n, 3))[k],
                 carray(_f64(h[A.ta]), (cap, n, 3))[k], carray(_f64(h[A.th]), (cap, n))[k],
                 carray(_f64(h[A.mass]), n), carray(_f64(h[A.gravity]), n),
                 carray(_f64(h[A.kp]), (n, 3)), carray(_f64(h[A.kd]), (n, 3)),
                 carray(_f64(h[A.ki]), (n, 3)), carray(_f64(h[A.lim]), n),
                 carray(_f64(h[A.zone]), n), carray(_f64(h[A.i_lim]), n),
                 carray(_f64(h[A.a_max]), n), carray(_u8(h[A.by_reference]), n),
                 carray(_f64(h[A.inertia]), (n, 3)), carray(_f64(h[A.k_att]), (n, 3)),
                 carray(_f64(h[A.k_rate]), (n, 3)), carray(_f64(h[A.max_rate]), (n, 3)),
                 carray(_f64(h[A.i_pos]), (n, 3)), carray(_f64(h[A.yaw_hold]), n),
                 thrust, torque, signals)


@njit(cache=True)
def _mixed(mixer, thrust, torque, omega_max, out):
    mixed_speeds(mixer, thrust, torque, omega_max, out)


@functools.cache
def tick():
    """The compiled tick, ``void tick(int64 block, double t)``: (cfunc, its address)."""
    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.int64, types.float64), cache=True)
        def quadrotor_tick(block, t):
            _tick(block, t)

    return quadrotor_tick, quadrotor_tick.address
