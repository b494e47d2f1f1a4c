"""pytest fixtures for physics tests of your own models, controllers and scenarios, installed
with swarm-sim (a ``pytest11`` entry point: nothing to import or configure).

``swarm_world(*vehicles, **world_options)``
    a :class:`swarm_sim.World` of the vehicles, closed after the test; a vehicle is a
    :class:`swarm_sim.VehicleSpec` or a model name (placed where its kind lives: a quadrotor
    20 m up hovering, a surface craft afloat, anything else 30 m deep; ids ``v0``, ``v1`` ...).
``run_scenario(scenario, duration=None, seed=None, out=None, record=False)``
    a scenario (a file, a shipped scenario's name, or a dict) run to its end or for
    ``duration`` s: a :class:`swarm_sim.runtime.RunResult` with ``status``, ``summary`` (the
    ``summary.json`` dict: metrics, events, checks) and ``timeseries`` (name -> array, ``t`` the
    sample times, s). ``out`` writes the run folder too.
``random_command_check(model, seconds=5.0, seed=0)``
    the model alone, stepped ``seconds`` s under random in-range commands
    (:func:`swarm_sim.smoke.random_commands`): a report whose ``passed`` is False and whose
    ``problems`` say why if MuJoCo or numpy warned, the physics diverged or the state is not
    finite.

It declares the marker ``smoke`` (``@pytest.mark.smoke``, selected with ``pytest -m smoke``), and
its ini option ``swarm_sim_models`` (a list of folders, relative to the ini file) puts your model
folders on ``SWARM_SIM_MODELS`` for the whole session::

    [tool.pytest.ini_options]
    swarm_sim_models = ["models"]
"""

from __future__ import annotations

import os

import pytest


def pytest_addoption(parser):
    parser.addini("swarm_sim_models", type="paths", default=[],
                  help="folders of swarm-sim model folders, put on SWARM_SIM_MODELS for the session")


def pytest_configure(config):
    config.addinivalue_line("markers", "smoke: a quick physics check (select with pytest -m smoke)")
    roots = [str(p) for p in config.getini("swarm_sim_models")]
    if roots:
        old = os.environ.get("SWARM_SIM_MODELS")
        os.environ["SWARM_SIM_MODELS"] = os.pathsep.join(roots + ([old] if old else []))


def _spec(vehicle, index: int):
    from swarm_sim import VehicleSpec
    from swarm_sim.smoke.model_checks import start_spec

    if isinstance(vehicle, VehicleSpec):
        return vehicle
    if isinstance(vehicle, str):
        return start_spec(vehicle, f"v{index}")
    raise TypeError(f"swarm_world: a vehicle is a VehicleSpec or a model name, got {vehicle!r}")


@pytest.fixture
def swarm_world():
    """Factory of worlds (``swarm_world("usv", VehicleSpec(...), environment=...)``), each
    closed after the test."""
    from swarm_sim import World

    made = []

    def make(*vehicles, **world_options):
        world = World([_spec(v, i) for i, v in enumerate(vehicles)], **world_options)
        made.append(world)
        return world

    yield make
    for world in made:
        world.close()


@pytest.fixture
def run_scenario():
    """Factory: ``run_scenario(scenario, duration=None, seed=None, out=None, record=False)`` ->
    :class:`swarm_sim.runtime.RunResult`."""
    from swarm_sim.runtime import execute, prepare

    def run(scenario, duration: float | None = None, seed: int | None = None, out=None,
            record: bool = False):
        plan = prepare(scenario, seed=seed, duration=duration)
        result = execute(plan, out, record=record and out is not None)
        if result.status == "interrupted":  # Ctrl-C: stop the test session, as pytest would
            raise KeyboardInterrupt(result.summary["message"])
        return result

    return run


@pytest.fixture
def random_command_check(swarm_world):
    """Factory: ``random_command_check(model, seconds=5.0, seed=0)`` ->
    :class:`swarm_sim.smoke.RandomCommandReport` (``assert report.passed, report.problems``)."""
    from swarm_sim.smoke import random_commands

    def check(model: str, seconds: float = 5.0, seed: int = 0):
        world = swarm_world(model)
        return random_commands(world, "v0", seconds, seed)

    return check
