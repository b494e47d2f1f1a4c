"""The runtime's promises: nothing computed is lost (interrupt, a bug), runs are replayable,
the step-wise runner is the same run as the whole one, validate is run's own check."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from swarm_sim.cli import main
from swarm_sim.runtime import Runner, execute, prepare

BUGGY_LAW = '''
from swarm_sim.api import Controller, register


@register("buggy_after_one_second")
class Buggy(Controller):
    """Holds still, then divides by zero after 1 s (a bug that is not the user's input)."""

    defaults = {"after": 1.0}
    outputs = ("force_x", "torque_z")

    def step(self, t, obs, neighbours, target):
        if t > self.p["after"]:
            return {"force_x": 1 / 0, "torque_z": 0.0}
        self.signals = {"t": t}
        return {"force_x": 0.0, "torque_z": 0.0}
'''


def _summary(path: Path) -> dict:
    return json.loads((path / "summary.json").read_text())


def _swarm_sim(*args, **kw) -> subprocess.Popen:
    env = {**os.environ, "MUJOCO_GL": "disable"}
    return subprocess.Popen([sys.executable, "-m", "swarm_sim.cli", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_stops_the_run_and_keeps_every_output(tmp_path, sig):
    out = tmp_path / "run"
    # an hour: long enough to be under way when the signal comes (default runs ~100x real time)
    proc = _swarm_sim("run", "default", "--out", str(out), "--duration", "3600")
    # wait until the run is under way: the recording is opened once the world is built, then
    # the recording's setup (the vehicles' meshes: trimesh is imported then) takes a few seconds
    # on a loaded machine before the first instant
    deadline = time.time() + 120
    while time.time() < deadline and not (out / "recording.rrd").exists():
        time.sleep(0.2)
    time.sleep(6.0)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    s = _summary(out)
    assert s["status"] == "interrupted" and signal.Signals(sig).name in s["message"]
    assert 1.0 < s["sim_time"] < 3600.0
    ts = np.load(out / "timeseries.npz")
    # sampled up to the stop: the stop is honoured at the next instant (a control tick), at most
    # one sample period (1 / 20 Hz) after the last sample
    assert 0.0 <= s["sim_time"] - ts["t"][-1] <= 0.05 + 1e-9
    assert np.isfinite(ts["uav/position"]).all()
    rerun = shutil.which("rerun")
    if rerun:
        # the interrupted run's recording is finished like any other: footer and all (before:
        # "Missing RRD footer")
        check = subprocess.run([rerun, "rrd", "verify", str(out / "recording.rrd")],
                               capture_output=True, text=True)
        assert check.returncode == 0, check.stdout + check.stderr


def test_a_bug_exits_4_with_the_traceback_and_the_outputs_so_far(tmp_path, capsys):
    (tmp_path / "buggy.py").write_text(BUGGY_LAW)
    (tmp_path / "s.yaml").write_text("""
name: buggy
duration: 5.0
controller_modules: [buggy.py]
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: buggy_after_one_second, rate: 10}
""")
    out = tmp_path / "run"
    assert main(["run", str(tmp_path / "s.yaml"), "--out", str(out)]) == 4
    s = _summary(out)
    assert s["status"] == "error" and "ZeroDivisionError" in s["message"]
    log = (out / "error.log").read_text()
    assert "Traceback" in log and "1 / 0" in log
    ts = np.load(out / "timeseries.npz")
    assert ts["t"][-1] == pytest.approx(1.0, abs=0.06)  # the samples up to the failing tick
    assert (out / "recording.rrd").stat().st_size > 1000
    assert "error.log" in capsys.readouterr().err
    # failing at the very first tick, before any sample: still a summary and empty series
    text = (tmp_path / "s.yaml").read_text().replace("rate: 10}", "rate: 10, params: {after: -1.0}}")
    (tmp_path / "s.yaml").write_text(text)
    assert main(["run", str(tmp_path / "s.yaml"), "--out", str(out), "--no-record"]) == 4
    assert _summary(out)["status"] == "error"
    ts = np.load(out / "timeseries.npz")
    assert ts["t"].shape == (0,) and ts["usv1/position"].shape == (0, 3)


def test_resolved_yaml_reproduces_the_run_bit_for_bit(tmp_path):
    # a variant (extends) with command-line overrides; its resolved.yaml runs from anywhere
    first, second = tmp_path / "a", tmp_path / "b"
    args = ["--duration", "3", "--seed", "5", "--no-record"]
    assert main(["run", "seed000_uav_usv_line_disturbed", "--out", str(first), *args]) in (0, 1)
    resolved = (first / "resolved.yaml").read_text()
    assert "extends" not in resolved and "seed: 5" in resolved and "duration: 3.0" in resolved
    assert main(["run", str(first / "resolved.yaml"), "--out", str(second), "--seed", "5",
                 "--no-record"]) in (0, 1)
    a, b = np.load(first / "timeseries.npz"), np.load(second / "timeseries.npz")
    assert set(a.files) == set(b.files)
    for key in a.files:
        assert np.array_equal(a[key], b[key], equal_nan=True), key
    p = _summary(first)["provenance"]
    assert p["seed"] == 5 and p["summary_schema"] >= 2 and len(p["scenario_sha256"]) == 64
    assert p["mujoco"] and p["numpy"] == np.__version__ and p["python"].count(".") == 2


def test_stepping_the_runner_is_the_same_run(tmp_path):
    plan = prepare("usv_column_obstacles", duration=4.0)
    whole = execute(plan, record=False).timeseries
    runner = Runner(plan, native=False)  # the Python path's instants (the run native: the same)
    runner.reset()
    instants = 0
    while not runner.done:
        runner.step()
        instants += 1
    assert runner.time == pytest.approx(4.0)
    # one instant per 0.05 s sample or 0.1 s control tick (all of them multiples of 0.05 s)
    assert instants == 4.0 / 0.05 + 1
    stepped = execute(plan, record=False, runner=runner).timeseries  # a reset episode: same again
    for key in whole:
        assert np.array_equal(whole[key], stepped[key], equal_nan=True), key


GOSSIP_LAW = '''
from swarm_sim.api import Controller, register


@register("gossip")
class Gossip(Controller):
    """Sends its tick count; records what the neighbours' messages carried and when."""

    outputs = ("force_x", "torque_z")

    def reset(self):
        self.ticks = 0

    def broadcast(self, t):
        return {"ticks": self.ticks, "sent_at": t}

    def step(self, t, obs, neighbours, target):
        self.ticks += 1
        msg = neighbours.get("a")
        self.signals = {"heard_ticks": msg.payload["ticks"] if msg else -1.0,
                        "heard_age": t - msg.payload["sent_at"] if msg else -1.0}
        return {"force_x": 0.0, "torque_z": 0.0}
'''


def test_controller_broadcasts_travel_as_messages_with_the_links_delay(tmp_path):
    (tmp_path / "gossip.py").write_text(GOSSIP_LAW)
    (tmp_path / "s.yaml").write_text("""
name: gossip
duration: 2.0
controller_modules: [gossip.py]
vehicles:
  a: {model: usv, initial: {pos: [0, 0, null]}, controller: {type: gossip, rate: 10}}
  b: {model: usv, initial: {pos: [0, 9, null]}, controller: {type: gossip, rate: 10}}
communication: {topology: edges, edges: [[a, b]], delay: 0.25}
recording: {rate: 10}
""")
    ts = execute(prepare(tmp_path / "s.yaml"), record=False).timeseries
    t, heard, age = ts["t"], ts["b/signal/heard_ticks"], ts["b/signal/heard_age"]
    assert np.all(heard[t < 0.25] == -1)  # nothing arrives before the 0.25 s delay
    late = t >= 0.5
    # at 10 Hz the newest message delivered is from 0.3 s ago (0.25 s delay, the next tick)
    np.testing.assert_allclose(age[late], 0.3, atol=1e-9)
    np.testing.assert_allclose(heard[late], np.round(t[late] * 10) - 3)  # a's count then
    assert np.all(ts["a/signal/heard_ticks"] == -1)  # the edge is one way


def test_validate_accepts_exactly_what_run_builds(tmp_path):
    # a controller whose outputs the vehicle cannot take is refused by validate, not mid-run
    bad = {"name": "mismatch", "duration": 1.0,
           "vehicles": {"auv": {"model": "remus100", "initial": {"pos": [0, 0, -5]},
                                "controller": {"type": "quadrotor_pid", "rate": 50}}}}
    (tmp_path / "bad.yaml").write_text(json.dumps(bad))
    assert main(["validate", str(tmp_path / "bad.yaml")]) == 2
    assert main(["run", str(tmp_path / "bad.yaml"), "--out", str(tmp_path / "r")]) == 2
    assert not (tmp_path / "r").exists()  # nothing half-written for a refused input


def test_mutated_scenarios_are_refused_cleanly_or_run():
    # 40 random mutations of the shipped scenarios (tests/mutations.py; the note on the runtime
    # work reports 200 and more): never a traceback, never valid-then-refused
    from tests.mutations import run

    counts, failures = run(40, seed=11, duration=1.0)
    assert not failures, failures
    assert counts["rejected"] >= 10 and sum(counts.values()) == 40  # the mutations do bite


def test_an_unobserved_python_run_skips_the_sample_instants_and_runs_the_same_run():
    # reference: the same episode with a time series taken (the runner then stops at every
    # sample instant, 20 Hz here, between the 10 Hz ticks of the per-vehicle law): the world
    # ends in the same state bit for bit, in half the runner's instants
    from swarm_sim.runtime.observers import TimeSeries

    plan = prepare("usv_station_keeping", duration=6.0)
    runs = {}
    for observed in (True, False):
        runner = Runner(plan, [TimeSeries()] if observed else [], batch=False, native=False)
        runner.reset()
        instants = 0
        while not runner.done:
            runner.step()
            instants += 1
        runs[observed] = (instants, runner.world.data.qpos.copy(), runner.world.data.qvel.copy())
    (n_obs, qpos_obs, qvel_obs), (n, qpos, qvel) = runs[True], runs[False]
    assert n_obs == 6.0 * 20 + 1 and n == 6.0 * 10 + 1
    assert np.array_equal(qpos, qpos_obs) and np.array_equal(qvel, qvel_obs)
