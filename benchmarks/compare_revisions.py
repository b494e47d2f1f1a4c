"""This tree against a git revision, side by side on one machine: every shipped scenario run by
``swarm-sim run NAME --no-record`` from a worktree of REV and from the working tree in turns
(A B A B ...), after one warm-up run of each (the first run of a revision compiles its native
code), printing both real-time factors (simulated s / the run loop's wall s, from each run's
``summary.json``) and their ratio, the median over the rounds. Speed is compared only this way:
hosts here differ by 2-3x, so figures of two machines or two sessions do not compare.

Each side imports its own code: a small bootstrap puts the tree's ``swarm_sim`` package and its
top-level ``models/``, ``scenarios/`` and ``controllers/`` (installed as ``swarm_sim.models``,
``swarm_sim.scenarios`` and ``swarm_sim.controllers``) first on the import path, before any
installed copy; the rest (numpy, MuJoCo, numba) is the environment's, the same for both.

    python benchmarks/compare_revisions.py REV [--duration S] [--rounds N] [--full] [scenario ...]

A scenario REV does not ship is listed as missing. The worktree is removed at the end.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# run as: python BOOTSTRAP TREE ARGS... -> swarm_sim.cli.main(ARGS) with TREE's packages
BOOTSTRAP = '''
import importlib.abc, importlib.util, sys
from pathlib import Path
root = Path(sys.argv[1])
places = {"swarm_sim": root / "swarm_sim", "swarm_sim.models": root / "models",
          "swarm_sim.scenarios": root / "scenarios", "swarm_sim.controllers": root / "controllers"}
class TreeFinder(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        where = places.get(name)
        if where is None:
            return None
        return importlib.util.spec_from_file_location(name, where / "__init__.py",
                                                      submodule_search_locations=[str(where)])
sys.meta_path.insert(0, TreeFinder())
sys.argv = ["swarm-sim"] + sys.argv[2:]
from swarm_sim.cli import main
sys.exit(main())
'''


def shipped_here() -> list[str]:
    return sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))


def capped(name: str, duration: float | None) -> float | None:
    """``duration`` (s), at most the scenario's own (where its file names one)."""
    import yaml

    path = ROOT / "scenarios" / f"{name}.yaml"
    own = yaml.safe_load(path.read_text()).get("duration") if path.exists() else None
    if duration is None or own is None:
        return duration
    return min(duration, float(own))


def run(tree: Path, bootstrap: Path, scenario: str, duration: float | None, out: Path) -> dict | None:
    """One ``swarm-sim run`` of ``scenario`` from ``tree``; its summary, or None if it did not
    run (a scenario the tree does not have, an error)."""
    if out.exists():
        shutil.rmtree(out)
    cmd = [sys.executable, str(bootstrap), str(tree), "run", scenario, "--no-record", "--out", str(out)]
    if duration is not None:
        cmd += ["--duration", str(duration)]
    env = dict(os.environ, MUJOCO_GL="disable")
    env.pop("PYTHONPATH", None)
    proc = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    summary = out / "summary.json"
    if proc.returncode in (2, 4) or not summary.exists():
        return None
    return json.loads(summary.read_text())


def factor(summary: dict) -> float:
    return summary["sim_time"] / summary["wall_time"]


def compare(rev: str, scenarios: list[str], duration: float | None, rounds: int) -> list[dict]:
    tmp = Path(tempfile.mkdtemp(prefix="swarm-sim-compare-"))
    old_tree = tmp / "rev"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "--force", str(old_tree), rev],
                   check=True, capture_output=True)
    bootstrap = tmp / "bootstrap.py"
    bootstrap.write_text(BOOTSTRAP)
    rows = []
    try:
        for name in scenarios:
            sides = {"rev": old_tree, "tree": ROOT}
            warm = {k: run(tree, bootstrap, name, 0.5, tmp / f"warm-{k}") for k, tree in sides.items()}
            if warm["tree"] is None:
                print(f"{name:44s} does not run in this tree", flush=True)
                continue
            if warm["rev"] is None:
                print(f"{name:44s} missing in {rev}", flush=True)
                rows.append({"scenario": name, "missing": True})
                continue
            factors: dict[str, list[float]] = {"rev": [], "tree": []}
            length = capped(name, duration)
            for _ in range(rounds):
                for k, tree in sides.items():
                    s = run(tree, bootstrap, name, length, tmp / f"run-{k}")
                    if s is not None:
                        factors[k].append(factor(s))
            old, new = statistics.median(factors["rev"]), statistics.median(factors["tree"])
            ratios = [b / a for a, b in zip(factors["rev"], factors["tree"])]
            row = {"scenario": name, "sim_s": s["sim_time"], "rev": old, "tree": new,
                   "speedup": statistics.median(ratios), "min": min(ratios), "max": max(ratios)}
            rows.append(row)
            print(f"{name:44s} {row['sim_s']:7.1f} s {old:8.1f}x {new:8.1f}x {row['speedup']:7.2f} "
                  f"({row['min']:.2f}-{row['max']:.2f})", flush=True)
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old_tree)],
                       capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)
    return rows


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("rev", help="a git revision (commit, tag, branch) of this repository")
    p.add_argument("scenarios", nargs="*", help="shipped scenario names (default: every one)")
    p.add_argument("--duration", type=float, default=20.0,
                   help="simulated s of each run, at most the scenario's (default 20)")
    p.add_argument("--full", action="store_true", help="each scenario's whole duration")
    p.add_argument("--rounds", type=int, default=3, help="runs of each side per scenario (default 3)")
    args = p.parse_args(argv)
    names = args.scenarios or shipped_here()
    print(f"real-time factors (simulated s / wall s of the run loop), --no-record, median of "
          f"{args.rounds} rounds in turns; speedup = this tree / {args.rev} (min-max over rounds)")
    print(f"{'scenario':44s} {'sim':>9} {args.rev[:9]:>9} {'tree':>9} {'speedup':>7}")
    compare(args.rev, names, None if args.full else args.duration, args.rounds)


if __name__ == "__main__":
    main()
