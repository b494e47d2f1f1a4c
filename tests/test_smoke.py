"""swarm-sim smoke: its checks catch what they name (each failing case built here and named in
the line it fails with), it finds what a repository holds, it reports to the terminal and to
JUnit XML, and the command behaves as a user calls it (defaults, bad paths, --jobs, Ctrl-C).

The shipped scenarios and built-in controllers passing the same checks are part of the smoke
suite (``pytest -m smoke``)."""

import os
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from swarm_sim import models, plugins, smoke
from swarm_sim.scenarios import shipped
from swarm_sim.smoke.controller_checks import check_controller, check_module
from swarm_sim.smoke.model_checks import check_model_folder
from swarm_sim.smoke.scenario_checks import check_scenario, first_difference

SCRIPT = Path(sys.executable).parent / "swarm-sim"  # the console script pip installed
COMMAND = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "swarm_sim.cli"]


# -- the smoke suite's own share: what swarm-sim ships passes ---------------------------------
@pytest.mark.smoke
@pytest.mark.parametrize("name", sorted(shipped()))
def test_every_shipped_scenario_validates_and_runs_2_s(name):
    passed, message = check_scenario(shipped()[name], 2.0, rerun=False)
    assert passed, message


@pytest.mark.smoke
@pytest.mark.parametrize("name", sorted(plugins.available()))
def test_every_builtin_controller_steps_on_a_synthetic_observation(name):
    assert check_controller(plugins.available()[name]) == []


# -- model folders ------------------------------------------------------------------------------
def usv_variant(root: Path, name: str, edit=lambda xml: xml) -> Path:
    """A copy of the shipped USV folder named ``name`` under ``root``, its XML edited."""
    src = models.MODELS_DIR / "usv"
    dst = root / name
    shutil.copytree(src / "assets", dst / "assets")
    xml = (src / "usv.xml").read_text().replace('model="usv"', f'model="{name}"')
    (dst / f"{name}.xml").write_text(edit(xml))
    (dst / "scene.xml").write_text((src / "scene.xml").read_text().replace("usv.xml", f"{name}.xml"))
    (dst / "README.md").write_text(f"# {name}\n\nA variant of the USV.\n")
    return dst


def test_a_sound_model_variant_passes(tmp_path):
    passed, message = check_model_folder(usv_variant(tmp_path, "heavy_usv",
                                                     lambda x: x.replace('mass="50"', 'mass="60"')))
    assert passed, message
    assert "5 s under random commands" in message


def pushy(xml: str) -> str:
    """X_u = +5e4 N s/m: surge grows at X_u / (m - X_udot) = 5e4 / 55 ~ 900 1/s until the
    quadratic terms hold it near 1100 m/s: finite, warning-free and absurd."""
    return xml.replace('name="X_u" data="-77.5544"', 'name="X_u" data="50000"')


def stiff(xml: str) -> str:
    """X_u = -5e6 N s/m: dt X_u / (m - X_udot) = 0.002 x 5e6 / 55 = 180, far past explicit
    integration's limit of 2 for a damping: it diverges within steps."""
    return xml.replace('name="X_u" data="-77.5544"', 'name="X_u" data="-5e6"')


def test_a_model_whose_damping_feeds_energy_in_fails_on_its_speed(tmp_path):
    passed, message = check_model_folder(usv_variant(tmp_path, "pushy_usv", pushy))
    assert not passed, message
    assert "pushy_usv: under random commands: its speed reached" in message and "bound 50" in message


def test_a_model_too_stiff_for_its_step_fails_on_divergence(tmp_path):
    passed, message = check_model_folder(usv_variant(tmp_path, "stiff_usv", stiff))
    assert not passed
    assert "stiff_usv: under random commands: vehicle 'v' diverged at t = " in message, message


def test_a_model_folder_missing_its_readme_or_scene_fails_naming_them(tmp_path):
    folder = usv_variant(tmp_path, "bare_usv")
    (folder / "README.md").unlink()
    passed, message = check_model_folder(folder)
    assert not passed and "missing README.md" in message
    (folder / "README.md").write_text("# bare\n")
    (folder / "scene.xml").write_text("<mujoco><worldbody><geom type='nonsense'/></worldbody></mujoco>")
    passed, message = check_model_folder(folder)
    assert not passed and "scene.xml: does not compile in MuJoCo" in message


def test_a_model_folder_with_a_builtin_name_fails_rather_than_test_the_builtin(tmp_path):
    passed, message = check_model_folder(usv_variant(tmp_path / "mine", "remus100"))
    assert not passed and "the model name 'remus100' is taken by" in message


# -- controller modules -------------------------------------------------------------------------
LAW = '''
import math
from swarm_sim.api import Controller, register

@register("{name}")
class Law(Controller):
    defaults = {defaults}
    outputs = ("force_x", "torque_z")
    def step(self, t, obs, neighbours, target):
        return {returns}
'''


def law_file(tmp_path: Path, name: str, returns: str, defaults: str = '{"k": 1.0}') -> str:
    path = tmp_path / f"{name}.py"
    path.write_text(LAW.format(name=name, returns=returns, defaults=defaults))
    return str(path)


def test_a_sound_controller_module_passes(tmp_path):
    passed, message = check_module(law_file(tmp_path, "smoke_ok",
                                            '{"force_x": self.p["k"], "torque_z": 0.0}'))
    assert passed, message


@pytest.mark.parametrize("returns,defaults,said", [
    ('{"force_x": math.nan, "torque_z": 0.0}', '{"k": 1.0}', "force_x = nan is not finite"),
    ('{"force_x": 1.0}', '{"k": 1.0}', "returned ['force_x'], declared ['force_x', 'torque_z']"),
    ('{"force_x": 1.0, "torque_z": 0.0}', '{"k": None}', "parameters are not typed by their defaults"),
    ('{"force_x": 1.0, "torque_z": 1 / 0}', '{"k": 1.0}', "raised ZeroDivisionError"),
    ('{"force_x": [1.0, "x"], "torque_z": 0.0}', '{"k": 1.0}', "is not finite"),
])
def test_a_broken_controller_fails_saying_how(tmp_path, returns, defaults, said):
    name = f"smoke_bad_{abs(hash((returns, defaults))) % 10**8}"
    passed, message = check_module(law_file(tmp_path, name, returns, defaults))
    assert not passed and said in message, message


def test_a_module_that_does_not_import_or_registers_nothing_fails(tmp_path):
    (tmp_path / "broken.py").write_text("import no_such_module_here\n")
    passed, message = check_module(str(tmp_path / "broken.py"))
    assert not passed and "does not import" in message and "no_such_module_here" in message
    (tmp_path / "empty.py").write_text("X = 1\n")
    passed, message = check_module(str(tmp_path / "empty.py"))
    assert not passed and "registers no controller" in message


# -- scenarios ----------------------------------------------------------------------------------
SCENARIO = """\
name: smoke_case
duration: 20.0
{extra}
vehicles:
  boat:
    model: usv
    initial: {{pos: [0.0, 0.0, null]}}
    controller: {{type: {law}, rate: 10}}
    reference: {{type: point, position: [10.0, 0.0, 0.0]}}
checks:
  - {{name: "near", metric: tracking_error, vehicles: [boat], after: {after}, statistic: max,
     below: 100.0}}
"""


def scenario_file(tmp_path: Path, law="usv_los_pid", after=10.0, extra="", name="case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(SCENARIO.format(law=law, after=after, extra=extra))
    return path


def test_a_sound_scenario_passes_and_is_the_same_when_run_again(tmp_path):
    passed, message = check_scenario(scenario_file(tmp_path), 2.0)
    assert passed, message
    assert "ran 2 s of 20" in message and "the same bit for bit" in message


def test_a_check_window_past_the_end_fails(tmp_path):
    passed, message = check_scenario(scenario_file(tmp_path, after=25.0), 2.0)
    assert not passed and "checks.0 (near): its window starts at 25 s" in message


def test_an_invalid_scenario_fails_with_its_key_path(tmp_path):
    passed, message = check_scenario(scenario_file(tmp_path, extra="physics: {timestep: -1}"), 2.0)
    assert not passed and message.startswith("invalid: ") and "physics.timestep" in message


def test_a_scenario_that_is_not_the_same_twice_fails_naming_the_series(tmp_path):
    # a controller drawing from numpy's global generator, unseeded: a real user's bug
    (tmp_path / "noisy.py").write_text(
        "import numpy as np\nfrom swarm_sim.api import Controller, register\n\n"
        "@register('smoke_noisy')\nclass Noisy(Controller):\n    outputs = ('force_x', 'torque_z')\n"
        "    def step(self, t, obs, neighbours, target):\n"
        "        return {'force_x': 50.0 * np.random.rand(), 'torque_z': 0.0}\n")
    path = scenario_file(tmp_path, law="smoke_noisy", extra="controller_modules: [noisy.py]")
    passed, message = check_scenario(path, 2.0)
    assert not passed and "a second run of seed" in message and "differs at t =" in message, message


@pytest.mark.parametrize("edit", [stiff, pushy])
def test_a_scenario_whose_vehicle_runs_away_fails_naming_it(tmp_path, edit):
    # the run itself ends "ok" with the boat at ~5e5 m/s (stiff) or ~1e3 m/s (pushy): finite,
    # so not a divergence to the runtime; the smoke check's bounds catch it
    usv_variant(tmp_path / "models", "bad_usv", edit)
    path = scenario_file(tmp_path)
    path.write_text(path.read_text().replace("model: usv", "model: bad_usv"))
    result = smoke.run(smoke.collect([tmp_path / "models", path]), 2.0)
    assert [r.passed for r in result] == [False, False]
    said = result[1].message
    assert "boat: its speed reached" in said and "(bound 50), first at t = " in said, said


def test_a_scenario_whose_controller_overflows_fails_on_the_warning(tmp_path):
    # numpy warns "overflow" when 1e308 * 10 becomes inf; the command itself stays finite
    (tmp_path / "overflowing.py").write_text(
        "import numpy as np\nfrom swarm_sim.api import Controller, register\n\n"
        "@register('smoke_overflowing')\nclass Overflowing(Controller):\n"
        "    outputs = ('force_x', 'torque_z')\n"
        "    def step(self, t, obs, neighbours, target):\n"
        "        self.signals = {'huge': float(np.isinf(np.float64(1e308) * 10.0))}\n"
        "        return {'force_x': 10.0, 'torque_z': 0.0}\n")
    path = scenario_file(tmp_path, law="smoke_overflowing", extra="controller_modules: [overflowing.py]")
    passed, message = check_scenario(path, 2.0)
    assert not passed
    assert message.startswith("warnings while running: RuntimeWarning: overflow"), message


def test_first_difference_is_none_for_equal_series_with_nan_and_names_the_first_change():
    a = {"t": np.arange(4.0), "x": np.array([[0.0, np.nan], [1, 2], [3, 4], [5, 6]])}
    b = {k: v.copy() for k, v in a.items()}
    assert first_difference(a, b) is None
    b["x"][2, 1] = np.nextafter(4.0, 5.0)  # one ulp
    assert first_difference(a, b) == "x differs at t = 2 s"


# -- finding what a repository holds ------------------------------------------------------------
def lab(tmp_path: Path) -> Path:
    """A repository with a model folder, a scenario using it, a controller module, a sweep file,
    a CI workflow and a plain helper module (the last three are not items)."""
    repo = tmp_path / "lab"
    usv_variant(repo / "models", "heavy_usv", lambda x: x.replace('mass="50"', 'mass="60"'))
    path = scenario_file(repo / "scenarios" if (repo / "scenarios").mkdir() is None else None,
                         law="smoke_ok", extra="controller_modules: [../controllers/smoke_ok.py]",
                         name="patrol.yaml")
    path.write_text(path.read_text().replace("model: usv", "model: heavy_usv"))
    (repo / "controllers").mkdir()
    law_file(repo / "controllers", "smoke_ok", '{"force_x": self.p["k"], "torque_z": 0.0}')
    (repo / "controllers" / "helpers.py").write_text("def clip(x):\n    return x\n")
    (repo / "sweeps").mkdir()
    (repo / "sweeps" / "gains.yaml").write_text("name: gains\nbase: ../scenarios/patrol.yaml\nseeds: 2\n")
    (repo / ".github" / "workflows").mkdir(parents=True)
    (repo / ".github" / "workflows" / "ci.yml").write_text("name: ci\non: [push]\n")
    (repo / "chart.yaml").write_text("values: {{ .Values }}\n")  # a template, not YAML
    return repo


def test_a_folder_is_searched_for_models_scenarios_and_controllers(tmp_path):
    repo = lab(tmp_path)
    items = smoke.collect([repo])
    assert [(i.kind, Path(i.target).name) for i in items] == [
        ("model", "heavy_usv"), ("scenario", "patrol.yaml"), ("controller", "smoke_ok.py")]
    (repo / "broken.yaml").write_text("vehicles:\n  a: [unclosed\n")  # a broken scenario is one
    assert [i.name for i in smoke.collect([repo]) if i.kind == "scenario"][0].endswith("broken.yaml")
    # named directly, and named twice: each once
    items = smoke.collect([repo / "models" / "heavy_usv", repo / "scenarios" / "patrol.yaml",
                           repo / "scenarios"])
    assert [i.kind for i in items] == ["model", "scenario"]


@pytest.mark.parametrize("path,said", [
    ("no/such/place", "no/such/place: no such file or folder"),
    ("notes.txt", "notes.txt: not a file swarm-sim smoke checks"),
    ("empty", "empty: holds no model folder"),
])
def test_a_path_that_names_nothing_is_an_input_error(tmp_path, monkeypatch, path, said):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "notes.txt").write_text("hello\n")
    (tmp_path / "empty").mkdir()
    with pytest.raises(smoke.SmokeInputError, match=said.replace(".", r"\.")):
        smoke.collect([path])


# -- the command, as a user calls it ------------------------------------------------------------
def swarm_sim_smoke(*args, cwd, timeout=600):
    env = {k: v for k, v in os.environ.items() if k != "SWARM_SIM_MODELS"}
    return subprocess.run(COMMAND + ["smoke", *args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)


def test_the_command_at_its_defaults_checks_the_working_folder(tmp_path):
    repo = lab(tmp_path)
    r = swarm_sim_smoke(cwd=repo)
    assert r.returncode == 0, r.stdout + r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "swarm-sim smoke: 3 items (1 model, 1 scenario, 1 controller)"
    assert [line.split()[:3] for line in lines[1:4]] == [
        ["PASS", "model", "heavy_usv:"], ["PASS", "scenario", "scenarios/patrol.yaml:"],
        ["PASS", "controller", "controllers/smoke_ok.py:"]]
    assert lines[-1].startswith("swarm-sim smoke: 3 passed, 0 failed in ")


def test_failures_exit_1_one_line_each_and_the_junit_report_lists_them(tmp_path):
    repo = lab(tmp_path)
    usv_variant(repo / "models", "stiff_usv", stiff)
    law_file(repo / "controllers", "smoke_nan", '{"force_x": math.nan, "torque_z": 0.0}')
    runs = {jobs: swarm_sim_smoke(".", "--junit", f"reports/smoke{jobs}.xml", "--jobs", str(jobs),
                                  "--duration", "3", cwd=repo)
            for jobs in (1, 2)}
    for jobs, r in runs.items():
        assert r.returncode == 1, r.stdout + r.stderr
        marks = sorted(line.split()[0] + " " + line.split()[2] for line in r.stdout.splitlines()
                       if line.startswith(("PASS", "FAIL")))
        assert marks == ["FAIL controllers/smoke_nan.py:", "FAIL stiff_usv:", "PASS controllers/smoke_ok.py:",
                         "PASS heavy_usv:", "PASS scenarios/patrol.yaml:"], (jobs, r.stdout)
        assert r.stdout.splitlines()[-1].startswith("swarm-sim smoke: 3 passed, 2 failed")
        assert "scenarios/patrol.yaml: valid; ran 3 s of 20 " in r.stdout  # --duration
        suite = ET.parse(repo / "reports" / f"smoke{jobs}.xml").getroot().find("testsuite")
        assert (suite.get("tests"), suite.get("failures")) == ("5", "2")
        failed = {case.get("name"): case.find("failure").get("message")
                  for case in suite.iter("testcase") if case.find("failure") is not None}
        assert set(failed) == {"stiff_usv", "controllers/smoke_nan.py"}
        assert "diverged" in failed["stiff_usv"] and "not finite" in failed["controllers/smoke_nan.py"]


def test_a_bad_path_exits_2_naming_it(tmp_path):
    r = swarm_sim_smoke("models/nope", cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().startswith("error: models/nope: no such file or folder (expected a model folder")
    r = swarm_sim_smoke("--jobs", "0", cwd=tmp_path)
    assert r.returncode == 2 and "--jobs: expected a positive whole number" in r.stderr


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_exits_130_with_the_items_that_ended_reported(tmp_path, sig):
    # the signal lands inside the second scenario's run (each item runs the default scenario
    # for 600 s twice, seconds with its laws and samples compiled); before, the runner ended
    # that run as "interrupted", the check reported it as not the same when run again, and the command
    # went on to the next item and exited 1
    folder = tmp_path / "scenarios"
    folder.mkdir()
    for k in range(4):  # 600 s each: several seconds a run, so the signal lands inside one
        text = shipped()["default"].read_text().replace("duration: 90.0", "duration: 600.0")
        (folder / f"case{k}.yaml").write_text(text)
    command = COMMAND + ["smoke", "scenarios", "--duration", "600", "--junit", "smoke.xml"]
    proc = subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    read = [""]
    while not read[-1].startswith("PASS"):  # the first item has ended
        read.append(proc.stdout.readline())
        assert read[-1] or proc.poll() is None, proc.stderr.read()
    time.sleep(1.0)  # past the second item's validation, into its run
    proc.send_signal(sig)
    rest, err = proc.communicate(timeout=120)
    out = "".join(read) + rest
    assert proc.returncode == 130, out + err
    assert [line.split()[0] for line in out.splitlines() if line.startswith(("PASS", "FAIL"))] == ["PASS"]
    last = out.splitlines()[-1]
    how = "SIGINT (Ctrl-C)" if sig == signal.SIGINT else "SIGTERM"
    assert f"interrupted by {how} after 1 of 4" in last, out
    suite = ET.parse(tmp_path / "smoke.xml").getroot().find("testsuite")
    assert suite.get("tests") == "1" and "interrupted" in suite.find("system-err").text
    assert "Traceback" not in err


def test_every_physics_mutation_still_finds_its_line_once():
    # tests/physics_mutations.py breaks these lines of the native step to measure what the
    # smoke suite catches (docs/smoke-tests.md); a refactor that moves one must move it too
    from tests.physics_mutations import MUTATIONS, ROOT

    for name, (_, file, before, after) in MUTATIONS.items():
        assert (ROOT / file).read_text().count(before) == 1, name
        assert before != after, name
