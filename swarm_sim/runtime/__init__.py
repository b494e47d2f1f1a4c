"""The runtime: a scenario built into runtime objects (:mod:`.build`), periodic tasks
(:mod:`.schedule`), one agent per vehicle (:mod:`.agent`), target sources (:mod:`.targets`), the
step-wise :class:`Runner` (:mod:`.loop`), its observers (:mod:`.observers`), and running a
scenario end to end into a run folder (:mod:`.execute`).

Typical use::

    from swarm_sim.runtime import prepare, execute
    plan = prepare("default", duration=10.0)      # a path or a shipped scenario's name
    result = execute(plan, out_dir=None, record=False)
    result.status, result.summary["metrics"], result.timeseries["t"]
    read_series("runs/default")["t"]               # a run folder's series, ended or still going

or step by step::

    runner = Runner(plan); runner.reset(seed=3)
    while not runner.done:
        runner.step()                              # one scheduled instant
"""

from swarm_sim.runtime.build import Plan, plan
from swarm_sim.runtime.execute import execute, prepare, resolve, validate
from swarm_sim.runtime.loop import Runner, RunResult, Snapshot
from swarm_sim.runtime.observers import Observer
from swarm_sim.runtime.series_store import read_series

__all__ = ["Observer", "Plan", "RunResult", "Runner", "Snapshot", "execute", "plan", "prepare", "read_series",
           "resolve", "validate"]
