"""Faults as scenario events: each against a reference run in the test.

References: the same vehicle commanded what the fault leaves of its actuators (a propeller lost
is a propeller at rest, bit for bit; a stuck fin is a fin commanded to that angle); the USV's
steady speed 2 f k n^2 / |X_u| under thrust at the fraction f (its linear damping, the model's
README); the true state less what the vehicle reports (a bias, a drift, a dead reckoning);
message counts per tick and receiver; an uninterrupted run for a resumed one.
"""

import json
import math
import warnings

import numpy as np
import pytest

from swarm_sim import Environment, PhysicsOptions, VehicleSpec, World
from swarm_sim.runtime import Runner, execute, prepare
from swarm_sim.scenario import ScenarioError
from tests.test_checkpoint import _whole_and_resumed


def usv_run(faults, duration=30.0, speeds=(80.0, 80.0), **extra):
    """One USV from rest at fixed propeller speeds (an open-loop law) with these faults."""
    return {"name": "usv_fault", "duration": duration, "physics": {"timestep": 0.005},
            "vehicles": {"usv": {"model": "usv", "initial": {"pos": [0.0, 0.0, None]},
                                 "controller": {"type": "trial_turning", "rate": 20.0, "params": {
                                     "speed": speeds[0], "angle": 0.0, "execute_at": 1.0}}}},
            "faults": faults, **extra}


def run(scenario, out=None, record=False):
    return execute(prepare(scenario), out, record=record)


def run_until(scenario, t_end: float, every=None):
    """A Runner stepped to t_end (s); every(runner) called after each instant's observations
    and broadcasts (before its commands and the step), its returns collected."""
    runner = Runner(prepare(scenario))
    runner.reset()
    out = []
    while runner.time < t_end - 1e-9:
        runner.begin_instant()
        if every is not None:
            out.append(every(runner))
        runner.end_instant()
    return runner, out


def test_a_lost_propeller_is_a_propeller_at_rest_bit_for_bit():
    # the programme keeps commanding 80 rad/s; from 5 s the left propeller pushes nothing. The
    # reference: a World whose left propeller is stopped dead at 5 s (no thrust, no torque)
    res = run(usv_run([{"type": "thruster", "vehicle": "usv", "actuator": "prop_left", "at": 5.0}],
                      duration=20.0))
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None))], Environment(),
                  PhysicsOptions(timestep=0.005))
    world.command("usv", propeller_speeds=[80.0, 80.0])
    world.step(1000)  # 5 s
    world.command("usv", propeller_speeds=[0.0, 80.0])
    v = world.vehicle("usv")
    world.data.act[v.act_adr[v.actuator_names.index("prop_left")]] = 0.0
    world.step(3000)
    s = world.state("usv")
    ts = res.timeseries
    assert np.array_equal(ts["usv/position"][-1], s.position)
    assert np.array_equal(ts["usv/vel_body"][-1], s.vel_body)
    assert res.summary["faults"][0]["onset"] == pytest.approx(5.0)
    assert res.summary["events"][0]["text"] == "fault: usv: prop_left lost"


def test_a_degraded_pair_of_propellers_gives_the_steady_speed_of_its_thrust():
    # both propellers at 40 %: the steady speed 2 f k n^2 / |X_u| (linear surge damping)
    f, n, k, X_u = 0.4, 80.0, 0.01108, 77.55
    res = run(usv_run([{"type": "thruster", "vehicle": "usv", "actuator": a, "fraction": f, "at": 0.0}
                       for a in ("prop_left", "prop_right")], duration=40.0))
    u = res.timeseries["usv/vel_body"][-1, 0]
    assert u == pytest.approx(2 * f * k * n * n / X_u, rel=2e-3)  # measured 0.1 % (0.731 m/s)


def remus_run(faults, rudder=0.0, duration=20.0):
    return {"name": "remus_fault", "duration": duration,
            "vehicles": {"auv": {"model": "remus100", "initial": {"pos": [0.0, 0.0, -20.0],
                                                                   "vel_body": [1.5, 0, 0]},
                                 "controller": {"type": "trial_turning", "rate": 20.0, "params": {
                                     "helm": "rudder", "speed": 1500.0, "angle": rudder,
                                     "execute_at": 2.0, "max_helm": 0.2618,
                                     # no heading hold: the rudder amidships until its order
                                     "hold_gain": 0.0, "hold_rate_gain": 0.0}}}},
            "faults": faults}


def test_a_stuck_rudder_holds_its_angle_whatever_is_commanded():
    # commanded amidships then to +0.2 rad; stuck at -0.1 rad from 1 s: the fin settles there
    # with its 0.1 s lag, and the vehicle turns to starboard as a rudder at -0.1 makes it
    scenario = remus_run([{"type": "fin_stuck", "vehicle": "auv", "actuator": "rudder", "angle": -0.1,
                           "at": 1.0}], rudder=0.2)
    runner, fins = run_until(scenario, 12.0, lambda r: (r.time, r.world.state("auv").actuator_states[1]))
    assert all(a == pytest.approx(-0.1, abs=1e-6) for t, a in fins if t > 3.0)  # 20 lags after
    assert runner.world.state("auv").omega_body[2] < 0  # a starboard turn (ENU yaw rate < 0)
    assert runner.world.state("auv").actuator_commands[1] == 0.2  # what the law still orders


def test_a_rate_limited_fin_ramps_at_its_rate():
    # the rudder ordered from 0 to 0.2 rad at 2 s, limited to 0.05 rad/s from 0 s: the setpoint
    # climbs 0.05 rad/s per second (2.5 mrad per 20 Hz tick) and reaches 0.2 at 6 s
    res = run(remus_run([{"type": "fin_rate_limit", "vehicle": "auv", "actuator": "rudder", "rate": 0.05}],
                        rudder=0.2, duration=10.0))
    ctrl, t = res.timeseries["auv/ctrl"][:, 1], res.timeseries["t"]
    slope = np.diff(ctrl) / np.diff(t)
    assert slope.max() <= 0.05 + 1e-9
    i = int(np.argmin(np.abs(t - 4.0)))  # sampled after the tick at 4 s: 41 ticks from 2 s
    assert ctrl[i] == pytest.approx(0.05 * (4.0 - 2.0 + 0.05), abs=1e-9)
    reached = t[np.argmax(ctrl >= 0.2 - 1e-9)]
    assert reached == pytest.approx(5.95, abs=1e-6)  # 80 ticks of 2.5 mrad


def sensing_run(fault, duration=12.0):
    """A USV holding station with the LOS/PID law; what it reports is in its broadcasts."""
    return {"name": "sensing", "duration": duration, "physics": {"timestep": 0.005},
            "vehicles": {"usv": {"model": "usv", "initial": {"pos": [0.0, 0.0, None]},
                                 "controller": {"type": "usv_los_pid", "rate": 10.0},
                                 "reference": {"type": "point", "position": [0.0, 0.0, 0.0]}},
                         "other": {"model": "usv", "initial": {"pos": [0.0, 30.0, None]}}},
            "faults": [fault]}


def reported_and_true(scenario, until: float, vid="usv"):
    """(t, what the vehicle broadcast, its true position) at each of its ticks to ``until`` s."""
    def look(runner):
        msg = runner.comms.inbox["other"].get(vid)
        if msg is not None and msg.t_sent == runner.time:
            return msg.t_sent, np.array(msg.position), runner.world.state(vid).position.copy()
        return None

    rows = [r for r in run_until(scenario, until, look)[1] if r is not None]
    assert len(rows) >= 10 * until - 1  # every 0.1 s tick
    return rows


def test_a_position_bias_and_drift_are_what_the_vehicle_reports_beyond_the_truth():
    bias = [2.0, -1.0, 0.0]
    rows = reported_and_true(sensing_run({"type": "sensor", "vehicle": "usv", "channel": "position",
                                          "mode": "bias", "value": bias, "at": 3.0}), 6.0)
    for t, reported, true in rows:
        expected = np.array(bias) if t >= 3.0 - 1e-9 else np.zeros(3)
        np.testing.assert_allclose(reported - true, expected, atol=1e-12)
    rows = reported_and_true(sensing_run({"type": "sensor", "vehicle": "usv", "channel": "position",
                                          "mode": "drift", "value": [0.5, 0.0, 0.0], "at": 2.0}), 6.0)
    for t, reported, true in rows:
        assert reported[0] - true[0] == pytest.approx(0.5 * max(t - 2.0, 0.0), abs=1e-9)


def test_a_position_dropout_dead_reckons_on_the_measured_velocity():
    # from 4 s no fixes: the position reported is the last fix plus the measured velocity times
    # each tick's 0.1 s (explicit Euler), so it departs from the truth by at most the change
    # of velocity over the outage times its length; frozen holds the last fix exactly
    rows = reported_and_true(sensing_run({"type": "sensor", "vehicle": "usv", "channel": "position",
                                          "mode": "dropout", "at": 4.0, "until": 8.0}), 10.0)
    during = [(t, r, x) for t, r, x in rows if 4.0 < t < 8.0]
    errors = [np.linalg.norm(r - x) for _, r, x in during]
    assert 0 < max(errors) < 0.5  # measured 0.05 m after 4 s while it accelerates to its point
    after = [(r, x) for t, r, x in rows if t >= 8.0]
    assert all(np.array_equal(r, x) for r, x in after)  # fixes again: the truth
    rows = reported_and_true(sensing_run({"type": "sensor", "vehicle": "usv", "channel": "position",
                                          "mode": "frozen", "at": 4.0}), 7.0)
    frozen = [r for t, r, _ in rows if t >= 4.0]
    assert all(np.array_equal(frozen[0], r) for r in frozen)


def test_position_fixes_denied_below_the_surface_only_while_submerged():
    # the REMUS dives from 0.2 m under the surface; with fixes denied below 1 m its reported
    # position is the truth until it is 1 m down, dead reckoned after
    scenario = {"name": "dive", "duration": 30.0,
                "vehicles": {"auv": {"model": "remus100", "initial": {"pos": [0.0, 0.0, -0.2],
                                                                       "vel_body": [1.5, 0, 0]},
                                     "controller": {"type": "trial_depth_change", "rate": 10.0, "params": {
                                         "speed": 1500.0, "change": 6.0, "execute_at": 1.0,
                                         "max_helm": 0.2618}}},
                             "other": {"model": "remus100", "initial": {"pos": [0.0, 30.0, -5.0]}}},
                "faults": [{"type": "sensor", "vehicle": "auv", "channel": "position", "mode": "dropout",
                            "where": {"below_depth": 1.0}}]}
    shallow, deep = [], []
    for _, reported, true in reported_and_true(scenario, 25.0, "auv"):
        (deep if true[2] < -1.0 else shallow).append(np.linalg.norm(reported - true))
    assert shallow and deep
    assert max(shallow) == 0.0 and max(deep) > 1e-6


def test_a_blackout_silences_a_vehicle_for_its_window():
    # usv and other broadcast at 10 Hz to each other; usv blacked out from 2 to 5 s: 30
    # messages each way not sent, and what 'other' last heard from usv then was sent before 2 s
    scenario = sensing_run({"type": "comms_blackout", "vehicle": "usv", "at": 2.0, "until": 5.0}, 8.0)
    runner = Runner(prepare(scenario))
    runner.reset()
    heard = []
    while not runner.done:
        runner.step()
        msg = runner.comms.inbox["other"].get("usv")
        heard.append((runner.time, msg.t_sent if msg is not None else None))
    assert max(s for t, s in heard if 2.0 < t < 5.0) < 2.0
    assert heard[-1][1] == pytest.approx(8.0)
    assert runner.comms.blacked_out == 60  # 30 ticks x 2 directions


def test_a_lost_quadrotor_falls_and_is_reported_lost_then_crashed(tmp_path):
    scenario = {"name": "lost", "duration": 6.0,
                "vehicles": {"q": {"model": "quadrotor", "keyframe": "hover",
                                   "initial": {"pos": [0.0, 0.0, 5.0]},
                                   "controller": {"type": "quadrotor_pid", "rate": 250.0},
                                   "reference": {"type": "point", "position": [0.0, 0.0, 5.0]}}},
                "faults": [{"type": "lost", "vehicle": "q", "at": 1.0}]}
    res = run(scenario, tmp_path / "run", record=True)
    texts = [e["text"] for e in res.summary["events"]]
    assert texts[0] == "fault: q: lost" and "q hit the water" in texts[1]
    # free fall from 5 m (the rotors run down in 0.02 s): about sqrt(2 h / g) = 1.01 s
    fall = math.sqrt(2 * 5 / 9.81)
    assert res.summary["metrics"]["crashes"]["q"]["time"] == pytest.approx(1.0 + fall, abs=0.06)
    assert res.summary["vehicle_status"]["q"] == "crashed"
    from rerun.chunk import RrdReader

    logged = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for chunk in RrdReader(str(tmp_path / "run" / "recording.rrd")).stream():
            if chunk.entity_path == "/events/encounters" and not chunk.is_static:
                logged += [str(x) for x in chunk.to_record_batch().column("TextLog:text").to_pylist()]
    assert any("fault: q: lost" in x for x in logged)


def test_a_lost_rotor_brings_a_quadrotor_down():
    scenario = {"name": "rotor", "duration": 5.0,
                "vehicles": {"q": {"model": "quadrotor", "keyframe": "hover",
                                   "initial": {"pos": [0.0, 0.0, 10.0]},
                                   "controller": {"type": "quadrotor_pid", "rate": 250.0},
                                   "reference": {"type": "point", "position": [0.0, 0.0, 10.0]}}},
                "faults": [{"type": "thruster", "vehicle": "q", "actuator": "rotor_2", "at": 1.0}]}
    runner, rotors = run_until(scenario, 1.5, lambda r: (r.time, r.world.state("q").actuator_states.copy()))
    # rotor 2's motor runs down with its 0.02 s lag, below the others from the first instant;
    # the cascade, not told, then throttles the rest as the airframe rolls
    assert all(w[2] < 1e-3 for t, w in rotors if t > 1.3)  # 15 lags after the fault
    assert all(w[2] < w[[0, 1, 3]].min() for t, w in rotors if 1.01 < t < 1.2)
    res = run(scenario)
    assert "q" in res.summary["metrics"]["crashes"]


def test_faults_resume_bit_for_bit_from_a_checkpoint_taken_after_they_started(tmp_path):
    # a degraded propeller (the thrust tables), a drifting position (the sensor's memory) and a
    # blackout under way (the cut links) at the checkpoint; a stuck propeller range after it
    scenario = sensing_run({"type": "thruster", "vehicle": "usv", "actuator": "prop_left",
                            "fraction": 0.3, "at": 2.0}, duration=10.0)
    scenario["faults"] += [
        {"type": "sensor", "vehicle": "usv", "channel": "position", "mode": "drift",
         "value": [0.2, 0.1, 0.0], "at": 1.0},
        {"type": "comms_blackout", "vehicle": "usv", "link": "other", "at": 3.0, "until": 6.0},
        {"type": "thruster", "vehicle": "usv", "actuator": "prop_right", "fraction": 0.0, "at": 7.0}]
    a, b = _whole_and_resumed(prepare(scenario), 5.3, tmp_path)
    assert len(a["t"]) == len(b["t"])
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k


def test_a_runner_reset_on_its_world_undoes_the_faults():
    p = prepare(usv_run([{"type": "thruster", "vehicle": "usv", "actuator": "prop_left", "at": 1.0}],
                        duration=5.0))
    runner = Runner(p)
    runner.reset()
    while not runner.done:
        runner.step()
    first = runner.world.state("usv").position.copy()
    runner.reset(reuse_world=True)
    assert runner.world.marine.prop_kpos[0] == pytest.approx(0.01108)  # the model's again
    while not runner.done:
        runner.step()
    assert np.array_equal(runner.world.state("usv").position, first)


@pytest.mark.parametrize("fault,key,message", [
    ({"type": "thruster", "vehicle": "nobody", "actuator": "prop_left"}, "faults.0.vehicle",
     "no vehicle 'nobody'"),
    ({"type": "thruster", "vehicle": "usv", "actuator": "rudder"}, "faults.0.actuator",
     "has no thruster 'rudder'; its thrusters: prop_left, prop_right"),
    ({"type": "fin_stuck", "vehicle": "usv", "actuator": "prop_left"}, "faults.0.actuator", "has no fin"),
    ({"type": "sensor", "vehicle": "usv", "channel": "sonar"}, "faults.0.channel", "has no sonar"),
    ({"type": "sensor", "vehicle": "usv", "channel": "position", "mode": "bias"}, "faults.0",
     "needs a non-zero value"),
    ({"type": "thruster", "vehicle": "usv", "actuator": "prop_left", "at": 5.0, "until": 2.0}, "faults.0",
     "must come after at"),
    ({"type": "thruster", "vehicle": "usv", "actuator": "prop_left", "fraction": 1.5},
     "faults.0.thruster.fraction", "less than or equal to 1"),
    ({"type": "comms_blackout", "network": "acoustic"}, "faults.0.network", "no network 'acoustic'"),
    ({"type": "sensor", "vehicle": "usv", "channel": "position", "where": {"near": "rock", "within": 5.0}},
     "faults.0.where.near", "no obstacle 'rock'"),
    ({"type": "melt", "vehicle": "usv"}, "faults.0", "type"),
    ({"type": "comms_blackout", "network": "comms", "when": {"below_depth": 1.0}}, "faults.0",
     "a condition (when) is a vehicle's"),
])
def test_a_bad_fault_is_refused_naming_its_key(fault, key, message):
    with pytest.raises(ScenarioError) as err:
        prepare(usv_run([fault]))
    assert key in str(err.value) and message in str(err.value)


def test_validate_refuses_a_quadrotor_rotor_at_a_fraction(tmp_path):
    import subprocess
    import sys

    import yaml

    path = tmp_path / "rotor.yaml"
    path.write_text(yaml.safe_dump({"name": "r", "duration": 2.0, "vehicles": {"q": {
        "model": "quadrotor", "keyframe": "hover", "initial": {"pos": [0, 0, 5]}}},
        "faults": [{"type": "thruster", "vehicle": "q", "actuator": "rotor_1", "fraction": 0.5}]}))
    res = subprocess.run([sys.executable, "-m", "swarm_sim.cli", "validate", str(path)],
                         capture_output=True, text=True)
    assert res.returncode == 2
    assert f"{path}: faults.0.fraction: a quadrotor's rotor can be lost (fraction 0)" in res.stderr


def test_compare_puts_runs_with_and_without_a_fault_side_by_side(tmp_path):
    from swarm_sim.evaluation.compare import compare

    run(usv_run([], duration=5.0), tmp_path / "clean")
    run(usv_run([{"type": "thruster", "vehicle": "usv", "actuator": "prop_left", "at": 2.0}], duration=5.0),
        tmp_path / "fault")
    rows = compare([tmp_path / "clean", tmp_path / "fault"])
    assert rows[0]["faults"] == "none" and rows[1]["faults"].startswith("usv: prop_left lost at 2.0 s")
    summary = json.loads((tmp_path / "fault" / "summary.json").read_text())
    assert summary["faults"][0]["onset"] == pytest.approx(2.0)


def test_a_fault_on_a_condition_starts_at_the_first_instant_the_vehicle_meets_it():
    # the USV runs east from rest; its left propeller is lost once it is past x = 5 m: the onset
    # is the first 50 ms instant at which its true position is inside the area
    res = run(usv_run([{"type": "thruster", "vehicle": "usv", "actuator": "prop_left",
                        "when": {"inside": [[5.0, -50.0], [100.0, 50.0]]}}], duration=15.0))
    ts = res.timeseries
    t, x = ts["t"], ts["usv/position"][:, 0]
    first = t[np.argmax(x >= 5.0)]  # the samples are the instants here (20 Hz, both)
    assert res.summary["faults"][0]["onset"] == pytest.approx(first, abs=1e-9)
    never = run(usv_run([{"type": "thruster", "vehicle": "usv", "actuator": "prop_left",
                          "when": {"below_depth": 2.0}}], duration=3.0))
    assert never.summary["faults"][0]["onset"] is None and not never.summary["events"]
