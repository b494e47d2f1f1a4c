"""Control groups: vehicles sharing a batched law, its rate and command keywords are
evaluated in one call per tick, and run the run the per-vehicle laws run."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from swarm_sim.runtime import Runner, execute, prepare

# A user's batched law: each row pushes with its own force and reports what its neighbours'
# broadcasts carried (their row's force), the way a formation law reads its inbox.
ROW_LAW = '''
import numpy as np

from swarm_sim.api import BatchController, RowView, register


class PushBatch(BatchController):
    """force_x = the row's ``force`` (N), torque_z = -k r (N m); broadcasts the force."""

    outputs = ("force_x", "torque_z")
    defaults = {"force": 10.0, "k": 5.0}

    def reset(self):
        self.ticks = np.zeros(len(self.ids))

    def broadcast(self, t):
        return [{"force": f} for f in self.p["force"]]

    def step(self, t, obs, inbox, targets):
        self.ticks += 1
        heard = [sum(m.payload["force"] for m in box.values()) for box in inbox]
        self.signals = {"ticks": self.ticks.copy(), "heard_force": np.array(heard)}
        return {"force_x": self.p["force"], "torque_z": -self.p["k"] * obs.omega_body[:, 2]}


@register("push")
class Push(RowView):
    """One vehicle's view of PushBatch."""

    batched = PushBatch
'''

SCENARIO = {
    "name": "groups", "duration": 2.0, "controller_modules": ["push.py"],
    "vehicles": {
        "a": {"model": "usv", "initial": {"pos": [0, 0, None]},
              "controller": {"type": "push", "rate": 10, "params": {"force": 10.0}}},
        "b": {"model": "usv", "initial": {"pos": [0, 8, None]},
              "controller": {"type": "push", "rate": 10, "params": {"force": 30.0}}},
        "c": {"model": "usv", "initial": {"pos": [0, 16, None]},
              "controller": {"type": "push", "rate": 5, "params": {"force": 20.0}}},
    },
    "communication": {"topology": "complete", "delay": 0.0},
    "recording": {"rate": 10},
}


@pytest.fixture
def scenario(tmp_path):
    (tmp_path / "push.py").write_text(ROW_LAW)
    path = tmp_path / "groups.yaml"
    path.write_text(json.dumps(SCENARIO))
    return path


def test_a_users_batched_law_runs_one_call_per_group_and_tick(scenario):
    runner = Runner(prepare(scenario))
    runner.reset()
    # one group per rate: a and b share 10 Hz, c runs alone at 5 Hz
    assert sorted(g.ids for g in runner.groups) == [("a", "b"), ("c",)]
    assert all(a.controller is None for a in runner.agents.values())
    ts = execute(runner.plan, record=False, runner=runner).timeseries
    t = ts["t"]
    # each row's own parameter; ticks counted per row (10 Hz: 21 ticks in 2 s, 5 Hz: 11)
    assert ts["a/signal/ticks"][-1] == 21 and ts["c/signal/ticks"][-1] == 11
    # the broadcast rows reach the others (no delay: heard from the first tick on)
    assert np.all(ts["a/signal/heard_force"] == 50.0) and np.all(ts["b/signal/heard_force"] == 30.0)
    assert np.all(ts["c/signal/heard_force"] == 40.0)
    # the pushes were applied: at 30 N the USV b is ahead of a at 10 N once under way
    assert t[-1] == pytest.approx(2.0)
    assert ts["b/position"][-1, 0] > ts["a/position"][-1, 0] > 0.0


def test_the_row_view_and_the_group_run_the_same_run(scenario):
    # the per-vehicle path (each vehicle a batch of one through RowView) against the group
    plan = prepare(scenario)
    per_vehicle = Runner(plan, batch=False)
    per_vehicle.reset()
    assert per_vehicle.groups == [] and all(a.controller for a in per_vehicle.agents.values())
    run_a = execute(plan, record=False, runner=per_vehicle)
    run_b = execute(plan, record=False)
    a, b = run_a.timeseries, run_b.timeseries
    for key in a:
        assert np.array_equal(a[key], b[key], equal_nan=True), key
    # the command statistics kept per group (rows of arrays) are those kept per vehicle
    stats_a, stats_b = run_a.summary["metrics"]["commands"], run_b.summary["metrics"]["commands"]
    assert stats_a == stats_b and list(stats_b) == ["a", "b", "c"]
    assert stats_b["b"]["force_x"]["effort_mean_square"] == pytest.approx(30.0**2)  # 30 N held


def test_vehicles_kept_per_vehicle_leave_their_group(scenario):
    runner = Runner(prepare(scenario), per_vehicle={"b"})
    runner.reset()
    assert sorted(g.ids for g in runner.groups) == [("a",), ("c",)]
    assert runner.agents["b"].controller is not None and runner.agents["b"].group is None


@pytest.mark.parametrize("name", ["seed004_quadrotor_swarm_ci", "seed000_uav_usv_line",
                                  "seed002_remus_school_seamount_ci"])
def test_the_shipped_laws_batched_fly_the_per_vehicle_laws_run(name):
    # reference: the same episode with every law per vehicle (the recorded laws' own path);
    # the batched laws agree with it to 1e-12 per command (tests/test_controller_streams.py),
    # so over 3 s the trajectories agree to well under a millimetre
    plan = prepare(name, duration=3.0)
    runs = {}
    for batch in (True, False):
        runner = Runner(plan, batch=batch)
        runs[batch] = execute(plan, record=False, runner=runner).timeseries
        if batch:
            assert runner.groups and sum(len(g.ids) for g in runner.groups) >= 3
    for key in runs[True]:
        if key.endswith("/position"):
            np.testing.assert_allclose(runs[True][key], runs[False][key], rtol=0, atol=1e-6,
                                       err_msg=key)


def test_the_command_line_runs_a_batched_user_law(scenario, tmp_path):
    env = {**os.environ, "MUJOCO_GL": "disable"}
    done = subprocess.run([sys.executable, "-m", "swarm_sim.cli", "run", str(scenario), "--out",
                           str(tmp_path / "run"), "--no-record"], env=env, capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "ok"


@pytest.mark.parametrize("frame", ["leader_heading", "world"])
@pytest.mark.parametrize("offsets", ["constant", "expressions"])
def test_a_groups_formation_slots_are_each_followers_own_bit_for_bit(frame, offsets):
    # reference: FormationSlot.__call__ per follower (the per-vehicle path) on random leader
    # messages, some followers hearing nothing, some leaders slower than the course threshold
    from swarm_sim.api import Message
    from swarm_sim.references import Formation
    from swarm_sim.runtime.targets import FormationSlot, FormationSlotRows
    from swarm_sim.scenario import schema as S

    rng = np.random.default_rng(5)
    ids = [f"f{i}" for i in range(7)]
    offs = {v: ((-10.0 * i, 4.0 - i, 0.5) if offsets == "constant" else
                (f"-{i} + 0.5*cos(0.1*t)", f"{i}*sin(0.2*t)", 0.0)) for i, v in enumerate(ids)}
    formation = Formation(S.FormationConfig(leader="l", frame=frame, offsets=offs))
    slots = [FormationSlot(formation, v, None) for v in ids]
    assert FormationSlotRows.applies(slots)
    rows = FormationSlotRows(slots)
    for k in range(40):
        t = 0.1 * k + 0.013
        boxes = []
        for _ in ids:
            speed = rng.choice([0.1, 1.5])  # below and above the course threshold (0.3 m/s)
            vel = np.array([*speed * rng.normal(size=2) / np.sqrt(2), rng.normal()])
            msg = Message("l", t - rng.uniform(0, 0.2), rng.normal(size=3) * 50, vel,
                          float(rng.uniform(-np.pi, np.pi)))
            boxes.append({} if rng.random() < 0.2 else {"l": msg})
        got = rows(t, boxes)
        for i, (slot, box) in enumerate(zip(slots, boxes)):
            want = slot(t, box)
            assert got.valid[i] == (want is not None)
            if want is None:
                assert not got.position[i].any() and np.isnan(got.heading[i])
                continue
            np.testing.assert_array_equal(got.position[i], want.position)
            np.testing.assert_array_equal(got.velocity[i], want.velocity)
            np.testing.assert_array_equal(got.acceleration[i], want.acceleration)
            assert (np.isnan(got.heading[i]) if want.heading is None else got.heading[i] == want.heading)
        # the metrics' slots from the leader's true state (FormationSlot.true_slot), as the
        # samples compute them (one compiled pass, the ticks' slot function: the C library's
        # atan2, cos and sin where numpy's are used here, so to 1e-12, not bit for bit)
        from types import SimpleNamespace

        from swarm_sim.native import kinematics as K
        from swarm_sim.runtime.samples import _derive

        leader = SimpleNamespace(position=rng.normal(size=3) * 50, rpy=rng.normal(size=3),
                                 vel_world=np.array([*rng.choice([0.1, 1.5]) * rng.normal(size=2), 0.2]))
        n = len(ids) + 1  # the followers, then the leader
        table = np.zeros((1, n, K.WIDTH))
        table[0, -1, K.POS:K.POS + 3] = leader.position
        table[0, -1, K.V_WORLD:K.V_WORLD + 3] = leader.vel_world
        table[0, -1, K.RPY:K.RPY + 3] = leader.rpy
        d, dd = rows.offsets_at(np.array([t]))
        true, heading = np.full((1, n, 3), np.nan), np.full((1, n), np.nan)
        _derive(table, np.ascontiguousarray(table[:, -1]), d, dd, rows.frame_mode,
                np.arange(len(ids)), true, heading, np.zeros(n, bool), np.ones(n),
                np.zeros((1, 0, 3)), np.zeros(0, np.int64))
        for i, slot in enumerate(slots):
            want = slot.true_slot(t, leader)
            np.testing.assert_allclose(true[0, i], want.position, rtol=0, atol=1e-12)
            assert (np.isnan(heading[0, i]) if want.heading is None
                    else abs(heading[0, i] - want.heading) < 1e-12)


def test_auv_command_rows_are_each_vehicles_own_command_bit_for_bit(monkeypatch):
    # reference: TorpedoAUV.command per vehicle (the per-vehicle path) in a depth-varying
    # current, at random poses and velocities, with commands inside and beyond the fins' and the
    # propeller's ranges and thrusts of both signs
    from swarm_sim import Current, Environment, VehicleSpec, World

    env = Environment(current=Current(depths=[0.0, 40.0], velocities=[[0.3, 0.1, 0.0], [-0.2, 0.0, 0.05]]))
    from swarm_sim.effects import Effects

    # auv3's propeller sees its inflow (K_T(J)): that row goes through its own command
    specs = [VehicleSpec(f"auv{i}", "remus100", pos=(10.0 * i, 0, -5 - 3 * i),
                         overrides={"M_u|u|ds": -6.15 - i} if i % 2 else {},
                         effects=Effects(propeller_inflow=i == 3)) for i in range(5)]
    one, rows = World(specs, env), World(specs, env)
    rng = np.random.default_rng(11)
    vehicles = list(rows.vehicles.values())
    apply = type(vehicles[0]).batch_commands(vehicles)
    assert apply.slow == [3] and len(apply.rows) == 4
    from swarm_sim.native import allocation

    called = {"torpedo_rows": 0, "torpedo_thrust_rows": 0}  # the rows' paths, not one by one

    def counting(name, kernel):
        def counted(*args):
            called[name] += 1
            return kernel(*args)
        return counted

    for name in called:
        monkeypatch.setattr(allocation, name, counting(name, getattr(allocation, name)))
    for _ in range(30):
        for w in (one, rows):
            w.data.qvel[:] = 0
        qvel = rng.normal(size=one.data.qvel.shape) * 0.8
        one.data.qvel[:] = rows.data.qvel[:] = qvel
        for v in one.vehicles.values():  # random attitudes
            q = rng.normal(size=4)
            one.data.qpos[v.qpos_adr + 3:v.qpos_adr + 7] = q / np.linalg.norm(q)
        rows.data.qpos[:] = one.data.qpos
        general = {"force_x": rng.normal(size=5) * 40, "torque_y": rng.normal(size=5) * 30,
                   "torque_z": rng.normal(size=5) * 30}
        # seed 002's form: a thrust and the fin angles themselves (beyond the fins' 15 deg too)
        thrust_and_fins = {"force_x": rng.normal(size=5) * 40, "stern": rng.normal(size=5) * 0.3,
                           "rudder": rng.normal(size=5) * 0.3}
        for command in (general, thrust_and_fins):
            for i, vid in enumerate(one.vehicles):
                one.vehicles[vid].command(**{k: float(v[i]) for k, v in command.items()})
            apply(**command)
            np.testing.assert_array_equal(rows.data.ctrl, one.data.ctrl)
            for vid in one.vehicles:
                assert rows.vehicles[vid].achieved == one.vehicles[vid].achieved
    assert called == {"torpedo_rows": 30, "torpedo_thrust_rows": 30}


SOLO_LAW = '''
from swarm_sim.api import Controller, register


@register("steer_on_what_it_sees")
class SteerOnWhatItSees(Controller):
    """Surge on the measured speed, yaw on the measured heading and rate; reports them."""

    outputs = ("force_x", "torque_z")

    def step(self, t, obs, neighbours, target):
        self.signals = {"x": obs.position[0], "vy": obs.velocity[1], "psi": obs.heading,
                        "u": obs.vel_body[0], "r": obs.omega_body[2], "roll": obs.rpy[0]}
        return {"force_x": 40.0 - 10.0 * obs.vel_body[0], "torque_z": -2.0 * obs.heading - obs.omega_body[2]}
'''


def test_per_vehicle_laws_observe_and_command_together_as_each_vehicle_alone(tmp_path, monkeypatch):
    # reference: Agent.observe of each vehicle's true state in turn and each vehicle's own
    # command (the runner's path before the per-vehicle laws' vehicles were measured together
    # from the kinematic table and their commands allocated together), with noise, biases and
    # wrapped headings; the same generators, so the same runs bit for bit
    import swarm_sim.runtime.loop as loop

    (tmp_path / "solo.py").write_text(SOLO_LAW)
    nav = {"position_noise": 0.3, "velocity_noise": 0.05, "attitude_noise_deg": 2.0,
           "rate_noise": 0.01, "position_bias": [0.5, -0.2, 0.0], "heading_bias_deg": 179.0}
    sc = {"name": "solo", "duration": 4.0, "controller_modules": ["solo.py"],
          "vehicles": {f"u{k}": {"model": "usv", "initial": {"pos": [0, 8 * k, None],
                                                             "rpy_deg": [0, 0, 2.0 * k]},
                                 "controller": {"type": "steer_on_what_it_sees", "rate": [10, 20, 25][k]},
                                 "sensors": nav} for k in range(3)},
          "recording": {"rate": 20}}
    path = tmp_path / "solo.yaml"
    path.write_text(json.dumps(sc))
    together = execute(prepare(path), record=False)
    monkeypatch.setattr(loop, "_solo_navigation",
                        lambda world, agents: ({}, None, np.zeros(0, np.int64)))

    class EachOwn:
        def apply(self, decided):
            for vehicle, command in decided:
                vehicle.command(**command)

    monkeypatch.setattr(loop, "CommandAppliers", EachOwn)
    alone = execute(prepare(path), record=False)
    a, b = together.timeseries, alone.timeseries
    assert "u1/signal/psi" in a and np.nanmax(np.abs(a["u1/signal/psi"])) > 2.5  # wrapped near pi
    for key in b:
        assert np.array_equal(a[key], b[key], equal_nan=True), key
