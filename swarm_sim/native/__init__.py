"""The per-step physics in compiled code (numba, cached on disk).

numba keys a cached function on its own source file's content only: a cached function that
calls compiled functions of another file keeps its stale machine code when only that other file
changes (the passive step in ``step`` is compiled together with ``kernels``, ``sea`` and
``effects``). So the native modules keep their cache in a folder named after a hash of all
their sources (:func:`cached_here`): any change to any of them compiles the whole step afresh,
and an unchanged set finds its cache. The folder is under ``NUMBA_CACHE_DIR`` when that is set,
else under the user's cache folder (``$XDG_CACHE_HOME`` or ``~/.cache``, then
``swarm-sim/numba``).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
from pathlib import Path

import numba


@functools.cache
def cache_dir() -> str:
    here = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(here.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "swarm-sim", "numba")
    return os.path.join(base, f"native-{digest.hexdigest()[:16]}")


@contextlib.contextmanager
def cached_here():
    """Functions decorated with ``cache=True`` inside the block cache in :func:`cache_dir`
    (numba chooses a function's cache folder when it is decorated)."""
    previous = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = cache_dir()
    try:
        yield
    finally:
        numba.config.CACHE_DIR = previous


with cached_here():  # the modules' functions are decorated as they are imported
    from swarm_sim.native import effects, kernels, kinematics, sea, step  # noqa: E402, F401
