"""benchmarks/compare_revisions.py as a developer calls it: against HEAD (a worktree of the same
commit), one shipped scenario, one short round. Both sides run from their own tree and write a
summary; it prints both real-time factors and their ratio, and removes its worktree.

Reference: the same code against itself, whose ratio is 1 up to the machine's noise (a factor
of 3 either way is allowed over a run this short: its wall time is tens of milliseconds)."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_tree_against_head_prints_both_factors_and_cleans_up():
    res = subprocess.run([sys.executable, "benchmarks/compare_revisions.py", "HEAD",
                          "usv_station_keeping", "--rounds", "1", "--duration", "0.5"],
                         cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stderr
    line = next(x for x in res.stdout.splitlines() if x.startswith("usv_station_keeping"))
    sim, rev, tree, speedup = line.split()[1], line.split()[3], line.split()[4], line.split()[5]
    assert float(sim) == 0.5 and rev.endswith("x") and tree.endswith("x")
    assert float(rev[:-1]) > 0 and float(tree[:-1]) > 0 and 1 / 3 < float(speedup) < 3
    worktrees = subprocess.run(["git", "worktree", "list"], cwd=ROOT, capture_output=True,
                               text=True).stdout
    assert "swarm-sim-compare-" not in worktrees
