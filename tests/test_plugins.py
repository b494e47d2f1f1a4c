"""Controllers from outside the repository: an installed package's entry point, and a module a
scenario names. The package is written to a temporary folder (with the metadata an installer
writes), so it is found exactly as an installed one would be."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from swarm_sim.runtime import execute, prepare
from swarm_sim.scenario import ScenarioError

LAW = '''
"""A surge-speed hold written against swarm_sim.api only."""
from swarm_sim.api import Controller


class SpeedHold(Controller):
    """Surge force proportional to the speed error, no yaw moment."""

    defaults = {"u_d": 1.0, "gain": 80.0}
    bounds = {"gain": (0.0, None)}
    outputs = ("force_x", "torque_z")

    def step(self, t, obs, neighbours, target):
        error = self.p["u_d"] - float(obs.vel_body[0])
        self.signals = {"speed_error": error}
        return {"force_x": self.p["gain"] * error, "torque_z": 0.0}
'''

SCENARIO = {"name": "outside", "duration": 20.0,
            "vehicles": {"usv1": {"model": "usv", "initial": {"pos": [0, 0, None]},
                                  "controller": {"type": "speed_hold", "rate": 10,
                                                 "params": {"u_d": 1.2}}}}}


@pytest.fixture()
def package(tmp_path):
    """tmp/extlaws (the code) + tmp/extlaws-0.1.dist-info (what pip writes): an entry point
    ``speed_hold = extlaws:SpeedHold`` in the group swarm_sim.controllers."""
    (tmp_path / "extlaws").mkdir()
    (tmp_path / "extlaws" / "__init__.py").write_text(LAW)
    info = tmp_path / "extlaws-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: extlaws\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[swarm_sim.controllers]\nspeed_hold = extlaws:SpeedHold\n")
    return tmp_path


def _cli(args, pythonpath, cwd):
    env = {**os.environ, "MUJOCO_GL": "disable", "PYTHONPATH": str(pythonpath)}
    return subprocess.run([sys.executable, "-m", "swarm_sim.cli", *args], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def test_an_installed_package_adds_a_controller_by_entry_point(package, tmp_path):
    (tmp_path / "s.json").write_text(json.dumps(SCENARIO))  # JSON is YAML
    listed = _cli(["list"], package, tmp_path)
    assert listed.returncode == 0 and "speed_hold" in listed.stdout
    ran = _cli(["run", "s.json", "--out", "run", "--no-record"], package, tmp_path)
    assert ran.returncode == 0, ran.stderr
    ts = np.load(tmp_path / "run" / "timeseries.npz")
    u = ts["usv1/vel_body"][:, 0]
    # a P speed hold against linear damping settles at u = k u_d / (k + |X_u|): 80 / 157.55 x 1.2
    # = 0.609 m/s (X_u = -77.55 N s/m from the USV model, quadratic surge damping zero)
    assert u[-1] == pytest.approx(80.0 * 1.2 / (80.0 + 77.55), rel=1e-3)  # measured: 3e-5 off
    bad = {**SCENARIO, "vehicles": {"usv1": {**SCENARIO["vehicles"]["usv1"], "controller": {
        "type": "speed_hold", "rate": 10, "params": {"gain": -1.0}}}}}
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    refused = _cli(["validate", "bad.json"], package, tmp_path)
    assert refused.returncode == 2
    assert "vehicles.usv1.controller.params.gain" in refused.stderr and "range" in refused.stderr


def test_a_scenario_names_its_own_controller_module(package, tmp_path):
    # the same law as a plain file beside the scenario: registered on import
    (tmp_path / "laws").mkdir()
    (tmp_path / "laws" / "hold.py").write_text(
        LAW + '\nfrom swarm_sim.api import register\nregister("speed_hold_file")(SpeedHold)\n')
    data = {**SCENARIO, "duration": 2.0, "controller_modules": ["laws/hold.py"]}
    data["vehicles"]["usv1"]["controller"]["type"] = "speed_hold_file"
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps(data))
    result = execute(prepare(path), record=False)
    assert result.status == "ok" and "usv1/signal/speed_error" in result.timeseries
    data["controller_modules"] = ["laws/missing.py"]
    path.write_text(json.dumps(data))
    with pytest.raises(ScenarioError, match="controller_modules.0: cannot import"):
        prepare(path)


@pytest.mark.slow
def test_a_built_wheel_runs_the_default_scenario_from_another_folder(tmp_path):
    # the wheel `pip install .` would install: models and scenarios must be inside it
    import shutil
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    src = tmp_path / "src"  # a copy, so the in-tree build leaves nothing in the checkout
    shutil.copytree(root, src, ignore=shutil.ignore_patterns(".git", "build", "runs", "*.egg-info",
                                                             "__pycache__", ".*_cache"))
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                            "-w", str(tmp_path / "wheel"), str(src)], capture_output=True, text=True,
                           timeout=600)
    assert built.returncode == 0, built.stderr
    wheel = next((tmp_path / "wheel").glob("swarm_sim-*.whl"))
    import zipfile

    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith((".dist-info", ".data"))}
    assert tops == {"swarm_sim"}, tops  # no generic top-level `controllers`, `models`, `scenarios`
    for inside in ("swarm_sim/controllers/los_pid.py", "swarm_sim/models/usv/usv.xml",
                   "swarm_sim/models/__init__.py", "swarm_sim/scenarios/default.yaml",
                   "swarm_sim/smoke/run.py", "swarm_sim/pytest_plugin.py"):
        assert inside in names, inside
    entry_points = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("entry_points.txt")))
    assert "[pytest11]\nswarm_sim = swarm_sim.pytest_plugin" in entry_points.decode()  # the fixtures
    site = tmp_path / "site"
    inst = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--target", str(site),
                           str(wheel)], capture_output=True, text=True, timeout=600)
    assert inst.returncode == 0, inst.stderr
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    which = _cli_code("import swarm_sim; print(swarm_sim.__file__)", site, elsewhere)
    assert which.stdout.strip().startswith(str(site)), which.stdout  # not this checkout
    from swarm_sim.native import step as native_step

    native_step.load()  # this checkout's cache is warm: the wheel's copy of the same code reuses it
    ran = _cli(["run", "default", "--duration", "1", "--out", "r"], site, elsewhere)
    assert ran.returncode in (0, 1), ran.stderr
    assert "compiling swarm-sim's native physics step" not in ran.stderr  # not once per location
    summary = json.loads((elsewhere / "r" / "summary.json").read_text())
    assert summary["sim_time"] == pytest.approx(1.0) and summary["source"].startswith(str(site))


def _cli_code(code, pythonpath, cwd):
    env = {**os.environ, "PYTHONPATH": str(pythonpath)}
    return subprocess.run([sys.executable, "-c", code], env=env, cwd=cwd, capture_output=True,
                          text=True, timeout=120)
