"""The samples of a run taken in compiled code: inside MuJoCo's step (from the control
callback, :mod:`swarm_sim.native.control`, between two wake-ups of the runner) and by the
runner at its own instants, with the same function, into one ring of preallocated columns.

A sample at step s (time t = ``d->time``) holds every vehicle's kinematic row
(:func:`swarm_sim.native.kinematics.states`), the controls acting over the step from t (the
laws' commands; a ditched drone's rotors read 0, as the passive step switches them off before
the actuation: the runner's sample at its instant does the same), the actuators' states,
each vehicle's contacts with other vehicles' hulls and whether it has ditched, each compiled
radio network's running counts (sent, delivered, dropped, late, bits transmitted) and, per
native group, how many ticks it has done (the Python side reads the signals of its newest tick
from the group's ring). The contacts and ditchings are those of the
*last* step, as Python sees them after stepping to t: inside the step the callback counts them
at step s - 1 (after that step's collisions and passive forces) and keeps them for the sample.

Block layout (int64): :data:`COUNTS` counts, then the addresses of :data:`ARRAYS`. ``cursor``
is [next sample step, samples taken, status, the step whose contacts are held]; status 1: a
sample step found no contacts held (a bug: the callback runs at every step). The ring is not
checked here: the runner drains it at least every ``capacity // 2`` samples and checks that
none was overwritten.
"""

from __future__ import annotations

import math

from numba import carray, njit, types

from swarm_sim.native import kinematics
from swarm_sim.native import radio as R
from swarm_sim.native.step import _f64, _i64, _pointer, _u8

_i32 = _pointer(types.int32)

(S_N, S_NQ, S_NV, S_NU, S_NA, S_K, S_CAP, S_EVERY, S_NG, S_NQUAD, S_NGEOM, S_NCON, S_CONTACT,
 S_CSIZE, S_CGEOM, S_DATA, S_RADIO, COUNTS) = range(18)
ARRAYS = ("cursor", "scalars", "qpos", "qvel", "ctrl", "act", "qpos_adr", "dof_adr",
          "geom_vehicle", "crashed", "quad_rows", "rotor_ctrl", "group_cursors", "held_crashed",
          "held_contacts", "out_t", "out_table", "out_ctrl", "out_act", "out_crashed",
          "out_contacts", "out_comms", "out_done")
(CURSOR, SCALARS, QPOS, QVEL, CTRL, ACT, QPOS_ADR, DOF_ADR, GEOM_VEHICLE, CRASHED, QUAD_ROWS,
 ROTOR_CTRL, GROUP_CURSORS, HELD_CRASHED, HELD_CONTACTS, OUT_T, OUT_TABLE, OUT_CTRL, OUT_ACT, OUT_CRASHED,
 OUT_CONTACTS, OUT_COMMS, OUT_DONE) = range(COUNTS, COUNTS + len(ARRAYS))
CUR_NEXT, CUR_TAKEN, CUR_STATUS, CUR_HELD, CURSOR_SIZE = range(5)
COMMS = 5  # per network: sent, delivered, dropped, late, bits transmitted (the comms' SERIES)
TOTALS = 5  # the compiled radio's running totals per network: sent, delivered, dropped, bits, late
GROUP_DONE = 1  # a native group's cursor field of the ticks it has done (tick_common.CUR_DONE)


@njit(cache=True)
def header(address):
    return carray(_i64(address), COUNTS + len(ARRAYS))


@njit(cache=True)
def _count(h, crashed, contacts):
    """Each vehicle's contacts with another vehicle's hull in MuJoCo's contact array now, and
    whether it has ditched (both (N,) floats)."""
    n = h[S_N]
    for i in range(n):
        crashed[i] = 0.0
        contacts[i] = 0.0
    nquad = h[S_NQUAD]
    if nquad:
        flags, rows = carray(_u8(h[CRASHED]), nquad), carray(_i64(h[QUAD_ROWS]), nquad)
        for j in range(nquad):
            if flags[j] != 0:
                crashed[rows[j]] = 1.0
    ncon = carray(_i32(h[S_DATA] + h[S_NCON]), 1)[0]
    if ncon == 0:
        return
    owner = carray(_i64(h[GEOM_VEHICLE]), h[S_NGEOM])
    base, size, at = carray(_i64(h[S_DATA] + h[S_CONTACT]), 1)[0], h[S_CSIZE], h[S_CGEOM]
    for c in range(ncon):
        geom = carray(_i32(base + c * size + at), 2)
        a, b = owner[geom[0]], owner[geom[1]]
        if a >= 0 and b >= 0 and a != b:
            contacts[a] += 1.0
            contacts[b] += 1.0


@njit(cache=True)
def _row(h, t, crashed, contacts):
    """One sample at t (s) into the ring's next row (the contacts and ditchings given)."""
    cur = carray(_i64(h[CURSOR]), CURSOR_SIZE)
    cap, n = h[S_CAP], h[S_N]
    k = cur[CUR_TAKEN] % cap
    carray(_f64(h[OUT_T]), cap)[k] = t
    kinematics.states(carray(_f64(h[QPOS]), h[S_NQ]), carray(_f64(h[QVEL]), h[S_NV]),
                      carray(_i64(h[QPOS_ADR]), n), carray(_i64(h[DOF_ADR]), n),
                      carray(_f64(h[OUT_TABLE]), (cap, n, kinematics.WIDTH))[k])
    nu, na = h[S_NU], h[S_NA]
    ctrl, out_ctrl = carray(_f64(h[CTRL]), nu), carray(_f64(h[OUT_CTRL]), (cap, nu))[k]
    for j in range(nu):
        out_ctrl[j] = ctrl[j]
    if na:
        act, out_act = carray(_f64(h[ACT]), na), carray(_f64(h[OUT_ACT]), (cap, na))[k]
        for j in range(na):
            out_act[j] = act[j]
    out_crashed = carray(_f64(h[OUT_CRASHED]), (cap, n))[k]
    out_contacts = carray(_f64(h[OUT_CONTACTS]), (cap, n))[k]
    for i in range(n):
        out_crashed[i] = crashed[i]
        out_contacts[i] = contacts[i]
    K = h[S_K]
    if h[S_RADIO] != 0 and K:
        totals = carray(_i64(R.header(h[S_RADIO])[R.TOTALS]), (K, TOTALS))
        comms = carray(_f64(h[OUT_COMMS]), (cap, K, COMMS))[k]
        for net in range(K):
            comms[net, 0], comms[net, 1] = totals[net, 0], totals[net, 1]
            comms[net, 2], comms[net, 3], comms[net, 4] = totals[net, 2], totals[net, 4], totals[net, 3]
    ng = h[S_NG]
    if ng:
        cursors, done = carray(_i64(h[GROUP_CURSORS]), ng), carray(_i64(h[OUT_DONE]), (cap, ng))[k]
        for g in range(ng):
            done[g] = carray(_i64(cursors[g]), GROUP_DONE + 1)[GROUP_DONE]
    cur[CUR_TAKEN] += 1
    return k


@njit(cache=True)
def in_step(h, t):
    """From MuJoCo's control callback at t (s): the contacts held for the sample of the next
    step, or the sample due now (with the contacts held at the last step)."""
    cur = carray(_i64(h[CURSOR]), CURSOR_SIZE)
    if cur[CUR_STATUS] != 0:
        return
    s = int(math.floor(t / carray(_f64(h[SCALARS]), 1)[0] + 0.5))
    nxt = cur[CUR_NEXT]
    if s == nxt:
        if cur[CUR_HELD] != nxt:
            cur[CUR_STATUS] = 1
            return
        n = h[S_N]
        _row(h, t, carray(_f64(h[HELD_CRASHED]), n), carray(_f64(h[HELD_CONTACTS]), n))
        cur[CUR_NEXT] = nxt + h[S_EVERY]
        nxt = cur[CUR_NEXT]
    if s == nxt - 1:  # this step's contacts are what the next sample sees as "the last step's"
        n = h[S_N]
        _count(h, carray(_f64(h[HELD_CRASHED]), n), carray(_f64(h[HELD_CONTACTS]), n))
        cur[CUR_HELD] = nxt


@njit(cache=True)
def now(h, t, step):
    """From the runner at its instant (step ``step``, t s, after stepping there): the sample,
    with MuJoCo's contacts as the last step left them; returns its ring row."""
    cur = carray(_i64(h[CURSOR]), CURSOR_SIZE)
    n = h[S_N]
    crashed, contacts = carray(_f64(h[HELD_CRASHED]), n), carray(_f64(h[HELD_CONTACTS]), n)
    _count(h, crashed, contacts)
    k = _row(h, t, crashed, contacts)
    nquad = h[S_NQUAD]
    if nquad:  # the controls acting over the next step: a ditched drone's rotors are off there
        flags, rows = carray(_u8(h[CRASHED]), nquad), carray(_i64(h[QUAD_ROWS]), nquad)
        rotors = carray(_i64(h[ROTOR_CTRL]), (nquad, 4))
        table = carray(_f64(h[OUT_TABLE]), (h[S_CAP], h[S_N], kinematics.WIDTH))[k]
        ctrl = carray(_f64(h[OUT_CTRL]), (h[S_CAP], h[S_NU]))[k]
        for j in range(nquad):
            if flags[j] != 0 or table[rows[j], kinematics.POS + 2] < 0.0:
                for r in range(4):
                    ctrl[rotors[j, r]] = 0.0
    cur[CUR_NEXT] = step + h[S_EVERY]  # (the callback holds its contacts at the step before)
    cur[CUR_HELD] = -1
    return k
