"""Where the fields the compiled callbacks read sit in MuJoCo's C structs, found at run time
(bytes from the struct's start).

The native passive callback receives only ``mjModel*`` and ``mjData*``. It reads ``m->nuserdata``
(to know whether a model is ours), ``d->userdata`` (where each world keeps the address of its
parameter block) and ``d->time`` (the stage time, which RK4 moves within a step). The Python
bindings do not publish struct offsets, so they are found by writing known values through the
bindings and looking for them in the struct's memory, each confirmed with a second value. This
works for any MuJoCo whose ``mjData`` has these fields, whatever their position.
"""

from __future__ import annotations

import ctypes
import functools
from dataclasses import dataclass

import mujoco
import numpy as np

_PROBE = """<mujoco><size nuserdata="{n}"/><worldbody><body><freejoint name="j"/>
<geom size="0.1"/></body></worldbody><actuator><general joint="j" dyntype="filter" dynprm="0.1"/>
</actuator></mujoco>"""
_SCAN_STEP = 4096  # bytes read at a time
_SCAN_LIMIT = 1 << 22  # give up after 4 MB: the field is not in the struct


@dataclass(frozen=True)
class Layout:
    model_nuserdata: int  # offset of mjtSize nuserdata in mjModel
    data_userdata: int  # offset of mjtNum* userdata in mjData
    data_time: int  # offset of mjtNum time in mjData


@dataclass(frozen=True)
class ContactLayout:
    data_ncon: int  # offset of int ncon in mjData
    data_contact: int  # offset of mjContact* contact in mjData
    size: int  # bytes of one mjContact
    geom: int  # offset of int geom[2] in mjContact


def _find(address: int, value: bytes, start: int = 0) -> int:
    """First 8-byte-aligned offset >= start at which the struct at ``address`` holds ``value``."""
    offset = start
    while offset < _SCAN_LIMIT:
        words = np.frombuffer(ctypes.string_at(address + offset, _SCAN_STEP), np.uint64)
        hits = np.nonzero(words == np.frombuffer(value, np.uint64)[0])[0]
        if hits.size:
            return offset + 8 * int(hits[0])
        offset += _SCAN_STEP
    raise RuntimeError("could not locate a field of MuJoCo's structs; this MuJoCo version is not "
                       "supported by the native step")


def _confirmed(find_at, read_at, width: int = 8) -> int:
    """Offset found with a first value, accepted only if a second value reads back there too."""
    offset = 0
    while True:
        offset = find_at(offset)
        if read_at(offset):
            return offset
        offset += width


@functools.cache
def layout() -> Layout:
    m1 = mujoco.MjModel.from_xml_string(_PROBE.format(n=12347))
    m2 = mujoco.MjModel.from_xml_string(_PROBE.format(n=7919))
    as_size = lambda v: np.int64(v).tobytes()  # noqa: E731
    nuser = _confirmed(lambda s: _find(m1._address, as_size(12347), s),
                       lambda o: ctypes.string_at(m2._address + o, 8) == as_size(7919))
    d = mujoco.MjData(m1)
    ptr = np.uint64(d.userdata.ctypes.data).tobytes()
    userdata = _find(d._address, ptr)

    def time_reads_back(offset):
        d.time = 2.718281828459045
        return ctypes.string_at(d._address + offset, 8) == np.float64(d.time).tobytes()

    d.time = 1234.5678901234567
    time = _confirmed(lambda s: _find(d._address, np.float64(1234.5678901234567).tobytes(), s),
                      time_reads_back)
    return Layout(nuser, userdata, time)


_CONTACT_PROBE = """<mujoco><worldbody><geom type="plane" size="5 5 .1"/><body pos="0 0 .09">
<freejoint/><geom size=".1"/></body></worldbody></mujoco>"""


def _find_i32(address: int, value: int, start: int = 0) -> int:
    """First 4-byte-aligned offset >= start at which the struct at ``address`` holds ``value``."""
    offset = start
    while offset < _SCAN_LIMIT:
        words = np.frombuffer(ctypes.string_at(address + offset, _SCAN_STEP), np.int32)
        hits = np.nonzero(words == value)[0]
        if hits.size:
            return offset + 4 * int(hits[0])
        offset += _SCAN_STEP
    raise RuntimeError("could not locate a field of MuJoCo's structs; this MuJoCo version is not "
                       "supported by the native step")


@functools.cache
def contact_layout() -> ContactLayout:
    """Where ``ncon`` and the ``contact`` pointer sit in mjData, and ``geom`` in mjContact (the
    bindings give the array's stride and the field's address: the struct's size and offset)."""
    m = mujoco.MjModel.from_xml_string(_CONTACT_PROBE)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)  # the sphere rests on the plane: one contact
    if d.ncon < 1:
        raise RuntimeError("the contact probe found no contact (a bug)")
    base = d.contact.dist.ctypes.data  # dist is mjContact's first field
    size, geom = int(d.contact.geom.strides[0]), int(d.contact.geom.ctypes.data - base)
    pointer = _find(d._address, np.uint64(base).tobytes())
    d.ncon = 12347

    def ncon_reads_back(offset):
        d.ncon = 7919
        back = int(np.frombuffer(ctypes.string_at(d._address + offset, 4), np.int32)[0])
        d.ncon = 12347
        return back == 7919

    ncon = _confirmed(lambda s: _find_i32(d._address, 12347, s), ncon_reads_back, 4)
    d.ncon = 1
    return ContactLayout(ncon, pointer, size, geom)
