"""Command line.

``swarm-sim run SCENARIO [--out DIR] [--duration S] [--seed N] [--no-record] [--checkpoint-every S]``
    SCENARIO is a path or a shipped scenario's name (``default``). Writes DIR/summary.json,
    DIR/timeseries.npz, DIR/resolved.yaml and DIR/recording.rrd, however the run ends; while it
    runs, the time series so far in DIR/timeseries.parts/ and, with ``--checkpoint-every``,
    DIR/checkpoint.pkl every S simulated seconds and when it is stopped.
``swarm-sim resume RUN_DIR [--no-record] [--checkpoint-every S]``  a stopped or killed run goes
on from its last checkpoint (the time series after it equal an uninterrupted run's, bit for bit).
``swarm-sim validate SCENARIO``  every check ``run`` makes, world compiled, nothing stepped.
``swarm-sim list``  models, controllers and shipped scenarios.
``swarm-sim compare RUN_DIR ... [--json FILE] [--markdown FILE] [--settling SIGNAL]``  a table of
metrics across runs.
``swarm-sim smoke [PATH ...] [--duration S] [--jobs N] [--junit FILE]``  physics smoke checks of
model folders, scenario files and controller modules (default: what the working folder holds),
one line per item; exit 0 if every one passed, 1 if one failed, 2 a path that names nothing.
``swarm-sim trial MODEL KIND [--helm X] [--change DEG] [--speed N] [--duration S] [--out DIR]``
a standard manoeuvring trial of a model (turning, zigzag, spiral, reverse_spiral, stopping,
pullout; depth_change and vertical_zigzag for a torpedo AUV; position_step, altitude_step,
heading_step and climb for a quadrotor): a run folder as ``run`` writes, with the trial's
criteria, the IMO limits scaled to the vehicle and its linear course stability in summary.json,
printed.
``swarm-sim demo``  steps a three-vehicle world open loop and prints positions.
``swarm-sim plot RUN_DIR ... [--out DIR]``  paper-style figures (PNG and PDF) of run folders:
trajectories with obstacles and slots, errors, commands, controller signals, separation and
clearance; several folders overlay.
``swarm-sim render SCENARIO --out run.mp4 [--camera chase|top|free] [--duration S] [--fps F]``
the scenario rendered offscreen to a video (MUJOCO_GL=egl or osmesa headless).
``swarm-sim view SCENARIO [--speed X]``  the scenario live in MuJoCo's viewer (needs a display).
``swarm-sim sweep SWEEP [--out DIR] [--workers N] [--ray ADDRESS|local] [--check]``  a sweep
file's runs (seeds x axes x variants) on local processes or Ray, resuming what DIR holds;
writes DIR/results.csv, statistics.csv, comparisons.csv, plots/ and sweep.json. Exit code 0 if
every run ended ok, 1 if some did not (their status is in the table), 2 invalid input, 130
interrupted (run it again to resume).

Exit codes: 0 ran and every check passed; 1 a check failed; 2 invalid input (the message names
the file, the key path and what was expected); 3 the simulation diverged; 4 an error that is not
the user's (a bug: the traceback is in DIR/error.log); 130 interrupted (SIGINT or SIGTERM).
In every case but 2, the outputs up to the end are written.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import signal
import sys
import time
from pathlib import Path

# the other codes are the run's status (swarm_sim.runtime.RunResult.EXIT_CODES)
EXIT_OK, EXIT_INPUT, EXIT_ERROR, EXIT_INTERRUPTED = 0, 2, 4, 130
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, as a shell reports a reader that closed early


def _prepare(args):
    """(plan, None) or (None, error text) for the scenario named on the command line."""
    from swarm_sim.runtime import prepare
    from swarm_sim.scenario import ScenarioError

    try:
        return prepare(args.scenario, seed=getattr(args, "seed", None),
                       duration=getattr(args, "duration", None)), None
    except ScenarioError as exc:
        return None, str(exc)


def _cmd_validate(args) -> int:
    from swarm_sim.evaluation.checks import unreachable
    from swarm_sim.native import step as native_step
    from swarm_sim.runtime import prepare, validate
    from swarm_sim.scenario import ScenarioError

    plan, err = None, None
    try:
        plan = prepare(args.scenario, seed=args.seed, duration=args.duration)
        native_step.load()  # building the world compiles it on a new install: say so, as run does
        _raise_if_interrupted()
        validate(plan)
    except ScenarioError as exc:
        err = str(exc)
    if err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_INPUT
    sc = plan.scenario
    for warning in unreachable(sc.checks, plan.duration):
        print(f"warning: {warning}", file=sys.stderr)
    print(f"{args.scenario}: valid ({sc.name}: {len(sc.vehicles)} vehicles, {plan.duration:g} s)")
    return EXIT_OK


class _StopOnSignal:
    """While active, SIGINT and SIGTERM ask the runner to stop at its next instant."""

    def __init__(self, runner):
        self.runner = runner

    def __enter__(self):
        def handler(signum, frame):
            self.runner.request_stop(f"stopped by {signal.Signals(signum).name}")

        self.old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
        return self

    def __exit__(self, *exc):
        for s, h in self.old.items():
            signal.signal(s, h)


def _nothing_to_resume(run_dir: Path) -> str | None:
    """Why a run folder cannot be resumed (no checkpoint), or None."""
    from swarm_sim.runtime.execute import CHECKPOINT

    if (run_dir / CHECKPOINT).exists():
        return None
    ended = run_dir / "summary.json"
    why = (f"the run has ended ({json.loads(ended.read_text()).get('status')}, {ended})" if ended.exists()
           else "start the run with --checkpoint-every S")
    return f"{run_dir / CHECKPOINT}: no checkpoint to resume from ({why})"


def _cmd_run(args) -> int:
    from swarm_sim.runtime import Runner, execute
    from swarm_sim.runtime.checkpoint import CheckpointError
    from swarm_sim.scenario import ScenarioError

    resume = getattr(args, "run_dir", None)
    if resume is not None:  # swarm-sim resume RUN_DIR: the plan the run was made from
        err = _nothing_to_resume(Path(resume))
        if err:
            print(f"error: {err}", file=sys.stderr)
            return EXIT_INPUT
        args.scenario, args.out = str(Path(resume) / "resolved.yaml"), resume
    plan, err = _prepare(args)
    if err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_INPUT
    out = Path(args.out) if args.out else Path("runs") / plan.scenario.name
    args.log_dir = out  # where main() writes error.log if something breaks before the run does
    from swarm_sim.evaluation.checks import unreachable
    from swarm_sim.native import step as native_step

    for warning in unreachable(plan.scenario.checks, plan.duration):
        print(f"warning: {warning}", file=sys.stderr)

    native_step.load()  # a first run compiles it: say so rather than sit silent
    _raise_if_interrupted()
    runner = Runner(plan)
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=round(plan.duration, 3), unit="sim s", leave=False)
    with _StopOnSignal(runner):
        try:
            result = execute(plan, out, record=not args.no_record,
                             progress=(lambda dt: bar.update(round(dt, 6))) if bar else None,
                             runner=runner, checkpoint_every=getattr(args, "checkpoint_every", None),
                             resume=resume is not None)
        except (ScenarioError, CheckpointError) as exc:  # found while compiling the world or resuming
            print(f"error: {exc}", file=sys.stderr)
            return EXIT_INPUT
        finally:
            if bar is not None:
                bar.close()
    s = result.summary
    rtf = f"{s['real_time_factor']:.1f}x real time" if s["real_time_factor"] else "no wall time"
    print(f"{plan.scenario.name}: {s['status']} after {s['sim_time']:.1f} s sim in {s['wall_time']:.1f} s "
          f"wall ({rtf}) -> {out}")
    if s["message"]:
        print(f"  {s['message']}")
    if result.traceback:
        print(f"  the traceback is in {out / 'error.log'}; please report it", file=sys.stderr)
    for c in s["checks"]:
        if c["passed"] is None:
            print(f"  [SKIP] {c['name']}: {c['reason']}")
            continue
        val = "n/a" if c["value"] is None else f"{c['value']:.3g}"
        who = f" ({c['worst_vehicle']})" if c["worst_vehicle"] else ""
        print(f"  [{'PASS' if c['passed'] else 'FAIL'}] {c['name']}: {val}{who}")
    return result.exit_code


def _cmd_compare(args) -> int:
    import json

    from swarm_sim.evaluation.compare import compare, table

    try:
        rows = compare(args.runs, tuple(args.settling))
    except (OSError, KeyError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    text = table(rows)
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2))
    if args.markdown:
        Path(args.markdown).write_text(text + "\n")
    return EXIT_OK


def _cmd_list(args) -> int:
    import shutil

    from swarm_sim import catalog

    kinds = [args.kind] if args.kind else list(catalog.KINDS)
    entries = {kind: catalog.entries(kind) for kind in kinds}
    if args.name:
        found = [e for kind in kinds for e in entries[kind] if e.name == args.name]
        if not found:
            names = sorted(e.name for kind in kinds for e in entries[kind])
            print(f"error: no {args.kind[:-1] if args.kind else 'model, controller or scenario'} named "
                  f"{args.name!r}; known: {', '.join(names)}", file=sys.stderr)
            return EXIT_INPUT
        for e in found:
            print(f"{e.name} ({e.kind}, {e.origin}{', ' + e.detail if e.detail else ''})\n")
            print(_wrapped(e.text or "(no description)"))
        return EXIT_OK
    width = shutil.get_terminal_size((100, 24)).columns
    for kind in kinds:
        print(f"{kind}:")
        rows = entries[kind]
        name_w = max((len(e.name) for e in rows), default=0)
        for e in rows:
            tag = f"[{e.origin}{', ' + e.detail if e.detail else ''}]"
            head = f"  {e.name:{name_w}s}  "
            if args.long:
                print(f"{head}{tag}")
                print(_wrapped(e.text or "(no description)", indent="      "))
                continue
            room = width - len(head) - len(tag) - 2
            text = catalog.one_line(e.summary, room) if room >= 20 else ""
            print(f"{head}{text}  {tag}" if text else f"{head}{tag}")
    return EXIT_OK


def _wrapped(text: str, indent: str = "") -> str:
    import shutil
    import textwrap

    width = min(shutil.get_terminal_size((100, 24)).columns, 100)
    return "\n\n".join(textwrap.fill(p, width, initial_indent=indent, subsequent_indent=indent,
                                       break_on_hyphens=False, break_long_words=False)
                       for p in text.split("\n\n"))


def _cmd_demo(args) -> int:
    """A quadrotor hovering over a USV under way and a REMUS at 1500 rpm, open loop."""
    import numpy as np

    from swarm_sim import Environment, VehicleSpec, World

    world = World([
        VehicleSpec("uav", "quadrotor", pos=(0, 0, 20), keyframe="hover"),
        VehicleSpec("usv", "usv", pos=(0, 0, None)),
        VehicleSpec("auv", "remus100", pos=(0, 5, -20), vel_body=(1.5, 0, 0)),
    ], environment=Environment(water_density=1025.0))
    world.command("usv", propeller_speeds=[70.0, 70.0])
    world.command("auv", rpm=1500)
    quad = world.vehicles["uav"]
    quad.command(rotor_speeds=[quad.hover_speed(world.environment.gravity)] * 4)
    steps = int(round(args.duration / world.timestep))
    chunk = max(1, int(round(1.0 / world.timestep)))
    t0 = time.perf_counter()
    print(f"{'t (s)':>6} " + " ".join(f"{vid + ' x, y, z (m)':>26}" for vid in world.vehicles))
    done = 0
    while done < steps:
        k = min(chunk, steps - done)
        world.step(k)
        done += k
        row = " ".join(f"{np.array2string(s.position, precision=2, suppress_small=True):>26}"
                       for s in world.states().values())
        print(f"{world.time:6.1f} {row}")
    wall = time.perf_counter() - t0
    print(f"simulated {world.time:.1f} s in {wall:.2f} s wall ({world.time / wall:.1f}x real time)")
    return EXIT_OK


def _cmd_plot(args) -> int:
    from swarm_sim.evaluation.figures import write

    args.log_dir = args.out or Path(args.runs[0]) / "plots"
    try:
        files = write(args.runs, args.log_dir)
    except FileNotFoundError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(f"{len(files)} files -> {files[0].parent}")
    return EXIT_OK


def _cmd_render(args) -> int:
    import os

    if os.environ.get("MUJOCO_GL", "") in ("", "disable"):
        os.environ["MUJOCO_GL"] = "egl"  # headless by default; MuJoCo reads it at first render
    from swarm_sim.video import RenderingUnavailable, render

    args.log_dir = Path(args.out).parent
    try:
        r = render(args.scenario, args.out, args.camera, args.duration, args.fps, args.width,
                   args.height, args.seed)
    except RenderingUnavailable as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(f"{r['frames']} frames at {args.fps:g} fps -> {r['path']}")
    return EXIT_OK


def _cmd_view(args) -> int:
    import os

    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        print("error: swarm-sim view opens a window and needs a display (DISPLAY is not set); "
              "run it under xvfb-run, or write a video with swarm-sim render", file=sys.stderr)
        return EXIT_INPUT
    from swarm_sim.viewer import view

    view(args.scenario, args.speed, args.duration, args.seed)
    return EXIT_OK


def _cmd_sweep(args) -> int:
    from swarm_sim.sweeps import check_runs, expand, load_sweep, run_sweep

    if args.workers is not None and args.workers < 1:
        print("error: --workers must be at least 1", file=sys.stderr)
        return EXIT_INPUT
    sweep, base = load_sweep(args.sweep)
    runs = expand(sweep, base, args.sweep)
    if args.check:
        check_runs(runs)
        print(f"{args.sweep}: valid ({len(runs)} runs: {len(sweep.variants)} variants, "
              f"{len(runs) // len(sweep.variants) // len(sweep.seed_list())} points, "
              f"{len(sweep.seed_list())} seeds)")
        return EXIT_OK
    out = args.out or f"sweeps_out/{sweep.name}"
    args.log_dir = out
    result = run_sweep(sweep, base, out, args.workers, args.ray, args.sweep, runs=runs)
    bad = sum(r["status"] != "ok" for r in result.rows)
    print(f"{sweep.name}: {len(result.rows)}/{len(runs)} runs finished ({result.ran} this time, "
          f"{result.wall_s:.0f} s), {bad} not ok -> {out}")
    if result.interrupted:
        return EXIT_INTERRUPTED
    return 1 if bad else EXIT_OK


def _cmd_trial(args) -> int:
    from swarm_sim.runtime import Runner
    from swarm_sim.scenario import ScenarioError
    from swarm_sim.trials import TrialError, run_trial, trial_plan
    from swarm_sim.trials.report import text

    options = dict(helm=args.helm, change=args.change, speed=args.speed, duration=args.duration)
    try:
        tr, plan = trial_plan(args.model, args.kind, **options)
    except (TrialError, ScenarioError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except ValueError as exc:  # an unknown model
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    out = Path(args.out) if args.out else Path("runs") / tr.name
    args.log_dir = out
    runner = Runner(plan)
    with _StopOnSignal(runner):
        result = run_trial(args.model, args.kind, out, record=not args.no_record, runner=runner,
                           **options)
    s = result.run.summary
    print(f"{tr.name}: {s['status']} after {s['sim_time']:.1f} s sim in {s['wall_time']:.1f} s wall "
          f"-> {out}")
    if s["message"]:
        print(f"  {s['message']}")
    print(text(result.report))
    return result.run.exit_code


def _cmd_smoke(args) -> int:
    from swarm_sim import smoke
    from swarm_sim.native import step as native_step
    from swarm_sim.smoke import junit

    try:
        items = smoke.collect(args.paths or ["."])
    except smoke.SmokeInputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    counts = ", ".join(f"{n} {kind}{'s' if n > 1 else ''}" for kind in smoke.KINDS
                       if (n := sum(i.kind == kind for i in items)))
    print(f"swarm-sim smoke: {len(items)} item{'s' if len(items) != 1 else ''} ({counts})", flush=True)
    native_step.load()  # a first run compiles it: say so rather than sit silent
    _raise_if_interrupted()
    results, t0 = [], time.perf_counter()

    def report(r):
        results.append(r)
        print(r.line(), flush=True)

    interrupted = None
    try:
        smoke.run(items, args.duration or smoke.DURATION, args.jobs, report)
    except KeyboardInterrupt as exc:  # also one a scenario's run ended on and the check raised again
        interrupted = _INTERRUPTED[0] if _INTERRUPTED else \
            "SIGTERM" if isinstance(exc, _Terminated) else "SIGINT (Ctrl-C)"
    failed = sum(not r.passed for r in results)
    if args.junit:
        print(f"JUnit XML -> {junit.write(results, args.junit, interrupted is not None)}")
    tail = f"; interrupted by {interrupted} after {len(results)} of {len(items)}" if interrupted else ""
    print(f"swarm-sim smoke: {len(results) - failed} passed, {failed} failed in "
          f"{time.perf_counter() - t0:.1f} s{tail}")
    return EXIT_INTERRUPTED if interrupted else (1 if failed else EXIT_OK)


SMOKE_EPILOG = """\
what each PATH may be:
  a model folder     NAME/NAME.xml with scene.xml and README.md (the SWARM_SIM_MODELS layout):
                     the scene compiles in MuJoCo; the vehicle steps 5 s under random in-range
                     commands with no MuJoCo or numerical warning, a finite state, speed within
                     50 m/s and body rates within 50 rad/s
  a scenario file    .yaml: it validates, its checks' windows lie inside its duration, it runs
                     --duration s without diverging or passing those bounds, and a second run
                     is the same bit for bit
  a controller       a .py file or a dotted module name: it imports and registers controllers
                     with typed parameters; steps on a synthetic observation return the
                     declared command keywords with finite values
  a folder           every model folder, scenario file and controller module inside it
The model folders named are visible to the scenarios checked with them.

exit codes: 0 every item passed; 1 an item failed (its line says what and where); 2 a path that
names nothing to check; 4 a bug (traceback in ./swarm-sim-error.log); 130 interrupted (the items
that ended are reported, and written to --junit).
"""


def _positive_seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text!r}")
    return value


TRIAL_EPILOG = """\
The helm's positive side turns to port. Differential thrust: the first two propellers at
speed (1 -+ helm); a 10/10 zig-zag is then 10 % / 10 degrees. The IMO rows apply the standards'
limits scaled by the vehicle's length and approach speed (turning at the helm's limit, 10/10 and
20/20 zig-zags, crash stop); they are a yardstick, written for ships over 100 m.

exit codes: 0 ran; 2 invalid input (an unknown model or kind, a helm beyond the limit); 3 the
simulation diverged; 4 a bug (traceback in the run folder's error.log); 130 interrupted.
"""

RUN_EPILOG = """\
outputs (in the run folder, however the run ends, except after exit 2):
  summary.json       status, metrics, events, checks and provenance (strict JSON)
  timeseries.npz     every sampled signal (while running: timeseries.parts/)
  resolved.yaml      the scenario as run (extends merged, overrides applied, paths absolute)
  recording.rrd      the rerun recording (unless --no-record); open it with `rerun`
  checkpoint.pkl     with --checkpoint-every: the episode's state (swarm-sim resume)
  error.log          after exit 4: the traceback

exit codes:
  0    it ran and every check that was evaluated passed (a check whose window starts after
       the run's end is not evaluated: it is reported as such and fails nothing)
  1    a check failed
  2    invalid input: the message names the file, the key path and what was expected
  3    the simulation diverged: the message names the vehicle and the last good time
  4    an error that is not the user's (a bug): the traceback is in error.log
  130  interrupted (Ctrl-C or SIGTERM): the run stops at its next instant
"""

ERRORS_EPILOG = ("exit codes: 0 done; 2 invalid input (the message names the file and key); "
                 "4 an error that is not yours (a bug: the traceback goes to a log file, named in "
                 "the message); 130 interrupted.")


class _VersionAction(argparse.Action):
    """``--version``: swarm-sim's version and those of the engines it runs on."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        from importlib.metadata import PackageNotFoundError, version

        import swarm_sim

        def of(dist):
            try:
                return version(dist)
            except PackageNotFoundError:
                return "not installed"

        print(f"swarm-sim {swarm_sim.__version__} (mujoco {of('mujoco')}, dm-control {of('dm-control')}, "
              f"numba {of('numba')}, rerun-sdk {of('rerun-sdk')}, Python {sys.version.split()[0]})")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    """The command line's parser (every command, its options and defaults)."""
    from swarm_sim.video import DEFAULT_HEIGHT, DEFAULT_WIDTH

    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(prog="swarm-sim", description="MuJoCo sandbox for "
                                     "heterogeneous robot swarms", epilog=ERRORS_EPILOG)
    parser.add_argument("--version", action=_VersionAction, help="print the versions and exit")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scenario headless", epilog=RUN_EPILOG, formatter_class=raw,
                         description="Run a scenario headless and write its run folder.")
    run.add_argument("scenario", help="a scenario file, or a shipped scenario's name (swarm-sim list)")
    run.add_argument("--out", help="run folder (default runs/<scenario name>)")
    run.add_argument("--duration", type=float, help="override the scenario's duration (s)")
    run.add_argument("--seed", type=int, help="override the scenario's seed")
    run.add_argument("--no-record", action="store_true", help="skip the rerun recording")
    run.add_argument("--checkpoint-every", type=_positive_seconds, metavar="S",
                     help="write RUN_DIR/checkpoint.pkl every S s of simulated time (swarm-sim resume)")
    run.set_defaults(fn=_cmd_run)
    res = sub.add_parser("resume", help="go on with a run from its last checkpoint", epilog=RUN_EPILOG,
                         formatter_class=raw)
    res.add_argument("run_dir", help="the run folder (with checkpoint.pkl and resolved.yaml)")
    res.add_argument("--no-record", action="store_true", help="skip the rest of the recording")
    res.add_argument("--checkpoint-every", type=_positive_seconds, metavar="S",
                     help="checkpoint every S s from now on (default: as the run did)")
    res.set_defaults(fn=_cmd_run)
    val = sub.add_parser("validate", help="check a scenario file", epilog="exit codes: 0 valid "
                         "(warnings on stderr); 2 invalid (the message names the file, the key path "
                         "and what was expected); 4 a bug (traceback in ./swarm-sim-error.log).")
    val.add_argument("scenario")
    val.add_argument("--duration", type=float, help="check with this duration (s)")
    val.add_argument("--seed", type=int, help="check with this seed")
    val.set_defaults(fn=_cmd_validate)
    ls = sub.add_parser("list", help="models, controllers, scenarios (one line each)")
    ls.add_argument("kind", nargs="?", choices=("models", "controllers", "scenarios"),  # catalog.KINDS
                    help="only this kind")
    ls.add_argument("name", nargs="?", help="the whole description of this one")
    ls.add_argument("--long", action="store_true", help="every description in full")
    ls.set_defaults(fn=_cmd_list)
    cmp_ = sub.add_parser("compare", help="a table of formation metrics from run folders")
    cmp_.add_argument("runs", nargs="+", help="run folders holding summary.json")
    cmp_.add_argument("--json", help="also write the rows to this JSON file")
    cmp_.add_argument("--markdown", help="also write the table to this markdown file")
    cmp_.add_argument("--settling", action="append", default=[], metavar="SIGNAL",
                      help="add the 2%% settling time of this controller signal (repeatable)")
    cmp_.set_defaults(fn=_cmd_compare)
    pl = sub.add_parser("plot", help="paper-style figures of run folders (overlaid)")
    pl.add_argument("runs", nargs="+", help="run folders holding timeseries.npz")
    pl.add_argument("--out", help="folder for the figures (default RUN_DIR/plots of the first)")
    pl.set_defaults(fn=_cmd_plot)
    rd = sub.add_parser("render", help="render a scenario offscreen to a video")
    rd.add_argument("scenario")
    rd.add_argument("--out", required=True, help="the video file (.mp4)")
    rd.add_argument("--camera", choices=("chase", "top", "free"), default="chase")
    rd.add_argument("--duration", type=float, help="override the scenario's duration (s)")
    rd.add_argument("--seed", type=int, help="override the scenario's seed")
    rd.add_argument("--fps", type=_positive_number, default=25.0, help="frames per simulated second")
    rd.add_argument("--width", type=_positive_int, default=DEFAULT_WIDTH, help="pixels")
    rd.add_argument("--height", type=_positive_int, default=DEFAULT_HEIGHT, help="pixels")
    rd.set_defaults(fn=_cmd_render)
    vw = sub.add_parser("view", help="watch a scenario live in MuJoCo's viewer")
    vw.add_argument("scenario")
    vw.add_argument("--speed", type=_positive_number, default=1.0, help="times real time")
    vw.add_argument("--duration", type=float, help="override the scenario's duration (s)")
    vw.add_argument("--seed", type=int, help="override the scenario's seed")
    vw.set_defaults(fn=_cmd_view)
    sw = sub.add_parser("sweep", help="a sweep file's runs over seeds, axes and variants")
    sw.add_argument("sweep", help="a sweep file (docs/sweeps.md)")
    sw.add_argument("--out", help="sweep folder (default sweeps_out/<sweep name>); resumed if it exists")
    sw.add_argument("--workers", type=int, help="processes (or Ray CPUs) at once (default: one per core)")
    sw.add_argument("--ray", metavar="ADDRESS", help="run on Ray: 'local' starts a cluster here, "
                    "an address joins one")
    sw.add_argument("--check", action="store_true", help="validate every run, run nothing")
    sw.set_defaults(fn=_cmd_sweep)
    sm = sub.add_parser("smoke", help="physics smoke checks of model folders, scenarios, controllers",
                        epilog=SMOKE_EPILOG, formatter_class=raw,
                        description="Physics smoke checks of what a repository holds, for its CI.")
    sm.add_argument("paths", nargs="*", metavar="PATH",
                    help="model folders, scenario files, controller modules or folders (default: .)")
    sm.add_argument("--duration", type=float, metavar="S",
                    help="simulated seconds each scenario runs (default 2, at most its own duration)")
    sm.add_argument("--jobs", type=_positive_int, default=1, metavar="N",
                    help="check N items at once in worker processes (default 1)")
    sm.add_argument("--junit", metavar="FILE", help="also write the results as JUnit XML")
    sm.set_defaults(fn=_cmd_smoke)
    tri = sub.add_parser("trial", help="a standard manoeuvring trial of a model",
                         epilog=TRIAL_EPILOG, formatter_class=raw,
                         description="A standard manoeuvring trial (ITTC, IMO MSC.137(76)) of a "
                         "vehicle model, run and recorded like a scenario.")
    tri.add_argument("model", help="a model folder's name (swarm-sim list models)")
    tri.add_argument("kind", help="the trial: turning, zigzag, spiral, reverse_spiral, stopping, "
                     "pullout; depth_change, vertical_zigzag (torpedo AUV); position_step, "
                     "altitude_step, heading_step, climb (quadrotor)")
    tri.add_argument("--helm", type=_positive_number, metavar="X",
                     help="helm: degrees of rudder (stern planes for vertical trials), or percent "
                     "of differential thrust (default: the trial's; turning: the limit)")
    tri.add_argument("--change", type=_positive_number, metavar="DEG",
                     help="a zig-zag's heading (pitch) change that reverses the helm (default 10)")
    tri.add_argument("--speed", type=_positive_number, metavar="N",
                     help="approach propulsion speed: rad/s, or rev/min for a torpedo AUV "
                     "(default: 3/4 of top speed; 1500 rev/min)")
    tri.add_argument("--duration", type=_positive_number, metavar="S", help="simulated seconds")
    tri.add_argument("--out", help="run folder (default runs/trial_<model>_<kind>)")
    tri.add_argument("--no-record", action="store_true", help="skip the rerun recording")
    tri.set_defaults(fn=_cmd_trial)
    demo = sub.add_parser("demo", help="step a three-vehicle world and print positions")
    demo.add_argument("--duration", type=float, default=10.0, help="simulated seconds")
    demo.set_defaults(fn=_cmd_demo)
    return parser


def _positive_number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text!r}")
    return value


class _Terminated(KeyboardInterrupt):
    """SIGTERM outside a run's own handler: unwinds like Ctrl-C, so it ends with exit 130."""


_INTERRUPTED: list[str] = []  # the signals received outside a run's own handler, in order


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """While active (main thread only), SIGTERM raises :class:`_Terminated` and SIGINT
    KeyboardInterrupt, each noted in ``_INTERRUPTED``: an interrupt raised inside a library's
    callback (numba's compiler calls back into Python while it caches machine code) is
    swallowed there and resurfaces as that library's own error, which is then still an
    interrupt, not a bug."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_term(signum, frame):
        _INTERRUPTED.append("SIGTERM")
        raise _Terminated()

    def on_int(signum, frame):
        _INTERRUPTED.append("SIGINT (Ctrl-C)")
        raise KeyboardInterrupt

    _INTERRUPTED.clear()  # this command's own signals only (main may run again in a process)
    old = {signal.SIGTERM: signal.signal(signal.SIGTERM, on_term)}
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        old[signal.SIGINT] = signal.signal(signal.SIGINT, on_int)
    old_hook = sys.unraisablehook
    sys.unraisablehook = _quiet_after_interrupt(old_hook)
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        if not _INTERRUPTED:  # interrupted: the process ends, its libraries' cleanup stays quiet
            sys.unraisablehook = old_hook


def _raise_if_interrupted() -> None:
    """Raise the interrupt that arrived meanwhile but was swallowed inside a library's callback
    (numba's compiler caching its code) without resurfacing as an error."""
    if _INTERRUPTED:
        raise _Terminated() if _INTERRUPTED[0] == "SIGTERM" else KeyboardInterrupt


def _quiet_after_interrupt(previous):
    """A ``sys.unraisablehook`` that drops what a library reports once an interrupt arrived
    (the interrupt raised inside numba's caching callback, printed by ctypes as "Exception
    ignored ..." with a traceback, and the half-built compiler objects' failing destructors):
    the interrupt itself is said in one line. Anything else goes to ``previous``."""
    def hook(unraisable):
        if _INTERRUPTED or isinstance(unraisable.exc_value, KeyboardInterrupt):
            return
        previous(unraisable)
    return hook


def _error_log(args) -> Path:
    """Where a command's traceback goes: its output folder's ``error.log`` once it knows one
    (``args.log_dir``), else ``swarm-sim-error.log`` in the working folder (or the temporary
    folder where that cannot be written)."""
    import tempfile
    import traceback

    text = traceback.format_exc()
    folder = getattr(args, "log_dir", None)
    candidates = ([Path(folder) / "error.log"] if folder else []) + \
        [Path("swarm-sim-error.log"), Path(tempfile.gettempdir()) / "swarm-sim-error.log"]
    for path in candidates:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
            return path.resolve()
        except OSError:
            continue
    return candidates[-1]


def _interrupted(argv) -> int:
    """EXIT_INTERRUPTED; as the command itself (no ``argv``), the process ends here: an
    interrupt can land inside numba's compiler, whose state the interpreter's teardown then
    crashed on (seen: SIGSEGV after the message, under load), and nothing is written yet."""
    if argv is None:
        import os

        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(EXIT_INTERRUPTED)
    return EXIT_INTERRUPTED


def main(argv: list[str] | None = None) -> int:
    code = _command(argv)
    if argv is None:  # the process ends now: its outputs are complete, and a Ctrl-C in the
        # interpreter's teardown (its exit handlers) killed it by SIGINT (exit -2) instead of
        # ending with this code
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    return code


def _command(argv: list[str] | None) -> int:
    """The command of ``argv`` (the process's own arguments if None), run; its exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    d = getattr(args, "duration", None)
    if d is not None and not (d > 0 and d < float("inf")):
        parser.error("--duration must be a positive number of seconds")
    from swarm_sim.scenario import ScenarioError

    with _sigterm_as_interrupt():
        try:
            return args.fn(args)
        except ScenarioError as exc:  # bad input, wherever a command meets it: exit 2 with the key path
            print(f"error: {exc}", file=sys.stderr)
            return EXIT_INPUT
        except BrokenPipeError:  # the reader went away (`swarm-sim list | head`): not an error of ours
            import os

            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_BROKEN_PIPE
        except KeyboardInterrupt as exc:  # before a run's own handler was installed, or elsewhere
            how = "SIGTERM" if isinstance(exc, _Terminated) else "SIGINT (Ctrl-C)"
            print(f"swarm-sim {args.command}: interrupted by {how} before it had written anything",
                  file=sys.stderr)
            return _interrupted(argv)
        except Exception as exc:  # not the user's fault: say so in one line, keep the traceback
            if _INTERRUPTED:  # an interrupt swallowed in a library callback, resurfacing as its error
                print(f"swarm-sim {args.command}: interrupted by {_INTERRUPTED[0]} before it had "
                      "written anything", file=sys.stderr)
                return _interrupted(argv)
            log = _error_log(args)
            print(f"error: {type(exc).__name__}: {exc}\n"
                  f"swarm-sim {args.command}: this is a bug in swarm-sim, not a problem with your input; "
                  f"the traceback is in {log}; please report it", file=sys.stderr)
            return EXIT_ERROR


if __name__ == "__main__":
    sys.exit(main())
