"""Start-up: what a run imports before its first step. trimesh (about 2 s to import, with
networkx and scipy.spatial) is needed only to build a hull's hydrostatic table (cached on disk by
the mesh file) or an obstacle's mesh, so a warm start of a scenario without obstacles or waves
does not import it. Reference: ``sys.modules`` of a fresh interpreter."""

from __future__ import annotations

import os
import subprocess
import sys

FIRST_STEP = """
import sys
from swarm_sim.runtime import Runner, prepare
runner = Runner(prepare("default"))
runner.reset()
runner.step()
print(sorted(m for m in ("trimesh", "networkx") if m in sys.modules))
"""


def test_a_warm_start_without_obstacles_does_not_import_trimesh():
    env = {**os.environ, "MUJOCO_GL": "disable"}
    first = subprocess.run([sys.executable, "-c", FIRST_STEP], env=env, capture_output=True,
                           text=True, timeout=600)  # builds the hull tables if not cached yet
    assert first.returncode == 0, first.stderr
    warm = subprocess.run([sys.executable, "-c", FIRST_STEP], env=env, capture_output=True,
                          text=True, timeout=600)
    assert warm.returncode == 0, warm.stderr
    assert warm.stdout.strip() == "[]", warm.stdout  # before: trimesh, imported by swarm_sim.world
