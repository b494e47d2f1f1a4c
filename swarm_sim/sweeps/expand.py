"""A sweep's grid expanded into runs: every combination of the axes' values, for every variant
and seed, each a scenario resolved exactly as ``swarm-sim run`` resolves it, then changed at the
axes' and the variant's key paths."""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from swarm_sim.runtime.execute import Resolved, resolve
from swarm_sim.scenario import ScenarioError, resolve_scenario_path
from swarm_sim.sweeps.spec import Axis, Sweep


@dataclass
class RunSpec:
    """One run of a sweep: its id, where it sits in the grid, and the scenario to run."""

    id: str
    variant: str
    seed: int
    point: dict  # axis key -> value
    resolved: Resolved = field(repr=False)
    time_limit: float | None = None


def axis_values(axis: Axis, rng: np.random.Generator) -> list:
    """The values of an axis: as listed, evenly spaced, or drawn (uniform, or log-uniform)."""
    if axis.values is not None:
        return list(axis.values)
    if axis.linspace is not None:
        start, stop, n = axis.linspace
        return [float(x) for x in np.linspace(start, stop, int(n))]
    r = axis.random
    u = rng.uniform(np.log(r.low), np.log(r.high), r.count) if r.log else rng.uniform(r.low, r.high, r.count)
    return [float(np.exp(x)) if r.log else float(x) for x in u]


def set_path(data: dict, key: str, value, file: str) -> None:
    """data[a][b][...] = value for ``key`` = "a.b...." (list items by index); mappings on the way
    are created, a list index must exist."""
    parts = key.split(".")
    node = data
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        where = ".".join(parts[: i + 1])
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ScenarioError(file, where, f"no item {part} in a list of {len(node)}")
            if last:
                node[int(part)] = value
            else:
                node = node[int(part)]
        elif isinstance(node, dict):
            if last:
                node[part] = value
            else:
                node = node.setdefault(part, {})
        else:
            raise ScenarioError(file, where, f"cannot set a key inside a {type(node).__name__}")


def run_id(variant: str, point: dict, seed: int) -> str:
    """A readable id that changes with what the run is: variant, seed and a digest of the point."""
    digest = hashlib.sha1(json.dumps(point, sort_keys=True, default=str).encode()).hexdigest()[:8]
    return f"{variant}-{digest}-s{seed}"


def expand(sweep: Sweep, base_dir: Path, source: str = "<sweep>") -> list[RunSpec]:
    """Every run of the sweep, in a fixed order (variant, point, seed)."""
    rng = np.random.default_rng(sweep.seed)
    values = [axis_values(a, rng) for a in sweep.axes]
    points = [dict(zip([a.column for a in sweep.axes], combo)) for combo in itertools.product(*values)]
    keys = {a.column: a.keys for a in sweep.axes}
    runs = []
    for name, variant in sweep.variants.items():
        key = f"variants.{name}.scenario" if variant.scenario else "scenario"
        base = _scenario(variant.scenario or sweep.scenario, base_dir, source, key)
        for point in points:
            for seed in sweep.seed_list():
                data = copy.deepcopy(base.data)
                for column, value in point.items():
                    for key in keys[column]:
                        set_path(data, key, value, source)
                for key, value in variant.set.items():
                    set_path(data, key, value, source)
                data["seed"] = int(seed)
                if sweep.duration is not None:
                    data["duration"] = float(sweep.duration)
                runs.append(RunSpec(run_id(name, point, seed), name, int(seed), point,
                                    Resolved(base.source, base.base_dir, data), sweep.time_limit))
    return runs


def _scenario(name: str, base_dir: Path, source: str, key: str) -> Resolved:
    """The base scenario of a variant: a path relative to the sweep file, or a shipped name."""
    candidate = base_dir / name
    try:
        return resolve(candidate if candidate.exists() else resolve_scenario_path(name))
    except ScenarioError as exc:
        raise ScenarioError(source, key, f"{exc.message} ({exc.file})") from None
