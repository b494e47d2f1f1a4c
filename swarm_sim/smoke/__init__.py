"""Physics smoke checks of what a user keeps in their own repository (``swarm-sim smoke``):
model folders, scenario files and controller modules, each checked in seconds.

- a **model folder** (``<name>/<name>.xml`` beside ``scene.xml`` and ``README.md``, the
  ``SWARM_SIM_MODELS`` layout): its scene compiles in plain MuJoCo, and the vehicle alone in a
  swarm-sim world steps 5 s under random in-range commands with no MuJoCo or numerical warning
  and a finite state (:mod:`.model_checks`, MuJoCo Menagerie's test of its models);
- a **scenario file**: it validates, its checks' windows lie inside its duration, it runs N
  seconds without diverging, and a second run gives the same time series bit for bit
  (:mod:`.scenario_checks`);
- a **controller module** (a ``.py`` file or a dotted module name): it imports and registers a
  controller, whose parameters are typed, and whose step on a synthetic observation returns its
  declared command keywords with finite values (:mod:`.controller_checks`).

What a path names is found by :mod:`.discovery`; :mod:`.run` runs the checks, :mod:`.junit`
writes their report.

Typical use::

    from swarm_sim import smoke
    items = smoke.collect(["models", "scenarios/patrol.yaml", "controllers/my_law.py"])
    results = smoke.run(items, duration=2.0)
    all(r.passed for r in results)
"""

from swarm_sim.smoke.discovery import KINDS, Item, SmokeInputError, collect
from swarm_sim.smoke.model_checks import RandomCommandReport, random_commands
from swarm_sim.smoke.run import Result, check, run
from swarm_sim.smoke.scenario_checks import DURATION

__all__ = ["DURATION", "KINDS", "Item", "RandomCommandReport", "Result", "SmokeInputError", "check",
           "collect", "random_commands", "run"]
