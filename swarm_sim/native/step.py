"""MuJoCo's passive callback as compiled code: one C function for the process, one parameter
block per world, no Python in the physics step.

How a world is found: every world's model reserves two ``userdata`` slots; the world writes a
marker and the address of its parameter block (an int64 array of counts and array addresses)
there. The callback (a numba ``cfunc``) reads ``d->userdata``; a model without the marker (any
other model, or one being compiled) is left alone, and a block refuses an ``mjData`` other than
the one it was made for, so a copied ``mjData`` gets no forces rather than another's.

The block points at MuJoCo's own arrays (``xpos``, ``xmat``, ``qvel``, ``act``, ``ctrl``, ``M``,
``qfrc_passive``: fixed for the life of an ``mjData``) and at the vehicle groups' parameter
arrays (the same arrays the numpy reference reads: one source of truth for the coefficients).
After the forces, ``mj_factorM`` is called through its address in the block, as the added mass
went into ``d.M`` after MuJoCo factored it.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import glob
import os
from collections import namedtuple

import mujoco
from llvmlite import ir
from numba import carray, cfunc, njit, types
from numba.extending import intrinsic

from swarm_sim.native import kernels as K
from swarm_sim.native import sea
from swarm_sim.native.layout import layout

MAGIC = 0x53574152_4D53494D  # "SWARMSIM": marks a model's userdata as ours
USERDATA_SLOTS = 3  # <size nuserdata>: [marker, address of the parameter block, control block]

# header of the parameter block: counts, then one address per array (ARRAYS, in order)
(H_DATA, H_FACTOR, H_NBODY, H_NV, H_NA, H_NU, H_NM, H_N, H_NMAR, H_NPROP, H_NQUAD, H_NDIST,
 H_NDRAW, H_NDEPTH, H_NR, H_NP, H_NROWS, H_NTERMS, H_NSCRATCH, H_NWAVE, H_NVERT, H_NFACE,
 H_NSAMPLE, H_NNODE, HEADER) = range(25)
ARRAYS = (
    # MuJoCo's data
    "xpos", "xmat", "qvel", "act", "ctrl", "M", "qfrc",
    # every vehicle
    "body", "dof", "wrench", "world_force", "disturbance_body", "disturbance_world",
    # marine
    "m_index", "m_body", "m_dof", "c_start", "c_factors", "c_value", "m_MA",
    "m_volume_scale", "m_wet_volume", "m_fin_act", "m_M_addr",
    "p_vehicle", "p_act", "p_pos", "p_unit", "p_torque_unit",
    "p_kpos", "p_kneg", "p_kq", "t_flat", "t_shape", "m_base0", "m_h0", "m_inv_dh", "m_deep",
    "roll_grid", "pitch_grid", "current_uniform", "current_depths", "current_velocities",
    "m_fx", "p_fx", "hull_verts", "hull_faces", "m_head", "m_deck", "m_samples", "m_grid", "m_nodes",
    "waves", "m_sea", "p_sea",
    # quadrotors
    "q_index", "q_body", "q_dof", "q_B", "q_rotor_act", "q_rotor_ctrl", "q_rotor_axis",
    "q_c_rotor", "q_drag_area", "q_angular_drag", "q_wreck_volume", "q_wreck_height",
    "q_water_damping", "q_water_angular", "q_mass", "q_inertia", "q_crashed", "q_impact_time",
    "q_impact_velocity", "wind_velocity", "gust_amplitude", "q_fx", "q_rotor_pos", "q_rotor_axes",
    "q_kf",
    # disturbances
    "d_kind", "d_frame", "d_start", "d_end", "d_period", "d_phase", "d_interval", "d_amplitude",
    "d_mask", "d_draw_base", "d_draws",
    # scalars (water density, gravity, air density, gust period, timestep, water depth for the
    # waves (<= 0: deep), highest possible crest sum |a|, steepest slope sum |a| k, the error
    # the waves on a hull are interpolated to (0: evaluated every call)), the status
    # word and
    # scratch space (no allocation in the step)
    "scalars", "status", "scratch",
)
S = namedtuple("Slots", ARRAYS)(*range(HEADER, HEADER + len(ARRAYS)))  # header index of each


def _pointer(nbtype):
    @intrinsic
    def as_pointer(typingctx, address):
        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(signature.return_type))
        return types.CPointer(nbtype)(types.int64), codegen
    return as_pointer


_f64 = _pointer(types.float64)
_i64 = _pointer(types.int64)
_u8 = _pointer(types.uint8)


@intrinsic
def _address(typingctx, pointer):
    def codegen(context, builder, signature, args):
        return builder.ptrtoint(args[0], ir.IntType(64))
    return types.int64(types.voidptr), codegen


@intrinsic
def _call_mj(typingctx, function, m, d):
    """Call a ``void f(const mjModel*, mjData*)`` at address ``function``."""
    def codegen(context, builder, signature, args):
        i8p = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i8p])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fn, [builder.inttoptr(args[1], i8p), builder.inttoptr(args[2], i8p)])
        return context.get_dummy_value()
    return types.void(types.int64, types.int64, types.int64), codegen


@njit(cache=True)
def _load_i64(address):
    return carray(_i64(address), 1)[0]


@njit(cache=True)
def _load_f64(address):
    return carray(_f64(address), 1)[0]


@njit(cache=True)
def _disturbances(h, t, n, wrench, world_force, status):
    nd = h[H_NDIST]
    K.disturbance_wrench(
        t, wrench, world_force, carray(_i64(h[S.d_kind]), nd),
        carray(_i64(h[S.d_frame]), nd), carray(_f64(h[S.d_start]), nd),
        carray(_f64(h[S.d_end]), nd), carray(_f64(h[S.d_period]), nd),
        carray(_f64(h[S.d_phase]), nd), carray(_f64(h[S.d_interval]), nd),
        carray(_f64(h[S.d_amplitude]), (nd, 6)), carray(_f64(h[S.d_mask]), (nd, n)),
        carray(_i64(h[S.d_draw_base]), nd),
        carray(_f64(h[S.d_draws]), (nd, h[H_NDRAW], n, 6)), status)


@njit(cache=True)
def _quadrotors(h, t, xpos, xmat, qvel, act, ctrl, wrench, scalars, scratch, wind):
    nq = h[H_NQUAD]
    K.quadrotor_wrench(
        t, scalars[4], xpos, xmat, qvel, act, ctrl, wrench,
        carray(_i64(h[S.q_index]), nq), carray(_i64(h[S.q_body]), nq),
        carray(_i64(h[S.q_dof]), nq), carray(_f64(h[S.q_B]), (nq, 6, 4)),
        carray(_i64(h[S.q_rotor_act]), (nq, 4)), carray(_i64(h[S.q_rotor_ctrl]), (nq, 4)),
        carray(_f64(h[S.q_rotor_axis]), (nq, 3)), carray(_f64(h[S.q_c_rotor]), nq),
        carray(_f64(h[S.q_drag_area]), (nq, 3)), carray(_f64(h[S.q_angular_drag]), (nq, 3)),
        carray(_f64(h[S.q_wreck_volume]), nq), carray(_f64(h[S.q_wreck_height]), nq),
        carray(_f64(h[S.q_water_damping]), nq), carray(_f64(h[S.q_water_angular]), nq),
        carray(_f64(h[S.q_mass]), nq), carray(_f64(h[S.q_inertia]), (nq, 3)),
        carray(_u8(h[S.q_crashed]), nq), carray(_f64(h[S.q_impact_time]), nq),
        carray(_f64(h[S.q_impact_velocity]), (nq, 3)),
        scalars[2], scalars[0], scalars[1], wind, scratch)


@njit(cache=True)
def _marine(h, t, xpos, xmat, qvel, act, wrench, scalars, scratch, wind):
    nm, npr, nr, npch = h[H_NMAR], h[H_NPROP], h[H_NR], h[H_NP]
    K.marine_wrench(
        t, xpos, xmat, qvel, act, carray(_f64(h[S.M]), h[H_NM]), wrench,
        carray(_i64(h[S.m_index]), nm), carray(_i64(h[S.m_body]), nm),
        carray(_i64(h[S.m_dof]), nm),
        carray(_i64(h[S.c_start]), 6 * nm + 1), carray(_i64(h[S.c_factors]), (3, h[H_NTERMS])),
        carray(_f64(h[S.c_value]), h[H_NTERMS]),
        carray(_f64(h[S.m_MA]), (nm, 6, 6)), carray(_f64(h[S.m_volume_scale]), nm),
        carray(_f64(h[S.m_wet_volume]), nm), carray(_i64(h[S.m_fin_act]), (nm, 2)),
        carray(_i64(h[S.m_M_addr]), (nm, 21)),
        carray(_i64(h[S.p_vehicle]), npr), carray(_i64(h[S.p_act]), npr),
        carray(_f64(h[S.p_pos]), (npr, 3)), carray(_f64(h[S.p_unit]), (npr, 6)),
        carray(_f64(h[S.p_torque_unit]), (npr, 6)), carray(_f64(h[S.p_kpos]), npr),
        carray(_f64(h[S.p_kneg]), npr), carray(_f64(h[S.p_kq]), npr),
        carray(_f64(h[S.t_flat]), (h[H_NROWS], 4)), carray(_i64(h[S.t_shape]), 3),
        carray(_i64(h[S.m_base0]), nm), carray(_f64(h[S.m_h0]), nm),
        carray(_f64(h[S.m_inv_dh]), nm), carray(_f64(h[S.roll_grid]), nr),
        carray(_f64(h[S.pitch_grid]), npch), carray(_f64(h[S.m_deep]), (nm, 4)),
        scalars[0], scalars[1], carray(_f64(h[S.current_uniform]), 3),
        carray(_f64(h[S.current_depths]), h[H_NDEPTH]),
        carray(_f64(h[S.current_velocities]), (h[H_NDEPTH], 3)),
        carray(_f64(h[S.m_fx]), (nm, K.N_FX)), carray(_f64(h[S.p_fx]), (npr, K.N_PX)),
        _waves(h), scalars[5], scalars[6], scalars[7], carray(_f64(h[S.hull_verts]), (h[H_NVERT], 3)),
        carray(_i64(h[S.hull_faces]), (h[H_NFACE], 3)), carray(_f64(h[S.m_head]), h[H_NVERT]),
        carray(_f64(h[S.m_samples]), (h[H_NSAMPLE], 4)), carray(_f64(h[S.m_grid]), (nm, 6)),
        carray(_f64(h[S.m_nodes]), h[H_NNODE]), wind, scalars[2],
        carray(_f64(h[S.m_sea]), (nm, sea.N_SEA)), carray(_f64(h[S.p_sea]), (npr, 2)),
        scalars[8], scalars[4], scratch)


@njit(cache=True)
def _waves(h):
    return carray(_f64(h[S.waves]), (6, h[H_NWAVE]))


@njit(cache=True)
def _rotors(h, t, xpos, xmat, act, wrench, world_force):
    nq, nm = h[H_NQUAD], h[H_NMAR]
    K.rotor_interactions(
        t, xpos, xmat, act, wrench, world_force, carray(_i64(h[S.q_index]), nq),
        carray(_i64(h[S.q_body]), nq), carray(_u8(h[S.q_crashed]), nq),
        carray(_i64(h[S.q_rotor_act]), (nq, 4)), carray(_f64(h[S.q_rotor_pos]), (nq, 4, 3)),
        carray(_f64(h[S.q_rotor_axes]), (nq, 4, 3)), carray(_f64(h[S.q_kf]), nq),
        carray(_f64(h[S.q_fx]), (nq, K.N_QX)), _waves(h), carray(_i64(h[S.m_body]), nm),
        carray(_f64(h[S.m_deck]), (nm, K.N_DK)))


@njit(cache=True)
def run(block_address, m, d, t):
    """The whole passive step of one world at stage time t (s): the wrenches start from the
    constant disturbances, each family adds its own (views of the block's arrays are made in
    the helpers above), then qfrc_passive and, after the added mass, mj_factorM."""
    h = carray(_i64(block_address), HEADER + len(ARRAYS))
    if h[H_DATA] != d:
        return
    nb, nv, n = h[H_NBODY], h[H_NV], h[H_N]
    xpos = carray(_f64(h[S.xpos]), (nb, 3))
    xmat = carray(_f64(h[S.xmat]), (nb, 9))
    qvel = carray(_f64(h[S.qvel]), nv)
    act = carray(_f64(h[S.act]), h[H_NA])
    scalars = carray(_f64(h[S.scalars]), 8)
    scratch = carray(_f64(h[S.scratch]), h[H_NSCRATCH])
    wrench = carray(_f64(h[S.wrench]), (n, 6))
    world_force = carray(_f64(h[S.world_force]), (n, 3))
    wrench[:] = carray(_f64(h[S.disturbance_body]), (n, 6))
    world_force[:] = carray(_f64(h[S.disturbance_world]), (n, 3))
    if h[H_NDIST]:
        _disturbances(h, t, n, wrench, world_force, carray(_i64(h[S.status]), 1))
    wind = scratch[112:115]  # outside the families' own scratch
    K.wind_at(t, carray(_f64(h[S.wind_velocity]), 3), carray(_f64(h[S.gust_amplitude]), 3),
              scalars[3], wind)
    if h[H_NQUAD]:
        _quadrotors(h, t, xpos, xmat, qvel, act, carray(_f64(h[S.ctrl]), h[H_NU]), wrench,
                    scalars, scratch, wind)
        _rotors(h, t, xpos, xmat, act, wrench, world_force)
    if h[H_NMAR]:
        _marine(h, t, xpos, xmat, qvel, act, wrench, scalars, scratch, wind)
    K.apply_wrench(wrench, world_force, xmat, carray(_i64(h[S.body]), n),
                   carray(_i64(h[S.dof]), n), carray(_f64(h[S.qfrc]), nv))
    if h[H_NMAR]:
        _call_mj(h[H_FACTOR], m, d)


def load(notice_after: float = 2.0, stream=None) -> None:
    """Load (or, on a cold numba cache, compile) the native step now; if that takes longer than
    ``notice_after`` s, say so on ``stream`` (stderr) so a first run's pause is explained."""
    import sys
    import threading

    from swarm_sim.native import cache_dir

    stream = stream or sys.stderr
    timer = threading.Timer(notice_after, lambda: print(
        "compiling swarm-sim's native physics step (once per version of the native code and cache "
        f"folder, about 30 s; cached in {cache_dir()}) ...",
        file=stream, flush=True))
    timer.daemon = True
    timer.start()
    try:
        callback()
    finally:
        timer.cancel()


@functools.cache
def callback():
    """The process's compiled ``mjcb_passive`` (made once: it bakes in the struct offsets)."""
    where = layout()
    nuser, userdata, time = where.model_nuserdata, where.data_userdata, where.data_time

    from swarm_sim.native import cached_here

    with cached_here():  # with the other native functions: recompiled when any of them changes
        @cfunc(types.void(types.voidptr, types.voidptr), cache=True)  # cached per offsets
        def passive(m, d):
            mi, di = _address(m), _address(d)
            if _load_i64(mi + nuser) < USERDATA_SLOTS:
                return
            ud = _load_i64(di + userdata)
            if _load_i64(ud) != MAGIC:
                return
            run(_load_i64(ud + 8), mi, di, _load_f64(di + time))

    return passive


@functools.cache
def _factor_m_address() -> int:
    """Address of MuJoCo's ``mj_factorM`` in the library the bindings loaded."""
    here = os.path.dirname(mujoco.__file__)
    names = sorted(glob.glob(os.path.join(here, "libmujoco*")) + glob.glob(os.path.join(here, "mujoco*.dll")))
    if not names:
        raise RuntimeError(f"the MuJoCo shared library was not found next to {mujoco.__file__}")
    lib = ctypes.CDLL(names[0])
    return ctypes.cast(lib.mj_factorM, ctypes.c_void_p).value



def install() -> None:
    """Make the compiled callback MuJoCo's ``mjcb_passive`` (if another is set, it is replaced).

    It stays installed: it leaves every model that is not a swarm-sim world alone, and models
    compile with it installed (it is not Python). The numpy reference path installs its own
    dispatcher only while it steps and restores this one after.
    """
    fn = callback().ctypes
    if mujoco.get_mjcb_passive() is not fn:
        mujoco.set_mjcb_passive(fn)


@contextlib.contextmanager
def installed():
    """:func:`install` for a block (kept installed after it)."""
    install()
    yield
