"""What every compiled control tick shares (:mod:`swarm_sim.native.quadrotor_tick`,
:mod:`swarm_sim.native.usv_tick`): the head of its block, whether it is due, the members'
navigation measurement, and the bookkeeping of a tick done.

A tick runs in two phases, as the Python path's instant does: *observe* (the members measure
themselves; their messages' fields, and what the law adds to them from its state before this
tick, are written for the radio) and *act* (the law, its command into ``ctrl``). Between the
two, the caller puts the messages on the air and delivers what is due (MuJoCo's callback and
the runner alike), so a follower acts on what its leader sent at the same instant where the
network has no delay, as the Python path's vehicles do (they broadcast while observing). Where
every network delays its messages, nothing sent at a step is due at it, and MuJoCo's callback
runs each tick whole (``WHOLE``: one call), with the same results.

A tick's block is ``COUNTS`` counts (the common ones, up to three of the law's own, the
address of the compiled radio's block, 0 without, and the width of the law's payload), then
the addresses of the :data:`COMMON` arrays, then those of the law's own arrays. Inputs and
outputs of tick k live in row ``k % capacity`` of each ring buffer. ``cursor`` is [next step
due, ticks done, ticks prepared, status, called by the runner (1) or by MuJoCo (0), ticks whose
messages went to compiled radio (:mod:`swarm_sim.native.radio`), ticks observed]; status 0
is good, 1 no inputs were prepared, 2 the prepared time is not ``d->time``, 3 a due step was
missed: the runner raises on any of them (a bug, never a user's error).

The measurement is the Python path's, with its own compiled functions in its order: the
members' states from ``qpos``/``qvel`` (:func:`swarm_sim.native.kinematics.states`), then their
biases and the noise the runner drew ahead from each sensor's generator
(:func:`swarm_sim.native.sensing.measure_rows`).
"""

from __future__ import annotations

import math

from numba import carray, njit

from swarm_sim.native import kinematics, sensing
from swarm_sim.native.step import _f64, _i64

C_N, C_EVERY, C_CAP, C_NQ, C_NV, C_NU, C_NSIG, C_LAW, C_RADIO, C_PAYLOAD, COUNTS = (
    0, 1, 2, 3, 4, 5, 6, 7, 10, 11, 12)
COMMON = (
    "cursor", "scalars", "qpos", "qvel", "ctrl", "qpos_adr", "dof_adr", "table", "bias",
    "heading_bias", "tick_time", "noise", "valid", "tp", "tv", "ta", "th", "rpy", "vel_body",
    "omega", "out_t", "out_pos", "out_vel", "out_heading", "out_signals", "senders",
    "world_rows", "leaders", "slot_modes", "out_payload",
)
(CURSOR, SCALARS, QPOS, QVEL, CTRL, QPOS_ADR, DOF_ADR, TABLE, BIAS, HEADING_BIAS, TICK_TIME,
 NOISE, VALID, TP, TV, TA, TH, RPY, VEL_BODY, OMEGA, OUT_T, OUT_POS, OUT_VEL, OUT_HEADING,
 OUT_SIGNALS, SENDERS, WORLD_ROWS, LEADERS, SLOT_MODES, OUT_PAYLOAD) = range(COUNTS, COUNTS + len(COMMON))
LAW = COUNTS + len(COMMON)  # the first of the law's own arrays
CUR_NEXT, CUR_DONE, CUR_PREPARED, CUR_STATUS, CUR_BY_RUNNER, CUR_RADIO, CUR_OBSERVED, CURSOR_SIZE = (
    range(8))
OBSERVE, ACT, WHOLE = 0, 1, 2  # a tick's phases, or both at once
# a world's control block (swarm_sim.native.control): [mjData address, groups, radio block
# address (0: none), sampler block address (0: none), whether the ticks run in two phases
# (a network delivers at the instant of sending), whether the world is stepping (1: inside
# World.step; another caller's mj_forward or mj_step, a viewer's, runs no tick), the faults'
# conditions' block (swarm_sim.native.watch; 0: none), then per group its tick's address and
# its block's address]
CB_DATA, CB_GROUPS, CB_RADIO, CB_SAMPLER, CB_SPLIT, CB_ON, CB_WATCH, CB_FIRST, MAX_GROUPS = (
    0, 1, 2, 3, 4, 5, 6, 7, 64)
CB_SIZE = CB_FIRST + 2 * MAX_GROUPS


def order(own: tuple[str, ...]) -> tuple[str, ...]:
    """The names of a tick's arrays in block order: the common ones, then the law's."""
    return COMMON + own


@njit(cache=True)
def header(block, n_own):
    return carray(_i64(block), LAW + n_own)


@njit(cache=True)
def wants(block, t, phase):
    """Whether the group's tick (its block's address) has something to do at t (s) in this
    phase: its due step reached (observe: the tick itself then says whether it is due, or
    missed), or an observed tick waiting to act. MuJoCo's callback asks before calling, so
    most steps call no tick at all."""
    h = carray(_i64(block), LAW)
    cur = carray(_i64(h[CURSOR]), CURSOR_SIZE)
    if phase == ACT:
        return cur[CUR_OBSERVED] > cur[CUR_DONE]
    scalars = carray(_f64(h[SCALARS]), 2)
    return int(math.floor(t / scalars[1] + 0.5)) >= cur[CUR_NEXT]


@njit(cache=True)
def observed_row(h, t):
    """The observe phase of the tick due at t (s): its ring row with the members measured and
    its messages' time and headings written (the law adds its payload), or -1 (not due, already
    observed, or a status set)."""
    cur = carray(_i64(h[CURSOR]), CURSOR_SIZE)
    scalars = carray(_f64(h[SCALARS]), 2)  # law period (s), physics timestep (s)
    s = int(math.floor(t / scalars[1] + 0.5))
    if s < cur[CUR_NEXT] or cur[CUR_STATUS] != 0 or cur[CUR_OBSERVED] > cur[CUR_DONE]:
        return -1
    if s > cur[CUR_NEXT]:
        cur[CUR_STATUS] = 3
        return -1
    if cur[CUR_DONE] >= cur[CUR_PREPARED]:
        cur[CUR_STATUS] = 1
        return -1
    cap = h[C_CAP]
    k = cur[CUR_DONE] % cap
    if carray(_f64(h[TICK_TIME]), cap)[k] != t:
        cur[CUR_STATUS] = 2
        return -1
    measure(h, k)
    n = h[C_N]
    rpy = carray(_f64(h[RPY]), (n, 3))
    heading = carray(_f64(h[OUT_HEADING]), (cap, n))[k]
    for i in range(n):
        heading[i] = rpy[i, 2]
    carray(_f64(h[OUT_T]), cap)[k] = t
    cur[CUR_OBSERVED] += 1
    return k


@njit(cache=True)
def phase_rows(h, t, phase):
    """A tick's phase at t (s): the observe phase where asked, then (the ring row just observed
    or -1, the ring row of the tick to act on or -1: nothing to act on in this phase). A law
    that adds a payload to its messages writes it into the observed row before it acts."""
    observed = -1
    if phase != ACT:
        observed = observed_row(h, t)
        if phase == OBSERVE:
            return observed, -1
    return observed, acting_row(h, t)


@njit(cache=True)
def phase_row(h, t, phase):
    """:func:`phase_rows`' row to act on, for a law that adds nothing to its messages."""
    return phase_rows(h, t, phase)[1]


@njit(cache=True)
def acting_row(h, t):
    """The ring row of the tick observed at t (s) and not yet acted on, or -1."""
    cur = carray(_i64(h[CURSOR]), CURSOR_SIZE)
    if cur[CUR_OBSERVED] != cur[CUR_DONE] + 1 or cur[CUR_STATUS] != 0:
        return -1
    cap = h[C_CAP]
    k = cur[CUR_DONE] % cap
    if carray(_f64(h[OUT_T]), cap)[k] != t:
        return -1
    return k


@njit(cache=True)
def payload(h, k):
    """The (n, width) payload rows of tick k's messages (what the law adds)."""
    return carray(_f64(h[OUT_PAYLOAD]), (h[C_CAP], h[C_N], max(h[C_PAYLOAD], 1)))[k]


@njit(cache=True)
def measure(h, k):
    """The members' navigation measurement into ring row k (position, velocity) and the
    scratch rows (rpy, body velocity, body rates)."""
    n, cap = h[C_N], h[C_CAP]
    table = carray(_f64(h[TABLE]), (n, kinematics.WIDTH))
    kinematics.states(carray(_f64(h[QPOS]), h[C_NQ]), carray(_f64(h[QVEL]), h[C_NV]),
                      carray(_i64(h[QPOS_ADR]), n), carray(_i64(h[DOF_ADR]), n), table)
    sensing.measure_rows(table, carray(_f64(h[BIAS]), (n, 3)), carray(_f64(h[HEADING_BIAS]), n),
                         carray(_f64(h[NOISE]), (cap, n, 4, 3))[k],
                         carray(_f64(h[OUT_POS]), (cap, n, 3))[k],
                         carray(_f64(h[OUT_VEL]), (cap, n, 3))[k], carray(_f64(h[RPY]), (n, 3)),
                         carray(_f64(h[VEL_BODY]), (n, 3)), carray(_f64(h[OMEGA]), (n, 3)))


@njit(cache=True)
def done(h, k, t):
    """Tick k at t (s) has acted: the next due step set."""
    cur = carray(_i64(h[CURSOR]), CURSOR_SIZE)
    scalars = carray(_f64(h[SCALARS]), 2)
    cur[CUR_NEXT] = int(math.floor(t / scalars[1] + 0.5)) + h[C_EVERY]
    cur[CUR_DONE] += 1


@njit(cache=True)
def rotors_into_ctrl(h, speeds, index, crashed, row):
    """A quadrotor group's rotor speeds (n, 4, rad/s) into ``ctrl`` at ``index`` (n, 4); inside
    mj_step the passive forces have already switched a ditched drone's rotors off for this step
    (``crashed`` by quadrotor, ``row``: each member's): they stay off, as a command written
    before the step would have left them."""
    ctrl = carray(_f64(h[CTRL]), h[C_NU])
    inside = by_mujoco(h)
    for i in range(h[C_N]):
        off = inside and crashed[row[i]] != 0
        for r in range(4):
            ctrl[index[i, r]] = 0.0 if off else speeds[i, r]


@njit(cache=True)
def by_mujoco(h):
    """Whether MuJoCo's callback runs this tick (not the runner)."""
    return carray(_i64(h[CURSOR]), CURSOR_SIZE)[CUR_BY_RUNNER] == 0


@njit(cache=True)
def ring(h, slot, width):
    """A (capacity, n, width) ring buffer of the block."""
    return carray(_f64(h[slot]), (h[C_CAP], h[C_N], width))


@njit(cache=True)
def rows(h, slot, width):
    """An (n, width) array of the block."""
    return carray(_f64(h[slot]), (h[C_N], width))


@njit(cache=True)
def column(h, slot):
    """An (n,) array of the block."""
    return carray(_f64(h[slot]), h[C_N])
