"""A run's faults (the scenario's ``faults:``, :mod:`swarm_sim.scenario.fault_schema`): when each
starts and clears, and what it does to the world, the sensors and the links.

The runner asks at every instant (:meth:`Faults.update`), so a fault starts at the first
instant at or after its time where its condition holds (to the period of the fastest scheduled
task). What a fault changes:

- a thruster's thrust (and torque) coefficient, scaled in the marine group's tables the native
  step reads (a propeller lost spins on and pushes nothing); a quadrotor rotor lost, and every
  actuator of a vehicle lost, by a control range of [0, 0], so the motor runs down with its lag;
- a fin stuck: its control range [angle, angle]; a fin's rate limit: its setpoint moved at most
  rate x the time since the last tick, after each command;
- a sensor: the observation (and so the vehicle's broadcast) rewritten before the controller
  sees it; a sonar or proximity sensor that stops;
- a blackout: the links the comms graph will not carry (:attr:`CommGraph.blocked`).

The controllers are not told: they see what the failed sensors report and their commands go
to the failed actuators. Every start and clear is an event (the summary, the recording).
Model changes are undone at the next reset and done again after a resume
(:meth:`restore`, :meth:`reapply`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from swarm_sim.frames import euler_to_rotmat


@dataclass
class FaultState:
    """One fault of the list: its index, configuration, and when it started and cleared (s)."""

    index: int
    cfg: object
    onset: float | None = None
    cleared: float | None = None
    watched: bool = False  # its condition looked at inside MuJoCo's step (swarm_sim.native.watch)

    @property
    def active(self) -> bool:
        return self.onset is not None and self.cleared is None

    def text(self) -> str:
        """What broke, in words."""
        c = self.cfg
        if c.type == "thruster":
            what = "lost" if c.fraction == 0 else f"at {100 * c.fraction:.0f} % thrust"
            return f"{c.vehicle}: {c.actuator} {what}"
        if c.type == "fin_stuck":
            where = "where it is" if c.angle is None else f"at {np.degrees(c.angle):.1f} deg"
            return f"{c.vehicle}: {c.actuator} stuck {where}"
        if c.type == "fin_rate_limit":
            return f"{c.vehicle}: {c.actuator} rate limited to {np.degrees(c.rate):.1f} deg/s"
        if c.type == "sensor":
            place = " (while there)" if c.where is not None else ""
            return f"{c.vehicle}: {c.channel} {c.mode}{place}"
        if c.type == "comms_blackout":
            who = c.vehicle or "every vehicle"
            link = f" to {c.link}" if c.link else ""
            net = f" on {c.network}" if c.network else ""
            return f"comms blackout of {who}{link}{net}"
        return f"{c.vehicle}: lost"


@dataclass
class NavMemory:
    """A vehicle's last good navigation fields (for dropouts and frozen outputs) and when."""

    t: float | None = None
    fields: dict = field(default_factory=dict)


CHANNELS = ("position", "velocity", "attitude", "rates")
FIELD = {"position": "position", "velocity": "velocity", "attitude": "rpy", "rates": "omega_body"}


# faults a native run goes on through: they change only the model the physics reads, or the
# links compiled radio carries
NATIVE_THROUGH = ("thruster", "fin_stuck", "comms_blackout")


def native_through(faults) -> bool:
    """Whether every fault only changes the world's model (a thruster's thrust, a fin stuck),
    cuts links (a comms blackout) or silences a sonar (its pings, and so its map, run in
    Python): a run's native ticks go on through them, the runner waking at the instants it
    starts and clears them (:meth:`Faults.next_change`), and at every instant from its time
    until its condition holds for one with a condition (``when``)."""
    return all(c.type in NATIVE_THROUGH or (c.type == "sensor" and c.channel == "sonar")
               for c in faults)


class Faults:
    """The faults of one episode (built at every reset; pickled with a checkpoint)."""

    def __init__(self, plan, world):
        self.items = [FaultState(k, cfg) for k, cfg in enumerate(plan.scenario.faults)]
        self.obstacles = {o.name: o for o in plan.obstacles}
        self.saved_range: dict[int, tuple[float, float]] = {}  # actuator -> original ctrlrange
        self.applied_range: dict[int, float] = {}  # actuator -> the value its range is pinned to
        self.saved_k: dict[int, tuple[float, float, float]] = {}  # marine prop -> kpos, kneg, kq
        self.applied_k: dict[int, float] = {}  # marine prop -> the fraction of its thrust
        self.rate_limits: dict[int, list] = {}  # actuator -> [vehicle, rate rad/s, last setpoint, t]
        # the vehicles with navigation faults: only theirs are rewritten (and remembered)
        self.navigating = {c.vehicle for c in plan.scenario.faults
                           if c.type == "sensor" and c.channel in CHANNELS}
        self.memory = {vid: NavMemory() for vid in self.navigating}
        self.nav_faults = {vid: [f for f in self.items if f.cfg.type == "sensor" and f.cfg.vehicle == vid
                                 and f.cfg.channel in CHANNELS] for vid in self.navigating}
        self.silent: set[str] = set()  # sonars and proximity sensors off: "vid/channel"
        self.ids = list(plan.ids)

    # -- onsets and clears ----------------------------------------------------------------------
    def next_change(self, plan, step: int) -> int | None:
        """The first of the plan's instants after ``step`` at which :meth:`update` would start or
        clear a fault by its time, or look at a fault's condition (every instant from its time
        until it holds; None: none is left), for a runner that sleeps between its instants
        (native ticks): it wakes there, as the Python path is there."""
        dt, total, best = plan.scenario.physics.timestep, plan.total_steps, None
        for f in self.items:
            if f.onset is None and f.cfg.when is not None and f.watched:  # MuJoCo's callback looks
                continue
            if f.onset is None:
                when = f.cfg.at
            elif f.cleared is None and math.isfinite(self._end(f)):
                when = self._end(f)
            else:
                continue
            first = max(int(math.ceil((when - 1e-9) / dt)), 0)  # the first step at that time
            if f.onset is None and f.cfg.when is not None:  # armed: each instant from then on
                at = plan.schedule.next_step(max(first - 1, step), total)
            else:
                at = plan.schedule.next_step(first - 1, total) if first > 0 else 0
            if at > step and (best is None or at < best):
                best = at
        return best

    def update(self, runner, t: float) -> None:
        """Start the faults due at t (s) and clear those whose time has come; each an event."""
        for f in self.items:
            c = f.cfg
            due = f.onset is None and t >= c.at - 1e-9
            if due and (c.when is None or self.holds(runner, c.vehicle, c.when)):
                f.onset = t
                self._start(runner, f)
                runner.emit_event(t, f"fault: {f.text()}", self._position(runner, c), "WARN")
            elif f.active and t >= self._end(f) - 1e-9:
                f.cleared = t
                self._clear(runner, f)
                runner.emit_event(t, f"fault cleared: {f.text()}", self._position(runner, c), "INFO")

    @staticmethod
    def _end(f: FaultState) -> float:
        """When a started fault clears (s; inf for never)."""
        c = f.cfg
        if c.until is not None:
            return c.until
        return f.onset + c.lasting if c.lasting is not None else float("inf")

    def _position(self, runner, c):
        vid = getattr(c, "vehicle", None)
        return runner.world.state(vid).position if vid else np.zeros(3)

    def holds(self, runner, vid: str, cond) -> bool:
        """Whether the vehicle's true state meets the condition (every key given)."""
        pos = runner.world.state(vid).position
        if cond.below_depth is not None and not pos[2] < -cond.below_depth:
            return False
        if cond.inside is not None:
            (x0, y0), (x1, y1) = cond.inside
            if not (x0 <= pos[0] <= x1 and y0 <= pos[1] <= y1):
                return False
        if cond.near is not None:
            if float(np.ravel(self.obstacles[cond.near].distance(pos[None, :]))[0]) > cond.within:
                return False
        return True

    def _start(self, runner, f: FaultState) -> None:
        c, world = f.cfg, runner.world
        if c.type == "thruster":
            self._thrust(world, c)
        elif c.type == "fin_stuck":
            a = world.vehicles[c.vehicle].actuator(c.actuator)
            angle = float(world.data.act[world.model.actuator_actadr[a]]) if c.angle is None else c.angle
            self._range(world, a, angle)
        elif c.type == "fin_rate_limit":
            a = world.vehicles[c.vehicle].actuator(c.actuator)
            self.rate_limits[a] = [c.vehicle, c.rate, float(world.data.ctrl[a]), world.time]
        elif c.type == "lost":
            for a in world.vehicles[c.vehicle].actuator_ids:
                self._range(world, a, 0.0)
        elif c.type == "sensor" and c.channel in ("sonar", "proximity"):
            self.silent.add(f"{c.vehicle}/{c.channel}")
        self._links(runner)

    def _clear(self, runner, f: FaultState) -> None:
        c = f.cfg
        if c.type == "sensor" and c.channel in ("sonar", "proximity"):
            self.silent.discard(f"{c.vehicle}/{c.channel}")
        self._links(runner)

    def _thrust(self, world, c) -> None:
        v = world.vehicles[c.vehicle]
        a = v.actuator(c.actuator)
        if world.marine is not None and v in world.marine.vehicles:
            self._scale(world, self._prop_index(world, v, c.actuator), c.fraction)
        else:  # a rotor: its motor stops (validated: fraction 0)
            self._range(world, a, 0.0)

    def _scale(self, world, p: int, fraction: float) -> None:
        """Marine propeller p's thrust and torque coefficients at ``fraction`` of the model's."""
        g = world.marine
        if p not in self.saved_k:
            self.saved_k[p] = (float(g.prop_kpos[p]), float(g.prop_kneg[p]), float(g.prop_kq[p]))
        kpos, kneg, kq = self.saved_k[p]
        g.prop_kpos[p], g.prop_kneg[p], g.prop_kq[p] = kpos * fraction, kneg * fraction, kq * fraction
        self.applied_k[p] = fraction

    @staticmethod
    def _prop_index(world, vehicle, name: str) -> int:
        """The propeller's row in the marine group's tables (vehicle order, then its own)."""
        k = 0
        for v in world.marine.vehicles:
            for p in v.props:
                if v is vehicle and p["name"] == name:
                    return k
                k += 1
        raise KeyError(f"{vehicle.id}: no propeller {name!r}")

    def _range(self, world, a: int, value: float) -> None:
        if a not in self.saved_range:
            self.saved_range[a] = tuple(float(x) for x in world.model.actuator_ctrlrange[a])
        world.model.actuator_ctrlrange[a] = (value, value)
        self.applied_range[a] = value

    def _links(self, runner) -> None:
        """The comms graph's blocked links from the active blackouts and lost vehicles."""
        blocked = set()
        for f in self.items:
            if f.active and f.cfg.type in ("comms_blackout", "lost"):
                blocked |= links_of(f.cfg)
        runner.comms.blocked = blocked

    def start_at(self, runner, f: FaultState, t: float, position) -> None:
        """Start ``f`` as :meth:`update` would have at t (s), where MuJoCo's callback found its
        condition holding with its vehicle at ``position`` (m) (:mod:`swarm_sim.native.watch`)."""
        f.onset = t
        self._start(runner, f)
        runner.emit_event(t, f"fault: {f.text()}", np.asarray(position, float), "WARN")

    # -- model changes across resets and resumes ----------------------------------------------
    def restore(self, world) -> None:
        """Undo this episode's changes to the model and the thrust tables."""
        for a, rng in self.saved_range.items():
            world.model.actuator_ctrlrange[a] = rng
        g = world.marine
        for p, (kpos, kneg, kq) in self.saved_k.items():
            g.prop_kpos[p], g.prop_kneg[p], g.prop_kq[p] = kpos, kneg, kq
        self.saved_range, self.applied_range, self.saved_k, self.applied_k = {}, {}, {}, {}

    def reapply(self, runner) -> None:
        """After a resume into a freshly built world: the started faults' changes again."""
        ranges, fractions = self.applied_range, self.applied_k
        self.saved_range, self.applied_range, self.saved_k, self.applied_k = {}, {}, {}, {}
        for a, value in ranges.items():
            self._range(runner.world, a, value)
        for p, fraction in fractions.items():
            self._scale(runner.world, p, fraction)
        self._links(runner)

    # -- what the sensors report ----------------------------------------------------------------
    def sensing(self, vid: str) -> list:
        """The started, uncleared sensor faults of a vehicle's navigation channels."""
        return [f for f in self.nav_faults[vid] if f.active]

    def observe(self, runner, vid: str, t: float, fields: dict) -> dict:
        """The navigation fields (position, velocity, rpy, omega_body: (3,) each) the failed
        sensors report at t (s); vel_body is derived again from what they report. The fields
        are this tick's arrays: a changed one is replaced, never written into, so the memory
        of the last tick's fields can hold them as they are."""
        if vid not in self.navigating:
            return fields
        faults = self.sensing(vid)
        memory = self.memory[vid]
        out = dict(fields)
        changed = False
        for f in faults:
            c = f.cfg
            if c.where is not None and not self.holds(runner, vid, c.where):
                continue
            k = FIELD[c.channel]
            last = memory.fields.get(k, out[k])
            if c.mode == "bias":
                out[k] = out[k] + np.asarray(c.value)
            elif c.mode == "drift":
                out[k] = out[k] + np.asarray(c.value) * (t - f.onset)
            elif c.mode == "frozen" or (c.mode == "dropout" and k != "position"):
                out[k] = np.array(last, float)
            else:  # a position dropout: dead reckoning on the velocity the vehicle measures
                dt = 0.0 if memory.t is None else t - memory.t
                out[k] = np.asarray(last, float) + out["velocity"] * dt
            changed |= k in ("velocity", "rpy")
        if changed:
            out["vel_body"] = euler_to_rotmat(*out["rpy"]).T @ out["velocity"]
        memory.t, memory.fields = t, out
        return out

    def quiet(self, vid: str, channel: str) -> bool:
        """Whether the vehicle's sonar or proximity sensor has failed."""
        return f"{vid}/{channel}" in self.silent

    def after_act(self, world, t: float, acted: set) -> None:
        """The rate-limited fins of the vehicles that acted: their setpoints moved at most
        rate x (t - their last tick)."""
        ctrl = world.data.ctrl
        for a, lim in self.rate_limits.items():
            vid, rate, last, t_last = lim
            if vid not in acted:
                continue
            step = rate * max(t - t_last, 0.0)
            ctrl[a] = last + float(np.clip(ctrl[a] - last, -step, step))
            lim[2], lim[3] = float(ctrl[a]), t

    # -- the summary -----------------------------------------------------------------------------
    def summary(self) -> list[dict]:
        return [{"index": f.index, "type": f.cfg.type, "vehicle": getattr(f.cfg, "vehicle", None),
                 "text": f.text(), "onset": f.onset, "cleared": f.cleared} for f in self.items]


def fault_observation(runner, vid: str, t: float, obs) -> None:
    """A vehicle's own observation (an :class:`~swarm_sim.api.Observation`) as its failed
    sensors report it, rewritten in place."""
    faults = runner.faults
    out = faults.observe(runner, vid, t, {"position": obs.position, "velocity": obs.velocity,
                                          "rpy": obs.rpy, "omega_body": obs.omega_body,
                                          "vel_body": obs.vel_body})
    shift = out["position"] - obs.position  # what the vehicle senses is placed where it thinks it is
    runner.agents[vid].nav_error = runner.agents[vid].nav_error + shift  # a mission sensor's too
    obs.position, obs.velocity, obs.rpy = out["position"], out["velocity"], out["rpy"]
    obs.omega_body, obs.vel_body = out["omega_body"], out["vel_body"]
    if shift.any() and faults.quiet(vid, "proximity") is False:
        for name in ("obstacles", "vehicles_near"):
            points = getattr(obs, name)
            if points is not None and len(points):
                setattr(obs, name, points + shift)
    if faults.quiet(vid, "proximity"):
        obs.obstacles = np.zeros((0, 3)) if obs.obstacles is not None else None
        obs.vehicles_near = np.zeros((0, 3)) if obs.vehicles_near is not None else None


def fault_rows(runner, t: float, batch) -> None:
    """A control group's observation rows (an :class:`~swarm_sim.api.ObservationBatch`) as
    its members' failed sensors report them, rewritten in place."""
    faults = runner.faults
    for i, vid in enumerate(batch.ids):
        if vid not in faults.navigating and not faults.quiet(vid, "proximity"):
            continue
        out = faults.observe(runner, vid, t, {"position": batch.position[i],
                                              "velocity": batch.velocity[i], "rpy": batch.rpy[i],
                                              "omega_body": batch.omega_body[i],
                                              "vel_body": batch.vel_body[i]})
        shift = out["position"] - batch.position[i]
        runner.agents[vid].nav_error = runner.agents[vid].nav_error + shift
        batch.position[i], batch.velocity[i], batch.rpy[i] = out["position"], out["velocity"], out["rpy"]
        batch.omega_body[i], batch.vel_body[i] = out["omega_body"], out["vel_body"]
        for points in (batch.obstacles, batch.vehicles_near):
            if points is not None and shift.any():
                points[i] += shift  # placed where it thinks it is (NaN padding stays NaN)
        if faults.quiet(vid, "proximity"):
            for points in (batch.obstacles, batch.vehicles_near):
                if points is not None:
                    points[i] = np.nan


def links_of(c) -> set:
    """The links a blackout (or a lost vehicle) cuts: (network or None, sender or None,
    receiver or None) triples, None for any."""
    net = getattr(c, "network", None)
    if c.vehicle is None:
        return {(net, None, None)}
    if getattr(c, "link", None):
        return {(net, c.vehicle, c.link), (net, c.link, c.vehicle)}
    return {(net, c.vehicle, None), (net, None, c.vehicle)}
