"""Where a sweep's runs execute: local processes (one per core by default) or a Ray cluster.
Both take the same (RunSpec, Collect) pairs to the same worker function and yield its rows as
runs finish, so the results are the same numbers on either.

Stopping: when the sweep is interrupted (Ctrl-C, SIGTERM, or its consumer stops reading), the
local workers are terminated at once (they ignore SIGINT, so a terminal's Ctrl-C reaches only the
sweep, which then stops them) and a Ray run cancels its tasks and shuts down the cluster it
started. The runs cut short have no row, so a resumed sweep runs them again."""

from __future__ import annotations

import multiprocessing
import os
import signal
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


def worker_signals() -> None:
    """A pool worker's signals: SIGINT ignored (the sweep decides), SIGTERM back to its default
    (a forked worker would otherwise inherit the command line's handler and not die)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def stop_workers(pool: ProcessPoolExecutor, workers: list, grace: float = 3.0) -> None:
    """Cancel what has not started and end the pool's processes now: SIGTERM, then SIGKILL
    for any still alive after ``grace`` s."""
    pool.shutdown(wait=False, cancel_futures=True)
    for p in workers:
        p.terminate()
    for p in workers:
        p.join(timeout=grace)
    for p in workers:
        if p.is_alive():
            p.kill()
            p.join(timeout=1.0)


def run_local(runs: list[RunSpec], collect: Collect, workers: int | None = None) -> Iterator[dict]:
    """Rows of the runs from a pool of ``workers`` processes, in the order they finish. A worker
    that dies (a segfault, the OOM killer) breaks the pool: the runs it held are tried once more
    in a new pool, and a run that kills a worker twice is recorded as crashed."""
    workers = workers or default_workers()
    todo, tries = list(runs), {r.id: 0 for r in runs}
    while todo:
        broken = []
        before = set(multiprocessing.active_children())
        pool = ProcessPoolExecutor(max_workers=min(workers, len(todo)), initializer=worker_signals)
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
        except BaseException:  # interrupted (Ctrl-C, SIGTERM, the consumer stopped): stop them all
            stop_workers(pool, [p for p in multiprocessing.active_children() if p not in before])
            raise
        pool.shutdown(wait=True)
        for spec in broken:
            tries[spec.id] += 1
            if tries[spec.id] >= 2:
                yield _crashed(spec, "the worker process died running it (twice)")
            else:
                todo.append(spec)


def _init_ray(ray, address: str, workers: int | None) -> None:
    """``ray.init`` with the command line's SIGTERM handler kept: Ray sets one that exits with
    code 15 (during start-up, a SIGTERM through it ends as an interrupt here)."""
    kwargs = {"num_cpus": workers or default_workers()} if address == "local" else {"address": address}
    ours = signal.getsignal(signal.SIGTERM)
    try:
        ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
    except SystemExit as exc:  # Ray's handler ran: SIGTERM while the cluster started
        raise KeyboardInterrupt("SIGTERM while Ray started") from exc
    finally:
        if ours is not None and signal.getsignal(signal.SIGTERM) is not ours:
            signal.signal(signal.SIGTERM, ours)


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
    refs: dict = {}
    try:
        if started:
            _init_ray(ray, address, workers)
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
    except BaseException:  # interrupted: the tasks still queued or running end now
        for ref in refs:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started:
            ray.shutdown()
