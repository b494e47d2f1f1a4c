"""Running a scenario end to end: resolve it, build it, run it with the standard observers,
write its run folder. The CLI, the tests and the benchmarks all go through here.

The run folder holds ``summary.json`` (with provenance), ``timeseries.npz``, ``resolved.yaml``
(the scenario after ``extends:`` and command-line overrides, file paths made absolute: run it
with the same seed to reproduce the run bit for bit), the rerun recording, and ``error.log``
with the traceback if the run ended on an error that is not the user's. These are written
however the run ends.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from swarm_sim.evaluation.summary import build_summary, file_digest, finite, json_default
from swarm_sim.runtime import checkpoint
from swarm_sim.runtime.build import Plan, plan
from swarm_sim.runtime.loop import Runner, RunResult
from swarm_sim.runtime.observers import CommandStatistics, Encounters, Recording, TimeSeries
from swarm_sim.scenario import ScenarioError, parse_scenario, read_scenario_data, resolve_scenario_path


@dataclass
class Resolved:
    """A scenario file read with its ``extends`` chain and overrides applied, not yet built."""

    source: str
    base_dir: Path
    data: dict


def resolve(scenario: str | Path | dict, seed: int | None = None,
            duration: float | None = None) -> Resolved:
    """Read a scenario (a path, the name of a shipped scenario, or a mapping of scenario keys
    whose files are relative to the working folder) and apply the overrides."""
    if isinstance(scenario, dict):
        path, data = Path("<scenario>"), json.loads(json.dumps(scenario))
    else:
        path = resolve_scenario_path(scenario)
        data = read_scenario_data(path)
    if isinstance(data, dict):
        if seed is not None:
            data["seed"] = int(seed)
        if duration is not None:
            data["duration"] = float(duration)
    return Resolved(str(path), path.parent if path.exists() else Path("."), data)


def prepare(scenario: str | Path | dict | Resolved, seed: int | None = None,
            duration: float | None = None) -> Plan:
    """The checked :class:`Plan` of a scenario file; raises ``ScenarioError`` on bad input."""
    r = scenario if isinstance(scenario, Resolved) else resolve(scenario, seed, duration)
    p = plan(parse_scenario(r.data, r.source), r.source, r.base_dir)
    p.resolved = _absolute_paths(r.data, r.base_dir)
    return p


def validate(scenario: str | Path | dict | Resolved | Plan, seed: int | None = None,
             duration: float | None = None) -> Plan:
    """Everything ``run`` checks, including building the world, without stepping (a ``Plan``
    from :func:`prepare` is taken as it is)."""
    p = scenario if isinstance(scenario, Plan) else prepare(scenario, seed, duration)
    runner = Runner(p)
    runner.reset()
    runner.world.close()
    return p


CHECKPOINT = "checkpoint.pkl"


@dataclass
class _Standard:
    """The standard observers of a run and what a checkpoint carries beside them."""

    series: TimeSeries
    encounters: Encounters
    stats: CommandStatistics
    wall_before: float = 0.0  # wall time (s) of the segments before a resume
    resumed_at: tuple = ()  # the simulated times (s) the run was resumed from
    every: float | None = None  # the checkpoint period (s of simulated time)
    source: tuple = ()  # (scenario file, its SHA-256) the run was started from

    @property
    def observers(self) -> list:
        return [self.series, self.encounters, self.stats]

    def save(self, runner, out: Path, wall_now: float) -> None:
        runner.flush_samples()  # the samples so far in the series the checkpoint keeps
        checkpoint.save(runner, out / CHECKPOINT, self.observers,
                        {"wall": self.wall_before + wall_now, "resumed_at": list(self.resumed_at),
                         "every": self.every, "source": list(self.source)})

    @classmethod
    def fresh(cls, p: Plan, out: Path | None) -> _Standard:
        return cls(TimeSeries(out), Encounters(), CommandStatistics(),
                   source=(p.source, file_digest(p.source)))

    @classmethod
    def resumed(cls, runner, out: Path) -> _Standard:
        (series, encounters, stats), extra = checkpoint.load(runner, out / CHECKPOINT)
        return cls(series, encounters, stats, extra["wall"], (*extra["resumed_at"], runner.time),
                   extra["every"], tuple(extra["source"]))

    def summarize(self, runner, status: str, message: str, wall: float) -> dict:
        """The run's summary; a resumed run's names the scenario file it was started from (not
        the run folder's resolved.yaml it was rebuilt from), with all its wall time."""
        summary = build_summary(runner, self.series.arrays(), self.stats.summary(), status, message,
                                self.wall_before + wall)
        if self.resumed_at:
            summary["source"] = self.source[0]
            summary["provenance"]["scenario_sha256"] = self.source[1]
            summary["resumed_at"] = list(self.resumed_at)
        return summary


def _checkpointer(std: _Standard, out: Path, every: float, t0: float):
    """The after-step hook writing a checkpoint at every multiple of ``every`` s after t0."""
    due = [every * (math.floor(t0 / every + 1e-9) + 1)]
    clock = time.perf_counter()

    def after_step(runner) -> None:
        if runner.time >= due[0] - 1e-9:
            std.save(runner, out, time.perf_counter() - clock)
            due[0] += every

    return after_step


def execute(p: Plan, out_dir: str | Path | None = None, record: bool = True, progress=None,
            runner: Runner | None = None, checkpoint_every: float | None = None,
            resume: bool = False) -> RunResult:
    """Run a plan from a fresh episode to its end (or its stop) and write the run folder if
    ``out_dir`` is given. ``runner``: a Runner of this plan to use (e.g. one a signal handler
    can stop); it is reset with its seed if it has been reset before, else with the plan's.
    ``checkpoint_every`` (s of simulated time): write ``checkpoint.pkl`` in the run folder that
    often, and when a requested stop ends the run (:mod:`swarm_sim.runtime.checkpoint`);
    ``resume``: go on from the folder's checkpoint instead of starting (raises
    ``CheckpointError`` if it cannot; checkpoints go on at the saved period unless
    ``checkpoint_every`` is given; the recording goes on in ``<name>.from-<t>s.rrd``)."""
    out = Path(out_dir) if out_dir is not None else None
    if (checkpoint_every is not None or resume) and out is None:
        raise ValueError("checkpoints need a run folder")
    if checkpoint_every is not None and not checkpoint_every > 0:
        raise ValueError(f"checkpoint_every: expected a positive number of seconds, got {checkpoint_every}")
    created = out is not None and not out.exists()
    if out is not None and not resume:
        _new_run_folder(out, p)
    runner = runner or Runner(p)
    std = _Standard.resumed(runner, out) if resume else _Standard.fresh(p, out)
    std.every = checkpoint_every if checkpoint_every is not None else std.every
    seed = runner.seed if resume or runner.world is not None else p.seed
    observers = std.observers + _recording(p, out, record, seed, std if resume else None,
                                           runner.time if resume else 0.0)
    own = list(runner.observers)
    runner.observers = own + observers
    try:
        if resume:
            for o in observers[3:]:  # the recording starts again; the others were saved
                o.start(runner)
        else:
            try:
                runner.reset(seed)
            except ScenarioError:
                if created and not any(out.iterdir()):
                    out.rmdir()
                raise
        after_step = _checkpointer(std, out, std.every, runner.time) if std.every else None
        runner.wake_every(std.every)  # checkpoints at their times, not at the next wake-up
        status, message, tb, wall = runner.run(progress, after_step)
    finally:
        runner.observers = own
        runner.wake_every(None)
    resumable = bool(std.every) and status == "interrupted"
    if resumable and runner.stop_requested:
        std.save(runner, out, wall)  # stopped between two instants: resume from here
    summary = std.summarize(runner, status, message, wall)
    result = RunResult(summary["status"], summary, std.series.arrays(), tb, out, runner)
    if out is not None:
        write_outputs(out, result, p.resolved, std.series, keep_parts=resumable)
        if std.every and not resumable:  # the run has ended: nothing left to resume
            _remove_checkpoint(out)
    return result


def _new_run_folder(out: Path, p: Plan) -> None:
    """The folder of a run starting: its resolved scenario (what a resume rebuilds the plan
    from), and no checkpoint of an earlier run left in it."""
    out.mkdir(parents=True, exist_ok=True)
    _remove_checkpoint(out)
    if p.resolved is not None:
        (out / "resolved.yaml").write_text(_yaml_text(p.resolved))


def _remove_checkpoint(out: Path) -> None:
    """The folder's checkpoint, and the temporary file of one a kill interrupted while written."""
    for name in (CHECKPOINT, CHECKPOINT + ".tmp"):
        (out / name).unlink(missing_ok=True)


def _recording(p: Plan, out: Path | None, record: bool, seed: int, resumed: _Standard | None,
               t: float) -> list:
    """The Recording observer if the scenario records and there is a run folder; a resumed run
    records into ``<name>.from-<t>s.rrd`` beside the first file (the same recording id, so
    rerun shows the files as one recording), its trails drawn from the series so far."""
    sc = p.scenario
    if not (record and sc.recording.enabled and out is not None):
        return []
    path, history = out / sc.recording.path, None
    if resumed is not None:
        path = path.with_name(f"{path.stem}.from-{t:g}s{path.suffix}")
        history = resumed.series.arrays()
        _finish_killed_recordings(out)
    return [Recording(path, f"{sc.name}-seed{seed}", sc.recording.chunk_seconds, history)]


def _finish_killed_recordings(out: Path) -> None:
    """Give rerun's footer to the recordings of the run's earlier segments that a kill left
    without one (complete up to their last flush), so that every file of a resumed run verifies."""
    from swarm_sim.rrd import finish, has_footer

    for old in sorted(out.glob("*.rrd")):
        if not has_footer(old):
            finish(old)


def write_outputs(out: Path, result: RunResult, resolved: dict | None, series: TimeSeries,
                  keep_parts: bool = False) -> None:
    """The run folder's files (``keep_parts``: leave the time series' part files for a resume)."""
    (out / "summary.json").write_text(json.dumps(finite(result.summary), indent=2, default=json_default))
    series.write(out / "timeseries.npz", keep_parts)
    if resolved is not None:
        (out / "resolved.yaml").write_text(_yaml_text(resolved))
    if result.traceback:
        (out / "error.log").write_text(result.traceback)


def _absolute_paths(data: dict, base_dir: Path) -> dict:
    """The scenario data with the files it names (mesh obstacles, controller module files)
    made absolute, so it runs from any folder."""
    data = json.loads(json.dumps(data, default=str))  # a deep copy of plain YAML data

    def absolute(f):
        return str((base_dir / f).resolve()) if isinstance(f, str) and not Path(f).is_absolute() else f

    for o in data.get("obstacles") or []:
        if isinstance(o, dict) and "file" in o:
            o["file"] = absolute(o["file"])
    mods = data.get("controller_modules")
    if isinstance(mods, list):
        data["controller_modules"] = [absolute(m) if isinstance(m, str) and m.endswith(".py") else m
                                      for m in mods]
    return data


def _yaml_text(data) -> str:
    """``yaml.safe_dump`` in key order, with libyaml's emitter where PyYAML has it (the same
    text, four times faster: 0.14 s -> 0.04 s for swarm100's 100 vehicles)."""
    return yaml.dump(data, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False)
