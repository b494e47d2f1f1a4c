"""swarm-sim: a MuJoCo sandbox for heterogeneous robot swarms (air, surface, underwater).

The names below are imported lazily, so ``import swarm_sim.frames`` (which controllers use)
does not load MuJoCo.
"""

import importlib
import os

# headless by default; set MUJOCO_GL=egl (or glfw with a display) before importing to render
os.environ.setdefault("MUJOCO_GL", "disable")

__version__ = "0.1.0"

_EXPORTS = {
    "Current": "swarm_sim.physics.environment",
    "Environment": "swarm_sim.physics.environment",
    "Wind": "swarm_sim.physics.environment",
    "VehicleSpec": "swarm_sim.vehicles.base",
    "VehicleState": "swarm_sim.vehicles.base",
    "PhysicsOptions": "swarm_sim.world",
    "Seabed": "swarm_sim.world",
    "SimulationDiverged": "swarm_sim.world",
    "World": "swarm_sim.world",
    "frames": "swarm_sim.frames",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        module = importlib.import_module(_EXPORTS[name])
        return module if name == "frames" else getattr(module, name)
    raise AttributeError(f"module 'swarm_sim' has no attribute {name!r}")
