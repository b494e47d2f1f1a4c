"""Sweeps: the sweep file's validation, the grid's expansion, the statistics against scipy and
hand computations, and small sweeps of a two-USV scenario on both executors (local processes and
a local Ray cluster: the same table), with a diverging parameter value, a run over its time
limit, and a resumed sweep that redoes nothing."""

import csv
import json
import math

import numpy as np
import pytest
from scipy import stats as sps

from swarm_sim.cli import main
from swarm_sim.scenario import ScenarioError
from swarm_sim.sweeps import expand, load_sweep, run_sweep
from swarm_sim.sweeps.spec import SeriesReduction
from swarm_sim.sweeps.stats import mean_ci, paired, summarize
from swarm_sim.sweeps.worker import reduce_series

SCENARIO = """
name: pair
duration: 6.0
vehicles:
  calm:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10, params: {u_max: 1.5}}
    reference: {type: line, start: [0, 0, 0], heading_deg: 0, speed: 1.0}
    sensors: {position_noise: 0.1}
  wild:
    model: usv
    initial: {pos: [20, 0, null]}
disturbances:
  - {type: constant, vehicles: [wild], force: [10.0, 0, 0], start: 2.0}
checks:
  - {name: "calm tracks within 2 m", metric: tracking_error, vehicles: [calm], statistic: max, below: 2.0}
"""

SWEEP = """
name: small
scenario: pair.yaml
seeds: 2
axes:
  - {key: disturbances.0.force.0, name: push, values: [10.0, 1.0e+300]}
variants:
  slow: {}
  fast: {set: {vehicles.calm.controller.params.u_max: 2.5}}
collect:
  checks: true
  metrics: {sim_time: sim_time}
  series:
    calm_final: {series: "calm/tracking_error", reduce: final}
    worst_speed: {series: "*/vel_body", reduce: max, after: 1.0}
"""


@pytest.fixture
def files(tmp_path):
    (tmp_path / "pair.yaml").write_text(SCENARIO)
    (tmp_path / "small.yaml").write_text(SWEEP)
    return tmp_path


def _table(path):
    with open(path) as f:
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(f)]


# -- the file and the grid ------------------------------------------------------------------------
@pytest.mark.parametrize("change,key,words", [
    ("seedz: 3\n", "seedz", "unknown key"),
    ("axes: [{key: x, values: [1], linspace: [0, 1, 3]}]\n", "axes.0", "exactly one of"),
    ("seeds: 0\n", "seeds", "at least one"),
    ("axes: [{key: x, random: {low: 2, high: 1, count: 3}}]\n", "axes.0.random", "high must exceed low"),
])
def test_a_bad_sweep_file_names_the_key(files, change, key, words):
    path = files / "bad.yaml"
    base = SWEEP.replace("seeds: 2\n", "").replace("axes:\n  - {key: disturbances.0.force.0, name: push, "
                                                   "values: [10.0, 1.0e+300]}\n", "")
    path.write_text(base + change)
    with pytest.raises(ScenarioError) as err:
        load_sweep(path)
    assert err.value.file == str(path) and err.value.path.startswith(key), err.value
    assert words in err.value.message


def test_the_grid_is_every_variant_point_and_seed_with_the_keys_set(files):
    sweep, base = load_sweep(files / "small.yaml")
    runs = expand(sweep, base)
    assert len(runs) == 2 * 2 * 2 and len({r.id for r in runs}) == 8
    fast = [r for r in runs if r.variant == "fast" and r.point["push"] == 1e300]
    assert [r.seed for r in fast] == [0, 1]
    data = fast[0].resolved.data
    assert data["disturbances"][0]["force"] == [1e300, 0, 0]
    assert data["vehicles"]["calm"]["controller"]["params"]["u_max"] == 2.5 and data["seed"] == 0


def test_an_axis_key_the_scenario_refuses_is_caught_before_anything_runs(files):
    path = files / "typo.yaml"
    path.write_text(SWEEP.replace("params.u_max", "params.u_maxx"))
    assert main(["sweep", str(path), "--check"]) == 2
    with pytest.raises(ScenarioError, match=r"vehicles\.calm\.controller\.params"):
        run_sweep(*load_sweep(path), files / "out", progress=False)
    assert not (files / "out" / "runs.jsonl").exists()


def test_random_axes_are_drawn_from_the_sweep_seed(files):
    path = files / "r.yaml"
    path.write_text(SWEEP.replace("values: [10.0, 1.0e+300]",
                                  "random: {low: 1, high: 100, count: 4, log: true}"))
    a = [r.point["push"] for r in expand(*load_sweep(path))]
    b = [r.point["push"] for r in expand(*load_sweep(path))]
    assert a == b and len(set(a)) == 4 and all(1 <= x <= 100 for x in a)


# -- statistics -------------------------------------------------------------------------------------
def test_mean_and_confidence_interval_are_student_t_over_the_seeds():
    m, sd, lo, hi, n = mean_ci([1.0, 2.0, 3.0, 4.0, math.nan])
    half = sps.t.ppf(0.975, 3) * math.sqrt(5 / 3) / 2  # s = sqrt(5/3), sqrt(n) = 2
    assert (m, n) == (2.5, 4) and sd == pytest.approx(math.sqrt(5 / 3))
    assert (lo, hi) == pytest.approx((2.5 - half, 2.5 + half))


def test_paired_comparison_matches_scipy_on_the_same_seeds():
    rng = np.random.default_rng(0)
    a, b = rng.normal(1.0, 0.3, 12), rng.normal(1.2, 0.3, 12)
    rows = [{"variant": v, "seed": s, "status": "ok", "err": float(x[s])}
            for v, x in (("a", a), ("b", b)) for s in range(12)]
    rows.append({"variant": "b", "seed": 99, "status": "ok", "err": 5.0})  # unpaired: ignored
    (c,) = paired(rows, [], ["a", "b"])
    assert c["n"] == 12 and c["mean_difference"] == pytest.approx(np.mean(b - a))
    assert c["t_test_p"] == pytest.approx(sps.ttest_rel(b, a).pvalue)
    assert c["wilcoxon_p"] == pytest.approx(sps.wilcoxon(b - a).pvalue)
    s = {(r["variant"], r["value"]): r for r in summarize(rows, [])}
    assert s[("a", "err")]["mean"] == pytest.approx(np.mean(a)) and s[("b", "err")]["n"] == 13


def test_series_reductions():
    t = np.arange(0.0, 10.0, 1.0)
    ts = {"t": t, "u1/e": t.copy(), "u2/e": -2 * t, "gap": np.column_stack([t, t + 1])}
    assert reduce_series(ts, SeriesReduction(series="u*/e", reduce="max", after=2.0, before=5.0)) == 5.0
    assert reduce_series(ts, SeriesReduction(series="u*/e", reduce="min", across="min")) == -18.0
    assert reduce_series(ts, SeriesReduction(series="u*/e", absolute=True, reduce="final")) == 18.0
    assert reduce_series(ts, SeriesReduction(series="u1/e", reduce="rms")) == pytest.approx(
        math.sqrt(np.mean(t**2)))
    assert reduce_series(ts, SeriesReduction(series="gap", reduce="final")) == 10.0
    assert math.isnan(reduce_series(ts, SeriesReduction(series="nothing/*")))
    # finite: the share of samples that hold a value (0, 1, 2 and 7 s: 4 of 10; from 5 s: 1 of 5)
    ts["u1/holding"] = np.where(t < 3.0, 1.0, np.nan)
    ts["u1/holding"][7] = 1.0
    assert reduce_series(ts, SeriesReduction(series="u*/holding", reduce="finite")) == pytest.approx(0.4)
    assert reduce_series(ts, SeriesReduction(series="u*/holding", reduce="finite", after=5.0)) == 0.2


# -- whole sweeps ---------------------------------------------------------------------------------
def test_a_diverging_value_is_recorded_and_the_sweep_goes_on(files):
    out = files / "out"
    assert main(["sweep", str(files / "small.yaml"), "--out", str(out), "--workers", "2"]) == 1
    rows = _table(out / "results.csv")
    assert len(rows) == 8
    status = {(r["variant"], float(r["push"])): r["status"] for r in rows}
    assert status[("slow", 10.0)] in ("ok", "checks_failed") and status[("slow", 1e300)] == "diverged"
    diverged = [r for r in rows if r["status"] == "diverged"]
    assert len(diverged) == 4 and all("'wild'" in r["message"] for r in diverged)
    assert all(float(r["sim_time"]) < 2.5 for r in diverged)  # stopped at the blow-up (2 s)
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["statuses"]["diverged"] == 4 and meta["runs_finished"] == 8
    assert (out / "statistics.csv").exists() and (out / "comparisons.csv").exists()
    assert any(p.endswith(".png") for p in meta["plots"])


def test_a_resumed_sweep_redoes_nothing_and_finishes_what_is_missing(files):
    sweep, base = load_sweep(files / "small.yaml")
    out = files / "out"
    first = run_sweep(sweep, base, out, workers=2, progress=False)
    table = _table(out / "results.csv")
    assert first.ran == 8 and len(table) == 8
    again = run_sweep(sweep, base, out, workers=2, progress=False)
    assert again.ran == 0 and _table(out / "results.csv") == table
    lines = (out / "runs.jsonl").read_text().splitlines()
    (out / "runs.jsonl").write_text("\n".join(lines[:5]) + "\n" + lines[5][:20])  # interrupted: a torn line
    resumed = run_sweep(sweep, base, out, workers=2, progress=False)
    assert resumed.ran == 3 and _table(out / "results.csv") == table
    # the docs' table of an axis with variants: a row per point and variant, then each variant
    # against the first per point and value (benchmarks/sweep_reports.py)
    from pathlib import Path

    from tests.scripts import load_script

    reports = load_script(Path(__file__).resolve().parents[1] / "benchmarks" / "sweep_reports.py",
                          "sweep_reports_under_test")
    text = reports.axis_table(resumed, sweep).splitlines()
    assert text[0].startswith("| push | variant | `calm_final` | `worst_speed` | `sim_time` |")
    rows = [line for line in text if line.startswith("| 10 | ")]
    assert [r.split(" | ")[1] for r in rows[:2]] == ["slow", "fast"]
    assert "| push | value | fast - slow (paired) | t-test p |" in text
    assert sum(line.startswith("| 10 | `") for line in text) == 3  # one per collected value


def test_a_run_over_its_time_limit_is_recorded_as_timeout(files):
    path = files / "slow.yaml"
    path.write_text(SWEEP.replace("seeds: 2", "seeds: 1\nduration: 100000\ntime_limit: 1.0")
                    .replace("values: [10.0, 1.0e+300]", "values: [10.0]"))
    result = run_sweep(*load_sweep(path), files / "slow", workers=2, progress=False)
    assert [r["status"] for r in result.rows] == ["timeout", "timeout"]
    assert all("time limit" in r["message"] and 0 < r["sim_time"] < 100000 for r in result.rows)


@pytest.mark.slow
def test_local_processes_and_ray_give_the_same_table(files):
    pytest.importorskip("ray")
    sweep, base = load_sweep(files / "small.yaml")
    run_sweep(sweep, base, files / "local", workers=2, progress=False)
    run_sweep(sweep, base, files / "ray", workers=2, ray_address="local", progress=False)
    local, ray = _table(files / "local" / "results.csv"), _table(files / "ray" / "results.csv")
    assert local == ray  # every value, as written, bit for bit
    assert json.loads((files / "ray" / "sweep.json").read_text())["executor"] == "ray (local)"


def test_an_interrupted_sweep_keeps_what_finished_and_resumes_after_it(files):
    # Ctrl-C on a terminal reaches the sweep and its workers (the process group): exit 130, the
    # finished runs kept; run again, it does only the rest
    import os
    import signal
    import subprocess
    import sys
    import time

    path = files / "long.yaml"
    path.write_text(SWEEP.replace("seeds: 2", "seeds: 4\nduration: 40")
                    .replace("values: [10.0, 1.0e+300]", "values: [10.0]").replace("  fast: {set: "
                    "{vehicles.calm.controller.params.u_max: 2.5}}\n", ""))
    out = files / "long_out"
    # SIGINT back to its default in the child: a test run from a background job (`cmd &` in a
    # script) inherits it ignored, and Python then never raises KeyboardInterrupt
    proc = subprocess.Popen([sys.executable, "-m", "swarm_sim.cli", "sweep", str(path), "--out", str(out),
                             "--workers", "1"], start_new_session=True, stderr=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, env={**os.environ, "MUJOCO_GL": "disable"},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    log = out / "runs.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and not (log.exists() and log.read_text().count("\n") >= 1):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    assert proc.wait(60) == 130
    kept = log.read_text().count("\n")
    assert 1 <= kept < 4
    resumed = run_sweep(*load_sweep(path), out, workers=1, progress=False)
    assert resumed.ran == 4 - kept and len(resumed.rows) == 4
    assert all(r["status"] in ("ok", "checks_failed") for r in resumed.rows)


def _session_processes(sid: int) -> list[int]:
    """Pids of the live processes (not zombies) in session ``sid`` (from /proc)."""
    from pathlib import Path

    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":  # state, ppid, pgrp, session
            pids.append(int(stat.parent.name))
    return pids


def _cmdlines(pids) -> str:
    out = []
    for pid in pids:
        try:
            out.append(open(f"/proc/{pid}/cmdline").read().replace("\0", " "))
        except OSError:
            pass
    return "\n".join(out)


def _start_and_terminate(files, extra, wait_for_children: int, startup: float, marker: str = ""):
    """Start ``swarm-sim sweep`` in a session of its own, wait for its worker processes, send
    SIGTERM to the sweep alone (not its group, as `kill PID` does); returns (exit code, seconds
    until the last process of the session was gone, pids left)."""
    import os
    import signal
    import subprocess
    import sys
    import time

    path = files / "long.yaml"
    path.write_text(SWEEP.replace("seeds: 2", "seeds: 6\nduration: 600")
                    .replace("values: [10.0, 1.0e+300]", "values: [10.0]"))
    proc = subprocess.Popen([sys.executable, "-m", "swarm_sim.cli", "sweep", str(path), "--out",
                             str(files / "term_out"), *extra], start_new_session=True,
                            stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            env={**os.environ, "MUJOCO_GL": "disable"})
    deadline = time.time() + startup
    while time.time() < deadline and (len(_session_processes(proc.pid)) < 1 + wait_for_children
                                       or marker not in _cmdlines(_session_processes(proc.pid))):
        time.sleep(0.2)
    assert len(_session_processes(proc.pid)) >= 1 + wait_for_children, "the workers never started"
    time.sleep(2.0)  # the workers are inside their runs
    t0 = time.time()
    os.kill(proc.pid, signal.SIGTERM)
    code = proc.wait(30)
    while _session_processes(proc.pid) and time.time() - t0 < 30:
        time.sleep(0.1)
    return code, time.time() - t0, _session_processes(proc.pid)


def test_sigterm_to_a_sweep_stops_its_worker_processes(files):
    # before: the sweep exited at once (SIGTERM's default) and its two workers, reparented, went
    # on computing their 600-s runs
    code, took, left = _start_and_terminate(files, ["--workers", "2"], wait_for_children=2, startup=120)
    assert code == 130 and left == [] and took < 5.0, (code, took, left)
    sweep = json.loads((files / "term_out" / "sweep.json").read_text())
    assert sweep["interrupted"] is True
    resumed_todo = 6 - sweep["runs_finished"]
    assert resumed_todo == 6  # the runs cut short have no row: a resume runs them again


@pytest.mark.slow
def test_sigterm_to_a_sweep_on_a_local_ray_cluster_shuts_the_cluster_down(files):
    pytest.importorskip("ray")
    code, took, left = _start_and_terminate(files, ["--workers", "2", "--ray", "local"],
                                            wait_for_children=3, startup=180, marker="ray::run_one")
    assert code == 130 and left == [], (code, took, left)
    # Ray's own shutdown (raylet, GCS, workers) takes 2-4 s on a quiet 2-core machine and was
    # seen at 6.8 s beside a loaded test suite; what matters is that nothing is left running
    assert took < 15.0, took
