"""Sensors: what a controller observes of its vehicle's true state."""

from swarm_sim.sensors.navigation import NavigationSensor

__all__ = ["NavigationSensor"]
