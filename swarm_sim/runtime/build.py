"""Building a run from a scenario: every input check happens here, once.

:func:`plan` turns a validated :class:`~swarm_sim.scenario.Scenario` into a :class:`Plan`: the
controller classes with their checked parameters, each periodic task in whole physics steps,
the obstacles, the paths and the formation. :func:`instantiate` makes the runtime objects of one
episode from a plan and a seed (the compiled world, the agents, the comms graph); a plan can be
instantiated any number of times. ``swarm-sim validate`` does both without stepping, so a file it
accepts is a file ``run`` accepts. Every problem is a :class:`ScenarioError` naming the file and
the key path.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from swarm_sim import models, plugins
from swarm_sim.api import Controller, ParameterError
from swarm_sim.comms import CommGraph
from swarm_sim.comms.policy import policies
from swarm_sim.disturbances import Disturbances
from swarm_sim.effects import Effects
from swarm_sim.mission.camera import Camera
from swarm_sim.mission.chart import Chart
from swarm_sim.mission.contacts import Clusterer, ContactBook
from swarm_sim.mission.seabed_sonar import SurveySonar
from swarm_sim.mission.state import Mission
from swarm_sim.mission.targets import TargetScenery, place_targets
from swarm_sim.obstacles import make_obstacle
from swarm_sim.occupancy import OccupancyGrid
from swarm_sim.physics.environment import Current, Environment, Wind
from swarm_sim.physics.waves import WaveField
from swarm_sim.references import Formation, make_path
from swarm_sim.runtime.agent import Agent
from swarm_sim.runtime.groups import ControlGroup, group_key
from swarm_sim.runtime.schedule import Schedule, Task, whole_steps
from swarm_sim.runtime.targets import FormationSlot, OwnPath, RelayedPath
from swarm_sim.scenario import Scenario, ScenarioError
from swarm_sim.sensors import NavigationSensor
from swarm_sim.sensors.proximity import OtherVehicles, ProximitySensor
from swarm_sim.sensors.sonar import Sonar
from swarm_sim.vehicles import ADAPTERS
from swarm_sim.world import PhysicsOptions, Seabed, World

UNCONTROLLED_RATE = 10.0  # Hz: vehicles without a controller still observe and broadcast
DETECTOR_KINDS = ("camera", "survey_sonar")  # a mission's sensors: schedule kinds and config keys


@dataclass
class VehiclePlan:
    """One vehicle's checked configuration: its adapter, controller class and parameters."""

    id: str
    adapter: str
    controller: type[Controller] | None
    params: dict
    control_every: int  # physics steps
    sonar_every: int | None
    looks_every: dict = field(default_factory=dict)  # mission sensor kind -> physics steps


@dataclass
class Plan:
    scenario: Scenario
    source: str  # the scenario file (for messages and the summary)
    base_dir: Path  # files named in the scenario are relative to it
    vehicles: dict[str, VehiclePlan]
    schedule: Schedule
    sample_every: int  # physics steps
    obstacles: list = field(default_factory=list)
    leader_path: object = None
    paths: dict = field(default_factory=dict)  # vehicle id -> its own path (tracking)
    formation: Formation | None = None
    slots: dict = field(default_factory=dict)  # follower id -> its FormationSlot (the metrics)
    resolved: dict | None = None  # the scenario data after extends and overrides (resolved.yaml)
    chart: Chart | None = None  # the charted seabed (mission sensors)

    @property
    def ids(self) -> list[str]:
        return list(self.vehicles)

    @property
    def seed(self) -> int:
        return self.scenario.seed

    @property
    def duration(self) -> float:
        """s"""
        return self.scenario.duration

    @property
    def total_steps(self) -> int:
        return int(round(self.duration / self.scenario.physics.timestep))

    @property
    def followers(self) -> list[str]:
        return list(self.formation.offsets) if self.formation else []


def _adapter_keywords(adapter: str) -> set[str]:
    """The command keywords an adapter's ``command`` takes (its signature is the spec)."""
    params = inspect.signature(ADAPTERS[adapter].command).parameters
    return {n for n, p in params.items() if n != "self" and p.kind is p.POSITIONAL_OR_KEYWORD}


def _keyed_error(source: str, exc: Exception) -> ScenarioError:
    """A model-level error whose message starts with its key path (``vehicles.x.y: ...``)."""
    msg = str(exc.args[0] if exc.args else exc)
    path, sep, rest = msg.partition(": ")
    if sep and path.startswith("vehicles.") and " " not in path:
        return ScenarioError(source, path, rest)
    return ScenarioError(source, "", msg)


def _vehicle_plan(vid, v, dt, source) -> VehiclePlan:
    where = f"vehicles.{vid}"
    available = models.available_models()
    if v.model not in available:
        raise ScenarioError(source, f"{where}.model",
                            f"unknown model {v.model!r}; expected one of {', '.join(available)}")
    try:  # parsed once per process: the world built from this plan reuses it
        root = models.variant(v.model, dict(v.overrides), where=f"{where}.overrides").root
    except (KeyError, ValueError) as exc:
        raise _keyed_error(source, exc) from None
    if v.keyframe is not None and root.find("key", v.keyframe) is None:
        keys = [k.name for k in root.find_all("key")]
        raise ScenarioError(source, f"{where}.keyframe", f"model {v.model!r} has no keyframe "
                            f"{v.keyframe!r}; it has {', '.join(keys) or 'none'}")
    adapter = models.texts(root).get("adapter")
    if adapter not in ADAPTERS:
        raise ScenarioError(source, f"{where}.model", f"model {v.model!r} names adapter {adapter!r}; "
                            f"expected one of {', '.join(sorted(ADAPTERS))}")
    if v.initial.pos[2] is None and not ADAPTERS[adapter].floats:
        raise ScenarioError(source, f"{where}.initial.pos", "z may be null only for a surface vessel "
                            "(it floats to its equilibrium); give a height in m")
    cls, params = None, {}
    rate = UNCONTROLLED_RATE
    if v.controller is not None:
        try:
            cls = plugins.controller_class(v.controller.type)
        except KeyError as exc:
            raise ScenarioError(source, f"{where}.controller.type", exc.args[0]) from None
        try:
            params = cls.check_params(dict(v.controller.params))
        except ParameterError as exc:
            path = f"{where}.controller.params" + (f".{exc.name}" if exc.name else "")
            raise ScenarioError(source, path, exc.message) from None
        missing = cls.command_keywords(params) - _adapter_keywords(adapter)
        if missing:
            raise ScenarioError(source, f"{where}.controller.type",
                                f"{v.controller.type} outputs {', '.join(sorted(missing))}, which a "
                                f"{adapter} ({v.model}) does not take; it takes "
                                f"{', '.join(sorted(_adapter_keywords(adapter)))}")
        rate = v.controller.rate
    every = whole_steps(rate, dt)
    if every is None:
        raise ScenarioError(source, f"{where}.controller.rate",
                            f"{rate:g} Hz is not a whole number of {dt * 1e3:g} ms physics steps")
    sonar_every = None
    if v.sonar is not None:
        sonar_every = whole_steps(v.sonar.rate, dt)
        if sonar_every is None:
            raise ScenarioError(source, f"{where}.sonar.rate", f"{v.sonar.rate:g} Hz is not a whole "
                                f"number of {dt * 1e3:g} ms physics steps")
        if root.find("site", v.sonar.site) is None:
            sites = [s.name for s in root.find_all("site")]
            raise ScenarioError(source, f"{where}.sonar.site", f"model {v.model!r} has no site "
                                f"{v.sonar.site!r} to mount a sonar on; it has {', '.join(sites)}")
    if v.occupancy is not None:
        try:
            OccupancyGrid.from_config(v.occupancy)
        except ValueError as exc:
            raise ScenarioError(source, f"{where}.occupancy", str(exc)) from None
    looks_every = {}
    for kind in DETECTOR_KINDS:
        cfg = getattr(v, kind)
        if cfg is None:
            continue
        looks_every[kind] = whole_steps(cfg.rate, dt)
        if looks_every[kind] is None:
            raise ScenarioError(source, f"{where}.{kind}.rate", f"{cfg.rate:g} Hz is not a whole "
                                f"number of {dt * 1e3:g} ms physics steps")
        if kind == "survey_sonar" and root.find("site", cfg.site) is None:
            sites = [s.name for s in root.find_all("site")]
            raise ScenarioError(source, f"{where}.survey_sonar.site", f"model {v.model!r} has no site "
                                f"{cfg.site!r} to mount a sonar on; it has {', '.join(sites)}")
    return VehiclePlan(vid, adapter, cls, params, every, sonar_every, looks_every)


def plan(scenario: Scenario, source: str = "<scenario>", base_dir: str | Path = ".") -> Plan:
    """Check everything about a scenario that does not need the compiled world (overrides of
    seed and duration are applied to the scenario data before: :func:`..execute.resolve`)."""
    base_dir = Path(base_dir)
    for k, module in enumerate(scenario.controller_modules):
        try:
            plugins.import_module(module, base_dir)
        except ImportError as exc:
            raise ScenarioError(source, f"controller_modules.{k}", f"cannot import: {exc}") from None
    dt = scenario.physics.timestep
    vehicles = {vid: _vehicle_plan(vid, v, dt, source) for vid, v in scenario.vehicles.items()}
    sample_every = whole_steps(scenario.recording.rate, dt)
    if sample_every is None:
        raise ScenarioError(source, "recording.rate", f"{scenario.recording.rate:g} Hz is not a whole "
                            f"number of {dt * 1e3:g} ms physics steps")
    obstacles = []
    for k, o in enumerate(scenario.obstacles):
        try:
            obstacles.append(make_obstacle(o, base_dir))
        except (OSError, ValueError) as exc:
            raise ScenarioError(source, f"obstacles.{k}", str(exc)) from None
    tasks = [Task("sonar", vid, p.sonar_every) for vid, p in vehicles.items() if p.sonar_every]
    tasks += [Task(kind, vid, every) for vid, p in vehicles.items() for kind, every in p.looks_every.items()]
    tasks += [Task("control", vid, p.control_every) for vid, p in vehicles.items()]
    tasks.append(Task("sample", None, sample_every))
    leader_path = make_path(scenario.reference) if scenario.reference else None
    paths = {vid: _vehicle_path(vid, v, leader_path, source, scenario.reference)
             for vid, v in scenario.vehicles.items() if v.reference}
    formation = Formation(scenario.formation) if scenario.formation else None
    if formation and formation.leader and leader_path is not None and formation.leader not in paths:
        paths[formation.leader] = leader_path
    slots = {vid: FormationSlot(formation, vid, leader_path) for vid in formation.offsets} \
        if formation else {}
    chart = Chart(scenario.environment.seabed_depth, obstacles)
    if scenario.mission is not None:
        _check_mission(scenario, chart, source)
    _check_faults(scenario, vehicles, source)
    return Plan(scenario, source, base_dir, vehicles, Schedule(tasks), sample_every, obstacles,
                leader_path, paths, formation, slots, chart=chart)


def _check_faults(scenario, vehicles: dict, source: str) -> None:
    """The actuators the faults name, against each vehicle's model: a thruster fault needs a
    propeller, thruster or rotor, a fin fault a fin and an angle within its range; a quadrotor's
    rotor can only be lost (its thrust coefficient is the vehicle's)."""
    for k, f in enumerate(scenario.faults):
        if f.type not in ("thruster", "fin_stuck", "fin_rate_limit"):
            continue
        where = f"faults.{k}.actuator"
        v = scenario.vehicles[f.vehicle]
        root = models.variant(v.model, dict(v.overrides)).root
        nums, texts = models.numerics(root), models.texts(root)
        names = [a.name for a in root.find_all("actuator")]
        fins = [texts[t] for t in texts if t.startswith("fin.")]
        adapter = vehicles[f.vehicle].adapter
        if f.type == "thruster":
            thrusters = [a for a in names if f"{a}.kT_pos" in nums or adapter == "quadrotor"]
            if f.actuator not in thrusters:
                raise ScenarioError(source, where, f"{f.vehicle} ({v.model}) has no thruster "
                                    f"{f.actuator!r}; its thrusters: {', '.join(thrusters) or 'none'}")
            if adapter == "quadrotor" and f.fraction != 0.0:
                raise ScenarioError(source, f"faults.{k}.fraction", "a quadrotor's rotor can be "
                                    "lost (fraction 0), not degraded: its thrust coefficient is "
                                    "the vehicle's, shared by its rotors")
            continue
        if f.actuator not in fins:
            raise ScenarioError(source, where, f"{f.vehicle} ({v.model}) has no fin "
                                f"{f.actuator!r}; its fins: {', '.join(fins) or 'none'}")
        if f.type == "fin_stuck" and f.angle is not None:
            act = root.find("actuator", f.actuator)
            lo, hi = (float(x) for x in act.ctrlrange)
            if not lo <= f.angle <= hi:
                raise ScenarioError(source, f"faults.{k}.angle", f"{f.angle:g} rad is outside the "
                                    f"fin's range [{lo:g}, {hi:g}]")


def _check_mission(scenario, chart, source: str) -> None:
    """Seabed targets need a seabed; the targets must lie in the area."""
    m = scenario.mission
    (x0, y0), (x1, y1) = m.area
    r = m.random_targets
    if chart.depth is None and (any(t.kind == "seabed" for t in m.targets) or (r and r.seabed)):
        raise ScenarioError(source, "mission.targets", "seabed targets need a seabed: give "
                            "environment.seabed_depth (or a seamount)")
    for k, t in enumerate(m.targets):
        if not (x0 <= t.pos[0] <= x1 and y0 <= t.pos[1] <= y1):
            raise ScenarioError(source, f"mission.targets.{k}.pos", f"{list(t.pos)} lies outside the "
                                f"mission area {[list(c) for c in m.area]}")


def _vehicle_path(vid: str, v, leader_path, source: str, leader_cfg=None):
    """A vehicle's own path; a 'parallel' one must keep its offset inside every turn; the
    leader's path object itself if the vehicle's reference is the scenario's (``leader_cfg``)."""
    where = f"vehicles.{vid}.reference"
    if leader_path is not None and v.reference == leader_cfg:
        return leader_path  # the leader's own path (a YAML alias of it): one path, one evaluation
    try:
        path = make_path(v.reference, leader_path)
    except ValueError as exc:
        raise ScenarioError(source, where, str(exc)) from None
    if v.reference.type == "parallel" and abs(v.reference.lateral) >= path.line.min_radius:
        raise ScenarioError(source, f"{where}.lateral", f"{abs(v.reference.lateral):g} m reaches past the "
                            f"centre of the path's tightest turn ({path.line.min_radius:.1f} m radius): "
                            "give less, or a larger turn_radius")
    return path


def sea_state(env, seed: int) -> WaveField | None:
    """The scenario's waves for one seed (its own generator stream), or None in calm water."""
    w = env.waves
    if w is None:
        return None
    return WaveField.from_spectrum(
        w.spectrum, w.significant_height, w.peak_period, np.deg2rad(w.heading_deg), w.spreading,
        w.components, w.gamma, w.depth if w.depth is not None else env.seabed_depth, seed,
        env.gravity)


def _environment(env, seed: int) -> Environment:
    return Environment(
        water_density=env.water_density, air_density=env.air_density, gravity=env.gravity,
        current=Current(velocity=env.current.velocity, depths=env.current.depths,
                        velocities=env.current.velocities),
        wind=Wind(velocity=env.wind.velocity, gust_amplitude=env.wind.gust_amplitude,
                  gust_period=env.wind.gust_period),
        waves=sea_state(env, seed))


def effects_of(sc, vid: str) -> Effects:
    """What vehicle ``vid`` feels: the defaults, the scenario's switches, then its own."""
    return Effects().updated(sc.effects.changes()).updated(sc.vehicles[vid].effects.changes())


def _world(p: Plan, seed: int, scenery=()) -> World:
    from swarm_sim.vehicles.base import VehicleSpec

    sc = p.scenario
    specs = [VehicleSpec(vid, v.model, pos=v.initial.pos, rpy=tuple(np.deg2rad(v.initial.rpy_deg)),
                         vel_body=v.initial.vel_body, omega_body=v.initial.omega_body,
                         overrides=dict(v.overrides), keyframe=v.keyframe,
                         effects=effects_of(sc, vid))
             for vid, v in sc.vehicles.items()]
    disturbances = Disturbances(sc.disturbances, p.ids, seed)
    seabed = Seabed(sc.environment.seabed_depth) if sc.environment.seabed_depth else None
    try:
        return World(specs, _environment(sc.environment, seed),
                     PhysicsOptions(sc.physics.timestep, sc.physics.integrator,
                                    sc.physics.wave_update_error), seabed=seabed,
                     scenery=list(p.obstacles) + list(scenery), disturbances=disturbances)
    except (KeyError, ValueError) as exc:  # model-level checks: the message names the key path
        raise _keyed_error(p.source, exc) from None


def instantiate(p: Plan, seed: int, world: World | None = None, batch: bool = True,
                per_vehicle=()):
    """(world, agents, comms, mission, groups) of one episode. One generator from the seed,
    split in a fixed order (sensors, comms, sonars), so the same seed gives bit-identical runs.
    world: this plan's compiled world, rewound instead of compiled again. batch: laws with a
    batched form run as :class:`ControlGroup` s, except for the vehicles in ``per_vehicle``
    (each then runs its own controller, as every vehicle does with batch False)."""
    sc = p.scenario
    targets = _targets(p, seed)
    if world is None:
        world = _world(p, seed, [TargetScenery(targets)] if targets else [])
    else:
        if targets:
            TargetScenery(targets).place(world.model)
        world.rewind(Disturbances(sc.disturbances, p.ids, seed), sea_state(sc.environment, seed))
    rng = np.random.default_rng(seed)
    sensor_rngs = rng.spawn(len(p.ids))
    comms_rng = rng.spawn(1)[0]
    sonar_rngs = rng.spawn(len(p.ids))
    proximity_rngs = rng.spawn(len(p.ids))  # spawned after the others: their streams stay as they were
    look_rngs = rng.spawn(len(p.ids))
    hubs: dict[str, dict] = {}
    for vid, v in sc.vehicles.items():
        if v.reference_via:
            hubs.setdefault(v.reference_via, {})[vid] = p.paths[vid]
    agents = {}
    radii = [v.radius for v in sc.vehicles.values()]  # m, world order (the scenario's)
    for (vid, v), sensor_rng, sonar_rng, prox_rng, look_rng in zip(
            sc.vehicles.items(), sensor_rngs, sonar_rngs, proximity_rngs, look_rngs):
        vp = p.vehicles[vid]
        dt = vp.control_every * world.timestep
        grouped = batch and vid not in per_vehicle and group_key(vp) is not None
        controller = vp.controller(vid, vp.params, dt) if vp.controller and not grouped else None
        sonar = Sonar(v.sonar, world, vid, sonar_rng) if v.sonar else None
        grid = OccupancyGrid.from_config(v.occupancy) if v.occupancy else None
        proximity = (ProximitySensor(p.obstacles, v.proximity.range, v.proximity.noise, prox_rng,
                                     OtherVehicles(world, radii, world.vehicles[vid].index))
                     if v.proximity else None)
        agents[vid] = Agent(vid, world.vehicles[vid], NavigationSensor(v.sensors, sensor_rng),
                            controller, target_source(p, vid), sonar, grid,
                            v.occupancy.query_radius if v.occupancy else None, hubs.get(vid),
                            proximity, _detectors(p, vid, world, look_rng, targets),
                            ContactBook(vid) if sc.mission else None)
    leader = sc.formation.leader if sc.formation else None
    comms = CommGraph(sc.communication, p.ids, leader, comms_rng, policies(sc))
    mission = None
    if sc.mission is not None:
        sensors = [(vid, kind, sensor.domain) for vid, a in agents.items()
                   for kind, (sensor, _) in a.detectors.items()]
        mission = Mission(sc.mission, targets, sensors)
    groups = _groups(p, agents, world) if batch else []
    return world, agents, comms, mission, groups


def _groups(p: Plan, agents: dict, world) -> list[ControlGroup]:
    """The control groups of the agents left without a controller of their own that have a
    batched law: one per (law, period, command keywords), members in vehicle order."""
    members: dict[tuple, list] = {}
    for vid, agent in agents.items():
        key = group_key(p.vehicles[vid])
        if key is not None and agent.controller is None:
            members.setdefault(key, []).append(agent)
    groups = []
    for (cls, every, _), group_agents in members.items():
        law = cls.batched([a.id for a in group_agents],
                          [p.vehicles[a.id].params for a in group_agents], every * world.timestep)
        group = ControlGroup(group_agents, law, [world.vehicles[a.id].index for a in group_agents])
        for row, agent in enumerate(group_agents):
            agent.group, agent.row = group, row
        groups.append(group)
    return groups


def _targets(p: Plan, seed: int) -> list:
    """The mission's targets for this seed (none without a mission)."""
    if p.scenario.mission is None:
        return []
    try:
        return place_targets(p.scenario.mission, p.chart, seed)
    except ValueError as exc:
        raise ScenarioError(p.source, "mission.random_targets", str(exc)) from None


def _detectors(p: Plan, vid: str, world, rng, targets) -> dict:
    """The vehicle's mission sensors with their clusterers: kind -> (sensor, Clusterer)."""
    v, out = p.scenario.vehicles[vid], {}
    if v.camera is not None:
        c = v.camera
        out["camera"] = (Camera(c, vid, targets, rng),
                         Clusterer(c.confirm_radius, c.confirm_detections, c.confirm_detections,
                                   c.confirm_window))
    if v.survey_sonar is not None:
        c = v.survey_sonar
        out["survey_sonar"] = (SurveySonar(c, world, vid, rng, p.chart, targets),
                               Clusterer(c.cluster_radius, c.min_returns, c.min_pings, c.confirm_window))
    return out


def course_extent(p: Plan, world) -> tuple[np.ndarray, float]:
    """The centre of a run's whole course and its size (m): the vehicles' start, their paths
    over the run (the leader's carries the formation), the obstacles; at least 20 m. For cameras
    that frame the run (the recording's eye, the video's top and free views)."""
    pos = np.array([s.position for s in world.states().values()])
    for path in p.paths.values():
        pos = np.vstack([pos, [path(t).position for t in np.linspace(0.0, p.duration, 50)]])
    lo, hi = pos.min(0), pos.max(0)
    for o in p.obstacles:
        b = o.mesh().bounds
        lo, hi = np.minimum(lo, b[0]), np.maximum(hi, b[1])
    return 0.5 * (lo + hi), max(float(np.linalg.norm(hi[:2] - lo[:2])), 20.0)


def target_source(p: Plan, vid: str):
    """The vehicle's target source: relayed, its own path, its formation slot, or None."""
    v = p.scenario.vehicles[vid]
    if v.reference_via:
        return RelayedPath(vid, v.reference_via)
    if vid in p.paths:
        return OwnPath(p.paths[vid])
    if p.formation is not None and vid in p.formation.offsets:
        return FormationSlot(p.formation, vid, p.leader_path)
    return None
