"""Sweeps: one scenario over many seeds, parameter values and variants, on local processes or
a Ray cluster, with the statistics to compare them (``swarm-sim sweep``, docs/sweeps.md).

    sweep, base = load_sweep("sweeps/seed000_controllers.yaml")
    result = run_sweep(sweep, base, "sweeps_out/seed000_controllers", workers=2)
"""

from __future__ import annotations

import json
import platform
import time
from dataclasses import dataclass
from pathlib import Path

from swarm_sim.sweeps.expand import RunSpec, expand
from swarm_sim.sweeps.spec import Sweep, load_sweep
from swarm_sim.sweeps.stats import paired, summarize, value_columns
from swarm_sim.sweeps.store import RowLog, read_rows, write_csv

__all__ = ["RunSpec", "Sweep", "SweepResult", "check_runs", "expand", "load_sweep", "run_sweep"]


@dataclass
class SweepResult:
    rows: list[dict]  # every run, in the grid's order
    statistics: list[dict]
    comparisons: list[dict]
    ran: int  # runs executed this time (the others were resumed from the folder)
    interrupted: bool
    wall_s: float


def check_runs(runs: list[RunSpec]) -> None:
    """Every check ``run`` makes (world compiled) on each distinct scenario of the sweep (the
    seeds do not change what is valid); raises ScenarioError naming the run's key path."""
    from swarm_sim.runtime import validate

    seen = set()
    for spec in runs:
        key = (spec.variant, json.dumps(spec.point, sort_keys=True, default=str))
        if key not in seen:
            seen.add(key)
            validate(spec.resolved)


def run_sweep(sweep: Sweep, base_dir: Path, out: str | Path, workers: int | None = None,
              ray_address: str | None = None, source: str = "<sweep>", progress: bool = True,
              runs: list[RunSpec] | None = None) -> SweepResult:
    """Run what the folder ``out`` does not hold yet, append each row as it finishes, then write
    the table, the statistics, the comparisons, the plots and sweep.json. Ctrl-C stops it with
    what finished kept (run it again to resume)."""
    from swarm_sim.sweeps import executors

    out = Path(out)
    runs = runs if runs is not None else expand(sweep, base_dir, source)
    check_runs(runs)
    done = {r["id"]: r for r in read_rows(out) if r["id"] in {s.id for s in runs}}
    todo = [s for s in runs if s.id not in done]
    t0, interrupted, ran = time.perf_counter(), False, 0
    log = RowLog(out)
    bar = _bar(len(runs), len(done), progress)
    stream = (executors.run_ray(todo, sweep.collect, ray_address, workers) if ray_address
              else executors.run_local(todo, sweep.collect, workers))
    try:
        for row in stream:
            if row["status"] == "interrupted":  # stopped with the sweep: redone on resume
                interrupted = True
                continue
            done[row["id"]] = row
            log.add(row)
            ran += 1
            bar.update(1)
            bar.set_postfix(failed=sum(r["status"] != "ok" for r in done.values()), refresh=False)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        stream.close()  # an interrupted stream stops its workers now, not when it is collected
        log.close()
        bar.close()
    wall = time.perf_counter() - t0
    rows = [done[s.id] for s in runs if s.id in done]
    return _write(sweep, out, rows, runs, ran, interrupted, wall, workers, ray_address, source)


def _bar(total: int, initial: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="run", disable=not enabled, dynamic_ncols=True)


def _write(sweep, out, rows, runs, ran, interrupted, wall, workers, ray_address, source) -> SweepResult:
    from swarm_sim.evaluation.summary import provenance
    from swarm_sim.sweeps import executors, plots

    axes = [a.column for a in sweep.axes]
    variants = list(sweep.variants)
    stats = summarize(rows, axes)
    comps = paired(rows, axes, variants)
    write_csv(out / "results.csv", rows, ["id", "variant", "seed", *axes, "status", "message", "wall_s"])
    write_csv(out / "statistics.csv", stats)
    write_csv(out / "comparisons.csv", comps)
    figures = out / "plots"
    figures.mkdir(exist_ok=True)
    chosen = list(sweep.collect.metrics) + list(sweep.collect.series)
    shown = chosen or [c for c in value_columns(rows, axes) if c.startswith("check:")]
    files = plots.plot_against_axes([s for s in stats if s["value"] in shown], axes, figures) + \
        plots.box_plots(rows, shown, variants, figures)
    meta = {"sweep": sweep.model_dump(mode="json"), "source": source, "runs_total": len(runs),
            "runs_finished": len(rows), "ran_this_time": ran, "interrupted": interrupted,
            "executor": f"ray ({ray_address})" if ray_address else "local processes",
            "workers": workers or executors.default_workers(), "wall_s": wall,
            "runs_per_minute": 60.0 * ran / wall if ran and wall > 0 else None,
            "statuses": {s: sum(r["status"] == s for r in rows) for s in sorted({r["status"] for r in rows})},
            "plots": [str(f.relative_to(out)) for f in files],
            "provenance": {**provenance(source, sweep.seed), "machine": platform.machine()}}
    (out / "sweep.json").write_text(json.dumps(meta, indent=2, default=str))
    return SweepResult(rows, stats, comps, ran, interrupted, wall)
