"""Vehicle adapters (one per vehicle type) and their vectorised force groups."""

from swarm_sim.vehicles import marine, quadrotor  # noqa: F401  (register the adapters)
from swarm_sim.vehicles.base import ADAPTERS, Vehicle, VehicleSpec, VehicleState, register_adapter

__all__ = ["ADAPTERS", "Vehicle", "VehicleSpec", "VehicleState", "register_adapter"]
