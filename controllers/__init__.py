"""Control and guidance laws: pure Python + numpy, never MuJoCo.

A controller maps (time, own observation, neighbour messages, reference) to a command in
physical units and keeps its own state (DESIGN.md, Controllers). The baselines and the papers'
controllers land here with the scenario runner.
"""

from controllers import adaptive_fixed_time, los_pid, quadrotor_cascade, virtual_school  # noqa: E402,F401  (register)
from controllers.registry import CONTROLLERS, Controller, Message, Observation, Target, make, register  # noqa: E402

__all__ = ["CONTROLLERS", "Controller", "Message", "Observation", "Target", "make", "register"]
