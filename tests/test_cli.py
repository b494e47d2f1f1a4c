"""The command line as a user calls it: every command at its own defaults, what a bug in any
command leaves behind (exit 4 and a traceback in a log file), Ctrl-C and SIGTERM while a run
starts, the compile notice of ``validate``, ``--version``, ``run --help`` and ``list``."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from swarm_sim.cli import main

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).parent / "swarm-sim"  # the console script pip installed


def _cli(args, cwd, env=None, timeout=300):
    command = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "swarm_sim.cli"]
    return subprocess.run(command + list(args), cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, **(env or {})})


def test_version_names_swarm_sim_and_its_engines(tmp_path):
    import mujoco

    import swarm_sim

    out = _cli(["--version"], tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith(f"swarm-sim {swarm_sim.__version__} (mujoco {mujoco.__version__},")
    assert "numba" in out.stdout and "rerun-sdk" in out.stdout


def test_run_help_gives_the_exit_codes_and_the_output_files(tmp_path):
    out = _cli(["run", "--help"], tmp_path).stdout
    for code in ("0 ", "1 ", "2 ", "3 ", "4 ", "130"):
        assert f"\n  {code}" in out, code
    for name in ("summary.json", "timeseries.npz", "resolved.yaml", "recording.rrd", "checkpoint.pkl",
                 "error.log"):
        assert name in out, name
    assert "not evaluated" in out


def test_render_at_its_own_defaults_writes_a_960_by_540_video(tmp_path):
    # before: the default frame (960 x 540) was larger than the model's offscreen framebuffer
    # (640 x 480) and the command crashed; the test rendered through the function at 640 x 480.
    # Every option at its default except --duration (the scenario's 90 s would take minutes).
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}  # the command picks egl itself
    command = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "swarm_sim.cli"]
    res = subprocess.run(command + ["render", "default", "--out", "v.mp4", "--duration", "1"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300, env=env)
    if res.returncode == 2 and "offscreen rendering needs OpenGL" in res.stderr:
        pytest.skip(res.stderr.strip().splitlines()[-1][:200])
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("26 frames at 25 fps")  # 0..1 s at the default 25 fps
    import imageio.v2 as imageio

    frames = [f for f in imageio.get_reader(tmp_path / "v.mp4")]
    assert len(frames) == 26 and frames[0].shape == (540, 960, 3)
    assert min(f.std() for f in frames) > 5.0  # a scene, not one colour


def test_view_without_a_display_says_so(tmp_path):
    env = {"DISPLAY": "", "WAYLAND_DISPLAY": ""}
    res = _cli(["view", "default"], tmp_path, env=env)
    assert res.returncode == 2 and "needs a display" in res.stderr and "Traceback" not in res.stderr


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run is not installed")
def test_view_at_its_own_defaults_on_a_virtual_screen(tmp_path):
    # real time at --speed 1 (its default): 2 s of the default scenario in a real window
    command = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "swarm_sim.cli"]
    res = subprocess.run(["xvfb-run", "-a", *command, "view", "default", "--duration", "2"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr


# -- a bug in any command -----------------------------------------------------------------------
def _boom(*args, **kwargs):
    raise RuntimeError("an internal failure planted by the test")


def _sweep_file(tmp_path):
    return str(ROOT / "sweeps" / "seed000_controllers.yaml")


def _resumable(tmp_path):
    run = tmp_path / "stopped"
    run.mkdir()
    shutil.copy(ROOT / "scenarios" / "usv_station_keeping.yaml", run / "resolved.yaml")
    (run / "checkpoint.pkl").write_bytes(b"not read: the run breaks first")
    return str(run)


# (command line, what to break, where the log must be: "out" = the command's output folder)
BUGS = {
    "run": (lambda p: ["run", "usv_station_keeping", "--out", str(p / "out"), "--duration", "1"],
            "swarm_sim.runtime.Runner", "out"),
    "resume": (lambda p: ["resume", _resumable(p)], "swarm_sim.runtime.execute", "stopped"),
    "validate": (lambda p: ["validate", "usv_station_keeping"], "swarm_sim.runtime.validate", None),
    "render": (lambda p: ["render", "default", "--out", str(p / "out" / "v.mp4")],
               "swarm_sim.video.render", "out"),
    "view": (lambda p: ["view", "default"], "swarm_sim.viewer.view", None),
    "sweep": (lambda p: ["sweep", _sweep_file(p), "--out", str(p / "out")],
              "swarm_sim.sweeps.run_sweep", "out"),
    "plot": (lambda p: ["plot", str(p), "--out", str(p / "out")], "swarm_sim.evaluation.figures.write",
             "out"),
    "compare": (lambda p: ["compare", str(p)], "swarm_sim.evaluation.compare.compare", None),
    "list": (lambda p: ["list"], "swarm_sim.catalog.scenarios", None),
    "smoke": (lambda p: ["smoke", str(p)], "swarm_sim.smoke.collect", None),
}


@pytest.mark.parametrize("command", sorted(BUGS))
def test_a_bug_in_any_command_exits_4_with_the_traceback_in_a_log(command, tmp_path, monkeypatch, capsys):
    # before: render, view, sweep, plot, compare and resume ended in a raw traceback
    argv, target, where = BUGS[command]
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("DISPLAY", ":0")  # view looks for a display before it opens anything
    module, name = target.rsplit(".", 1)
    monkeypatch.setattr(f"{module}.{name}", _boom)
    assert main(argv(tmp_path)) == 4
    err = capsys.readouterr().err
    log = tmp_path / where / "error.log" if where else tmp_path / "swarm-sim-error.log"
    assert log.is_file(), err
    assert "RuntimeError: an internal failure planted by the test" in log.read_text()
    assert "Traceback" in log.read_text() and "Traceback" not in err
    assert str(log.resolve()) in err and "bug in swarm-sim" in err


# -- signals while a run starts ------------------------------------------------------------------
NOTICE = "compiling swarm-sim's native physics step"


class _Started:
    """A command started with an empty numba cache (so the native step compiles, ~30-100 s),
    its stderr collected by a thread."""

    def __init__(self, args, tmp_path):
        import threading

        env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
        command = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "swarm_sim.cli"]
        self.proc = subprocess.Popen(command + args, cwd=tmp_path, env=env, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE, text=True, start_new_session=True,
                                     preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        self.lines: list[str] = []
        self.reader = threading.Thread(target=lambda: self.lines.extend(self.proc.stderr), daemon=True)
        self.reader.start()

    def said(self, text: str, within: float) -> bool:
        deadline = time.time() + within
        while time.time() < deadline and self.proc.poll() is None:
            if any(text in line for line in self.lines):
                return True
            time.sleep(0.1)
        return any(text in line for line in self.lines)

    def stop(self, sig=signal.SIGKILL) -> tuple[int, list[str]]:
        self.proc.send_signal(sig)
        code = self.proc.wait(60)
        self.reader.join(10)
        return code, [line.rstrip("\n") for line in self.lines]


def test_validate_says_it_is_compiling_the_native_step(tmp_path):
    # before: validate sat silent for ~100 s on a new install
    started = _Started(["validate", "default"], tmp_path)
    assert started.said(NOTICE, within=20), started.lines
    started.stop()


def test_a_signal_once_the_command_is_done_leaves_its_exit_code(tmp_path):
    # Ctrl-C after a run had written everything, while the interpreter tore down (its exit
    # handlers, its threads, the native libraries unloading), killed the process by SIGINT: exit
    # -2 instead of the run's code (seen at random moments on seed 004's silent wreck). The
    # command, run as the process itself, ignores SIGINT and SIGTERM from the moment its code is
    # known; called with arguments (from Python) it leaves the handlers as they were.
    # Reference: a signal sent to the process itself then, and the exit code of validate (0).
    probe = ("import os, signal, sys\n"
             "from swarm_sim.cli import main\n"
             "sys.argv = ['swarm-sim', 'validate', 'usv_station_keeping']\n"
             "code = main()\n"
             "os.kill(os.getpid(), signal.SIGINT)\n"
             "os.kill(os.getpid(), signal.SIGTERM)\n"
             "sys.exit(code)\n")
    res = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, capture_output=True, text=True,
                         timeout=300, env={**os.environ, "MUJOCO_GL": "disable"},
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert res.returncode == 0, res.stderr
    assert "KeyboardInterrupt" not in res.stderr
    previous = signal.getsignal(signal.SIGINT)
    assert main(["validate", "usv_station_keeping"]) == 0
    assert signal.getsignal(signal.SIGINT) is previous


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_while_the_native_step_compiles_exits_130_in_one_line(sig, tmp_path):
    # before: Ctrl-C ended the process by the signal with a raw traceback
    started = _Started(["run", "default", "--out", "r"], tmp_path)
    assert started.said(NOTICE, within=20), started.lines
    code, err = started.stop(sig)
    assert code == 130, err
    assert err[-1].startswith("swarm-sim run: interrupted by") and "Traceback" not in "\n".join(err)
    assert not (tmp_path / "r" / "summary.json").exists()  # nothing ran; no half-written folder


def test_an_interrupt_swallowed_by_a_library_callback_still_exits_130(tmp_path, monkeypatch, capsys):
    # seen once: Ctrl-C landed while numba's compiler was inside its caching callback into
    # Python; the callback swallowed the KeyboardInterrupt and numba then failed with
    # "RuntimeError: no compiled object yet", which the command line took for a bug (exit 4)
    import swarm_sim.cli as cli

    def interrupted_compile(*args, **kwargs):
        try:
            signal.raise_signal(signal.SIGINT)  # through the command line's own handler
        except KeyboardInterrupt:
            pass  # what the library callback does with it
        raise RuntimeError("no compiled object yet for <Library 'disturbance_wrench'>")

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(cli, "_INTERRUPTED", [])
    monkeypatch.setattr("swarm_sim.runtime.validate", interrupted_compile)
    # Ctrl-C as from a terminal: a test run started as a background job inherits SIGINT ignored,
    # which the command line leaves as it is (then raise_signal does nothing and this exits 4)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        assert main(["validate", "usv_station_keeping"]) == 130
    finally:
        signal.signal(signal.SIGINT, previous)
    err = capsys.readouterr().err
    assert err.strip() == "swarm-sim validate: interrupted by SIGINT (Ctrl-C) before it had written anything"
    assert not (tmp_path / "swarm-sim-error.log").exists()


# -- checks past the end -------------------------------------------------------------------------
def test_a_check_whose_window_starts_after_the_end_is_not_evaluated(tmp_path):
    # before: `swarm-sim run default --duration 20` reported "after 45 s" as a failure (nan), exit 1
    val = _cli(["validate", "default", "--duration", "20"], tmp_path)
    assert val.returncode == 0 and "will not be evaluated" in val.stderr and "checks." in val.stderr
    res = _cli(["run", "default", "--duration", "20", "--out", "r", "--no-record"], tmp_path)
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    late = [c for c in summary["checks"] if c["after"] > 20]
    early = [c for c in summary["checks"] if c["after"] <= 20]
    assert late and all(c["evaluated"] is False and c["passed"] is None for c in late)
    assert all("[SKIP] " + c["name"] + ": not evaluated" in res.stdout for c in late)
    assert all(c["evaluated"] is True for c in early)
    failed = [c for c in early if c["passed"] is False]
    assert summary["status"] == ("checks_failed" if failed else "ok")
    assert res.returncode == (1 if failed else 0), res.stdout


# -- list ----------------------------------------------------------------------------------------
def test_list_gives_one_clean_line_each_with_where_it_comes_from(tmp_path):
    out = _cli(["list"], tmp_path, env={"COLUMNS": "120"}).stdout.splitlines()
    body = [line for line in out if line.startswith("  ")]
    assert body and all(len(line) <= 120 for line in body), max(body, key=len)
    assert not any("`" in line for line in body)  # no reST markup
    for line in body:
        text = line.rsplit("  [", 1)[0]
        assert line.endswith("]") and ("[built-in" in line or "[installed" in line), line
        if text.endswith("..."):
            assert text[-4] == " "  # cut at a word: "word ...", never "wor..."
    assert any(line.split()[0] == "seed002_remus_school_seamount_paper_gains" for line in body)


def test_list_long_and_list_kind_name_give_the_whole_text(tmp_path):
    from swarm_sim.catalog import plain
    from swarm_sim.scenario import load_scenario
    from swarm_sim.scenarios import shipped

    whole = " ".join(plain(load_scenario(shipped()["mission_search"]).description).split())
    one = _cli(["list", "scenarios", "mission_search"], tmp_path)
    assert one.returncode == 0 and " ".join(one.stdout.split()[3:]) == whole
    long = _cli(["list", "scenarios", "--long"], tmp_path, env={"COLUMNS": "100"}).stdout
    assert whole in " ".join(long.split())
    missing = _cli(["list", "scenarios", "no_such"], tmp_path)
    assert missing.returncode == 2 and "no scenario named 'no_such'" in missing.stderr
