"""MuJoCo's control callback as compiled code: the laws of native control groups tick inside
``mj_step``, with no Python between two wake-ups of the runner.

How a world's laws are found: the world's ``d->userdata`` holds, beside the passive step's marker
and block (:mod:`swarm_sim.native.step`), the address of a *control block* in slot 2: an int64
array ``[data address, number of groups, radio block address (0: none), sampler block address
(0: none), two phases or one, stepping, faults' conditions block (0: none), (tick address, group
block address) per group]`` (:mod:`swarm_sim.native.tick_common`'s ``CB_*``). The callback (one
numba ``cfunc`` for the process, installed as ``mjcb_control``) runs only while
:meth:`World.step` steps (another caller's ``mj_forward``, a viewer's, runs no tick); it reads
the block, cuts the links of a blackout whose condition holds now (:mod:`swarm_sim.native.watch`),
delivers what compiled radio
(:mod:`swarm_sim.native.radio`) has due, calls each group's tick function, itself a ``cfunc``
``void tick(int64 block, double t, int64 phase)`` compiled for one law (e.g.
:mod:`swarm_sim.native.quadrotor_tick`), through its address: every group's observe phase,
then the ticks' messages on the air and what is due at once delivered, then every group's act
phase (:mod:`swarm_sim.native.tick_common`: the Python path's instant, whose vehicles broadcast
while observing and act on what was delivered after; where no network delivers at the instant
of sending, each tick whole, then the messages); last it takes the run's sample if one is due
(:mod:`swarm_sim.native.sampler`). A model
without the marker, a control slot of 0 or a block made for another ``mjData`` is left alone.

MuJoCo calls ``mjcb_control`` once per ``mj_step`` under Euler and implicitfast (in
``mj_forward``, after the passive forces and before the actuation), so a tick sees the state at
``d->time`` and its controls act from that step on: the zero-order hold of a control tick taken
before the step. Each group's tick decides itself whether it is due (its block holds the next
step at which it is, so a second call at the same time does nothing).

Group blocks (:class:`GroupBlock`) are int64 arrays of counts followed by the addresses of the
arrays a tick reads and writes, in an order the tick's module names; the block keeps a
reference to each array so none is freed while it is in use.
"""

from __future__ import annotations

import functools

import mujoco
import numpy as np
from llvmlite import ir
from numba import carray, cfunc, types
from numba.extending import intrinsic

from swarm_sim.native import radio as R
from swarm_sim.native import sampler as SM
from swarm_sim.native import step as S
from swarm_sim.native import tick_common as T
from swarm_sim.native import watch as W
from swarm_sim.native.layout import layout

CONTROL_SLOT = 2  # d->userdata[2]: the address of the world's control block (0: none)
MAX_GROUPS = T.MAX_GROUPS


@intrinsic
def _call_tick(typingctx, function, block, t, phase):
    """Call a ``void f(int64 block, double t, int64 phase)`` at address ``function``."""
    def codegen(context, builder, signature, args):
        i64 = ir.IntType(64)
        fnty = ir.FunctionType(ir.VoidType(), [i64, ir.DoubleType(), i64])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fn, [args[1], args[2], args[3]])
        return context.get_dummy_value()
    return types.void(types.int64, types.int64, types.float64, types.int64), codegen


@functools.cache
def callback():
    """The process's compiled ``mjcb_control`` (made once: it bakes in the struct offsets)."""
    where = layout()
    nuser, userdata, time = where.model_nuserdata, where.data_userdata, where.data_time

    from swarm_sim.native import cached_here

    with cached_here():
        @cfunc(types.void(types.voidptr, types.voidptr), cache=True)
        def control(m, d):
            mi, di = S._address(m), S._address(d)
            if S._load_i64(mi + nuser) <= CONTROL_SLOT:
                return
            ud = S._load_i64(di + userdata)
            if S._load_i64(ud) != S.MAGIC:
                return
            block = S._load_i64(ud + 8 * CONTROL_SLOT)
            if block == 0:
                return
            h = carray(S._i64(block), T.CB_SIZE)
            if h[T.CB_DATA] != di or h[T.CB_ON] == 0:
                return
            t = S._load_f64(di + time)
            radio = h[T.CB_RADIO]
            watch = h[T.CB_WATCH]
            if watch != 0 and radio != 0:  # faults whose condition holds now cut their links
                W.look(W.header(watch), t, R.header(radio))
            if radio != 0:  # what is due by now into the inboxes the followers read
                R.deliver(R.header(radio), t)
            ng, split = h[T.CB_GROUPS], h[T.CB_SPLIT] != 0
            first = T.OBSERVE if split else T.WHOLE
            for g in range(ng):
                if T.wants(h[T.CB_FIRST + 2 * g + 1], t, T.OBSERVE):
                    _call_tick(h[T.CB_FIRST + 2 * g], h[T.CB_FIRST + 2 * g + 1], t, first)
            if radio != 0:  # the ticks' messages on the air, in the Python path's order; what
                # a network without delay has due at once is delivered before the laws act,
                # as the Python path delivers after its instant's messages
                if R.pump(R.header(radio), h):
                    R.deliver(R.header(radio), t)
            if split:
                for g in range(ng):
                    if T.wants(h[T.CB_FIRST + 2 * g + 1], t, T.ACT):
                        _call_tick(h[T.CB_FIRST + 2 * g], h[T.CB_FIRST + 2 * g + 1], t, T.ACT)
            sampler = h[T.CB_SAMPLER]
            if sampler != 0:  # after the ticks: their controls and messages are in the sample
                SM.in_step(SM.header(sampler), t)

    return control


def install() -> None:
    """Make the compiled callback MuJoCo's ``mjcb_control`` (if another is set, it is replaced).
    It stays installed: it leaves every model that is not a swarm-sim world with native groups
    alone."""
    fn = callback().ctypes
    if mujoco.get_mjcb_control() is not fn:
        mujoco.set_mjcb_control(fn)


class GroupBlock:
    """An int64 header: ``counts`` first, then the address of each named array in ``order``."""

    def __init__(self, counts, arrays: dict[str, np.ndarray], order: tuple[str, ...]):
        self.arrays = {}
        self.header = np.zeros(len(counts) + len(order), np.int64)
        self.header[:len(counts)] = counts
        for k, name in enumerate(order):
            a = arrays[name]
            if not a.flags.c_contiguous:
                raise RuntimeError(f"native control: array {name!r} must be contiguous")
            self.arrays[name] = a  # kept alive with the block
            self.header[len(counts) + k] = a.ctypes.data
        self.address = int(self.header.ctypes.data)


class ControlBlock:
    """The ticks of one world's native groups, found by the callback through ``d->userdata``."""

    def __init__(self, data, ticks: list[tuple[int, GroupBlock]], radio: int = 0,
                 split: bool = False):
        if len(ticks) > MAX_GROUPS:
            raise ValueError(f"at most {MAX_GROUPS} native control groups in a world")
        self.data = data
        self.blocks = [b for _, b in ticks]  # kept alive with the header
        self.header = np.zeros(T.CB_SIZE, np.int64)
        self.header[[T.CB_DATA, T.CB_GROUPS, T.CB_RADIO, T.CB_SPLIT]] = (
            data._address, len(ticks), radio, int(split))
        for g, (fn, block) in enumerate(ticks):
            at = T.CB_FIRST + 2 * g
            self.header[at], self.header[at + 1] = fn, block.address
        self.address = int(self.header.ctypes.data)

    def stepping(self, on: bool) -> None:
        """Whether the world is stepping now: the callback runs the ticks only then (a viewer's
        own mj_forward, or World.forward, leaves them to the runner)."""
        self.header[T.CB_ON] = int(on)

    def watch(self, address: int) -> None:
        """The faults' conditions' block (:mod:`swarm_sim.native.watch`) the callback looks at
        before each step's ticks, or 0: none."""
        self.header[T.CB_WATCH] = address

    def take_samples(self, address: int) -> None:
        """The samples' block (:class:`swarm_sim.runtime.samples.SampleRing`) the callback
        writes into, or 0: the runner takes every sample itself."""
        self.header[T.CB_SAMPLER] = address

    def attach(self) -> None:
        """Write the block's address into ``d->userdata[2]`` and install the callback."""
        install()
        self.data.userdata.view(np.int64)[CONTROL_SLOT] = self.header.ctypes.data

    def detach(self) -> None:
        """No native ticks in this data any more (its laws run in Python, or the run ended)."""
        ud = self.data.userdata.view(np.int64)
        if ud[CONTROL_SLOT] == self.header.ctypes.data:
            ud[CONTROL_SLOT] = 0
