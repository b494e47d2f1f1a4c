"""Where a sweep's runs execute: local processes (one per core by default) or a Ray cluster.
Both take the same (RunSpec, Collect) pairs to the same worker function and yield its rows as
runs finish, so the results are the same numbers on either."""

from __future__ import annotations

import os
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from swarm_sim.sweeps.expand import RunSpec
from swarm_sim.sweeps.spec import Collect
from swarm_sim.sweeps.worker import run_one


def default_workers() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _crashed(spec: RunSpec, message: str) -> dict:
    return {"id": spec.id, "variant": spec.variant, "seed": spec.seed, **spec.point,
            "status": "crashed", "message": message, "wall_s": float("nan")}


def run_local(runs: list[RunSpec], collect: Collect, workers: int | None = None) -> Iterator[dict]:
    """Rows of the runs from a pool of ``workers`` processes, in the order they finish. A worker
    that dies (a segfault, the OOM killer) breaks the pool: the runs it held are tried once more
    in a new pool, and a run that kills a worker twice is recorded as crashed."""
    workers = workers or default_workers()
    todo, tries = list(runs), {r.id: 0 for r in runs}
    while todo:
        broken = []
        pool = ProcessPoolExecutor(max_workers=min(workers, len(todo)))
        try:
            pending = {pool.submit(run_one, spec, collect): spec for spec in todo}
            todo = []
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    spec = pending.pop(future)
                    try:
                        yield future.result()
                    except BrokenProcessPool:
                        broken.append(spec)
        finally:  # interrupted (Ctrl-C, the consumer stopped): start nothing more
            pool.shutdown(wait=True, cancel_futures=True)
        for spec in broken:
            tries[spec.id] += 1
            if tries[spec.id] >= 2:
                yield _crashed(spec, "the worker process died running it (twice)")
            else:
                todo.append(spec)


def run_ray(runs: list[RunSpec], collect: Collect, address: str = "local",
            workers: int | None = None) -> Iterator[dict]:
    """Rows of the runs as Ray tasks, in the order they finish. ``address``: ``local`` starts a
    cluster on this machine (``workers`` CPUs), anything else joins that cluster. A task whose
    worker dies is recorded as crashed (Ray has already retried it)."""
    try:
        import ray
    except ImportError:
        raise SystemExit("--ray needs Ray: pip install 'swarm-sim[ray]'") from None
    started = not ray.is_initialized()
    if started:
        kwargs = {"num_cpus": workers or default_workers()} if address == "local" else {"address": address}
        ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
    try:
        task = ray.remote(num_cpus=1, max_retries=1)(run_one)
        collect_ref = ray.put(collect)
        refs = {task.remote(spec, collect_ref): spec for spec in runs}
        while refs:
            done, _ = ray.wait(list(refs), num_returns=1)
            spec = refs.pop(done[0])
            try:
                yield ray.get(done[0])
            except (ray.exceptions.WorkerCrashedError, ray.exceptions.RayTaskError) as exc:
                yield _crashed(spec, f"{type(exc).__name__}: {str(exc).splitlines()[0]}")
    finally:
        if started:
            ray.shutdown()
