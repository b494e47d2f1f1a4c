"""swarm-sim: a MuJoCo sandbox for heterogeneous robot swarms (air, surface, underwater)."""

from swarm_sim.physics.environment import Current, Environment, Wind
from swarm_sim.vehicles.base import VehicleSpec, VehicleState
from swarm_sim.world import PhysicsOptions, Seabed, SimulationDiverged, World

__all__ = ["Current", "Environment", "PhysicsOptions", "Seabed", "SimulationDiverged",
           "VehicleSpec", "VehicleState", "Wind", "World"]
__version__ = "0.1.0"
