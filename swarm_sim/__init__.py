"""swarm-sim: a MuJoCo sandbox for heterogeneous robot swarms (air, surface, underwater)."""

import os

# headless by default; set MUJOCO_GL=egl (or glfw with a display) before importing to render
os.environ.setdefault("MUJOCO_GL", "disable")

from swarm_sim.physics.environment import Current, Environment, Wind  # noqa: E402
from swarm_sim.vehicles.base import VehicleSpec, VehicleState  # noqa: E402
from swarm_sim.world import PhysicsOptions, Seabed, SimulationDiverged, World  # noqa: E402

__all__ = ["Current", "Environment", "PhysicsOptions", "Seabed", "SimulationDiverged",
           "VehicleSpec", "VehicleState", "Wind", "World"]
__version__ = "0.1.0"
