"""Scenario runs end to end: outputs, recordings, determinism, divergence, CLI exit codes."""

import json
from pathlib import Path

import numpy as np
import pytest

from swarm_sim.cli import main
from swarm_sim.evaluation.compare import compare
from swarm_sim.runtime import Runner, execute, prepare
from swarm_sim.scenario import load_scenario
from swarm_sim.scenarios import SCENARIOS_DIR, shipped

SCENARIOS = list(shipped().values())


def strict_json(path: Path) -> dict:
    def no_nan(x):
        raise ValueError(f"non-standard JSON constant {x}")
    return json.loads(path.read_text(), parse_constant=no_nan)


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_every_scenario_runs_a_short_horizon(path, tmp_path):
    # the CI variant of each scenario: its first 4 s, all outputs written
    code = main(["run", str(path), "--out", str(tmp_path), "--duration", "4"])
    assert code in (0, 1)  # ran (checks over a 4 s horizon may not hold yet)
    s = strict_json(tmp_path / "summary.json")
    assert s["status"] in ("ok", "checks_failed") and s["sim_time"] == pytest.approx(4.0)
    assert (tmp_path / "recording.rrd").stat().st_size > 1000
    ts = np.load(tmp_path / "timeseries.npz")
    scenario = load_scenario(path)
    for vid in scenario.vehicles:
        pos = ts[f"{vid}/position"]
        assert pos.shape == (ts["t"].size, 3) and np.isfinite(pos).all()
    assert ts["t"][-1] == pytest.approx(4.0)


def test_recording_holds_the_entity_layout(tmp_path):
    import rerun.chunk as rc

    main(["run", str(SCENARIOS_DIR / "usv_column_obstacles.yaml"), "--out", str(tmp_path),
          "--duration", "3"])
    rows, times = {}, {}
    for chunk in rc.RrdReader(tmp_path / "recording.rrd").stream():
        e = chunk.entity_path
        rows[e] = rows.get(e, 0) + chunk.num_rows
        rb = chunk.to_record_batch()
        if "sim_time" in rb.schema.names:
            t = rb.column("sim_time").cast("int64").to_numpy() * 1e-9  # ns durations
            times[e] = (min(times.get(e, (np.inf,))[0], t.min()), max(times.get(e, (0, -np.inf))[1], t.max()))
    for vid in ("lead", "usv2", "usv3"):
        assert rows[f"/world/{vid}"] == 61  # 3 s at 20 Hz, both ends included
        assert f"/world/{vid}/mesh" in rows and f"/world/trails/{vid}" in rows
        assert f"/telemetry/{vid}/signals/heading_error" in rows
        assert times[f"/world/{vid}"] == pytest.approx((0.0, 3.0))
    for vid in ("usv2", "usv3"):
        assert rows[f"/world/slots/{vid}"] == 61 + 1  # the samples and the static colour and size
    for name in ("buoy_north", "buoy_south", "pier"):
        assert f"/world/obstacles/{name}" in rows


def test_encounters_are_events_in_summary_and_recording(tmp_path):
    import rerun.chunk as rc

    data = {"name": "encounter", "duration": 6.0,
            "vehicles": {"auv": {"model": "remus100", "initial": {"pos": [0, 0, -10],
                                                                   "vel_body": [1.5, 0, 0]},
                                 "overrides": {"displaced_volume": 0.029591},
                                 "controller": {"type": "auv_los_pid", "rate": 10}}},
            "environment": {"water_density": 1030.0},
            "reference": {"type": "line", "start": [0, 0, -10], "speed": 1.5},
            "obstacles": [{"name": "rock", "type": "sphere", "pos": [5, 3, -10], "radius": 1.0,
                           "detection_radius": 4.0, "safety_radius": 1.0}]}
    result = execute(prepare(data), tmp_path)
    texts = [e["text"] for e in result.summary["events"]]
    assert any("detection radius of rock" in t for t in texts), texts
    logged = [c.entity_path for c in rc.RrdReader(tmp_path / "recording.rrd").stream()]
    assert "/events/encounters" in logged and "/events/markers" in logged
    clearance = result.summary["metrics"]["obstacle_clearance"]["rock"]["min"]
    # passing the rock 3 m abeam on a straight line: 3 - 1 (rock) - 1 (vehicle radius) = 1 m,
    # less any tracking error of the baseline (a few cm here)
    assert clearance == pytest.approx(1.0, abs=0.1)


def test_same_seed_is_bit_identical_and_seeds_matter():
    plan = prepare("default", duration=3.0)
    runner = Runner(plan)

    def run(seed):  # one runner, reset with each seed (a fresh episode each time)
        runner.reset(seed)
        return execute(plan, record=False, runner=runner).timeseries

    a, b, c = run(1), run(1), run(2)
    for key in a:
        assert np.array_equal(a[key], b[key], equal_nan=True), key
    assert not np.array_equal(a["usv1/position"], c["usv1/position"])  # sensor noise differs


def test_diverging_run_exits_3_and_keeps_its_outputs(tmp_path):
    path = tmp_path / "diverge.yaml"
    path.write_text("""
name: diverge
duration: 10.0
vehicles:
  calm: {model: usv, initial: {pos: [0, 0, null]}}
  wild: {model: usv, initial: {pos: [20, 0, null]}}
disturbances:
  - {type: constant, vehicles: [wild], force: [1.0e+300, 0, 0], start: 2.0}
""")
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out)]) == 3
    s = strict_json(out / "summary.json")
    assert s["status"] == "diverged"
    assert "'wild'" in s["message"] and "t = 2.0" in s["message"]
    ts = np.load(out / "timeseries.npz")
    assert ts["t"][-1] == pytest.approx(2.0, abs=0.06)  # everything up to the blow-up is kept
    assert np.isfinite(ts["calm/position"]).all()
    assert (out / "recording.rrd").stat().st_size > 1000


def test_cli_exit_codes(tmp_path, capsys):
    good = SCENARIOS_DIR / "default.yaml"
    assert main(["validate", str(good)]) == 0
    bad = Path(__file__).parent / "broken_scenarios" / "unknown_model.yaml"
    assert main(["validate", str(bad)]) == 2
    assert "vehicles.usv1.model" in capsys.readouterr().err
    assert main(["run", str(bad)]) == 2
    failing = tmp_path / "fail.yaml"
    failing.write_text("""
name: fail
duration: 1.0
vehicles:
  usv1: {model: usv, initial: {pos: [0, 0, null]}}
checks:
  - {name: impossible, metric: speed, statistic: max, above: 100.0}
""")
    assert main(["run", str(failing), "--out", str(tmp_path / "f"), "--no-record"]) == 1
    assert not (tmp_path / "f" / "recording.rrd").exists()
    s = strict_json(tmp_path / "f" / "summary.json")
    assert s["checks"][0]["passed"] is False and s["status"] == "checks_failed"
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "usv_los_pid" in out and "remus100" in out and "default " in out


def test_seed_and_duration_overrides(tmp_path):
    code = main(["run", str(SCENARIOS_DIR / "default.yaml"), "--out", str(tmp_path),
                 "--duration", "1.5", "--seed", "42", "--no-record"])
    assert code in (0, 1)
    s = strict_json(tmp_path / "summary.json")
    assert s["seed"] == 42 and s["sim_time"] == pytest.approx(1.5)


def test_mesh_obstacle_from_a_file(tmp_path):
    import trimesh

    rock = trimesh.creation.box(extents=[2.0, 2.0, 2.0])
    rock.export(tmp_path / "rock.stl")
    (tmp_path / "s.yaml").write_text("""
name: meshrock
duration: 1.0
vehicles:
  u: {model: usv, initial: {pos: [0, 0, null]}, radius: 1.0}
obstacles:
  - {name: rock, type: mesh, file: rock.stl, pos: [10, 0, 0], detection_radius: 9.0}
""")
    r = execute(prepare(tmp_path / "s.yaml"), tmp_path / "out")
    # the rock's face is 9 m from the USV's origin, less its 1 m radius: 8 m (k-d tree samples
    # of the surface, ~0.1 m apart on this small mesh)
    assert r.summary["metrics"]["obstacle_clearance"]["rock"]["min"] == pytest.approx(8.0, abs=0.1)
    assert any("detection radius of rock" in e["text"] for e in r.summary["events"])
    model = r.runner.world.model
    names = [model.geom(i).name for i in range(model.ngeom)]
    assert "obstacle_rock" in names  # a collision geom in the MuJoCo world


def test_compare_builds_a_table_from_run_folders(tmp_path, capsys):
    out = tmp_path / "run"
    main(["run", str(SCENARIOS_DIR / "default.yaml"), "--out", str(out), "--duration", "3",
          "--no-record"])
    assert main(["compare", str(out), "--json", str(tmp_path / "c.json"), "--markdown",
                 str(tmp_path / "c.md")]) == 0
    text = capsys.readouterr().out
    assert "| run |" in text and "usv_los_pid" in text
    assert text.endswith((tmp_path / "c.md").read_text())  # the same table, for docs
    rows = json.loads((tmp_path / "c.json").read_text())
    # a 3 s run of a scenario whose steady window starts at 45 s has no 'after' statistics
    assert rows[0]["run"] == "default" and rows[0]["force_x_mean"] is None
    assert rows[0]["rms_after_m"] is None
    summary = json.loads((out / "summary.json").read_text())
    # the 3 s run ends before the windows of two checks (after 10 s, after 45 s): not evaluated
    done = [c for c in summary["checks"] if c["evaluated"]]
    skipped = len(summary["checks"]) - len(done)
    assert skipped > 0 and all(c["passed"] is None for c in summary["checks"] if not c["evaluated"])
    passed = sum(c["passed"] for c in done)
    assert rows[0]["checks_passed"] == f"{passed}/{len(done)} ({skipped} not evaluated)"
    # the links' columns, from the summary's counts
    msgs = summary["metrics"]["messages"]
    assert rows[0]["messages_per_s"] == msgs["networks"]["comms"]["messages_per_second"] > 0
    assert rows[0]["delivered_fraction"] == msgs["delivered"] / msgs["sent"]
    # a window that holds samples
    data = load_scenario("default").model_dump()
    data["formation"]["evaluate_after"] = 1.0
    execute(prepare(data, duration=3.0), tmp_path / "w", record=False)
    row = compare([tmp_path / "w"])[0]
    assert row["force_x_mean"] > 0 and row["rms_after_m"] > 0
    assert main(["compare", str(tmp_path / "missing")]) == 2


def test_hub_relays_references_over_the_acoustic_link(tmp_path):
    # the AUV does not know its reference: the USV hub sends it once a second through water
    # (0.3 s processing + range / 1500 m/s); the AUV dead-reckons the newest one it heard
    data = {
        "name": "relay", "duration": 3.05, "physics": {"timestep": 0.01},
        "environment": {"water_density": 1030.0},
        "vehicles": {
            "hub": {"model": "usv", "initial": {"pos": [0.0, 0.0, None]}},
            "auv": {"model": "remus100", "overrides": {"displaced_volume": 0.029591},
                    "initial": {"pos": [0.0, 0.0, -300.0], "vel_body": [1.5, 0, 0]},
                    "reference_via": "hub",
                    "reference": {"type": "segments", "start": [15.0, 0.0, -300.0],
                                  "segments": [{"speed": 1.5, "yaw_rate": 0.02, "pitch": -0.1}]},
                    "controller": {"type": "remus_virtual_school", "rate": 20}}},
        "communication": {"topology": "star", "hub": "hub", "delay": 0.3, "sound_speed": 1500.0,
                          "interval": 1.0},
        "recording": {"enabled": False},
    }
    plan = prepare(data)
    runner = Runner(plan)
    runner.reset()
    auv = runner.agents["auv"]
    assert auv.target(0.0, runner.comms.inbox["auv"]) is None  # nothing heard yet: hold
    res = execute(plan, tmp_path, runner=runner)
    assert res.status == "ok"
    held = res.timeseries["auv/signal/holding"]
    t = res.timeseries["t"]
    heard = t[np.isnan(held)][0]
    assert heard == pytest.approx(0.3 + 300.0 / 1500.0, abs=0.06)  # first relay, at a 20 Hz tick
    msg = runner.comms.inbox["auv"]["hub"]
    assert msg.t_sent == pytest.approx(2.0)  # the 3 s message is still in the water at 3.05 s
    now = runner.time
    truth = plan.paths["auv"](now)
    relayed = auv.target(now, runner.comms.inbox["auv"])
    assert np.linalg.norm(relayed.position - truth.position) < 1e-3  # 2nd-order dead reckoning
    assert runner.comms.sent == 2 * 4  # 4 slots (0, 1, 2, 3 s) each way on the star
