"""What counting the links costs: the communication graph's own cost per message, and whole
scenarios with their links timed and their broadcasts event-triggered, measured in one run.

1. Per message (one broadcast to its receivers and its delivery, with the counts): a radio
   star of one sender and four receivers without a bit rate (the shipped seed 000 link), the
   same at 9600 bit/s (airtime, the modem's queue), an acoustic network of four at 1200 bit/s
   (travel times, half duplex, collisions), and the event-triggered rule's check per tick.
   Printed in microseconds and against one bare ``mj_step`` of seed 000's world.
2. Whole scenarios (no recording, after a 1-s warm-up): seed 000 with its shipped link, at
   9600 bit/s broadcasting every tick, and event-triggered (the shipped `_event_triggered`):
   simulated over wall time, and each against the shipped link; each case run ``--repeats``
   times in turns, the fastest kept.

Run: python benchmarks/bench_comms.py [--duration S] [--messages N] [--repeats K] [--write]
(``--write``: the tables into docs/communication.md, between its generated markers).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from bench_faults import wall as scenario_wall  # noqa: E402
from seed_reports import write_tables  # noqa: E402

from swarm_sim.api import Message  # noqa: E402
from swarm_sim.comms import CommGraph  # noqa: E402
from swarm_sim.comms.policy import EventTriggered  # noqa: E402
from swarm_sim.runtime import Runner, prepare  # noqa: E402
from swarm_sim.runtime.execute import resolve  # noqa: E402
from swarm_sim.scenario import schema as S  # noqa: E402

LINKS = {
    "radio star 1 -> 4, no bit rate": ({"topology": "star", "hub": "a", "directed": True}, False),
    "radio star 1 -> 4, 9600 bit/s": ({"topology": "star", "hub": "a", "directed": True,
                                       "bit_rate": 9600.0}, False),
    "acoustic complete 4, 1200 bit/s": ({"topology": "complete", "sound_speed": 1500.0,
                                         "bit_rate": 1200.0, "encoding": "compact"}, True),
}
IDS = ["a", "b", "c", "d", "e"]


def per_message(link: dict, acoustic: bool, n: int) -> float:
    """s per broadcast and delivery: n messages, one sender at a time, every 0.5 s."""
    ids = IDS[:4] if acoustic else IDS
    g = CommGraph(S.CommunicationConfig(**link), ids, None, np.random.default_rng(0))
    pos = {v: np.array([300.0 * k, 0.0, -50.0]) for k, v in enumerate(ids)}
    senders = [ids[k % len(ids)] for k in range(n)] if acoustic else ["a"] * n
    t0 = time.perf_counter()
    for k, s in enumerate(senders):
        t = 0.5 * k
        g.broadcast(Message(s, t, pos[s], np.zeros(3), 0.0), pos)
        g.deliver(t)
    return (time.perf_counter() - t0) / n


def policy_check(n: int) -> float:
    """s per tick of the event-triggered rule (a vehicle on a straight line: no events)."""
    p = EventTriggered(S.BroadcastConfig(policy="event_triggered", threshold=0.5, min_interval=0.1))
    v = np.array([1.5, 0.0, 0.0])
    p.sent(0.0, np.zeros(3), v, None)
    t0 = time.perf_counter()
    for k in range(1, n + 1):
        t = 0.004 * k
        p.due(t, v * t, v, None)
    return (time.perf_counter() - t0) / n


def mj_step_time(n: int = 2000) -> float:
    """s per bare mj_step of seed 000's compiled world."""
    runner = Runner(prepare("seed000_uav_usv_line"))
    runner.reset()
    m, d = runner.world.model, runner.world.data
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
    return (time.perf_counter() - t0) / n


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=20.0, help="simulated s per scenario run")
    ap.add_argument("--messages", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=3,
                    help="scenario runs per case, in turns (the fastest kept)")
    ap.add_argument("--write", action="store_true", help="write the tables into docs/communication.md")
    args = ap.parse_args(argv)
    step = mj_step_time()
    lines = [f"Bare `mj_step` of seed 000's world: {1e6 * step:.1f} us.", "",
             "| per message | us | / bare mj_step |", "|---|---:|---:|"]
    for name, (link, acoustic) in LINKS.items():
        c = per_message(link, acoustic, args.messages)
        lines.append(f"| {name} | {1e6 * c:.1f} | {c / step:.2f} |")
    c = policy_check(args.messages)
    lines.append(f"| event-triggered check, per tick | {1e6 * c:.1f} | {c / step:.2f} |")

    base = resolve("seed000_uav_usv_line").data
    timed = resolve("seed000_uav_usv_line_event_triggered").data
    periodic = {**timed, "communication": {**timed["communication"], "broadcast": {"policy": "periodic"}}}
    cases = {"seed000_uav_usv_line (shipped link)": base,
             "at 9600 bit/s, every tick": periodic,
             "seed000_uav_usv_line_event_triggered": timed}
    scenario_wall(base, 1.0)  # warm-up: the compiled step and laws loaded
    walls = {name: float("inf") for name in cases}
    for _ in range(args.repeats):  # in turns, the fastest of each: the least disturbed by the host
        for name, data in cases.items():
            walls[name] = min(walls[name], scenario_wall(data, args.duration))
    first = walls[next(iter(walls))]
    lines += ["", f"| seed 000, {args.duration:g} s | wall (s) | x real time | / shipped link |",
              "|---|---:|---:|---:|"]
    for name, w in walls.items():
        lines.append(f"| {name} | {w:.2f} | {args.duration / w:.1f} | {w / first:.3f} |")
    table = "\n".join(lines)
    print(table)
    if args.write:
        doc = Path(__file__).resolve().parents[1] / "docs" / "communication.md"
        write_tables(doc, {"bench_comms": table}, "generated by python benchmarks/bench_comms.py --write")


if __name__ == "__main__":
    main()
