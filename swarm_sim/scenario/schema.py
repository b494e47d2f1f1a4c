"""The scenario schema: typed, with defaults; unknown keys are errors.

Units: SI; angles in radians except keys ending in ``_deg``. World frame ENU (z up, water at 0).
Vehicles are a mapping ``id -> vehicle``; that id is the MJCF prefix, the rerun path and the
summary key.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from swarm_sim.expressions import Expression, ExpressionError
from swarm_sim.scenario.common import Rect, Strict, Vec3
from swarm_sim.scenario.comms_schema import (  # noqa: F401 (LinkConfig, NetworkConfig: its names too)
    BroadcastConfig,
    CommunicationConfig,
    LinkConfig,
    NetworkConfig,
)
from swarm_sim.scenario.fault_schema import Fault
from swarm_sim.scenario.fault_schema import check_references as check_fault_references

Scalar = float | str  # a number or a safe expression of t


def _check_expression(value):
    if isinstance(value, str):
        try:
            Expression(value)
        except ExpressionError as exc:
            raise ValueError(str(exc)) from None
    return value


class PhysicsConfig(Strict):
    timestep: float = Field(0.002, gt=0, le=0.05, description="s")
    integrator: Literal["euler", "implicitfast", "implicit", "rk4"] = "implicitfast"
    wave_update_error: float = Field(
        0.01, ge=0, le=0.05, description="relative error of the waves on a surface hull "
        "interpolated between updates (0: evaluated at every step)")


class CurrentConfig(Strict):
    velocity: Vec3 = (0.0, 0.0, 0.0)
    depths: list[float] | None = None  # m, positive down, increasing
    velocities: list[Vec3] | None = None

    @model_validator(mode="after")
    def _table(self):
        if (self.depths is None) != (self.velocities is None):
            raise ValueError("give both 'depths' and 'velocities', or neither")
        if self.depths is not None:
            if len(self.depths) != len(self.velocities) or len(self.depths) < 2:
                raise ValueError("'depths' and 'velocities' need the same length, at least 2")
            if any(b <= a for a, b in zip(self.depths, self.depths[1:])):
                raise ValueError("'depths' must increase")
        return self


class WindConfig(Strict):
    velocity: Vec3 = (0.0, 0.0, 0.0)
    gust_amplitude: Vec3 = (0.0, 0.0, 0.0)  # m/s, sinusoidal gust on top of the mean
    gust_period: float = Field(10.0, gt=0)  # s


class WavesConfig(Strict):
    """A sea state (swarm_sim.physics.waves): linear waves from a spectrum, seeded phases."""

    spectrum: Literal["jonswap", "pierson_moskowitz", "regular"] = "jonswap"
    significant_height: float = Field(..., gt=0, le=20)  # m (regular: the wave height H)
    peak_period: float = Field(..., gt=0, le=30)  # s (regular: the period)
    heading_deg: float = 0.0  # direction the waves travel to, counter-clockwise from east (+x)
    spreading: float | None = Field(None, gt=0)  # s of cos^2s((th - th0) / 2); None: long-crested
    components: int = Field(24, ge=1, le=200)
    gamma: float = Field(3.3, ge=1, le=10)  # JONSWAP peak enhancement
    depth: float | None = Field(None, gt=0)  # m for the dispersion; None: seabed_depth, or deep

    @model_validator(mode="after")
    def _regular(self):
        if self.spectrum == "regular" and (self.spreading is not None or self.components != 24):
            raise ValueError("a regular wave is one component: no 'spreading' or 'components'")
        return self


class EffectsConfig(Strict):
    """The switchable effects (swarm_sim.effects); at the top level unset flags take the
    defaults, in a vehicle's block they take the scenario's."""

    waves: bool | None = None
    hull_wind: bool | None = None
    propeller_inflow: bool | None = None
    fin_stall: bool | None = None
    downwash: bool | None = None
    ground_effect: bool | None = None

    def changes(self) -> dict[str, bool]:
        return {k: v for k, v in self.model_dump().items() if v is not None}


class EnvironmentConfig(Strict):
    water_density: float = Field(1025.0, gt=0)
    air_density: float = Field(1.225, gt=0)
    gravity: float = Field(9.81, gt=0)
    current: CurrentConfig = CurrentConfig()
    wind: WindConfig = WindConfig()
    waves: WavesConfig | None = None  # a sea state; None: calm water
    seabed_depth: float | None = Field(None, gt=0)  # m; a flat seabed plane


class InitialState(Strict):
    pos: tuple[float, float, float | None] = (0.0, 0.0, 0.0)  # z: null floats a surface vessel
    rpy_deg: Vec3 = (0.0, 0.0, 0.0)
    vel_body: Vec3 = (0.0, 0.0, 0.0)
    omega_body: Vec3 = (0.0, 0.0, 0.0)


class ControllerConfig(Strict):
    type: str
    rate: float = Field(50.0, gt=0, description="Hz")
    params: dict[str, Any] = {}


class SensorConfig(Strict):
    """True state plus Gaussian noise (standard deviations) and constant biases."""

    position_noise: float = Field(0.0, ge=0)  # m
    velocity_noise: float = Field(0.0, ge=0)  # m/s
    attitude_noise_deg: float = Field(0.0, ge=0)
    rate_noise: float = Field(0.0, ge=0)  # rad/s
    position_bias: Vec3 = (0.0, 0.0, 0.0)
    heading_bias_deg: float = 0.0
    delay: float = Field(0.0, ge=0)  # s: the controller sees the measurement taken this long ago


class LineReference(Strict):
    type: Literal["line"]
    start: Vec3
    heading_deg: float = 0.0  # ENU: 0 = east, 90 = north
    speed: float = Field(..., ge=0)
    climb_rate: float = 0.0  # m/s


class CircleReference(Strict):
    type: Literal["circle"]
    center: Vec3
    radius: float = Field(..., gt=0)
    speed: float = Field(..., ge=0)
    phase_deg: float = 0.0  # start angle about the centre
    clockwise: bool = False


class WaypointsReference(Strict):
    type: Literal["waypoints"]
    points: list[Vec3] = Field(..., min_length=2)
    speed: float = Field(..., gt=0)
    loop: bool = False


class PointReference(Strict):
    """Station keeping: a fixed position (and optionally a heading to hold there)."""

    type: Literal["point"]
    position: Vec3
    heading_deg: float | None = None


class ExpressionReference(Strict):
    type: Literal["expression"]
    x: Scalar
    y: Scalar
    z: Scalar = 0.0

    _x = field_validator("x", "y", "z")(_check_expression)


class Segment(Strict):
    """One leg of a kinematic reference, lasting until ``until`` s (null: for ever)."""

    until: float | None = None
    speed: float = Field(..., ge=0)  # m/s along the path
    pitch: float = 0.0  # rad, flight-path angle, positive climbs
    yaw_rate: float = 0.0  # rad/s, ENU (positive turns left, counter-clockwise from above)


class SegmentsReference(Strict):
    """A path given by speed, flight-path angle and turn rate, piecewise constant in time, and
    integrated in closed form from ``start`` and ``heading_deg`` (a helix per leg)."""

    type: Literal["segments"]
    start: Vec3
    heading_deg: float = 0.0  # ENU: 0 = east, 90 = north
    segments: list[Segment] = Field(..., min_length=1)
    time_offset: float = 0.0  # s: the path is evaluated at t + time_offset (a later start)

    @model_validator(mode="after")
    def _order(self):
        ends = [s.until for s in self.segments]
        if any(e is None for e in ends[:-1]):
            raise ValueError("only the last segment may leave 'until' out")
        given = [e for e in ends if e is not None]
        if any(b <= a for a, b in zip(given, given[1:])):
            raise ValueError("segment 'until' times must increase")
        return self


class LinearSystemReference(Strict):
    """A virtual leader kappa = [x, y, psi] (m, m, rad, ENU) with d kappa/dt = A kappa from
    ``initial`` (e.g. seed 001's A = [[0, 1, 0], [-1, 0, 0], [1, 0, 0]]: a circle), at height z."""

    type: Literal["linear_system"]
    A: tuple[Vec3, Vec3, Vec3]
    initial: Vec3
    z: float = 0.0  # m


class SurveyReference(Strict):
    """A survey pattern over a rectangular area, flown at constant speed and height with its
    corners rounded (:class:`swarm_sim.references.SurveyPath`): a lawnmower (legs ``spacing`` m
    apart, parallel to ``legs_heading_deg``, from the area's first corner) or an expanding square
    (from the area's centre, legs growing by ``spacing`` every second leg), reached from
    ``launch`` in a straight transit."""

    type: Literal["survey"]
    pattern: Literal["lawnmower", "expanding_square"]
    area: tuple[tuple[float, float], tuple[float, float]]  # [min corner, max corner], m, ENU
    spacing: float = Field(..., gt=0)  # m between legs
    speed: float = Field(..., gt=0)  # m/s along the path
    z: float = 0.0  # m, ENU (negative: a depth)
    legs_heading_deg: Literal[0, 90] = 0  # lawnmower legs along x (0) or y (90)
    turn_radius: float | None = Field(None, gt=0)  # m; default spacing / 2 (a lawnmower U-turn)
    launch: tuple[float, float] | None = None  # m: where the path starts (default: the pattern's start)
    hold: float = Field(0.0, ge=0)  # s at the start before moving (a dive, a take-off)

    @model_validator(mode="after")
    def _area(self):
        (x0, y0), (x1, y1) = self.area
        if not (x1 > x0 and y1 > y0):
            raise ValueError("area: give [[x_min, y_min], [x_max, y_max]] with max > min")
        if self.spacing > min(x1 - x0, y1 - y0):
            raise ValueError(f"spacing {self.spacing:g} m exceeds the area's narrower side")
        return self


class ParallelReference(Strict):
    """The top-level reference shifted ``lateral`` m to its left (negative: right) and set at
    height ``z``, as a rigid formation: on a turn the inner side slows (v (1 - kappa lateral))."""

    type: Literal["parallel"]
    lateral: float = 0.0  # m, to the left of the path
    z: float = 0.0  # m, ENU


Reference = Annotated[LineReference | CircleReference | WaypointsReference | PointReference
                      | ExpressionReference | SegmentsReference | LinearSystemReference
                      | SurveyReference | ParallelReference,
                      Field(discriminator="type")]


class SonarConfig(Strict):
    """A forward-looking multibeam sonar (:mod:`swarm_sim.sensors.sonar`)."""

    site: str = "sonar"  # the model's mount site
    range: float = Field(150.0, gt=0)  # m
    rate: float = Field(1.0, gt=0)  # Hz, pings
    horizontal_fov_deg: float = Field(120.0, gt=0, le=360)
    vertical_fov_deg: float = Field(20.0, ge=0, le=180)
    beams_horizontal: int = Field(31, ge=1, le=1024)
    beams_vertical: int = Field(5, ge=1, le=256)
    tilt_deg: float = 0.0  # fan centre elevation, positive looks up
    range_noise: float = Field(0.0, ge=0)  # m, standard deviation
    dropout: float = Field(0.0, ge=0, lt=1)  # probability a beam returns nothing


class OccupancyConfig(Strict):
    """A vehicle's log-odds occupancy grid built from its sonar (:mod:`swarm_sim.occupancy`)."""

    bounds: tuple[Vec3, Vec3]  # [min corner, max corner], m, world ENU
    resolution: float = Field(5.0, gt=0)  # m, cell edge
    hit: float = Field(0.85, gt=0)  # log-odds added at a return
    miss: float = Field(-0.4, lt=0)  # log-odds added along a beam before its return
    clamp: tuple[float, float] = (-2.0, 3.5)
    threshold: float = 0.5  # log-odds above which a cell is occupied
    query_radius: float = Field(200.0, gt=0)  # m: occupied cells this near reach the controller


class ProximityConfig(Strict):
    """The nearest surface point of every obstacle within ``range`` (:mod:`swarm_sim.sensors.proximity`)."""

    range: float = Field(..., gt=0)  # m
    noise: float = Field(0.0, ge=0)  # m, standard deviation on each point


class CameraConfig(Strict):
    """A downward camera (:mod:`swarm_sim.mission.camera`): its footprint on the water, a
    detection probability per frame falling with slant range, false alarms, and the rule that
    turns detections into a contact."""

    fov_deg: tuple[float, float] = (90.0, 70.0)  # across and along the body's x axis, degrees
    rate: float = Field(1.0, gt=0)  # Hz, frames
    p_max: float = Field(0.9, gt=0, le=1)  # detection probability per frame at short range
    range_50: float = Field(60.0, gt=0)  # m, slant range at which it falls to p_max / 2
    exponent: float = Field(4.0, gt=0)  # steepness of the fall: p = p_max / (1 + (s / range_50)^k)
    false_alarms: float = Field(0.05, ge=0)  # expected false detections per frame (Poisson)
    position_noise: float = Field(1.0, ge=0)  # m, standard deviation of a detection's position
    confirm_detections: int = Field(2, ge=1)  # detections from different frames ...
    confirm_radius: float = Field(5.0, gt=0)  # ... within this many m make a contact
    confirm_window: float = Field(30.0, gt=0)  # s: detections older than this are forgotten

    @field_validator("fov_deg")
    @classmethod
    def _fov(cls, v):
        if not all(0 < a < 170 for a in v):
            raise ValueError("fields of view are between 0 and 170 degrees")
        return v


class SurveySonarConfig(Strict):
    """A downward multibeam echosounder (:mod:`swarm_sim.mission.seabed_sonar`): one fan of beams
    across the track; returns standing out of the charted seabed make contacts."""

    site: str = "sonar"  # the model's mount site
    swath_deg: float = Field(120.0, gt=0, lt=180)  # across-track fan, centred on straight down
    beams: int = Field(101, ge=2, le=1024)
    rate: float = Field(2.0, gt=0)  # Hz, pings
    range: float = Field(80.0, gt=0)  # m
    range_noise: float = Field(0.05, ge=0)  # m, standard deviation
    dropout: float = Field(0.0, ge=0, lt=1)  # probability a beam returns nothing
    min_height: float = Field(0.4, gt=0)  # m above the chart: a return standing out of the seabed
    cluster_radius: float = Field(2.0, gt=0)  # m
    min_returns: int = Field(4, ge=1)  # standing returns within cluster_radius ...
    min_pings: int = Field(2, ge=1)  # ... from this many pings make a contact
    confirm_window: float = Field(30.0, gt=0)  # s: returns older than this are forgotten


class VehicleConfig(Strict):
    model: str
    initial: InitialState = InitialState()
    keyframe: str | None = None
    overrides: dict[str, float | list[float]] = {}
    controller: ControllerConfig | None = None
    sensors: SensorConfig = SensorConfig()
    reference: Reference | None = None  # this vehicle's own path (the leader uses the top level)
    # the vehicle hears its reference from this vehicle (a hub that computes and relays it over
    # the comms graph) instead of knowing it: it dead-reckons the newest relayed reference state
    reference_via: str | None = None
    radius: float = Field(1.0, gt=0)  # m: size for separation and clearance metrics
    sonar: SonarConfig | None = None
    occupancy: OccupancyConfig | None = None
    proximity: ProximityConfig | None = None  # nearby obstacles' closest points -> obs.obstacles
    camera: CameraConfig | None = None  # a downward camera looking for surface targets (mission)
    survey_sonar: SurveySonarConfig | None = None  # a downward multibeam for seabed targets (mission)
    effects: EffectsConfig = EffectsConfig()  # this vehicle's switches (unset: the scenario's)
    broadcast: BroadcastConfig | None = None  # when it broadcasts (unset: communication.broadcast)

    @model_validator(mode="after")
    def _needs(self):
        if self.proximity is not None and self.occupancy is not None:
            raise ValueError("'proximity' and 'occupancy' both fill obs.obstacles: give one")
        if self.occupancy is not None and self.sonar is None:
            raise ValueError("'occupancy' is built from a sonar: give 'sonar' too")
        if self.reference_via is not None and self.reference is None:
            raise ValueError("'reference_via' relays this vehicle's 'reference': give one")
        return self


class FormationConfig(Strict):
    # the leading vehicle; null: a virtual leader, the top-level reference (source 'reference')
    leader: str | None = None
    # offsets [x, y, z]: in the leader's heading frame, in the world frame, or along the leader's
    # reference path (x: arc length along it, negative = behind; y: to its left; needs
    # source 'reference'), the natural frame of a column
    frame: Literal["leader_heading", "world", "path"] = "leader_heading"
    # where a follower's slot comes from: the leader's state as heard over the comms graph, or
    # the leader's reference path (a 'virtual leader')
    source: Literal["state", "reference"] = "state"
    offsets: dict[str, tuple[Scalar, Scalar, Scalar]]  # m, in the formation frame
    tolerance: float = Field(1.0, gt=0)  # m: a follower has converged once it stays this close
    evaluate_after: float = Field(0.0, ge=0)  # s: the summary's RMS and max errors start here

    @field_validator("offsets")
    @classmethod
    def _offsets(cls, v):
        for vid, off in v.items():
            for c in off:
                try:
                    _check_expression(c)
                except ValueError as exc:
                    raise ValueError(f"offset of {vid!r}: {exc}") from None
        return v


class _ObstacleBase(Strict):
    name: str
    detection_radius: float = Field(0.0, ge=0)  # m from the surface: an encounter is logged
    safety_radius: float = Field(0.0, ge=0)  # m from the surface: a safety event is logged


class SphereObstacle(_ObstacleBase):
    type: Literal["sphere"]
    pos: Vec3
    radius: float = Field(..., gt=0)


class CylinderObstacle(_ObstacleBase):
    type: Literal["cylinder"]
    pos: Vec3  # centre of the base
    radius: float = Field(..., gt=0)
    height: float = Field(..., gt=0)  # vertical


class BoxObstacle(_ObstacleBase):
    type: Literal["box"]
    pos: Vec3  # centre
    size: Vec3  # full edge lengths, m
    yaw_deg: float = 0.0


class MeshObstacle(_ObstacleBase):
    type: Literal["mesh"]
    file: str  # relative to the scenario file
    pos: Vec3 = (0.0, 0.0, 0.0)
    scale: float = Field(1.0, gt=0)


class SeamountObstacle(_ObstacleBase):
    """A bump on a flat seabed: h(r) = height (1 + cos(pi r / radius)) / 2 for r < radius."""

    type: Literal["seamount"]
    center: tuple[float, float]
    height: float = Field(..., gt=0)  # m above the seabed
    radius: float = Field(..., gt=0)  # m, base radius
    base_depth: float = Field(..., gt=0)  # m, seabed depth below the surface
    extent: float | None = Field(None, gt=0)  # half-width of the modelled seabed patch, m
    resolution: int = Field(48, ge=8, le=256)


Obstacle = Annotated[SphereObstacle | CylinderObstacle | BoxObstacle | MeshObstacle | SeamountObstacle,
                     Field(discriminator="type")]


class DisturbanceConfig(Strict):
    """An external wrench: constant, sinusoidal (amplitude x sin(2 pi t / period + phase)) or
    random (piecewise constant, resampled every ``interval`` s from the scenario seed, uniform in
    [-a, a] or normal with standard deviation a)."""

    type: Literal["constant", "sinusoidal", "random"]
    vehicles: list[str] | Literal["all"] = "all"
    frame: Literal["body", "world"] = "body"
    force: Vec3 = (0.0, 0.0, 0.0)  # N (amplitude / scale)
    torque: Vec3 = (0.0, 0.0, 0.0)  # N m (body frame even when frame = world)
    period: float = Field(10.0, gt=0)  # s
    phase_deg: float = 0.0
    interval: float = Field(1.0, gt=0)  # s
    distribution: Literal["uniform", "normal"] = "uniform"
    start: float = Field(0.0, ge=0)
    end: float | None = None


class RecordingConfig(Strict):
    enabled: bool = True
    path: str = "recording.rrd"  # relative to the run folder
    rate: float = Field(20.0, gt=0)  # Hz, samples of poses, signals and metrics
    chunk_seconds: float = Field(10.0, gt=0)  # sim seconds buffered between flushes




def _check_rect(v):
    (x0, y0), (x1, y1) = v
    if not (x1 > x0 and y1 > y0):
        raise ValueError("give [[x_min, y_min], [x_max, y_max]] with max > min")
    return v


class PlacedTarget(Strict):
    """A target at a given place: on the water (``surface``) or resting on the seabed."""

    name: str
    kind: Literal["surface", "seabed"]
    pos: tuple[float, float]  # m, ENU x, y (z: the water, or the charted seabed)
    radius: float = Field(0.6, gt=0)  # m


class RandomTargets(Strict):
    """Targets drawn uniformly from the scenario seed within ``area`` (default: the mission's),
    at least ``min_separation`` m apart."""

    surface: int = Field(0, ge=0)
    seabed: int = Field(0, ge=0)
    area: Rect | None = None
    min_separation: float = Field(30.0, ge=0)
    radius: float = Field(0.6, gt=0)  # m

    _area = field_validator("area")(lambda v: v if v is None else _check_rect(v))


class MissionConfig(Strict):
    """A search (:mod:`swarm_sim.mission`): targets, the area whose coverage is measured, the hub
    where contacts are fused (a target is found when a contact of it reaches the hub)."""

    area: Rect
    cell: float = Field(10.0, gt=0)  # m, coverage grid cell edge
    hub: str
    association_radius: float = Field(10.0, gt=0)  # m: a contact this near a target is of it
    targets: list[PlacedTarget] = []
    random_targets: RandomTargets | None = None

    _area = field_validator("area")(_check_rect)

    @model_validator(mode="after")
    def _some(self):
        names = [t.name for t in self.targets]
        if len(set(names)) != len(names):
            raise ValueError("targets: names must be unique")
        r = self.random_targets
        if not self.targets and (r is None or r.surface + r.seabed == 0):
            raise ValueError("a mission needs targets: give 'targets' or 'random_targets'")
        return self


class CheckConfig(Strict):
    """A pass criterion: ``statistic`` of ``metric`` over ``vehicles`` between ``after`` and
    ``before`` s (default: to the end), compared with ``below`` and/or ``above``."""

    name: str | None = None
    metric: str  # a registered check metric (swarm_sim.evaluation.checks)
    vehicles: list[str] | Literal["all", "followers", "leader"] = "all"
    obstacle: str | None = None  # obstacle_clearance: one obstacle (default: all)
    # metric 'signal': a recorded controller or sensor signal's name; metric 'mission': one of
    # the mission's series (targets_found, targets_found_fraction, false_contacts, coverage_surface,
    # coverage_seabed)
    signal: str | None = None
    absolute: bool = False  # take |x| before the statistic (errors of either sign)
    after: float = Field(0.0, ge=0)
    before: float | None = Field(None, gt=0)
    statistic: Literal["max", "min", "mean", "rms", "final"] = "max"
    below: float | None = None
    above: float | None = None

    @field_validator("metric")
    @classmethod
    def _metric(cls, v):
        from swarm_sim.evaluation.checks import CHECK_METRICS

        if v not in CHECK_METRICS:
            raise ValueError(f"unknown check metric {v!r}; expected one of {', '.join(CHECK_METRICS)}")
        return v

    @model_validator(mode="after")
    def _bound(self):
        if self.below is None and self.above is None:
            raise ValueError("a check needs 'below' or 'above'")
        if self.before is not None and self.before <= self.after:
            raise ValueError("'before' must be later than 'after'")
        if (self.metric in ("signal", "mission")) != (self.signal is not None):
            raise ValueError("metrics 'signal' and 'mission' need 'signal: <name>', and 'signal' "
                             "needs one of them")
        return self


class Scenario(Strict):
    name: str
    description: str = ""
    seed: int = Field(0, ge=0)  # numpy's generators take non-negative seeds
    duration: float = Field(..., gt=0)  # s
    physics: PhysicsConfig = PhysicsConfig()
    environment: EnvironmentConfig = EnvironmentConfig()
    effects: EffectsConfig = EffectsConfig()  # which effects the vehicles feel (swarm_sim.effects)
    vehicles: dict[str, VehicleConfig] = Field(..., min_length=1)
    formation: FormationConfig | None = None
    reference: Reference | None = None  # the leader's path
    obstacles: list[Obstacle] = []
    communication: CommunicationConfig = CommunicationConfig()
    disturbances: list[DisturbanceConfig] = []
    recording: RecordingConfig = RecordingConfig()
    mission: MissionConfig | None = None  # a search for targets (detections, coverage)
    checks: list[CheckConfig] = []
    faults: list[Fault] = []  # what breaks, when (swarm_sim.scenario.fault_schema)
    # modules that register further controllers: dotted names, or .py files next to the scenario
    controller_modules: list[str] = []

    @field_validator("vehicles")
    @classmethod
    def _ids(cls, v):
        for vid in v:
            if not vid or not vid.replace("_", "").replace("-", "").isalnum():
                raise ValueError(f"vehicles.{vid}: a vehicle id uses letters, digits, '_' or '-'")
        return v

    def _slots_fit(self) -> None:
        """Every sender's smallest message fits its TDMA slot at its network's bit rate."""
        from swarm_sim.comms.medium import slot_misfits

        c = self.communication
        relays: dict[str, int] = {}
        for v in self.vehicles.values():
            if v.reference_via:
                relays[v.reference_via] = relays.get(v.reference_via, 0) + 1
        leader = self.formation.leader if self.formation else None
        where = ["communication"] if not c.networks else [f"communication.networks.{k}"
                                                          for k in range(len(c.networks))]
        for key, n in zip(where, c.all_networks()):
            misfits = slot_misfits(n, list(self.vehicles), leader, relays)
            if misfits:
                raise ValueError(f"{key}.bit_rate: " + "; ".join(misfits))

    @model_validator(mode="after")
    def _cross_references(self):
        ids = set(self.vehicles)

        def known(vid, where):
            if vid not in ids:
                raise ValueError(f"{where}: no vehicle {vid!r} (vehicles: {', '.join(self.vehicles)})")

        if self.formation is not None:
            if self.formation.leader is None and self.formation.source != "reference":
                raise ValueError("formation.leader: a formation without a leading vehicle follows a "
                                 "virtual leader, the top-level 'reference': set source 'reference'")
            if self.formation.leader is not None:
                known(self.formation.leader, "formation.leader")
            for vid in self.formation.offsets:
                known(vid, f"formation.offsets.{vid}")
            if self.formation.leader in self.formation.offsets:
                raise ValueError("formation.offsets: the leader has no slot")
            if self.formation.source == "reference" and self.reference is None:
                raise ValueError("formation.source 'reference' needs a top-level 'reference'")
            if self.formation.frame == "path" and self.formation.source != "reference":
                raise ValueError("formation.frame 'path' needs formation.source 'reference'")
        c = self.communication
        for where, n in ([("communication", c)] if not c.networks else
                         [(f"communication.networks.{k}", n) for k, n in enumerate(c.networks)]):
            members = list(self.vehicles) if getattr(n, "members", "all") == "all" else n.members
            for vid in members:
                known(vid, f"{where}.members")

            def member(vid, key, members=members):
                known(vid, key)
                if vid not in members:
                    raise ValueError(f"{key}: {vid!r} is not a member of this network")

            for vid in [n.hub] if n.hub else []:
                member(vid, f"{where}.hub")
            for vid in n.order or []:
                member(vid, f"{where}.order")
            for k, (a, b) in enumerate(n.edges or []):
                member(a, f"{where}.edges.{k}")
                member(b, f"{where}.edges.{k}")
        for vid, v in self.vehicles.items():
            if v.reference_via is not None:
                known(v.reference_via, f"vehicles.{vid}.reference_via")
                if v.reference_via == vid:
                    raise ValueError(f"vehicles.{vid}.reference_via: a vehicle cannot relay to itself")
        for k, dcfg in enumerate(self.disturbances):
            if dcfg.vehicles != "all":
                for vid in dcfg.vehicles:
                    known(vid, f"disturbances.{k}.vehicles")
        names = [o.name for o in self.obstacles]
        if len(set(names)) != len(names):
            raise ValueError("obstacles: names must be unique")
        if self.mission is not None:
            known(self.mission.hub, "mission.hub")
        for vid, v in self.vehicles.items():
            if (v.camera or v.survey_sonar) and self.mission is None:
                raise ValueError(f"vehicles.{vid}: a camera or survey sonar looks for a mission's "
                                 "targets: give 'mission'")
        for k, chk in enumerate(self.checks):
            if chk.metric == "mission" and self.mission is None:
                raise ValueError(f"checks.{k}: metric 'mission' needs a 'mission'")
            if isinstance(chk.vehicles, list):
                for vid in chk.vehicles:
                    known(vid, f"checks.{k}.vehicles")
            if chk.metric == "formation_error" and self.formation is None:
                raise ValueError(f"checks.{k}: formation_error needs a 'formation'")
            if chk.obstacle is not None and chk.obstacle not in names:
                raise ValueError(f"checks.{k}.obstacle: no obstacle {chk.obstacle!r}")
        self._slots_fit()
        networks = [n.name for n in c.all_networks()]
        check_fault_references(self.faults, self.vehicles, self.obstacles, networks)
        return self
