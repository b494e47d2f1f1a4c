"""Writes docs/benchmarks.md, and the summary block of the README, from one run of every
benchmark on this machine.

The physics step against MuJoCo's floor and against bare ``mj_step`` (bench_physics), one REMUS
against PythonVehicleSimulator (with ``--pvs``), whole scenarios with and without recording and
against the floor (bench_scenarios), the sonar's cost and its share of a whole seed 002 run
(bench_sonar), the control loop's own cost per vehicle and instant (bench_overhead), where a
scenario's instant spends its time (bench_instant), the cost
of each switchable effect (bench_effects), start-up with a cold and a
warm numba cache (bench_startup), sweep throughput on local processes and Ray (bench_sweeps),
learning-environment steps per second (bench_envs) and a long run's memory (bench_soak). Every
ratio is measured in one run; absolute times depend on the machine and its load.

    python benchmarks/report.py [--pvs DIR] [--others-duration 200]
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")
sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_effects  # noqa: E402
import bench_envs  # noqa: E402
import bench_instant  # noqa: E402
import bench_overhead  # noqa: E402
import bench_physics  # noqa: E402
import bench_scenarios  # noqa: E402
import bench_soak  # noqa: E402
import bench_sonar  # noqa: E402
import bench_startup  # noqa: E402
import bench_sweeps  # noqa: E402
import mujoco  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402

from swarm_sim.scenarios import shipped  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DOC, README = ROOT / "docs" / "benchmarks.md", ROOT / "README.md"

# simulated s of the soak run: 90 min, since the run got fast enough (70x real time) for the
# resident memory's one early step (it levels off within ~15 simulated minutes) to dominate a
# slope fitted over 30 min (3.1 % per hour over 1800 s, 0.35 % over 5400 s, measured)
SOAK_S = 5400.0

# the targets of the speed work (docs/design-notes.md, "The native step" and "The control loop"):
# (what, value, goal, True if the value must be at least the goal)
RECORDED_GOALS = (("default", 100), ("seed000_uav_usv_line", 100),
                  ("seed001_cs2_formation_scaled", 100), ("seed002_remus_school_seamount", 100),
                  ("seed003_remus_line", 100), ("seed004_quadrotor_swarm", 40),
                  ("mission_search", 50), ("swarm100", 20), ("seed000_uav_usv_line_sea_state", 50))


def _targets(phys: dict, remus: dict, scen: dict, sonar_share: float, soak: dict,
             overhead: dict, effects: list, envs: list, startup: dict, big: dict) -> list[tuple]:
    rows = [("physics step / floor step, 5 marine vehicles", phys[5]["ratio_floor"], 1.5, False),
            ("physics step / floor step, 100 marine vehicles", phys[100]["ratio_floor"], 1.3, False)]
    if remus["ratio"] is not None:
        rows.append(("one REMUS: sandbox (2 ms) / PythonVehicleSimulator (20 ms), wall per simulated "
                     "second", remus["ratio"], 1.0, False))
    for name, goal in RECORDED_GOALS:
        if name in scen:
            rows.append((f"`{name}` with recording, x real time", scen[name]["recorded"], goal, True))
    rows += _loop_targets(scen)
    rows.append(("`seed000_uav_usv_line` wall / (steps x floor step)",
                 scen["seed000_uav_usv_line"]["over_floor"], 4.0, False))
    rows.append(("seed 002: sonar and grid share of the run's wall time", sonar_share, 0.2, False))
    for law, what in (("compiled", "a shipped law with a compiled tick (usv_los_pid)"),
                      ("batched", "a Python BatchController"),
                      ("per-vehicle", "a per-vehicle Python Controller")):
        rows.append((f"runtime cost per vehicle-instant beyond the physics, µs (20 USVs, {what}, "
                     "50 Hz, `execute` without recording)", overhead[law]["run_overhead_us"],
                     bench_overhead.TARGETS[law], False))
    waves = next(r for r in effects if r["model"] == "usv" and r["effect"] == "waves")
    rows.append(("waves on a USV hull, µs per vehicle-step", (waves["on"] - waves["off"]) / 4, 5.0, False))
    steps = {r["env"].split(",")[0]: r["steps_per_s"] for r in envs if "steps_per_s" in r}
    rows.append(("PettingZoo parallel environment, 5 agents (seed000), steps/s",
                 steps["PettingZoo parallel"], 20000, True))
    rows.append(("Gymnasium environment, 1 USV, steps/s", steps["Gymnasium"], 5000, True))
    rows.append(("warm start: the default scenario's tenth instant after the interpreter started, s",
                 startup["warm"]["total_s"], 1.0, False))
    rows.append(("`swarm100`'s world built, warm, s", big["world_s"], 2.0, False))
    rows.append((f"`default`, {SOAK_S:.0f} s recorded: memory slope after the first minute, % of its RSS "
                 "per simulated hour", 100 * soak["slope_share_per_sim_hour"], 1.0, False))
    return rows


HEAVY_LAWS = ("seed001_", "seed004_")  # families whose laws are heavy: a looser bound


def _loop_targets(scen: dict) -> list[tuple]:
    """The control loop's bounds per scenario: the run without recording against its physics
    alone (the heavy laws' families, the rest), and the recorded run against the one without;
    each row names the scenario furthest from its bound (the worst ratio)."""
    def worst(names, ratio):
        name = max(names, key=ratio)
        return name, ratio(name)

    def loop(n):
        return scen[n]["physics_only"] / scen[n]["no_record"]

    heavy = [n for n in scen if n.startswith(HEAVY_LAWS)]
    light = [n for n in scen if not n.startswith(HEAVY_LAWS)]
    rows = []
    for names, goal, what in ((light, 1.5, "every shipped scenario but seed 001's and 004's"),
                              (heavy, 2.5, "seed 001's and seed 004's families")):
        name, value = worst(names, loop)
        rows.append((f"no recording: wall / physics alone, the worst of {what} (`{name}`)",
                     value, goal, False))
    name, value = worst(list(scen), lambda n: scen[n]["no_record"] / scen[n]["recorded"])
    rows.append((f"recorded wall / wall without recording, the worst scenario (`{name}`)", value,
                 2.0, False))
    return rows


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def previous_figures(doc: Path) -> dict:
    """The figures of the report ``doc`` holds (the last one written): ``scenarios`` maps a
    scenario to its (recorded x, floor step) cells, ``targets`` a target's text to its measured
    cell; empty where the report has none."""
    prev: dict = {"scenarios": {}, "targets": {}}
    if not doc.exists():
        return prev
    section = None
    for line in doc.read_text().splitlines():
        if line.startswith("## "):
            section = line[3:].strip()
        if not line.startswith("|"):
            continue
        cells = _cells(line)
        if cells[0] in ("scenario", "target") or set(cells[0]) <= set("-: "):
            continue
        if section == "Whole scenarios" and len(cells) >= 8:
            prev["scenarios"][cells[0]] = (cells[3], cells[6])
        elif section == "Against the targets" and len(cells) >= 3:
            prev["targets"][cells[0]] = cells[1]
    return prev


def _previous_target(what: str, prev: dict) -> str:
    """A target's figure in the previous report: its own row, or for a scenario's real-time
    factor that report's whole-scenarios table."""
    if what in prev["targets"]:
        return prev["targets"][what]
    m = re.match(r"`([^`]+)` with recording, x real time$", what)
    if m and m.group(1) in prev["scenarios"]:
        return prev["scenarios"][m.group(1)][0].rstrip("x")
    return "–"


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pvs", default=os.environ.get("PYTHON_VEHICLE_SIMULATOR"),
                   help="the src folder of a PythonVehicleSimulator clone (for the REMUS comparison)")
    p.add_argument("--others-duration", type=float, default=200.0,
                   help="at most this many simulated s of the shipped scenarios beyond the four "
                        "headline ones (each over its whole duration up to this)")
    args = p.parse_args(argv)
    prev = previous_figures(DOC)
    L = ["# Benchmarks", "",
         "Generated by `python benchmarks/report.py` (do not edit by hand): "
         f"{os.cpu_count()} cores, Python {platform.python_version()}, mujoco {mujoco.__version__}, "
         f"numba {numba.__version__}, numpy {np.__version__}. Ratios are measured in one run; "
         "absolute times move with the machine's load.", ""]
    phys = {n: bench_physics.measure(n, 2000 if n <= 20 else 500) for n in (1, 5, 20, 100)}
    L += ["## The physics step against MuJoCo's floor", "",
          "2 ms, implicitfast, a fleet alternating USVs and REMUS under way "
          "(`benchmarks/bench_physics.py`). *Floor*: the same bodies and collision geoms without "
          "actuators or our forces, bare `mj_step`; *bare*: the world's own compiled model (with "
          "its actuator filters) stepped without our forces; *sandbox*: `World.step`.", "",
          "| vehicles | floor | bare | sandbox | sandbox / floor | sandbox / bare | ours per vehicle "
          "| real time |",
          "|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for n, r in phys.items():
        L.append(f"| {n} | {r['floor_us']:.1f} µs | {r['bare_us']:.1f} µs | {r['sim_us']:.1f} µs | "
                 f"{r['ratio_floor']:.2f} | {r['ratio_bare']:.2f} | {r['per_vehicle_us']:.2f} µs | "
                 f"{r['rtf']:.0f}x |")
    remus = bench_physics.one_remus(args.pvs)
    L += ["", "## One REMUS against PythonVehicleSimulator", "",
          "Wall time per simulated second of one REMUS under way: the sandbox at 2 ms steps, and "
          "Fossen's PythonVehicleSimulator `remus100` at its own 20 ms Euler step.", "",
          "| sandbox (2 ms) | PythonVehicleSimulator (20 ms) | ratio |", "|---:|---:|---:|",
          f"| {remus['ours_s'] * 1e3:.2f} ms | " + (
              "not measured (run with `--pvs`) | – |" if remus["pvs_s"] is None else
              f"{remus['pvs_s'] * 1e3:.2f} ms | {remus['ratio']:.2f} |")]
    headline = {name: bench_scenarios.measure(name) for name in bench_scenarios.HEADLINE}
    others = {name: bench_scenarios.measure(name, args.others_duration) for name in shipped()
              if name not in headline}
    L += ["", "## Whole scenarios", "",
          "Simulated time / wall time with recording (as `swarm-sim run`, outputs written), "
          "without, and of the physics alone (commands held); *wall / floor*: the recorded run's "
          "wall time over physics steps x the floor's step time (`benchmarks/bench_scenarios.py`). "
          "The four headline scenarios over their whole duration, the others over theirs up to "
          f"{args.others_duration:g} s; each warmed up first (start-up is below). *Previous*: the "
          "recorded figure of the report this one replaced, with its floor step (the machine's "
          "speed then).", "",
          "| scenario | vehicles | simulated | recorded | no recording | physics only | floor step "
          "| wall / floor | previous: recorded (floor step) |",
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in list(headline.values()) + list(others.values()):
        before = prev["scenarios"].get(r["scenario"])
        L.append(f"| {r['scenario']} | {r['vehicles']} | {r['sim_s']:.0f} s | {r['recorded']:.1f}x | "
                 f"{r['no_record']:.1f}x | {r['physics_only']:.1f}x | {r['floor_us']:.1f} µs | "
                 f"{r['over_floor']:.1f} | "
                 + (f"{before[0]} ({before[1]}) |" if before else "– |"))
    overheads = [bench_overhead.measure(law=law) for law in bench_overhead.LAWS]
    overhead = {m["law"]: m for m in overheads}
    first = overheads[0]
    L += ["", "## The control loop's own cost", "",
          f"{first['vehicles']} USVs at {first['rate']:g} Hz, {first['duration']:g} s simulated, no "
          "noise, no recording "
          "(`benchmarks/bench_overhead.py`): the world stepped alone between the same instants, "
          "the runner with no observers, and `execute` without recording, in turns three times, "
          "each wall the best of its three. *Overhead*: wall time "
          "beyond the physics per vehicle and control instant. The law: `usv_los_pid`, each vessel "
          "on a line of its own (*compiled*: its tick runs inside MuJoCo's step), and a law "
          "returning the same command at every tick as a batched law (one call per tick for the "
          "group) and as a per-vehicle `Controller`.", "",
          "| law | timed | wall | real time | overhead per vehicle-instant |",
          "|---|---|---:|---:|---:|"]
    for m in overheads:
        L += bench_overhead.table_rows(m)
    L += ["", "## Where an instant's time goes", "",
          "Per scenario, 20 s simulated without recording after a 1-s warm-up "
          "(`benchmarks/bench_instant.py`): the share of the run's wall time, and the time per "
          "call, of the due vehicles observing and broadcasting with the comms delivering "
          "(*observe*), the laws acting with their targets and commands (*act*), the samples "
          "(*sample*) and `World.step` between instants (*physics*). A small physics share means "
          "the runtime's per-instant Python bounds the scenario, not its physics.", ""]
    L += bench_instant.table_rows([bench_instant.measure(name) for name in bench_instant.SCENARIOS])
    L += ["", "## Switchable effects", "",
          "Per physics step, fleets of four with one effect on against the same fleet without it "
          "and against MuJoCo's floor, in turns in one run (`benchmarks/bench_effects.py`; the "
          "models and sources: `docs/sea-and-air.md`).", ""]
    effects = bench_effects.main([])
    L += bench_effects.table_rows(effects)
    s = bench_sonar.measure()
    share = bench_sonar.share_of_run()
    L += ["", "## Sonar and occupancy grid", "",
          "Per call on the seed 002 CI world 80 s in, and the share of a whole recorded seed 002 run "
          "spent in pings, grid updates and grid queries (`benchmarks/bench_sonar.py`).", "",
          "| what | cost |", "|---|---:|",
          f"| one ping, {s['beams']} beams | {s['ping_s'] * 1e6:.0f} µs |",
          f"| one grid update ({s['cells'] / 1e6:.1f} M cells, {s['occupied']} occupied) | "
          f"{s['update_s'] * 1e6:.0f} µs |",
          f"| one `occupied_near` query | {s['query_s'] * 1e6:.1f} µs |",
          f"| seed 002 ({share['sim_s']:.0f} s, recorded): sonars and grids / the run's wall time | "
          f"{share['sonar_s']:.2f} s / {share['wall_s']:.1f} s = {100 * share['share']:.1f} % |"]
    st = bench_startup.measure()
    L += ["", "## Start-up", "",
          "A fresh process each: importing swarm-sim, loading or compiling the native step, "
          "building the default scenario's world and stepping to its plan's tenth instant (the same "
          "simulated span whether the runner wakes at each instant or sleeps through them; "
          "`benchmarks/bench_startup.py`). "
          "Cold: an empty numba cache, as after installing; warm: every later run.", "",
          "| cache | import | native step | first world | total |", "|---|---:|---:|---:|---:|"]
    for label, v in st.items():
        L.append(f"| {label} | {v['import_s']:.2f} s | {v['native_s']:.2f} s | {v['first_world_s']:.2f} s "
                 f"| {v['total_s']:.2f} s |")
    big = bench_startup.measure_warm("swarm100")
    L += ["", f"`swarm100` (100 vehicles), warm: its world built in {big['world_s']:.2f} s "
          f"(target 2 s; its plan {big['plan_s']:.2f} s, the first ten instants, which load the "
          f"laws' compiled code, {big['ten_instants_s']:.2f} s), {big['total_s']:.2f} s from a "
          "fresh process. "
          f"Warm, the default scenario reaches its tenth instant {st['warm']['total_s']:.2f} s "
          f"after the interpreter started (target 1 s).", ""]
    L += ["", "## Sweeps", "",
          "One small sweep (the default scenario, 8 seeds of 10 s, no recording) with 1 and 2 local "
          "worker processes and on a local Ray cluster (`benchmarks/bench_sweeps.py`). *Overhead per "
          "run*: worker time not spent inside runs (process or cluster start, imports, transport), "
          "per run.", "",
          "| executor | workers | runs | wall | runs per minute | mean run | overhead per run |",
          "|---|---:|---:|---:|---:|---:|---:|"]
    L += bench_sweeps.table_rows(bench_sweeps.main([]))
    L += ["", "## Learning environments", "",
          "Environment steps per second with random actions (`benchmarks/bench_envs.py`): the "
          "Gymnasium environment with one USV agent at 10 Hz, the PettingZoo parallel environment "
          "with five agents (a drone at 250 Hz and four USVs: a step per drone tick), without and "
          "with a 320 x 240 frame from MuJoCo's offscreen renderer each step (software OpenGL "
          "here); and `reset`, which rewinds the compiled world, against compiling it again.", "",
          "| environment | steps per second | with a frame each step |", "|---|---:|---:|"]
    envs = bench_envs.measure_in_subprocess(2000)
    L += bench_envs.table_rows(envs)
    soak = bench_soak.measure_in_subprocess(SOAK_S)
    L += ["", "## Long runs", "",
          f"The default scenario over {SOAK_S:.0f} s of simulated time, recorded and checkpointed every "
          "300 s, in a process of its own (`benchmarks/bench_soak.py`): its resident memory "
          "sampled every 30 simulated seconds; the slope is the least-squares fit after the first "
          "minute.", "",
          "| RSS after the first minute | largest after it | at the end | slope per simulated hour "
          "| speed | checkpoints |", "|---:|---:|---:|---:|---:|---:|"]
    L += bench_soak.table_rows(soak)
    rows = _targets(phys, remus, {**headline, **others}, share["share"], soak, overhead, effects,
                    envs, st, big)
    L += ["", "## Against the targets", "",
          "Scenarios beyond the four headline ones count over the durations above. Where a "
          "target is not met, *by* is how far: the factor the value must still gain (or lose).",
          "", "| target | measured | goal | met | by | previous report |",
          "|---|---:|---:|:---:|---:|---:|"]
    for what, value, goal, at_least in rows:
        met = value >= goal if at_least else value <= goal
        by = "" if met else f"{(goal / value if at_least else value / goal):.1f}x"
        L.append(f"| {what} | {value:.2f} | {'≥' if at_least else '≤'} {goal:g} | "
                 f"{'yes' if met else 'no'} | {by} | {_previous_target(what, prev)} |")
    DOC.write_text("\n".join(L) + "\n")
    _readme(phys, remus, headline, st, soak)
    print("\n".join(L))


def _readme(phys, remus, headline, startup, soak) -> None:
    """The README's summary between its ``benchmarks`` markers."""
    lines = ["| measured on the machine that wrote `docs/benchmarks.md` | |", "|---|---:|"]
    for n in (5, 100):
        lines.append(f"| physics step / MuJoCo floor, {n} marine vehicles | {phys[n]['ratio_floor']:.2f} |")
    if remus["ratio"] is not None:
        lines.append("| one REMUS (2 ms steps) / PythonVehicleSimulator (20 ms), wall per simulated "
                     f"second | {remus['ratio']:.2f} |")
    for r in headline.values():
        lines.append(f"| `{r['scenario']}` ({r['vehicles']} vehicles) with recording | "
                     f"{r['recorded']:.0f}x real time |")
    lines.append(f"| start-up, warm / cold numba cache | {startup['warm']['total_s']:.1f} s / "
                 f"{startup['cold']['total_s']:.1f} s |")
    lines.append(f"| memory of a {SOAK_S:.0f}-s recorded run (`default`): after the first minute / slope | "
                 f"{soak['rss_after_first_minute_mb']:.0f} MB / {soak['slope_mb_per_sim_hour']:.1f} MB "
                 f"per simulated hour |")
    text = README.read_text()
    pattern = re.compile(r"(<!-- BEGIN generated: benchmarks -->\n).*?(<!-- END generated: benchmarks -->)",
                         re.S)
    if not pattern.search(text):
        raise SystemExit("README.md has no <!-- BEGIN/END generated: benchmarks --> markers")
    README.write_text(pattern.sub(lambda m: m.group(1) + "\n".join(lines) + "\n" + m.group(2), text))


if __name__ == "__main__":
    main()
