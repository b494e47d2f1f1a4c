"""A controller module's smoke check: it imports and registers at least one controller; each
one's parameters are typed (their defaults pass its own declaration); and a few steps on a
synthetic observation, alone and beside a neighbour's message, return exactly its declared
command keywords with finite values (and finite signals). A law with a batched implementation
is stepped as a group of two as well, the way scenarios run it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

DT = 0.02  # the synthetic control period (s)
STEPS = 5


def synthetic_inputs():
    """An observation of a vehicle at rest at the origin, level, heading east; a target 5 m
    ahead and 2 m to port, 1 m up, heading 0.3 rad; a neighbour's message from 2 m astern."""
    from swarm_sim.api import Message, Observation, Target

    obs = Observation(0.0, np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3))
    target = Target(np.array([5.0, 2.0, 1.0]), np.array([0.5, 0.0, 0.0]), 0.3)
    neighbour = Message("smoke_neighbour", 0.0, np.array([-2.0, 0.0, 0.0]), np.array([0.5, 0.0, 0.0]), 0.0)
    return obs, target, neighbour


def _problems(out, declared: set, signals: dict, where: str) -> list[str]:
    if not isinstance(out, dict):
        return [f"{where}: step returned {type(out).__name__}, not a dict of command keywords"]
    found = []
    if set(out) != declared:
        found.append(f"{where}: returned {sorted(out)}, declared {sorted(declared)}")
    for key, value in out.items():
        try:
            finite = bool(np.isfinite(np.asarray(value, float)).all())
        except (TypeError, ValueError):
            finite = False
        if not finite:
            found.append(f"{where}: {key} = {value!r} is not finite")
    bad = [k for k, v in signals.items() if not (isinstance(v, (int, float)) and math.isfinite(v))]
    if bad:
        found.append(f"{where}: signals {bad} are not finite numbers")
    return found


def check_controller(cls) -> list[str]:
    """What is wrong with one registered controller class (empty if nothing)."""
    name = cls.type_name or cls.__name__
    try:
        cls.params_model()
        p = cls.check_params({})
    except Exception as exc:
        return [f"{name}: its parameters are not typed by their defaults: {exc}"]
    declared = set(cls.command_keywords(p))
    if not declared:
        return [f"{name}: declares no command keywords (set outputs)"]
    obs, target, neighbour = synthetic_inputs()
    try:
        law = cls("smoke_v", {}, dt=DT)
        problems = []
        for k in range(STEPS):
            obs.t = k * DT
            inbox = {neighbour.sender: neighbour} if k else {}
            law.broadcast(obs.t)
            out = law.step(obs.t, obs, inbox, target)
            problems += _problems(out, declared, law.signals, f"{name} step {k}")
        if problems:
            return problems[:3]
        batched = getattr(cls, "batched", None)
        if batched is not None:
            return _check_batch(name, batched, declared)
    except Exception as exc:
        return [f"{name}: stepping on a synthetic observation raised {type(exc).__name__}: {exc}"]
    return []


def _check_batch(name: str, batched, declared: set) -> list[str]:
    from swarm_sim.api import ObservationBatch, TargetBatch

    obs, target, neighbour = synthetic_inputs()
    law = batched(("smoke_a", "smoke_b"), [{}, {}], dt=DT)
    for k in range(STEPS):
        obs.t = k * DT
        batch = ObservationBatch.stack(law.ids, [obs, obs])
        law.broadcast(obs.t)
        out = law.step(obs.t, batch, [{neighbour.sender: neighbour}] * 2, TargetBatch.stack([target, target]))
        if set(out) != declared:
            return [f"{name} as a group of two, step {k}: returned {sorted(out)}, "
                    f"declared {sorted(declared)}"]
        bad = [key for key, v in out.items()
               if np.shape(v)[:1] != (2,) or not np.isfinite(np.asarray(v, float)).all()]
        if bad:
            return [f"{name} as a group of two, step {k}: {bad} are not two finite rows"]
    return []


def check_module(spec: str) -> tuple[bool, str]:
    """(passed, what was seen) for a controller module: a ``.py`` file's path or a dotted name."""
    from swarm_sim import plugins
    from swarm_sim.api import CONTROLLERS

    path = Path(spec)
    try:
        plugins.available()  # the installed ones first, so a module's own are told apart
        module = plugins.import_module(path.name, path.parent) if spec.endswith(".py") else \
            plugins.import_module(spec, Path.cwd())
    except ImportError as exc:
        return False, f"does not import: {exc}"
    found = [cls for cls in CONTROLLERS.values() if cls.__module__ == module]
    if not found:
        return False, "registers no controller (decorate a swarm_sim.api.Controller with @register(\"name\"))"
    problems = [p for cls in found for p in check_controller(cls)]
    names = ", ".join(cls.type_name for cls in found)
    if problems:
        return False, "; ".join(problems)
    return True, (f"{names}: typed parameters; {STEPS} steps on a synthetic observation give the "
                  "declared keywords, finite")
