"""Scenario files: broken ones are refused with the file, the key path and what was expected."""

from pathlib import Path

import pytest

from swarm_sim.expressions import Expression, ExpressionError
from swarm_sim.runtime import validate
from swarm_sim.scenario import ScenarioError, load_scenario, parse_scenario
from swarm_sim.scenarios import shipped

BROKEN = sorted((Path(__file__).parent / "broken_scenarios").glob("*.yaml"))
SCENARIOS = list(shipped().values())


def expectation(path: Path) -> tuple[str, str]:
    first = path.read_text().splitlines()[0]
    key, _, words = first.removeprefix("# expect:").partition("::")
    return key.strip(), words.strip()


@pytest.mark.parametrize("path", BROKEN, ids=[p.stem for p in BROKEN])
def test_broken_file_names_file_key_and_expectation(path):
    # validate is every check run makes (world compiled), so each broken file fails there
    key, words = expectation(path)
    with pytest.raises(ScenarioError) as err:
        validate(path)
    e = err.value
    assert e.file == str(path)
    assert e.path.startswith(key), f"{path.name}: key path {e.path!r}, expected {key!r}"
    assert words.lower() in e.message.lower(), f"{path.name}: {e.message!r}"
    assert str(path) in str(e)


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_every_shipped_scenario_validates(path):
    s = validate(path).scenario  # the whole build, world compiled
    assert s.vehicles and s.duration > 0 and s.description


def minimal(**extra):
    data = {"name": "t", "duration": 1.0,
            "vehicles": {"usv1": {"model": "usv", "initial": {"pos": [0, 0, None]},
                                  "controller": {"type": "usv_los_pid", "rate": 10}}}}
    data.update(extra)
    return data


def test_defaults_are_filled_in():
    s = parse_scenario(minimal())
    assert s.physics.timestep == 0.002 and s.physics.integrator == "implicitfast"
    assert s.environment.water_density == 1025.0 and s.seed == 0
    assert s.recording.rate == 20.0 and s.communication.topology == "complete"


@pytest.mark.parametrize("change,path,words", [
    ({"vehicles": {"usv1": {"model": "usv", "controller": {"type": "usv_los_pid", "rate": 7}}}},
     "vehicles.usv1.controller.rate", "whole number"),
    ({"vehicles": {"usv1": {"model": "usv", "controller": {"type": "usv_los_pid",
                                                           "params": {"k_psii": 1.0}}}}},
     "vehicles.usv1.controller.params", "unknown parameter"),
])
def test_run_time_errors_also_name_the_key(change, path, words):
    with pytest.raises(ScenarioError) as err:
        validate(minimal(**change))
    assert err.value.path.startswith(path) and words in err.value.message


def test_override_errors_name_the_vehicle_and_key():
    with pytest.raises(ScenarioError, match=r"vehicles\.usv1\.overrides\.Y_vv"):
        validate(minimal(vehicles={"usv1": {"model": "usv", "overrides": {"Y_vv": 1.0}}}))


def test_safe_expressions():
    assert Expression("0.2 + 0.1*cos(t)")(0.0) == pytest.approx(0.3)
    assert Expression(2.5)(100.0) == 2.5
    for bad in ['__import__("os")', "open('x')", "(1).__class__", "x + 1", "1/0", "[1, 2]"]:
        with pytest.raises(ExpressionError):
            Expression(bad)(0.0)


def test_compiled_expressions_equal_simpleeval():
    # the closures built from simpleeval's tree give simpleeval's own values (the reference)
    from simpleeval import SimpleEval

    from swarm_sim.expressions import CONSTANTS, FUNCTIONS
    for src in ["0.2 + 0.1*cos(t)", "-1.0 + 0.5*cos(0.1*t)", "clip(2**t, 0, 5) - abs(-t) % 3 // 1",
                "atan2(t, 2) + e*pi", "sign(t - 1) * sqrt(t + 1)", "max(t, 1) if t > 1 else 0"]:
        x, ref = Expression(src), SimpleEval(functions=FUNCTIONS, names=dict(CONSTANTS))
        for t in (0.0, 0.7, 3.3):
            ref.names["t"] = t
            assert x(t) == ref.eval(src), src
    assert Expression("0.2 + 0.1*cos(t)")._fast is not None  # arithmetic: compiled
    assert Expression("max(t, 1) if t > 1 else 0")._fast is None  # the rest: simpleeval
    with pytest.raises(ExpressionError, match="at t = 1"):
        Expression("1/(t - 1)")(1.0)


def test_extends_merges_mappings_and_replaces_the_rest(tmp_path):
    (tmp_path / "base.yaml").write_text(
        "name: base\nduration: 100.0\nvehicles:\n  a: {model: usv, initial: {pos: [1, 2, null]},"
        " radius: 2.0}\nchecks:\n  - {metric: speed, statistic: max, below: 5.0}\n")
    (tmp_path / "variant.yaml").write_text(
        "extends: base.yaml\nname: variant\nvehicles:\n  a: {initial: {pos: [5, 6, null]}}\n"
        "checks:\n  - {metric: speed, statistic: max, below: 3.0}\n")
    s = load_scenario(tmp_path / "variant.yaml")
    assert s.name == "variant" and s.duration == 100.0
    assert s.vehicles["a"].initial.pos == (5, 6, None) and s.vehicles["a"].radius == 2.0
    assert len(s.checks) == 1 and s.checks[0].below == 3.0  # lists are replaced, not appended
    (tmp_path / "loop.yaml").write_text("extends: loop2.yaml\n")
    (tmp_path / "loop2.yaml").write_text("extends: loop.yaml\n")
    with pytest.raises(ScenarioError, match="extends: .*cycle"):
        load_scenario(tmp_path / "loop.yaml")
