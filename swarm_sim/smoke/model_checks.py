"""A model folder's smoke check: its layout, its scene in plain MuJoCo, and the vehicle alone in
a swarm-sim world stepped 5 s under random in-range commands (MuJoCo Menagerie's test of its
models, with swarm-sim's physics added), with no MuJoCo or numerical warning and a finite state.
"""

from __future__ import annotations

import contextlib
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

SECONDS = 5.0  # simulated time under random commands (s)
COMMAND_PERIOD = 0.1  # a new random setpoint every ... (s)
HOVER_BAND = (0.8, 1.1)  # a quadrotor's random rotor speeds, as fractions of its hover speed
# bounds no vehicle of this field reaches under its own actuators (the shipped models peak at
# 15 m/s, a quadrotor falling and tumbling, and 7 rad/s): beyond them the physics is feeding
# energy in (a damping of the wrong sign settles at absurd speeds without ever diverging)
MAX_SPEED = 50.0  # m/s
MAX_RATE = 50.0  # rad/s, any body axis
LAYOUT = ("{name}.xml", "scene.xml", "README.md")
# warnings about APIs, not about the numbers: they fail nothing
_API_WARNINGS = (DeprecationWarning, PendingDeprecationWarning, ImportWarning)


def numerical_warnings(caught) -> list[str]:
    """The recorded warnings that are about numbers, not APIs, as ``category: message (file:line)``."""
    return [f"{w.category.__name__}: {w.message} ({Path(w.filename).name}:{w.lineno})"
            for w in caught if not issubclass(w.category, _API_WARNINGS)]


@dataclass
class RandomCommandReport:
    """What :func:`random_commands` saw: ``seconds`` simulated, the largest speed and body rate,
    MuJoCo's warnings that fired (name -> count), the Python warnings raised while stepping
    (category: message), the divergence if the physics blew up, and the vehicle's final position
    (m) and speed (m/s)."""

    vehicle: str
    seconds: float
    max_speed: float = 0.0  # m/s, over the samples every command period
    max_rate: float = 0.0  # rad/s, the largest body rate component over them
    mujoco_warnings: dict[str, int] = field(default_factory=dict)
    python_warnings: list[str] = field(default_factory=list)
    diverged: str | None = None
    position: np.ndarray | None = None
    speed: float = float("nan")

    @property
    def problems(self) -> list[str]:
        """Everything that fails the check, one sentence each (empty if it passed)."""
        out = []
        if self.diverged:
            out.append(self.diverged)
        out += [f"MuJoCo warning {name} ({n} times)" for name, n in self.mujoco_warnings.items()]
        out += self.python_warnings
        if self.max_speed > MAX_SPEED:
            out.append(f"its speed reached {self.max_speed:.3g} m/s (bound {MAX_SPEED:g}: the physics "
                       "feeds energy in, e.g. a damping coefficient of the wrong sign)")
        if self.max_rate > MAX_RATE:
            out.append(f"its body rate reached {self.max_rate:.3g} rad/s (bound {MAX_RATE:g})")
        if not self.diverged and (self.position is None or not np.isfinite(self.position).all()
                                  or not np.isfinite(self.speed)):
            out.append(f"non-finite state after {self.seconds:g} s")
        return out

    @property
    def passed(self) -> bool:
        return not self.problems


def random_commands(world, vehicle_id: str, seconds: float = SECONDS, seed: int = 0,
                    period: float = COMMAND_PERIOD) -> RandomCommandReport:
    """Step ``world`` for ``seconds`` (s) with vehicle ``vehicle_id``'s actuators set to uniform
    random values in their control ranges every ``period`` s (a quadrotor's rotor speeds within
    :data:`HOVER_BAND` of its hover speed: it tumbles and falls, and ditches if the fall is long
    enough); report what went wrong (:attr:`RandomCommandReport.problems`)."""
    import mujoco

    from swarm_sim.world import SimulationDiverged

    v = world.vehicles[vehicle_id]
    lo, hi = v.ctrl_range[:, 0].copy(), v.ctrl_range[:, 1].copy()
    if hasattr(v, "hover_speed"):
        hover = v.hover_speed(world.environment.gravity)
        lo[:], hi[:] = HOVER_BAND[0] * hover, HOVER_BAND[1] * hover
    rng = np.random.default_rng(seed)
    chunk = max(1, int(round(period / world.timestep)))
    steps = int(round(seconds / world.timestep))
    report = RandomCommandReport(vehicle_id, 0.0)
    before = np.array([w.number for w in world.data.warning])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        done = 0
        try:
            while done < steps:
                world.data.ctrl[v.actuator_ids_arr] = rng.uniform(lo, hi)
                k = min(chunk, steps - done)
                world.step(k)
                done += k
                s = world.state(vehicle_id)
                report.max_speed = max(report.max_speed, s.speed)
                report.max_rate = max(report.max_rate, float(np.abs(s.omega_body).max()))
        except SimulationDiverged as exc:
            report.diverged = str(exc)
    report.seconds = done * world.timestep
    fired = np.array([w.number for w in world.data.warning]) - before
    report.mujoco_warnings = {mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(fired) if n > 0}
    report.python_warnings = numerical_warnings(caught)
    s = world.state(vehicle_id)
    report.position, report.speed = s.position, s.speed
    return report


def start_spec(name: str, vehicle_id: str = "v"):
    """A :class:`VehicleSpec` of model ``name`` where its kind lives: a quadrotor 20 m up from
    its ``hover`` keyframe if it has one, a surface craft at its equilibrium height, anything
    else 30 m deep."""
    from swarm_sim import VehicleSpec, models
    from swarm_sim.vehicles import ADAPTERS

    root = models.load_model(name)
    adapter = ADAPTERS.get(models.texts(root).get("adapter", ""))
    keys = {k.name for k in root.find_all("key")}
    if adapter is not None and adapter.family == "quadrotor":
        return VehicleSpec(vehicle_id, name, pos=(0.0, 0.0, 20.0),
                           keyframe="hover" if "hover" in keys else None)
    if adapter is not None and adapter.floats:
        return VehicleSpec(vehicle_id, name, pos=(0.0, 0.0, None))
    return VehicleSpec(vehicle_id, name, pos=(0.0, 0.0, -30.0))


@contextlib.contextmanager
def models_on_path(*roots: Path):
    """While active, ``SWARM_SIM_MODELS`` lists ``roots`` first (then what it held)."""
    old = os.environ.get("SWARM_SIM_MODELS")
    os.environ["SWARM_SIM_MODELS"] = os.pathsep.join([str(r) for r in roots] + ([old] if old else []))
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("SWARM_SIM_MODELS", None)
        else:
            os.environ["SWARM_SIM_MODELS"] = old


def check_model_folder(folder: Path, seconds: float = SECONDS) -> tuple[bool, str]:
    """(passed, what was seen) for one model folder."""
    import mujoco

    from swarm_sim import World, models

    folder = Path(folder).resolve()
    name = folder.name
    layout = [f.format(name=name) for f in LAYOUT]
    missing = [f for f in layout if not (folder / f).is_file()]
    if missing:
        return False, f"{folder}: missing {', '.join(missing)} (a model folder holds {', '.join(layout)})"
    try:
        m = mujoco.MjModel.from_xml_path(str(folder / "scene.xml"))
        d = mujoco.MjData(m)
        mujoco.mj_step(m, d)
    except Exception as exc:
        return False, f"{folder / 'scene.xml'}: does not compile in MuJoCo: {exc}"
    with models_on_path(folder.parent):
        found = models.model_dirs().get(name)
        if found is None or found.resolve() != folder:
            return False, (f"{folder}: the model name {name!r} is taken by {found}; swarm-sim would "
                           "use that one (rename the folder and its .xml)")
        try:
            world = World([start_spec(name)])
        except Exception as exc:
            return False, f"{folder / layout[0]}: swarm-sim cannot build it: {type(exc).__name__}: {exc}"
        try:
            report = random_commands(world, "v", seconds)
        finally:
            world.close()
    if not report.passed:
        return False, f"{name}: under random commands: {'; '.join(report.problems)}"
    return True, (f"compiles; {report.seconds:g} s under random commands, no warnings, finite state "
                  f"(at most {report.max_speed:.2g} m/s, {report.max_rate:.2g} rad/s)")
