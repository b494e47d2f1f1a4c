"""The step loop: a scenario's world, controllers at their own rates, sensors, comms, recording.

Physics advances at its timestep; each controller runs every ``1/rate`` s (a whole number of
physics steps) and its command is held in between (zero-order hold). At a control tick, every
vehicle due observes itself through its sensor and broadcasts that observation over the comms
graph; due messages are delivered; then each due controller maps (t, observation, neighbour
messages, target) to a command, which the vehicle adapter saturates and applies. Sonars ping at
their own rates before the tick's observations, updating their vehicle's occupancy grid; such a
vehicle observes the occupied cells near it (``Observation.obstacles``). A hub's broadcast carries
the references it relays (``reference_via``), which its receivers dead-reckon to now. One
``numpy.random.Generator`` from the scenario seed feeds sensors and comms (in a fixed order), so
the same seed gives bit-identical runs.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from controllers import registry
from controllers.registry import Message, Target
from swarm_sim import metrics as M
from swarm_sim.comms import CommGraph
from swarm_sim.disturbances import Disturbances
from swarm_sim.obstacles import make_obstacle
from swarm_sim.occupancy import OccupancyGrid
from swarm_sim.physics.environment import Current, Environment, Wind
from swarm_sim.references import Formation, make_path
from swarm_sim.scenario import Scenario, ScenarioError
from swarm_sim.sensors import NavigationSensor
from swarm_sim.sensors.sonar import Sonar
from swarm_sim.vehicles.base import VehicleSpec
from swarm_sim.world import PhysicsOptions, Seabed, SimulationDiverged, World

NEAR_VEHICLE_GAP = 1.0  # m: surface gap under which a vehicle-vehicle encounter is logged


@dataclass
class RunResult:
    status: str  # "ok", "checks_failed", "diverged"
    summary: dict
    out_dir: Path | None
    timeseries: dict = field(repr=False, default_factory=dict)

    @property
    def exit_code(self) -> int:
        return {"ok": 0, "checks_failed": 1, "diverged": 3}[self.status]


class Simulation:
    def __init__(self, scenario: Scenario, base_dir: str | Path = ".", seed: int | None = None,
                 duration: float | None = None, source: str = "<scenario>"):
        self.sc = scenario
        self.source = source
        self.seed = scenario.seed if seed is None else int(seed)
        self.duration = scenario.duration if duration is None else float(duration)
        self.base_dir = Path(base_dir)
        self.ids = list(scenario.vehicles)
        rng = np.random.default_rng(self.seed)
        sensor_rngs = rng.spawn(len(self.ids))
        comms_rng = rng.spawn(1)[0]
        sonar_rngs = rng.spawn(len(self.ids))
        self.obstacles = [make_obstacle(o, self.base_dir) for o in scenario.obstacles]
        self.disturbances = Disturbances(scenario.disturbances, self.ids, self.seed)
        env = scenario.environment
        wind_gust = None
        if any(env.wind.gust_amplitude):
            amp, period = np.asarray(env.wind.gust_amplitude), env.wind.gust_period

            def wind_gust(pos, t, amp=amp, period=period):
                return np.broadcast_to(amp * np.sin(2 * np.pi * t / period), pos.shape)

        environment = Environment(
            water_density=env.water_density, air_density=env.air_density, gravity=env.gravity,
            current=Current(velocity=env.current.velocity, depths=env.current.depths,
                            velocities=env.current.velocities),
            wind=Wind(velocity=env.wind.velocity, gust=wind_gust))
        specs = [VehicleSpec(vid, v.model, pos=v.initial.pos, rpy=tuple(np.deg2rad(v.initial.rpy_deg)),
                             vel_body=v.initial.vel_body, omega_body=v.initial.omega_body,
                             overrides=dict(v.overrides), keyframe=v.keyframe)
                 for vid, v in scenario.vehicles.items()]
        try:
            self.world = World(specs, environment,
                               PhysicsOptions(scenario.physics.timestep, scenario.physics.integrator),
                               seabed=Seabed(env.seabed_depth) if env.seabed_depth else None,
                               scenery=self.obstacles,
                               disturbance_fn=self.disturbances if self.disturbances else None)
        except (KeyError, ValueError) as exc:
            msg = exc.args[0] if exc.args else str(exc)
            raise ScenarioError(source, "", str(msg)) from None
        dt = self.world.timestep
        self.controllers, self.period = {}, {}
        for vid, v in scenario.vehicles.items():
            rate = v.controller.rate if v.controller else 10.0  # vehicles without one broadcast at 10 Hz
            steps = int(round(1.0 / (rate * dt)))
            if steps < 1 or abs(steps * dt - 1.0 / rate) > 1e-6 * (1.0 / rate):
                raise ScenarioError(source, f"vehicles.{vid}.controller.rate",
                                    f"{rate} Hz is not a whole number of {dt * 1e3:g} ms physics steps")
            self.period[vid] = steps
            if v.controller is not None:
                try:
                    self.controllers[vid] = registry.make(v.controller.type, vid,
                                                          dict(v.controller.params), steps * dt)
                except ValueError as exc:
                    raise ScenarioError(source, f"vehicles.{vid}.controller.params", str(exc)) from None
        self.sensors = {vid: NavigationSensor(v.sensors, r)
                        for (vid, v), r in zip(scenario.vehicles.items(), sensor_rngs)}
        self.sonars, self.grids = {}, {}
        for (vid, v), r in zip(scenario.vehicles.items(), sonar_rngs):
            if v.sonar is None:
                continue
            steps = int(round(1.0 / (v.sonar.rate * dt)))
            if steps < 1 or abs(steps * dt - 1.0 / v.sonar.rate) > 1e-6 / v.sonar.rate:
                raise ScenarioError(source, f"vehicles.{vid}.sonar.rate", f"{v.sonar.rate} Hz is not a "
                                    f"whole number of {dt * 1e3:g} ms physics steps")
            try:
                self.sonars[vid] = Sonar(v.sonar, self.world, vid, r)
            except ValueError as exc:
                raise ScenarioError(source, f"vehicles.{vid}.sonar.site", str(exc)) from None
            self.period[f"sonar:{vid}"] = steps
            if v.occupancy is not None:
                o = v.occupancy
                try:
                    self.grids[vid] = OccupancyGrid(o.bounds, o.resolution, o.hit, o.miss, o.clamp,
                                                    o.threshold)
                except ValueError as exc:
                    raise ScenarioError(source, f"vehicles.{vid}.occupancy", str(exc)) from None
        self.relayed = {vid: v.reference_via for vid, v in scenario.vehicles.items() if v.reference_via}
        self.hubs: dict[str, list[str]] = {}
        for vid, hub in self.relayed.items():
            self.hubs.setdefault(hub, []).append(vid)
        leader = scenario.formation.leader if scenario.formation else None
        self.comms = CommGraph(scenario.communication, self.ids, leader, comms_rng)
        self.leader_path = make_path(scenario.reference) if scenario.reference else None
        self.paths = {vid: make_path(v.reference) for vid, v in scenario.vehicles.items() if v.reference}
        if leader and self.leader_path is not None and leader not in self.paths:
            self.paths[leader] = self.leader_path
        self.formation = Formation(scenario.formation) if scenario.formation else None
        self.radii = np.array([v.radius for v in scenario.vehicles.values()])
        self.events: list[tuple[float, str]] = []  # (t, text) of encounters, in order

    # -- targets --------------------------------------------------------------------------------
    def target_for(self, vid: str, t: float) -> Target | None:
        if vid in self.relayed:
            msg = self.comms.inbox[vid].get(self.relayed[vid])
            ref = msg.payload.get("references", {}).get(vid) if msg is not None else None
            if ref is None:
                return None  # nothing relayed yet: hold
            dt = t - msg.t_sent  # dead reckoning over the acoustic delay
            return Target(ref.position + ref.velocity * dt + 0.5 * ref.acceleration * dt * dt,
                          ref.velocity + ref.acceleration * dt, ref.heading, ref.acceleration)
        if vid in self.paths:
            return self.paths[vid](t)
        f = self.formation
        if f is None or vid not in f.offsets:
            return None
        if f.cfg.frame == "path":
            return f.slot_on_path(vid, t, self.leader_path)
        if f.cfg.source == "reference":
            lt = self.leader_path(t)
            heading = lt.heading if lt.heading is not None else 0.0
            return f.slot(vid, t, lt.position, lt.velocity, heading)
        msg = self.comms.inbox[vid].get(f.leader)
        if msg is None:
            return None  # nothing heard from the leader yet: hold
        pos = msg.position + msg.velocity * (t - msg.t_sent)  # dead reckoning over the delay
        return f.slot(vid, t, pos, msg.velocity, _formation_heading(msg.velocity, msg.heading))

    def true_slot(self, vid: str, t: float) -> np.ndarray | None:
        """The slot from the leader's true state (for the metrics, free of sensing and comms)."""
        f = self.formation
        if f is None or vid not in f.offsets:
            return None
        if f.cfg.frame == "path":
            return f.slot_on_path(vid, t, self.leader_path).position
        if f.cfg.source == "reference":
            lt = self.leader_path(t)
            return f.slot(vid, t, lt.position, lt.velocity, lt.heading or 0.0).position
        s = self.world.state(f.leader)
        return f.slot(vid, t, s.position, s.vel_world, _formation_heading(s.vel_world, s.rpy[2])).position

    # -- the loop -------------------------------------------------------------------------------
    def run(self, out_dir: str | Path | None = None, record: bool = True,
            progress: bool = False) -> RunResult:
        sc, world = self.sc, self.world
        out = Path(out_dir) if out_dir is not None else None
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
        dt = world.timestep
        total = int(round(self.duration / dt))
        rec_every = max(1, int(round(1.0 / (sc.recording.rate * dt))))
        recorder = None
        if record and sc.recording.enabled and out is not None:
            from swarm_sim.recording import Recorder

            recorder = Recorder(out / sc.recording.path, f"{sc.name}-seed{self.seed}",
                                sc.recording.chunk_seconds)
            self._log_static(recorder)
        after = sc.formation.evaluate_after if sc.formation else 0.0
        stats = {vid: M.CommandStats(after) for vid in self.controllers}
        signals = {vid: {} for vid in self.ids}
        sensor_signals = {vid: {} for vid in self.ids}
        series = _Series(self.ids)
        zones: dict = {}
        status, message = "ok", ""
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=round(self.duration, 3), unit="sim s", disable=None, leave=False)
        wall0 = time.perf_counter()
        step = 0
        try:
            while True:
                t = world.time
                for vid, sonar in self.sonars.items():
                    if step % self.period[f"sonar:{vid}"] == 0:
                        self._ping(vid, sonar, t, recorder, sensor_signals)
                due = [vid for vid in self.ids if step % self.period[vid] == 0]
                if due:
                    obs = {}
                    true_pos = {vid: s.position for vid, s in world.states().items()} \
                        if self.comms.sound_speed else None
                    for vid in due:
                        state = world.state(vid)
                        obs[vid] = o = self.sensors[vid].observe(state)
                        if vid in self.grids:
                            o.obstacles = self.grids[vid].occupied_near(
                                state.position, sc.vehicles[vid].occupancy.query_radius)
                            sensor_signals[vid]["occupied_cells_near"] = float(len(o.obstacles))
                        payload = {"references": {v: self.paths[v](t) for v in self.hubs[vid]}} \
                            if vid in self.hubs else {}
                        self.comms.broadcast(Message(vid, t, o.position, o.velocity, o.heading, payload),
                                             true_pos)
                    self.comms.deliver(t)
                    for vid in due:
                        ctrl = self.controllers.get(vid)
                        if ctrl is None:
                            continue
                        target = self.target_for(vid, t)
                        cmd = ctrl.step(t, obs[vid], dict(self.comms.inbox[vid]), target)
                        world.command(vid, **cmd)
                        stats[vid].add(t, cmd)
                        signals[vid] = dict(ctrl.signals)
                    for vid in due:
                        signals[vid].update(sensor_signals[vid])
                if step % rec_every == 0:
                    self._sample(t, series, signals, recorder, zones)
                if step >= total:
                    break
                nxt = min([total] + [(step // p + 1) * p for p in self.period.values()]
                          + [(step // rec_every + 1) * rec_every])
                world.step(nxt - step)
                if bar is not None:
                    bar.update(round((nxt - step) * dt, 6))
                step = nxt
        except SimulationDiverged as exc:
            status, message = "diverged", str(exc)
        finally:
            if bar is not None:
                bar.close()
        wall = time.perf_counter() - wall0
        ts = series.arrays()
        summary = self._summary(ts, stats, status, message, step, wall)
        if summary["status"] == "ok" and not all(c["passed"] for c in summary["checks"]):
            summary["status"] = status = "checks_failed"
        if recorder is not None:
            if status == "diverged":
                recorder.event(world.time, message, [0, 0, 0], level="ERROR")
            recorder.close()
        if out is not None:
            (out / "summary.json").write_text(json.dumps(_finite(summary), indent=2, default=_json_default))
            np.savez_compressed(out / "timeseries.npz", **ts)
        return RunResult(status, summary, out, ts)

    def _ping(self, vid, sonar, t, recorder, sensor_signals) -> None:
        """One sonar ping of vehicle vid: into its grid, its signals and the recording."""
        ping = sonar.ping(t)
        hits = ping.hits
        sig = sensor_signals[vid]
        sig["sonar_returns"] = float(len(hits))
        sig["sonar_min_range"] = float(np.nanmin(ping.ranges)) if len(hits) else np.nan
        grid = self.grids.get(vid)
        if grid is not None:
            grid.update(ping)
            sig["occupied_cells"] = float(len(grid.occupied()))
        if recorder is not None:
            recorder.sonar(t, vid, ping.origin, hits)
            if grid is not None:
                near = grid.occupied_near(self.world.state(vid).position,
                                          self.sc.vehicles[vid].occupancy.query_radius)
                recorder.occupancy(t, vid, near, grid.res)

    # -- sampling -------------------------------------------------------------------------------
    def _sample(self, t, series, signals, recorder, zones) -> None:
        world = self.world
        states = world.states()
        pos = np.array([states[v].position for v in self.ids])
        slots = {}
        for vid in self.ids:
            s = states[vid]
            slot = self.true_slot(vid, t)
            path = self.paths.get(vid)
            track = np.linalg.norm(path(t).position - s.position) if path is not None else np.nan
            ferr = np.linalg.norm(self._formation_delta(vid, slot, s.position)) if slot is not None \
                else np.nan
            if slot is not None:
                slots[vid] = slot
            v = world.vehicles[vid]
            series.add(vid, t, s, np.array([world.data.ctrl[j] for j in v.actuator_ids]), slot, ferr,
                       track, signals[vid])
        gaps = M.pairwise_gaps(pos[None], self.radii)[0]
        series.add_global(t, gaps, {o.name: o.distance(pos) - self.radii for o in self.obstacles})
        self._encounters(t, pos, gaps, recorder, zones)
        if recorder is not None:
            scalars = {}
            for vid in self.ids:
                for k, val in signals[vid].items():
                    scalars[f"telemetry/{vid}/{k}"] = val
                fe = series.last(vid, "formation_error")
                if np.isfinite(fe):
                    scalars[f"telemetry/{vid}/formation_error"] = fe
                scalars[f"telemetry/{vid}/speed"] = float(np.linalg.norm(states[vid].vel_world))
                v = world.vehicles[vid]
                for name, j in zip(v.actuator_names, v.actuator_ids):
                    scalars[f"telemetry/{vid}/actuators/{name}"] = float(world.data.ctrl[j])
            recorder.sample(t, {vid: (states[vid].position, states[vid].quat) for vid in self.ids},
                            slots, scalars)

    def _formation_delta(self, vid, slot, position):
        """Formation error vector: 3-D, or horizontal for surface vessels (they cannot leave z = 0)."""
        d = slot - position
        if self.world.vehicles[vid].adapter_name == "surface_vessel":
            d = d[:2]
        return d

    def _encounters(self, t, pos, gaps, recorder, zones) -> None:
        events = []
        for o in self.obstacles:
            d = o.distance(pos) - self.radii
            for i, vid in enumerate(self.ids):
                zone = 2 if d[i] < o.safety_radius else 1 if d[i] < o.detection_radius else 0
                key = (vid, o.name)
                if zone > zones.get(key, 0):
                    what = "safety" if zone == 2 else "detection"
                    events.append((f"{vid} inside the {what} radius of {o.name} "
                                   f"(clearance {d[i]:.2f} m) at t = {t:.2f} s", pos[i],
                                   "WARN" if zone == 2 else "INFO"))
                zones[key] = zone
        n = len(self.ids)
        for i in range(n):
            for j in range(i + 1, n):
                key = (self.ids[i], self.ids[j])
                near = gaps[i, j] < NEAR_VEHICLE_GAP
                if near and not zones.get(key, False):
                    events.append((f"{key[0]} and {key[1]} within {gaps[i, j]:.2f} m at t = {t:.2f} s",
                                   0.5 * (pos[i] + pos[j]), "WARN"))
                zones[key] = near
        self.events += [(t, e[0]) for e in events]
        if recorder is not None:
            for text, p, level in events:
                recorder.event(t, text, p, level)

    # -- summary --------------------------------------------------------------------------------
    def _summary(self, ts, stats, status, message, steps, wall) -> dict:
        sc = self.sc
        t = ts["t"]
        sim_time = steps * self.world.timestep
        followers = list(self.formation.offsets) if self.formation else []
        formation = {}
        for vid in followers:
            e = ts[f"{vid}/formation_error"]
            after = sc.formation.evaluate_after
            formation[vid] = {"final": M.statistic(t, e, 0, "final"), "max": M.statistic(t, e, 0, "max"),
                              "after": after, "rms_after": M.statistic(t, e, after, "rms"),
                              "max_after": M.statistic(t, e, after, "max"),
                              "tolerance": sc.formation.tolerance,
                              "convergence_time": M.convergence_time(t, e, sc.formation.tolerance)}
        gaps = ts["separation"]
        sep = {"min": float(np.nanmin(gaps)) if gaps.size else None}
        clearance = {}
        for o in self.obstacles:
            d = ts[f"clearance/{o.name}"]
            k = np.unravel_index(np.nanargmin(d), d.shape) if d.size else None
            clearance[o.name] = {"min": float(d[k]), "vehicle": self.ids[k[1]], "time": float(t[k[0]])} \
                if k else {}
        tracking = {vid: {"rms": M.statistic(t, ts[f"{vid}/tracking_error"], 0, "rms"),
                          "final": M.statistic(t, ts[f"{vid}/tracking_error"], 0, "final")}
                    for vid in self.paths}
        checks = [self._check(k, c, ts) for k, c in enumerate(sc.checks)]
        return {
            "scenario": sc.name, "source": self.source, "seed": self.seed, "status": status,
            "controllers": {vid: v.controller.type for vid, v in sc.vehicles.items() if v.controller},
            "message": message, "steps": steps, "sim_time": sim_time, "wall_time": wall,
            "real_time_factor": sim_time / wall if wall > 0 else None,
            "metrics": {"formation_error": formation, "tracking_error": tracking,
                        "min_separation": sep, "obstacle_clearance": clearance,
                        "commands": {vid: s.summary() for vid, s in stats.items()},
                        "messages": {"sent": self.comms.sent, "dropped": self.comms.dropped},
                        "sonar": {vid: {"pings": sonar.pings,
                                        "occupied_cells": (len(self.grids[vid].occupied())
                                                           if vid in self.grids else None)}
                                  for vid, sonar in self.sonars.items()}},
            "events": [{"t": et, "text": txt} for et, txt in self.events],
            "checks": checks,
        }

    def _check(self, k, c, ts) -> dict:
        t = ts["t"]
        followers = list(self.formation.offsets) if self.formation else []
        if c.vehicles == "all":
            vids = self.ids if c.metric != "formation_error" else followers
        elif c.vehicles == "followers":
            vids = followers
        elif c.vehicles == "leader":
            vids = [self.formation.leader] if self.formation else []
        else:
            vids = list(c.vehicles)
        per, problems = {}, []
        for vid in vids:
            i = self.ids.index(vid)
            if c.metric == "formation_error":
                x = ts[f"{vid}/formation_error"]
            elif c.metric == "tracking_error":
                x = ts[f"{vid}/tracking_error"]
            elif c.metric == "separation":
                x = np.nanmin(ts["separation"][:, i, :], axis=1)
            elif c.metric == "obstacle_clearance":
                names = [c.obstacle] if c.obstacle else [o.name for o in self.obstacles]
                x = (np.min([ts[f"clearance/{n}"][:, i] for n in names], axis=0) if names
                     else np.full(t.shape, np.inf))
            elif c.metric == "speed":
                x = np.linalg.norm(ts[f"{vid}/vel_world"], axis=1)
            elif c.metric == "depth":
                x = -ts[f"{vid}/position"][:, 2]
            elif c.metric == "signal":
                key = f"{vid}/signal/{c.signal}"
                if key not in ts:  # the check fails and says why; the run's outputs stay
                    have = sorted(s.split("/")[-1] for s in ts if s.startswith(f"{vid}/signal/"))
                    problems.append(f"checks.{k}.signal: {vid} recorded no signal {c.signal!r} "
                                    f"(it has: {', '.join(have) or 'none'})")
                    x = np.full(t.shape, np.nan)
                else:
                    x = ts[key]
            else:  # altitude
                x = ts[f"{vid}/position"][:, 2]
            if c.absolute:
                x = np.abs(x)
            per[vid] = M.statistic(t, x, c.after, c.statistic, c.before)
        passed = bool(per) and all(np.isfinite(v) and (c.below is None or v < c.below)
                                   and (c.above is None or v > c.above) for v in per.values())
        worst = None
        if per:
            worst = max(per, key=per.get) if c.below is not None else min(per, key=per.get)
        window = f"after {c.after:g} s" + (f" before {c.before:g} s" if c.before else "")
        bounds = (f" < {c.below:g}" if c.below is not None else "") + \
            (f" > {c.above:g}" if c.above is not None else "")
        what = c.signal if c.metric == "signal" else c.metric
        name = c.name or f"{c.statistic} {'|' + what + '|' if c.absolute else what} {window}{bounds}"
        return {"name": name, "metric": c.metric, "statistic": c.statistic, "after": c.after,
                "before": c.before,
                "below": c.below, "above": c.above, "values": per,
                "value": per.get(worst) if worst else None, "worst_vehicle": worst, "passed": passed,
                **({"problems": problems} if problems else {})}

    def _log_static(self, recorder) -> None:
        for vid, v in self.world.vehicles.items():
            mesh = _vehicle_mesh(self.world, vid)
            if mesh is not None:
                recorder.vehicle_mesh(vid, mesh, v.adapter_name)
        for o in self.obstacles:
            recorder.obstacle(o.name, o.mesh())


def _formation_heading(velocity, yaw: float) -> float:
    """The leader's heading for its formation frame: its course when moving (> 0.3 m/s), else its yaw."""
    if np.linalg.norm(velocity[:2]) > 0.3:
        return float(np.arctan2(velocity[1], velocity[0]))
    return float(yaw)


def _vehicle_mesh(world, vid):
    """The vehicle's visual mesh (its hull, or the quadrotor's body) in its body frame."""
    import io

    import trimesh

    root = world.vehicle_roots[vid]
    for geom_name in ("hull", "body"):
        g = root.find("geom", geom_name)
        if g is not None and g.mesh is not None:
            f = g.mesh.file
            return trimesh.load(io.BytesIO(f.contents), file_type=f.extension.lstrip("."))
    return None


class _Series:
    """Samples at the recording rate, as arrays at the end (the keys of timeseries.npz)."""

    def __init__(self, ids):
        self.ids = ids
        self.t: list[float] = []
        self.data: dict[str, list] = {}
        self.sig: dict[str, dict[str, list]] = {vid: {} for vid in ids}

    def _put(self, key, value):
        self.data.setdefault(key, []).append(value)

    def add(self, vid, t, s, ctrl, slot, ferr, track, signals):
        if vid == self.ids[0]:
            self.t.append(t)
        n = len(self.t)
        self._put(f"{vid}/position", s.position)
        self._put(f"{vid}/quat", s.quat)
        self._put(f"{vid}/vel_world", s.vel_world)
        self._put(f"{vid}/vel_body", s.vel_body)
        self._put(f"{vid}/omega_body", s.omega_body)
        self._put(f"{vid}/rpy", s.rpy)
        self._put(f"{vid}/ctrl", ctrl)
        self._put(f"{vid}/slot", slot if slot is not None else np.full(3, np.nan))
        self._put(f"{vid}/formation_error", ferr)
        self._put(f"{vid}/tracking_error", track)
        for k, v in signals.items():
            col = self.sig[vid].setdefault(k, [np.nan] * (n - 1))
            col.append(v)
        for col in self.sig[vid].values():
            if len(col) < n:
                col.append(np.nan)

    def add_global(self, t, gaps, clearances):
        self._put("separation", gaps)
        for name, d in clearances.items():
            self._put(f"clearance/{name}", d)

    def last(self, vid, key):
        return self.data[f"{vid}/{key}"][-1]

    def arrays(self) -> dict:
        out = {"t": np.asarray(self.t)}
        for k, v in self.data.items():
            out[k] = np.asarray(v, float)
        for vid, sigs in self.sig.items():
            for k, col in sigs.items():
                out[f"{vid}/signal/{k}"] = np.asarray(col, float)
        if "separation" not in out:
            out["separation"] = np.zeros((0, len(self.ids), len(self.ids)))
        return out


def _finite(o):
    """NaN and infinities become None, so summary.json is strict JSON."""
    if isinstance(o, dict):
        return {k: _finite(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite(v) for v in o]
    if isinstance(o, (float, np.floating)) and not np.isfinite(o):
        return None
    return o


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(type(o))
