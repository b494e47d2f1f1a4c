"""Checkpoints of a running episode: everything a :class:`Runner` holds between two instants,
written atomically, and a Runner rebuilt from it that continues bit for bit.

What is saved: the world's episode state (:meth:`World.episode_state`: MuJoCo's integration
state, disturbances set by hand, the drones' ditching state, the last achieved wrenches), and
the rest of the episode by pickling: agents (sensors and their random generators, controllers,
sonars, occupancy grids), the comms graph (queues, generators), the mission, events, crashes,
the step counter and the observers given (time series, encounters, command statistics). The
compiled world, its vehicles, MuJoCo's objects and the plan are not pickled but referred to:
loading builds them again from the same plan and seed (deterministic) and puts the state back.

A checkpoint names the code and the scenario it was written by (a hash of the package's Python
sources with the versions of MuJoCo, numba and numpy, and of the resolved scenario); loading it
with other code or another scenario is refused (:class:`CheckpointError`), since neither the
pickled objects nor the continuation could be trusted then.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
from pathlib import Path

import mujoco

from swarm_sim.runtime.build import instantiate
from swarm_sim.vehicles.base import Vehicle

FORMAT = 2


class CheckpointError(Exception):
    """A checkpoint that cannot be resumed here (missing, unreadable, other code or scenario)."""


def code_digest() -> str:
    """sha256 of this package's Python sources (the engine and its controllers, wherever the
    install put them), of its model files and of the versions of MuJoCo, numba and numpy (what the
    pickled objects and the floating-point results depend on)."""
    import numba
    import numpy

    import swarm_sim.controllers
    import swarm_sim.models

    digest = hashlib.sha256(f"{mujoco.__version__} {numba.__version__} {numpy.__version__}".encode())
    files: dict[str, Path] = {}  # name inside the installed package -> file (a wheel nests them)
    for package, pattern in ((swarm_sim, "*.py"), (swarm_sim.controllers, "*.py"),
                             (swarm_sim.models, "*.xml")):
        root = Path(package.__file__).parent
        prefix = package.__name__.replace(".", "/")
        for f in root.rglob(pattern):
            files.setdefault(f"{prefix}/{f.relative_to(root).as_posix()}", f)
    for name in sorted(files):
        digest.update(name.encode())
        digest.update(files[name].read_bytes())
    return digest.hexdigest()


def scenario_digest(plan) -> str:
    """sha256 of the resolved scenario a plan was made from."""
    return hashlib.sha256(json.dumps(plan.resolved, sort_keys=True, default=str).encode()).hexdigest()


class _Pickler(pickle.Pickler):
    def __init__(self, file, runner):
        super().__init__(file, protocol=5)
        self.runner = runner

    def persistent_id(self, obj):
        r = self.runner
        if obj is r.world:
            return ("world",)
        if obj is r.plan:
            return ("plan",)
        if isinstance(obj, Vehicle):
            return ("vehicle", obj.id)
        if isinstance(obj, mujoco.MjModel):
            return ("model",)
        if isinstance(obj, mujoco.MjData):
            return ("data",)
        return None


class _Unpickler(pickle.Unpickler):
    def __init__(self, file, plan, world):
        super().__init__(file)
        self.plan, self.world = plan, world

    def persistent_load(self, pid):
        refs = {"world": self.world, "plan": self.plan, "model": self.world.model, "data": self.world.data}
        if pid[0] == "vehicle":
            return self.world.vehicles[pid[1]]
        if pid[0] in refs:
            return refs[pid[0]]
        raise pickle.UnpicklingError(f"unknown reference {pid!r} in a checkpoint")


def save(runner, path: str | Path, observers=(), extra: dict | None = None) -> None:
    """Write the episode's state to ``path`` atomically (a temporary file, synced, then renamed
    over the old one: a kill at any moment leaves the previous checkpoint or this one). The
    file is a header (what wrote it, plain data) followed by the pickled episode, streamed to
    disk without a copy in memory. ``extra``: small plain data kept in the header (e.g. the
    wall time so far)."""
    header = {"format": FORMAT, "code": code_digest(), "scenario": scenario_digest(runner.plan),
              "seed": runner.seed, "time": runner.time, "world": runner.world.episode_state(),
              "extra": dict(extra or {})}
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        pickle.dump(header, f, protocol=5)
        _Pickler(f, runner).dump({"observers": list(observers), **runner.episode_state()})
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def read_header(path: str | Path, plan=None, file=None) -> dict:
    """A checkpoint's header, checked against this code and (if given) ``plan``; raises
    :class:`CheckpointError` saying what does not match. ``file``: the checkpoint open for
    reading (left just past the header)."""
    path = Path(path)
    if file is None:
        if not path.exists():
            raise CheckpointError(f"{path}: no checkpoint (run with --checkpoint-every S)")
        with open(path, "rb") as f:
            return read_header(path, plan, f)
    try:
        header = pickle.load(file)
    except Exception as exc:
        raise CheckpointError(f"{path}: not a readable checkpoint ({type(exc).__name__}: {exc})") from exc
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise CheckpointError(f"{path}: a checkpoint of another format (expected format {FORMAT})")
    if header["code"] != code_digest():
        raise CheckpointError(f"{path}: written by other swarm-sim code than this one; a run resumes "
                              "only with the code that started it")
    if plan is not None and header["scenario"] != scenario_digest(plan):
        raise CheckpointError(f"{path}: written for another scenario than {plan.source}")
    return header


def load(runner, path: str | Path) -> tuple[list, dict]:
    """Put the episode saved at ``path`` into ``runner`` (a Runner of the same plan): its world
    is built again for the saved seed, then the saved state is put back. Returns the observers
    saved with it and the ``extra`` data."""
    path = Path(path)
    if not path.exists():
        raise CheckpointError(f"{path}: no checkpoint (run with --checkpoint-every S)")
    with open(path, "rb") as f:
        header = read_header(path, runner.plan, f)
        world = instantiate(runner.plan, header["seed"])[0]
        world.set_episode_state(header["world"])
        try:
            episode = _Unpickler(f, runner.plan, world).load()
        except Exception as exc:
            world.close()
            raise CheckpointError(f"{path}: its episode could not be read ({type(exc).__name__}: {exc}); "
                                  "the file is damaged") from exc
    runner.seed, runner.world = header["seed"], world
    observers = episode.pop("observers")
    runner.set_episode_state(episode)
    return observers, header["extra"]
