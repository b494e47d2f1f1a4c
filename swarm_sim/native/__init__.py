"""The per-step physics in compiled code (numba, cached on disk).

numba keys a cached function on its own source file's content only: a cached function that
calls compiled functions of another file keeps its stale machine code when only that other file
changes (the passive step in ``step`` is compiled together with ``kernels``, ``sea`` and
``effects``). So the native modules keep their cache in a folder named after a hash of all
their sources (:func:`cached_here`): any change to any of them compiles the whole step afresh,
and an unchanged set finds its cache. The folder is under ``NUMBA_CACHE_DIR`` when that is set,
else under the user's cache folder (``$XDG_CACHE_HOME`` or ``~/.cache``, then
``swarm-sim/numba``).

numba's own locator files a function's cache under a hash of its source file's absolute path, so
a second install of the same code (another virtual environment, a wheel beside an editable
checkout) would compile everything again. :class:`SourceHashLocator` files the native modules'
functions under the content-hashed folder alone: any install of the same sources reuses one
cache (numba checks each file's content hash before it loads an entry, as it always does).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
from pathlib import Path

import numba
from numba.core import caching

_NATIVE_DIR = Path(__file__).resolve().parent


class SourceHashLocator(caching.UserProvidedCacheLocator):
    """numba cache locator for the functions of this folder: their cache lives in
    ``numba.config.CACHE_DIR`` (:func:`cache_dir`, already named by the sources' hash) itself,
    not in a sub-folder named after where the sources are installed."""

    def __init__(self, py_func, py_file):
        super().__init__(py_func, py_file)
        self._cache_path = numba.config.CACHE_DIR

    @classmethod
    def from_function(cls, py_func, py_file):
        if Path(py_file).resolve().parent != _NATIVE_DIR:
            return None
        return super().from_function(py_func, py_file)


_LOCATORS = ("swarm_sim.native.SourceHashLocator, UserProvidedCacheLocator, InTreeCacheLocator, "
             "UserWideCacheLocator, IPythonCacheLocator, ZipCacheLocator")


# controllers' modules whose row kernels native ticks compile in (swarm_sim.native.quadrotor_tick):
# their sources name the cache folder too, so a change to a law compiles its tick afresh
COMPILED_IN = ("quadrotor_cascade.py", "los_pid.py", "row_math.py", "pigeon_kernels.py",
               "adaptive_fixed_time.py", "cascade_backstepping.py", "ado_kernels.py")
SHARED_IN = ("compiled_math.py",)  # swarm_sim's own modules compiled into the ticks likewise


def _controllers_dir() -> Path:
    import importlib.util

    spec = importlib.util.find_spec("swarm_sim.controllers")  # found, not imported
    return Path(next(iter(spec.submodule_search_locations)))


@functools.cache
def cache_dir() -> str:
    here = Path(__file__).parent
    digest = hashlib.sha256()
    laws = _controllers_dir()
    shared = [here.parent / name for name in SHARED_IN]
    for path in sorted(here.glob("*.py")) + [laws / name for name in COMPILED_IN] + shared:
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "swarm-sim", "numba")
    return os.path.join(base, f"native-{digest.hexdigest()[:16]}")


@contextlib.contextmanager
def cached_here():
    """Functions decorated with ``cache=True`` inside the block cache in :func:`cache_dir`
    (numba chooses a function's cache folder when it is decorated)."""
    previous = numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES
    numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES = cache_dir(), _LOCATORS
    try:
        yield
    finally:
        numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES = previous


def cached_njit(fn):
    """``numba.njit(cache=True)`` for a function outside this folder that calls the native
    modules' compiled code: cached in :func:`cache_dir` (named by their sources), so a change to
    them compiles it afresh (its own file's cache key would not see that change)."""
    with cached_here():
        return numba.njit(cache=True)(fn)


with cached_here():  # the modules' functions are decorated as they are imported (all of them:
    # one imported later would cache beside its own file, keyed on that file alone, and keep the
    # constants of the others it was compiled with, e.g. a block layout's offsets)
    from swarm_sim.native import (  # noqa: E402, F401
        ado_tick,
        aft_tick,
        allocation,
        auv_tick,
        backstepping_tick,
        control,
        effects,
        kernels,
        kinematics,
        layout,
        pigeon_tick,
        potential_tick,
        proximity,
        quadrotor_tick,
        radio,
        sampler,
        school_tick,
        sea,
        sensing,
        step,
        tick_common,
        usv_tick,
        watch,
    )
