"""Checkpoints of a running episode (WIP, issue 19): everything a :class:`Runner` holds between
two instants, written atomically, and a Runner rebuilt from it that continues bit for bit.

What is saved: MuJoCo's integration state (time, qpos, qvel, act, ctrl, warm start, applied
forces; not ``userdata``, which holds this process's address of the native parameter block),
the world's own mutable arrays (disturbances set by hand, the drones' ditching state, each
vehicle's last achieved wrench, the divergence-warning counters), and the rest of the episode by
pickling: agents (sensors and their generators, controllers, sonars, grids), the comms graph
(queues, generators), the mission, events, crashes, the step counter and the observers given.
The compiled world, its vehicles, MuJoCo's objects and the plan are not pickled but referred
to: loading builds them again from the same plan and seed (deterministic) and puts the saved
state back.
"""

from __future__ import annotations

import io
import os
import pickle
from pathlib import Path

import mujoco
import numpy as np

from swarm_sim.runtime.build import instantiate
from swarm_sim.vehicles.base import Vehicle

_SPEC = int(mujoco.mjtState.mjSTATE_INTEGRATION) & ~int(mujoco.mjtState.mjSTATE_USERDATA)
VERSION = 1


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
        kind = pid[0]
        if kind == "world":
            return self.world
        if kind == "plan":
            return self.plan
        if kind == "vehicle":
            return self.world.vehicles[pid[1]]
        if kind == "model":
            return self.world.model
        if kind == "data":
            return self.world.data
        raise pickle.UnpicklingError(f"unknown reference {pid!r} in a checkpoint")


def _world_state(world) -> dict:
    m, d = world.model, world.data
    state = np.empty(mujoco.mj_stateSize(m, _SPEC))
    mujoco.mj_getState(m, d, state, _SPEC)
    return {"mujoco": state, "disturbance_body": world.disturbance_body.copy(),
            "disturbance_world": world.disturbance_world.copy(),
            "quadrotors": world.quadrotors.save() if world.quadrotors is not None else None,
            "reported": world.quadrotors._reported.copy() if world.quadrotors is not None else None,
            "achieved": {vid: v.achieved for vid, v in world.vehicles.items()},
            "warnings": world._warnings.copy()}


def _put_world_state(world, s: dict) -> None:
    mujoco.mj_setState(world.model, world.data, s["mujoco"], _SPEC)
    world.disturbance_body[:] = s["disturbance_body"]
    world.disturbance_world[:] = s["disturbance_world"]
    if world.quadrotors is not None:
        world.quadrotors.restore(s["quadrotors"])
        world.quadrotors._reported[:] = s["reported"]
    for vid, a in s["achieved"].items():
        world.vehicles[vid].achieved = a
    world._warnings[:] = s["warnings"]


def save(runner, path: str | Path, observers=()) -> None:
    """Write the episode's state to ``path`` atomically (a temporary file, then a rename)."""
    buf = io.BytesIO()
    episode = {"agents": runner.agents, "comms": runner.comms, "mission": runner.mission,
               "events": runner.events, "crashes": runner.crashes, "radii": runner.radii,
               "step": runner._step, "finished": runner._finished, "observers": list(observers)}
    _Pickler(buf, runner).dump(episode)
    payload = {"version": VERSION, "seed": runner.seed, "world": _world_state(runner.world),
               "episode": buf.getvalue()}
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        pickle.dump(payload, f, protocol=5)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def load(runner, path: str | Path) -> list:
    """Put the episode saved at ``path`` into ``runner`` (a Runner of the same plan): its world
    is built again for the saved seed, then the saved state is put back. Returns the observers
    that were saved with it."""
    with open(path, "rb") as f:
        payload = pickle.load(f)
    if payload.get("version") != VERSION:
        raise ValueError(f"{path}: a checkpoint of another format version")
    runner.seed = payload["seed"]
    world, _, _, _ = instantiate(runner.plan, runner.seed)
    _put_world_state(world, payload["world"])
    ep = _Unpickler(io.BytesIO(payload["episode"]), runner.plan, world).load()
    runner.world = world
    runner.agents, runner.comms, runner.mission = ep["agents"], ep["comms"], ep["mission"]
    runner.events, runner.crashes, runner.radii = ep["events"], ep["crashes"], ep["radii"]
    runner._step, runner._finished = ep["step"], ep["finished"]
    world.forward()
    return ep["observers"]
