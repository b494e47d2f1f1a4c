"""Running the smoke checks of collected items, in this process or in ``jobs`` worker processes,
each item's outcome reported as it ends."""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

from swarm_sim.smoke.discovery import Item
from swarm_sim.smoke.model_checks import models_on_path
from swarm_sim.smoke.scenario_checks import DURATION


@dataclass
class Result:
    """An item's outcome: ``passed``, a one-line ``message`` (what was seen, or what failed and
    where), and the wall time it took (s)."""

    item: Item
    passed: bool
    message: str
    seconds: float

    def line(self) -> str:
        return (f"{'PASS' if self.passed else 'FAIL'}  {self.item.kind:10s} {self.item.name}: "
                f"{self.message} ({self.seconds:.1f} s)")


def check(item: Item, duration: float = DURATION) -> Result:
    """Check one item; a check that raises is a failure naming the exception (an interrupt is
    not caught)."""
    from swarm_sim.smoke.controller_checks import check_module
    from swarm_sim.smoke.model_checks import check_model_folder
    from swarm_sim.smoke.scenario_checks import check_scenario

    t0 = time.perf_counter()
    try:
        if item.kind == "model":
            passed, message = check_model_folder(Path(item.target))
        elif item.kind == "scenario":
            passed, message = check_scenario(item.target, duration)
        else:
            passed, message = check_module(item.target)
    except Exception as exc:
        where = traceback.extract_tb(exc.__traceback__)[-1]
        passed, message = False, (f"the check raised {type(exc).__name__}: {exc} "
                                  f"({Path(where.filename).name}:{where.lineno})")
    return Result(item, passed, " ".join(message.split()), time.perf_counter() - t0)


def model_roots(items: list[Item]) -> list[Path]:
    """The folders holding the model folders among ``items`` (what ``SWARM_SIM_MODELS`` needs
    for the scenarios checked beside them), each once."""
    roots: list[Path] = []
    for item in items:
        root = Path(item.target).parent
        if item.kind == "model" and root not in roots:
            roots.append(root)
    return roots


def run(items: list[Item], duration: float = DURATION, jobs: int = 1,
        on_result: Callable[[Result], None] | None = None) -> list[Result]:
    """Every item's :class:`Result`, in the items' order; ``on_result`` is called as each one
    ends (in the order they end with ``jobs`` > 1). The model folders among the items are on
    ``SWARM_SIM_MODELS`` while the checks run, so scenarios checked with them find them."""
    results: dict[int, Result] = {}

    def done(i: int, r: Result) -> None:
        results[i] = r
        if on_result is not None:
            on_result(r)

    with models_on_path(*model_roots(items)):
        if jobs <= 1 or len(items) <= 1:
            for i, item in enumerate(items):
                done(i, check(item, duration))
        else:
            _run_pool(items, duration, jobs, done)
    return [results[i] for i in sorted(results)]


def _run_pool(items: list[Item], duration: float, jobs: int, done) -> None:
    import multiprocessing

    from swarm_sim.sweeps.executors import stop_workers, worker_signals

    before = set(multiprocessing.active_children())
    pool = ProcessPoolExecutor(max_workers=min(jobs, len(items)), initializer=worker_signals)
    try:
        pending = {pool.submit(check, item, duration): i for i, item in enumerate(items)}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                i = pending.pop(future)
                try:
                    r = future.result()
                except Exception as exc:  # the worker died (a segfault, the OOM killer)
                    r = Result(items[i], False, f"the worker process died checking it: {exc}", float("nan"))
                done(i, r)
    except BaseException:  # interrupted: stop the workers now
        stop_workers(pool, [p for p in multiprocessing.active_children() if p not in before])
        raise
    pool.shutdown(wait=True)
