"""The README's Python example runs as printed and does what it says."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def run_block(marker: str) -> dict:
    """Execute the README's python block that contains ``marker``; returns its variables."""
    block = next(b for b in re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
                 if marker in b)
    scope: dict = {}
    exec(compile(block, "README.md", "exec"), scope)
    return scope


def test_readme_api_example_runs():
    scope = run_block("World(")
    world = scope["world"]
    assert abs(world.time - 10.0) < 1e-9
    assert scope["s"].depth > 25  # the AUV is still down there
    assert world.state("usv1").vel_world[0] > 1.0  # under way


def test_readme_commands_match_ci():
    text = README.read_text()
    ci = (README.parent / ".ci" / "run").read_text()
    test_cmd = 'pip install -c constraints.txt -e ".[dev]" && python -m pytest -q'
    assert test_cmd in text and test_cmd in ci


def test_readme_first_command_runs_the_default_scenario():
    text = README.read_text()
    assert 'pip install -c constraints.txt -e ".[dev]" && swarm-sim run default' in text
    from swarm_sim.scenarios import shipped

    assert "default" in shipped()


def test_readme_runtime_example_runs():
    scope = run_block("Runner(plan)")
    runner = scope["runner"]
    # the block runs an episode to its end, then starts another on the rewound world
    assert not runner.done and runner.time == 0.0 and runner.seed == 8
    assert abs(scope["result"].timeseries["t"][-1] - 5.0) < 1e-9


def _covers(row: str, name: str) -> bool:
    """Whether a row of the README's scenario table names this shipped scenario: the row's file
    pattern matches it and it is the pattern's base name, or the row names it in full, or names
    the variant's suffix (a backticked ``_suffix`` it ends with)."""
    import fnmatch

    pattern = row.split("|")[1].strip().strip("`")
    if not fnmatch.fnmatch(f"{name}.yaml", pattern):
        return False
    tokens = re.findall(r"`([^`]+)`", row)
    return (name == pattern.removesuffix(".yaml").replace("*", "") or name in tokens
            or f"{name}.yaml" in tokens or any(t.startswith("_") and name.endswith(t) for t in tokens))


def test_the_readme_scenario_table_names_every_shipped_scenario():
    # before: seed002_remus_school_seamount_paper_gains and seed004_quadrotor_swarm_rotor_effects
    # were in no row
    from swarm_sim.scenarios import shipped

    table = README.read_text().split("### Scenarios", 1)[1].split("\n\n")
    rows = [line for block in table[:4] for line in block.splitlines() if line.startswith("| `")]
    missing = [name for name in shipped() if not any(_covers(r, name) for r in rows)]
    assert rows and missing == []
