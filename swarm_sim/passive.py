"""The process-global MuJoCo passive-force callback and its dispatcher.

``mjcb_passive`` is one C function pointer for the whole process. One dispatcher serves every
world: it finds the world by ``id(model)`` and ignores models it does not know.

Measured on MuJoCo 4.0.1 (not in the MuJoCo docs): while a Python ``mjcb_passive`` is installed,
*compiling* any model fails with "engine error: Python exception raised", because compilation runs
forward passes before a Python wrapper of the new model exists. So the dispatcher is installed
only while a world steps (:func:`installed`), and the previous callback is restored after.
"""

from __future__ import annotations

import contextlib
import weakref

import mujoco

_WORLDS: dict[int, weakref.ref] = {}


def register(model: mujoco.MjModel, world) -> None:
    key = id(model)
    _WORLDS[key] = weakref.ref(world, lambda _ref, key=key: _WORLDS.pop(key, None))


def unregister(model: mujoco.MjModel) -> None:
    _WORLDS.pop(id(model), None)


def dispatch(m: mujoco.MjModel, d: mujoco.MjData) -> None:
    ref = _WORLDS.get(id(m))
    world = ref() if ref is not None else None
    if world is not None:
        world.passive(d)


@contextlib.contextmanager
def installed():
    """Install the dispatcher for the duration of a block (re-entrant)."""
    previous = mujoco.get_mjcb_passive()
    if previous is dispatch:
        yield
        return
    mujoco.set_mjcb_passive(dispatch)
    try:
        yield
    finally:
        mujoco.set_mjcb_passive(previous)
