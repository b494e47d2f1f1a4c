"""Seeing a run: the figures of a short run (files, axes, the data they show), the recording's
blueprint read back from the file, a short video rendered headless (frames not blank; skipped
where there is no offscreen OpenGL), and the viewer's pacing (against a stand-in viewer)."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from swarm_sim.cli import main
from swarm_sim.evaluation import figures as F

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def run_dirs(tmp_path_factory):
    base = tmp_path_factory.mktemp("runs")
    a, b = base / "a", base / "b"
    main(["run", "usv_column_obstacles", "--out", str(a), "--duration", "8"])
    main(["run", "usv_column_obstacles", "--out", str(b), "--duration", "8", "--seed", "5", "--no-record"])
    return a, b


def test_plot_writes_every_figure_as_png_and_pdf(run_dirs, tmp_path):
    assert main(["plot", str(run_dirs[0]), str(run_dirs[1]), "--out", str(tmp_path)]) == 0
    stems = {p.stem for p in tmp_path.glob("*.png")}
    assert {"trajectories_top", "trajectories_3d", "errors", "commands", "separation_clearance"} <= stems
    assert {f"signals_{v}" for v in ("lead", "usv2", "usv3")} <= stems
    assert {p.stem for p in tmp_path.glob("*.pdf")} == stems
    assert all(p.stat().st_size > 5000 for p in tmp_path.glob("*.png"))


def test_the_figures_show_the_runs_data(run_dirs):
    runs = [F.Run(d) for d in run_dirs]
    ts = runs[0].ts
    top = F.trajectories_top(runs)
    ax = top.axes[0]
    lines = {ln.get_label(): ln for ln in ax.lines}
    p = ts["usv2/position"]
    got = lines["usv2 (a)"].get_xydata()
    np.testing.assert_allclose(got, p[:, :2])  # the trajectory as recorded, both runs overlaid
    assert "usv2 (b)" in lines
    assert len(ax.patches) >= 3  # the buoys and the pier, filled
    err = F.errors(runs)
    form = {ln.get_label(): ln for ln in err.axes[0].lines}
    np.testing.assert_allclose(form["usv3 (a)"].get_ydata(), ts["usv3/formation_error"])
    cmd = F.commands(runs)
    assert len(cmd.axes) == 3 and len(cmd.axes[1].lines) == 2 * ts["usv2/ctrl"].shape[1]
    sep = F.separation_clearance(runs)
    closest = sep.axes[0].lines[0].get_ydata()
    gaps = np.where(np.eye(3, dtype=bool)[None], np.inf, ts["separation"])
    np.testing.assert_allclose(closest, gaps.reshape(len(ts["t"]), -1).min(1))
    assert F.signals(runs, "usv2").axes[0].get_ylabel() in runs[0].signals("usv2")


def test_plot_refuses_a_folder_that_is_not_a_run(tmp_path):
    assert main(["plot", str(tmp_path)]) == 2


def test_the_recording_carries_its_blueprint(run_dirs):
    import rerun.chunk as rc

    reader = rc.RrdReader(run_dirs[0] / "recording.rrd")
    views = set()  # (name, origin) of every view
    for chunk in reader.stream(store=reader.blueprints()[0]):
        rb = chunk.to_record_batch()
        if "ViewBlueprint:display_name" in rb.schema.names:
            views.add((rb.column("ViewBlueprint:display_name").to_pylist()[0][0],
                       rb.column("ViewBlueprint:space_origin").to_pylist()[0][0]))
    assert {("3-D", "world"), ("events", "events"), ("formation and tracking errors (m)", "telemetry/errors"),
            ("heading errors (rad)", "telemetry/heading_errors")} <= views
    # per vehicle one axis per actuator (setpoint and state together) and one per controller signal
    for vid in ("lead", "usv2", "usv3"):
        for prop in ("prop_left", "prop_right"):
            assert (prop, f"telemetry/{vid}/actuators/{prop}") in views
    assert ("cross_track_error", "telemetry/usv2/signals/cross_track_error") in views
    rows = {}
    for chunk in reader.stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    assert "/world/surface" in rows and "/world/usv2/label" in rows
    assert "/telemetry/errors/usv2/formation" in rows
    prop = "/telemetry/usv2/actuators/prop_left"
    assert {f"{prop}/state", f"{prop}/setpoint"} <= set(rows)


def test_a_short_video_rendered_headless_is_not_blank(tmp_path):
    out = tmp_path / "run.mp4"
    code = (f"from swarm_sim.video import render\n"
            f"r = render('usv_column_obstacles', {str(out)!r}, 'chase', duration=2.0, fps=10,\n"
            "           width=160, height=96)\n"
            "print(r['frames'], r['std'].min())")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                         env={**os.environ, "MUJOCO_GL": "egl"}, timeout=300)
    no_gl = ("EGL" in res.stderr or "OpenGL" in res.stderr or "libGL" in res.stderr
             or "gladLoad" in res.stderr)
    if res.returncode != 0 and no_gl:
        pytest.skip(f"no offscreen OpenGL here: {res.stderr.strip().splitlines()[-1][:200]}")
    assert res.returncode == 0, res.stderr
    frames, std = res.stdout.split()
    assert int(frames) == 21 and float(std) > 5.0  # 0..2 s at 10 fps; texture, not one colour
    import imageio.v2 as imageio

    video = np.array([f for f in imageio.get_reader(out)])
    assert video.shape == (21, 96, 160, 3)
    assert video.std(axis=(1, 2, 3)).min() > 5.0 and np.abs(np.diff(video.astype(float), axis=0)).max() > 0


class _Viewer:
    """Stands in for mujoco's passive viewer: closes after ``polls`` looks at it."""

    def __init__(self, polls):
        self.polls, self.synced = polls, 0

    def is_running(self):
        self.polls -= 1
        return self.polls >= 0

    def sync(self):
        self.synced += 1

    def lock(self):
        import contextlib

        return contextlib.nullcontext()


def test_the_viewer_runs_at_the_asked_speed_and_pauses():
    from swarm_sim.runtime import prepare
    from swarm_sim.runtime.loop import Runner
    from swarm_sim.viewer import REFRESH_HZ, Pacer

    # as swarm_sim.viewer.view builds it: the runner returns at least at the refresh rate (its
    # vessels tick natively, inside MuJoCo's step, and would let it sleep to the run's end)
    runner = Runner(prepare("usv_column_obstacles", duration=5.0), frame_rate=REFRESH_HZ)
    runner.reset()
    now = [0.0]
    slept = []

    def sleep(dt):
        slept.append(dt)
        now[0] += dt

    pacer = Pacer(runner, speed=2.0)
    steps = pacer.run(_Viewer(10_000), clock=lambda: now[0], sleep=sleep)
    assert runner.done and steps > 0
    assert now[0] == pytest.approx(5.0 / 2.0, abs=0.05)  # 5 s of simulation at twice real time
    runner.reset()
    pacer = Pacer(runner)
    pacer.key(Pacer.SPACE)
    assert pacer.paused
    pacer.key(Pacer.RIGHT)  # one instant while paused
    pacer.run(_Viewer(50), clock=lambda: now[0], sleep=sleep)  # paused: one instant, then waits
    assert 0.0 < runner.time <= 1.0 / REFRESH_HZ + 1e-9  # one instant: the next refresh at most


@pytest.mark.parametrize("n", [1, 999, 1000, 1001, 36001])
def test_a_trail_is_bounded_evenly_spaced_and_ends_at_the_vehicle(n):
    # reference (closed form): after n points with room for 1000, the kept ones are the
    # multiples of the smallest power-of-two stride s with ceil(n / s) <= 1000, then the newest
    from swarm_sim.recording import Trail

    trail = Trail(1000)
    for i in range(n):
        trail.add([i, 0.0, 0.0])
    s = 1
    while -(-n // s) > 1000:
        s *= 2
    expected = list(range(0, n, s)) + ([n - 1] if (n - 1) % s else [])
    assert trail.points()[:, 0].tolist() == expected and len(expected) <= 1001
