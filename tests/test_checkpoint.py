"""Checkpoint and resume: a run killed with SIGKILL after a checkpoint and resumed gives the
outputs of an uninterrupted run (the time series bit for bit, the same metrics); a run stopped
by a signal checkpoints where it stopped; the episode state (random disturbances, noise, lossy
links, sonars and occupancy grids) goes on exactly from a checkpoint in-process too; a
checkpoint that does not belong to the run is refused with a message naming the file.

Reference: the same scenario run without interruption in the same test."""

import io
import json
import os
import pickle
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from swarm_sim.cli import main
from swarm_sim.native import kernels
from swarm_sim.runtime import Runner, execute, prepare
from swarm_sim.runtime import checkpoint as C
from swarm_sim.runtime.observers import Observer, TimeSeries

ENV = {**os.environ, "MUJOCO_GL": "disable"}
# what a resumed run's summary may differ in: when and how fast it ran, and that it was resumed
NOT_COMPARED = {"wall_time", "real_time_factor", "provenance", "resumed_at"}


def _cli(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "swarm_sim.cli", *args], env=ENV,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)


def _same_outputs(a_dir, b_dir, samples):
    with np.load(a_dir / "timeseries.npz") as a, np.load(b_dir / "timeseries.npz") as b:
        assert set(a.files) == set(b.files) and len(a["t"]) == samples
        for k in a.files:
            assert np.array_equal(a[k], b[k], equal_nan=True), k
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a_dir, b_dir))
    assert {k: v for k, v in sa.items() if k not in NOT_COMPARED} == \
        {k: v for k, v in sb.items() if k not in NOT_COMPARED}
    return sb


def test_a_killed_run_resumes_to_the_uninterrupted_outputs(tmp_path):
    full, killed = tmp_path / "full", tmp_path / "killed"
    assert _cli("run", "default", "--duration", "200", "--out", str(full), "--no-record").wait() == 0
    proc = _cli("run", "default", "--duration", "200", "--out", str(killed), "--no-record",
                "--checkpoint-every", "50")
    deadline = time.time() + 120
    while not (killed / "checkpoint.pkl").exists() and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(0.05)  # past the checkpoint: what follows is lost (the run has ~1 s left)
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (killed / "timeseries.npz").exists() and (killed / "timeseries.parts").is_dir()
    assert _cli("resume", str(killed), "--no-record").wait() == 0
    s = _same_outputs(full, killed, 4001)
    # resumed at a checkpoint: a multiple of 50 s (to the clock's repeated additions)
    assert s["resumed_at"] and abs(s["resumed_at"][0] - 50 * round(s["resumed_at"][0] / 50)) < 1e-6
    assert s["source"].endswith("default.yaml")  # the scenario it was started from


class StopAt(Observer):
    """Asks the runner to stop once simulated time reaches ``t`` (as SIGINT's handler does)."""

    def __init__(self, t):
        self.t = t

    def sample(self, runner, snap):
        if snap.t >= self.t:
            runner.request_stop("stopped by the test")


def test_a_stopped_run_checkpoints_where_it_stopped_and_resumes_from_there(tmp_path, capsys):
    # stopped at 123 s, past the first 2048-sample chunk (102.4 s): the resume needs its part file
    p = prepare("default", duration=150.0)
    execute(p, tmp_path / "full", record=False)
    stopped = Runner(p, observers=[StopAt(123.0)])
    first = execute(p, tmp_path / "stopped", record=False, runner=stopped, checkpoint_every=1000.0)
    assert first.status == "interrupted"
    assert pickle.loads((tmp_path / "stopped" / "checkpoint.pkl").read_bytes())["time"] \
        == pytest.approx(123.0, abs=0.06)  # not a multiple of 1000 s: written at the stop
    second = execute(prepare("default", duration=150.0), tmp_path / "stopped", record=False, resume=True)
    assert second.status == "ok"
    s = _same_outputs(tmp_path / "full", tmp_path / "stopped", 3001)
    assert s["resumed_at"] == [pytest.approx(123.0, abs=0.06)]
    # the run has ended: its checkpoint and parts are gone, and resume says so
    assert not list((tmp_path / "stopped").glob("checkpoint.pkl*"))
    assert not (tmp_path / "stopped" / "timeseries.parts").exists()
    assert main(["resume", str(tmp_path / "stopped")]) == 2
    assert "the run has ended (ok" in capsys.readouterr().err


def _last_trail(path, vid):
    import rerun.chunk as rc

    strips = [c.to_record_batch().column("LineStrips3D:strips").to_pylist()[-1][0]
              for c in rc.RrdReader(path).stream() if c.entity_path == f"/world/trails/{vid}"]
    return np.array(strips[-1])


def _verified(path) -> bool:
    """``rerun rrd verify`` at its defaults passes (footer included); True where rerun's command
    is not installed, with the footer checked by swarm_sim.rrd instead."""
    import shutil

    from swarm_sim.rrd import has_footer

    rerun = shutil.which("rerun")
    if rerun is None:
        return has_footer(path)
    return subprocess.run([rerun, "rrd", "verify", str(path)], capture_output=True).returncode == 0


def test_a_killed_recording_gets_its_footer_when_the_run_is_resumed(tmp_path):
    # a SIGKILL leaves the recording complete to its last flush but without rerun's footer;
    # resume finishes it, so every file of the run verifies
    run = tmp_path / "run"
    proc = _cli("run", "default", "--duration", "120", "--out", str(run), "--checkpoint-every", "30")
    deadline = time.time() + 120
    while not (run / "checkpoint.pkl").exists() and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not _verified(run / "recording.rrd")
    assert _cli("resume", str(run)).wait() in (0, 1)
    files = sorted(run.glob("*.rrd"))
    assert len(files) == 2 and all(_verified(f) for f in files), files


def test_a_resumed_recording_goes_on_in_its_own_file_with_the_whole_trail(tmp_path):
    # reference: the recording of the same run uninterrupted; the resumed file's last trail is
    # the same points (drawn from the series before the checkpoint, then its own samples)
    p = prepare("default", duration=40.0)
    execute(p, tmp_path / "full")
    execute(p, tmp_path / "run", runner=Runner(p, observers=[StopAt(25.0)]), checkpoint_every=100.0)
    execute(prepare("default", duration=40.0), tmp_path / "run", resume=True)
    resumed = next((tmp_path / "run").glob("recording.from-*s.rrd"))
    assert resumed.name.startswith("recording.from-25.")
    for path in (tmp_path / "full" / "recording.rrd", tmp_path / "run" / "recording.rrd", resumed):
        assert _verified(path), path  # complete, interrupted and resumed: each with its footer
    for vid in ("uav", "usv1"):
        a, b = _last_trail(tmp_path / "full" / "recording.rrd", vid), _last_trail(resumed, vid)
        assert len(a) == 801 and np.array_equal(a, b)


@pytest.mark.parametrize("name", ["seed000_uav_usv_line_disturbed", "seed002_remus_school_seamount_ci"])
def test_an_episode_goes_on_exactly_from_a_checkpoint(name, tmp_path):
    # random hull forces, sensor noise, a lossy delayed link (seed 000 disturbed); sonars, their
    # occupancy grids and the avoidance they drive (seed 002): saved at 17.3 s, loaded into a new
    # runner (its world compiled again), run to 40 s: every sample equals the uninterrupted run's
    a, b = _whole_and_resumed(prepare(name, duration=40.0), 17.3, tmp_path)
    assert len(a["t"]) == len(b["t"]) and a["t"][-1] == pytest.approx(40.0)
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k


def test_a_swarm_with_proximity_sensors_goes_on_exactly_from_a_checkpoint(tmp_path):
    # seed 004's drones sense the obstacles and each other (proximity sensors, their own noise
    # streams) and fly as one control group: saved at 1.7 s, loaded into a new runner, run to
    # 4 s, every sample equals the uninterrupted run's
    p = prepare("seed004_quadrotor_swarm_disturbed", duration=4.0)
    a, b = _whole_and_resumed(p, 1.7, tmp_path, lambda r: r.groups and r.agents["f1"].proximity)
    assert len(a["t"]) == len(b["t"]) and a["t"][-1] == pytest.approx(4.0)
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k


def test_a_vessel_in_a_sea_state_goes_on_exactly_from_a_checkpoint(tmp_path):
    # the waves on each hull are interpolated between update instants the step keeps (native
    # state beside MuJoCo's): saved at 3.31 s, inside an update interval, loaded into a new
    # runner, run to 6 s, every sample equals the uninterrupted run's
    p = prepare("seed000_uav_usv_line_sea_state", duration=6.0)
    on_schedule = lambda r: (r.world.physics_options.wave_update_error > 0  # noqa: E731
                             and r.world.marine.fx[:, kernels.FX_PRESSURE].all())
    a, b = _whole_and_resumed(p, 3.31, tmp_path, on_schedule)
    assert len(a["t"]) == len(b["t"]) and a["t"][-1] == pytest.approx(6.0)
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k


def _whole_and_resumed(p, at: float, tmp_path, check=None, check_resumed=None):
    """The time series of p run whole, and of p saved at ``at`` s, loaded into a new runner
    (its world compiled again) and run to the end. check(runner): asserted on the first;
    check_resumed(runner): on the second, once loaded."""
    whole = Runner(p, observers=[TimeSeries()])
    whole.reset()
    while not whole.done:
        whole.step()
    first = Runner(p, observers=[TimeSeries()])
    first.reset()
    assert check is None or check(first)
    while first.time < at:
        first.step()
    C.save(first, tmp_path / "ck.pkl", first.observers)
    second = Runner(p)
    second.observers, _ = C.load(second, tmp_path / "ck.pkl")
    assert check_resumed is None or check_resumed(second)
    while not second.done:
        second.step()
    return whole.observers[0].arrays(), second.observers[0].arrays()


def test_a_checkpoint_that_is_not_the_runs_is_refused(tmp_path, capsys):
    run = tmp_path / "run"
    p = prepare("default", duration=2.0)
    whole = execute(p, tmp_path / "whole", record=False)
    execute(p, run, record=False, runner=Runner(p, observers=[StopAt(1.0)]), checkpoint_every=100.0)
    ck = run / "checkpoint.pkl"
    other = prepare("default", duration=3.0)  # another scenario (its duration differs)
    with pytest.raises(C.CheckpointError, match="another scenario"):
        C.load(Runner(other), ck)
    f = io.BytesIO(ck.read_bytes())
    header, episode = pickle.load(f), f.read()  # the file: a header, then the pickled episode
    ck.write_bytes(pickle.dumps({**header, "code": "0" * 64}) + episode)
    with pytest.raises(C.CheckpointError, match="other swarm-sim code"):
        C.load(Runner(p), ck)
    ck.write_bytes(pickle.dumps(header) + episode[:len(episode) // 2])  # cut short
    with pytest.raises(C.CheckpointError, match="the file is damaged"):
        C.load(Runner(p), ck)
    ck.write_bytes(pickle.dumps(header) + episode)
    assert main(["resume", str(run), "--no-record"]) == whole.exit_code  # the same bytes resume
    ck.write_bytes(b"not a pickle")
    assert main(["resume", str(run), "--no-record"]) == 2
    assert "checkpoint.pkl: not a readable checkpoint" in capsys.readouterr().err
    ck.unlink()
    assert main(["resume", str(run)]) == 2
    assert "checkpoint.pkl: no checkpoint to resume from" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["run", "default", "--checkpoint-every", "0"])
    assert exc.value.code == 2 and "expected a positive number of seconds" in capsys.readouterr().err
