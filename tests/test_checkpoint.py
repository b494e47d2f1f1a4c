"""Checkpoint and resume: a run killed with SIGKILL after a checkpoint and resumed gives the
time series of an uninterrupted run bit for bit; the episode state (random disturbances, noise,
lossy links, sonars and occupancy grids) goes on exactly from a checkpoint in-process too."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from swarm_sim.runtime import Runner, prepare
from swarm_sim.runtime import checkpoint as C
from swarm_sim.runtime.observers import TimeSeries

ENV = {**os.environ, "MUJOCO_GL": "disable"}


def _cli(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "swarm_sim.cli", *args], env=ENV,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)


def test_a_killed_run_resumes_to_the_uninterrupted_outputs(tmp_path):
    full, killed = tmp_path / "full", tmp_path / "killed"
    assert _cli("run", "default", "--duration", "200", "--out", str(full), "--no-record").wait() == 0
    proc = _cli("run", "default", "--duration", "200", "--out", str(killed), "--no-record",
                "--checkpoint-every", "50")
    deadline = time.time() + 120
    while not (killed / "checkpoint.pkl").exists() and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(0.3)  # past the checkpoint: what follows is lost
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (killed / "timeseries.npz").exists()
    assert _cli("resume", str(killed), "--no-record").wait() == 0
    with np.load(full / "timeseries.npz") as a, np.load(killed / "timeseries.npz") as b:
        assert set(a.files) == set(b.files) and len(a["t"]) == 4001
        for k in a.files:
            assert np.array_equal(a[k], b[k], equal_nan=True), k


@pytest.mark.parametrize("name", ["seed000_uav_usv_line_disturbed", "seed002_remus_school_seamount_ci"])
def test_an_episode_goes_on_exactly_from_a_checkpoint(name, tmp_path):
    # random hull forces, sensor noise, a lossy delayed link (seed 000 disturbed); sonars, their
    # occupancy grids and the avoidance they drive (seed 002): saved at 17.3 s, loaded into a new
    # runner (its world compiled again), run to 40 s: every sample equals the uninterrupted run's
    p = prepare(name, duration=40.0)
    whole = Runner(p)
    series = TimeSeries()
    whole.observers = [series]
    whole.reset()
    while not whole.done:
        whole.step()
    first = Runner(p)
    first.observers = [TimeSeries()]
    first.reset()
    while first.time < 17.3:
        first.step()
    C.save(first, tmp_path / "ck.pkl", first.observers)
    second = Runner(p)
    second.observers = C.load(second, tmp_path / "ck.pkl")
    while not second.done:
        second.step()
    a, b = series.arrays(), second.observers[0].arrays()
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k
