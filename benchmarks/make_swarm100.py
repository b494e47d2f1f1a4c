"""Writes ``scenarios/swarm100.yaml``: 100 vehicles in one formation (the speed
benchmark's large scenario). A leader quadrotor flies a line east at 10 m; three drones fly a
wedge behind it; 48 USVs (a 6 x 8 grid) follow on the surface and 48 REMUS (a staggered 6 x 8
grid) at 15 m depth, every follower steering for its slot from the leader's state as heard over
a directed star link. Each vehicle starts 1-2 m off its slot (seeded here, written literally).

Run: python benchmarks/make_swarm100.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "scenarios" / "swarm100.yaml"
ALTITUDE, SPEED = 10.0, 1.5  # m, m/s

HEADER = """\
# Written by benchmarks/make_swarm100.py: edit that script, not this file.
name: swarm100
description: >
  100 vehicles in one formation: a quadrotor leads along a line east at 10 m and 1.5 m/s, three
  drones fly a wedge behind it, 48 USVs follow in a 6 x 8 grid on the surface and 48 REMUS in a
  staggered 6 x 8 grid at 15 m depth; every follower steers for its slot from the leader's state
  as heard over a directed star link (50 ms delay, 2 % loss). Cascaded PID on the drones, LOS
  guidance + PID on the vessels. The speed benchmark's large scenario, at 4 ms physics steps (a
  USV and a REMUS turning for 20 s end within 6 mm of where 2 ms steps put them).
seed: 3
duration: 60.0
physics: {timestep: 0.004, integrator: implicitfast}
environment:
  current: {velocity: [0.0, 0.05, 0.0]}
  wind: {velocity: [1.0, 0.0, 0.0]}

reference: {type: line, start: [0.0, 0.0, ALTITUDE], heading_deg: 0.0, speed: SPEED}

vehicles:
"""

# the first vehicle of each kind carries the settings; the others merge them (<<: *kind)
TEMPLATES = {
    "drone": """model: quadrotor, keyframe: hover, controller: {type: quadrotor_pid, rate: 125},
      sensors: {position_noise: 0.05, velocity_noise: 0.02, attitude_noise_deg: 0.2}, radius: 0.3""",
    "usv": """model: usv, controller: {type: usv_los_pid, rate: 10},
      sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.5}, radius: 1.1""",
    "auv": """model: remus100, controller: {type: auv_los_pid, rate: 10},
      sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.2}, radius: 0.9""",
}

FOOTER = """
formation:
  leader: uav0
  frame: leader_heading
  source: state
  tolerance: 3.0
  evaluate_after: 40.0
  offsets:
OFFSETS

communication: {topology: star, hub: uav0, directed: true, delay: 0.05, loss: 0.02}

recording: {rate: 5.0}

checks:
  - {name: "every follower within 5 m of its slot after 40 s", metric: formation_error,
     vehicles: followers, after: 40.0, statistic: max, below: 5.0}
  - {name: "vehicles keep 1 m apart", metric: separation, vehicles: all, statistic: min,
     above: 1.0}
"""


def slots() -> dict[str, tuple[str, tuple[float, float, float]]]:
    """vehicle id -> (template, offset in the leader's heading frame, m)."""
    out = {f"uav{k}": ("drone", off) for k, off in
           enumerate([(-6.0, 6.0, 0.0), (-6.0, -6.0, 0.0), (-12.0, 0.0, 0.0)], start=1)}
    for i in range(6):
        for j in range(8):
            out[f"usv{8 * i + j + 1}"] = ("usv", (-20.0 - 10.0 * i, -35.0 + 10.0 * j, -ALTITUDE))
            out[f"auv{8 * i + j + 1}"] = ("auv", (-25.0 - 10.0 * i, -30.0 + 10.0 * j, -ALTITUDE - 15.0))
    return out


def main() -> None:
    rng = np.random.default_rng(100)
    lines = [f"  uav0: &drone {{{TEMPLATES['drone']},\n      initial: {{pos: [0.0, 0.0, {ALTITUDE}]}}}}"]
    seen = {"drone"}
    for vid, (template, off) in slots().items():
        jitter = rng.uniform(-1.5, 1.5, 3) * (1.0, 1.0, 0.0 if template == "usv" else 0.3)
        x, y = off[0] + jitter[0], off[1] + jitter[1]
        z = "null" if template == "usv" else f"{ALTITUDE + off[2] + jitter[2]:.2f}"
        u = SPEED if template != "drone" else 0.0
        initial = f"initial: {{pos: [{x:.2f}, {y:.2f}, {z}], vel_body: [{u}, 0.0, 0.0]}}"
        if template in seen:
            lines.append(f"  {vid}: {{<<: *{template}, {initial}}}")
        else:
            seen.add(template)
            lines.append(f"  {vid}: &{template} {{{TEMPLATES[template]},\n      {initial}}}")
    offsets = "\n".join(f"    {vid}: [{o[0]}, {o[1]}, {o[2]}]" for vid, (_, o) in slots().items())
    text = (HEADER + "\n".join(lines) + "\n" + FOOTER).replace("ALTITUDE", str(ALTITUDE))
    OUT.write_text(text.replace("SPEED", str(SPEED)).replace("OFFSETS", offsets))
    print("wrote", OUT)


if __name__ == "__main__":
    main()
