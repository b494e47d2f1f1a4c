"""Random mutations of the shipped scenarios, to check that validate is run's own check.

Each mutation takes a shipped scenario (its ``extends`` chain resolved), picks one key path at
random and deletes it, replaces its value with a hostile one (wrong type, out of range, not
finite, empty, huge) or adds an unknown key beside it. Then it validates the result and, if
valid, runs it for a short horizon. A mutation fails the contract if anything raises other than
a :class:`ScenarioError` (a traceback), if ``validate`` accepts what the run then refuses, or if
the run ends in status ``error`` (an exception inside the run).

    python -m tests.mutations --n 200 [--seed 0] [--duration 2]

prints the counts and every failure.
"""

from __future__ import annotations

import argparse
import json
import traceback
from collections import Counter

import numpy as np

from swarm_sim.runtime import execute, prepare, validate
from swarm_sim.scenario import ScenarioError, read_scenario_data
from swarm_sim.scenarios import shipped

HOSTILE = [None, "x", "", -1, 0, -1e9, 1e9, 0.5, 7, True, [], {}, [1, 2], [[1, 2]], {"a": 1},
           float("nan"), float("inf"), "1/0", "__import__('os')", "t" * 300]


def _paths(data, prefix=()):
    """Every key path into the data (mappings and lists)."""
    out = []
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else ()
    for k, v in items:
        out.append(prefix + (k,))
        out += _paths(v, prefix + (k,))
    return out


def mutate(data: dict, rng: np.random.Generator) -> tuple[dict, str]:
    """One mutated copy of the data and a description of the change."""
    data = json.loads(json.dumps(data))  # plain data: YAML anchors no longer shared
    path = _paths(data)[rng.integers(len(_paths(data)))]
    parent = data
    for k in path[:-1]:
        parent = parent[k]
    key = path[-1]
    kind = rng.choice(["delete", "replace", "replace", "add"])
    where = ".".join(map(str, path))
    if kind == "delete":
        if isinstance(parent, list):
            parent.pop(key)
        else:
            del parent[key]
        return data, f"delete {where}"
    if kind == "add" and isinstance(parent, dict):
        parent["unknown_key"] = 1.0
        return data, f"add {'.'.join(map(str, path[:-1] + ('unknown_key',)))}"
    value = HOSTILE[rng.integers(len(HOSTILE))]
    parent[key] = value
    return data, f"set {where} = {value!r}"[:120]


def check(data: dict, duration: float) -> tuple[str, str]:
    """(outcome, detail): rejected | ok | checks_failed | diverged | interrupted | FAILURE-..."""
    try:
        validate(data, duration=duration)
    except ScenarioError as exc:
        return "rejected", str(exc)[:160]
    except Exception:  # noqa: BLE001 - the point is to find these
        return "FAILURE-validate-traceback", traceback.format_exc(limit=3)
    try:
        result = execute(prepare(data, duration=duration), record=False)
    except ScenarioError as exc:
        return "FAILURE-valid-then-refused", str(exc)[:200]
    except Exception:  # noqa: BLE001
        return "FAILURE-run-traceback", traceback.format_exc(limit=3)
    if result.status == "error":
        return "FAILURE-run-error", result.summary["message"][:200]
    return result.status, ""


def sources() -> list[dict]:
    return [read_scenario_data(p) for p in shipped().values()]


def run(n: int, seed: int = 0, duration: float = 2.0) -> tuple[Counter, list]:
    rng = np.random.default_rng(seed)
    bases = sources()
    counts, failures = Counter(), []
    for _ in range(n):
        data, change = mutate(bases[rng.integers(len(bases))], rng)
        data = json.loads(json.dumps(data))  # plain data, as YAML would give
        outcome, detail = check(data, duration)
        counts[outcome.split(":")[0]] += 1
        if outcome.startswith("FAILURE"):
            failures.append((data.get("name"), change, outcome, detail))
    return counts, failures


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--duration", type=float, default=2.0)
    args = p.parse_args()
    counts, failures = run(args.n, args.seed, args.duration)
    for k, v in sorted(counts.items()):
        print(f"{k:32s} {v}")
    for name, change, outcome, detail in failures:
        print(f"\n{outcome}: {name}: {change}\n{detail}")


if __name__ == "__main__":
    main()
