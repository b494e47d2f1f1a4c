"""The repository's layout (models/, scenarios/, controllers/ beside swarm_sim/) against what
gets installed (swarm_sim.models, swarm_sim.scenarios, swarm_sim.controllers)."""

import os
import subprocess
import sys
import tomllib
import warnings
from pathlib import Path

import pytest

from swarm_sim import plugins

ROOT = Path(__file__).resolve().parents[1]


def test_every_subpackage_is_in_the_package_list():
    # pyproject lists the packages by hand (three of them come from top-level folders): a
    # subpackage missing from the list would be missing from the wheel
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "swarm_sim").rglob("__init__.py")}
    found |= set(config["package-dir"])
    assert found == listed
    assert config["package-dir"] == {"swarm_sim.models": "models", "swarm_sim.scenarios": "scenarios",
                                     "swarm_sim.controllers": "controllers"}


def test_the_editable_install_reads_the_top_level_folders_from_another_folder(tmp_path):
    code = ("import swarm_sim.models as m, swarm_sim.scenarios as s, swarm_sim.controllers as c; "
            "print(m.MODELS_DIR); print(s.SCENARIOS_DIR); print(c.__file__); "
            "print(sorted(m.available_models())); print('default' in s.shipped())")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True,
                         text=True, timeout=120, check=True).stdout.splitlines()
    # (the wheel is tested the same way in test_plugins.py)
    if not out[0].startswith(str(ROOT)):
        pytest.skip("swarm-sim is not installed from this checkout (not an editable install)")
    assert out[:3] == [str(ROOT / "models"), str(ROOT / "scenarios"),
                       str(ROOT / "controllers" / "__init__.py")]
    assert out[3] == str(["cybership2", "quadrotor", "remus100", "usv"]) and out[4] == "True"


def test_an_old_scenario_naming_the_top_level_controllers_package_still_loads():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        plugins.import_module("controllers.los_pid", ROOT)
    assert "swarm_sim.controllers.los_pid" in sys.modules
    assert any("swarm_sim.controllers.los_pid" in str(w.message) for w in caught)
    assert plugins.controller_class("usv_los_pid").__module__ == "swarm_sim.controllers.los_pid"


def test_a_users_own_controllers_package_wins_over_the_old_alias(tmp_path, monkeypatch):
    pkg = tmp_path / "controllers"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "los_pid.py").write_text("MARK = 'theirs'\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in [n for n in sys.modules if n == "controllers" or n.startswith("controllers.")]:
        monkeypatch.delitem(sys.modules, name)
    plugins.import_module("controllers.los_pid", tmp_path)
    assert sys.modules["controllers.los_pid"].MARK == "theirs"
    for name in [n for n in sys.modules if n == "controllers" or n.startswith("controllers.")]:
        monkeypatch.delitem(sys.modules, name)
