"""The runner's parts on their own: metrics, comms, paths, formation, sensors, disturbances."""

import numpy as np
import pytest

from swarm_sim.api import Message
from swarm_sim.comms import CommGraph, edges_for
from swarm_sim.disturbances import Disturbances
from swarm_sim.evaluation import metrics as M
from swarm_sim.references import Formation, make_path
from swarm_sim.scenario import schema as S


def test_convergence_time_and_statistics():
    t = np.arange(0, 10.01, 0.5)
    err = np.exp(-t)  # below 0.1 from t = ln 10 = 2.30 s on
    assert M.convergence_time(t, err, 0.1) == pytest.approx(2.5)  # first sample after 2.30 s
    bump = err.copy()
    bump[12] = 0.5  # t = 6.0 s: leaves the band once, settles again at 6.5 s
    assert M.convergence_time(t, bump, 0.1) == pytest.approx(6.5)
    assert M.convergence_time(t, np.ones_like(t), 0.1) is None
    x = np.where(t >= 5, 2.0, 10.0)
    assert M.statistic(t, x, 5.0, "max") == 2.0 and M.statistic(t, x, 0.0, "max") == 10.0
    assert M.statistic(t, x, 0.0, "final") == 2.0
    assert M.statistic(t, np.full_like(t, 3.0), 0, "rms") == pytest.approx(3.0)
    assert M.statistic(t, x, 2.0, "min", before=4.0) == 10.0
    assert M.convergence_time(t[:0], err[:0], 0.1) is None  # a run stopped before its first sample


def test_settling_time_is_the_two_percent_band_of_the_whole_change():
    # x = 1 + 0.1 (1 - exp(-t)): within 2 % of the 0.1 change of its final value once
    # exp(-t) - exp(-T) <= 0.02 (1 - exp(-T)), t = 3.91 s for T = 20 s
    t = np.arange(0, 20.001, 0.05)
    x = 1 + 0.1 * (1 - np.exp(-t))
    T = t[-1]
    t_s = -np.log(0.02 * (1 - np.exp(-T)) + np.exp(-T))
    assert M.settling_time(t, x) == pytest.approx(t_s, abs=0.05)
    assert M.settling_time(t, np.full_like(t, 2.0)) == 0.0  # no change: settled from the start
    assert M.settling_time(t, np.full_like(t, np.nan)) is None


def test_chattering_index_is_total_variation_per_second():
    stats = M.CommandStats(after=5.0)
    for k in range(11):  # a square wave of amplitude 1 at 1 s steps until 5 s, then constant 3
        stats.add(float(k), {"force_x": (-1.0) ** k if k < 5 else 3.0, "torque": (0.0, 0.0, 2.0)})
    s = stats.summary()
    # whole run: jumps of 2 at 1, 2, 3, 4 s and from +1 to 3 at 5 s: 10 over 10 s
    assert s["force_x"]["chattering_per_s"] == pytest.approx(1.0)
    assert s["force_x"]["chattering_after_per_s"] == 0.0  # steady after 5 s
    assert s["force_x"]["mean_after"] == 3.0 and s["force_x"]["max_abs_after"] == 3.0
    assert s["force_x"]["effort_mean_square"] == pytest.approx((5 * 1.0 + 6 * 9.0) / 11)
    assert s["torque_2"]["chattering_per_s"] == 0.0 and s["torque_2"]["effort_mean_square"] == 4.0


def test_a_vehicles_commands_added_in_batches_are_its_commands_added_one_by_one():
    # reference: CommandStats.add at every tick (Python floats); CommandStatistics keeps a
    # per-vehicle law's commands and adds them 64 at a time as a group of one: the same sums
    # bit for bit, also where the channels change (a keyword appears, then goes)
    from types import SimpleNamespace

    from swarm_sim.runtime.observers import CommandStatistics

    # a second vehicle's law returns one dict it changes in place at every tick, numbers only
    # but for a stretch of vectors whose length changes, and the two come together in one call
    rng = np.random.default_rng(5)
    one, other = M.CommandStats(after=3.0), M.CommandStats(after=3.0)
    stats = CommandStatistics()
    agent = SimpleNamespace(controller=object())
    stats.start(SimpleNamespace(plan=SimpleNamespace(scenario=SimpleNamespace(
        formation=SimpleNamespace(evaluate_after=3.0))), agents={"v": agent, "w": agent}, groups=[]))
    reused = {}
    for k in range(300):
        t = 0.02 * k
        command = {"force_x": float(rng.normal()), "torque": tuple(rng.normal(size=3))}
        if 100 <= k < 170:
            command["speed"] = float(rng.normal()) if k != 120 else np.nan
        reused["force_x"] = float(rng.normal())
        reused.pop("rotors", None)
        if 40 <= k < 90:
            reused["rotors"] = rng.normal(size=4 if k < 60 else 2)
        one.add(t, command)
        other.add(t, dict(reused))
        if k % 2:
            stats.command(None, "v", t, command)
            stats.command(None, "w", t, reused)
        else:
            stats.commands(None, t, [("v", command), ("w", reused)])
    summary = stats.summary()
    np.testing.assert_equal(summary["v"], one.summary())  # (NaN equal to NaN)
    np.testing.assert_equal(summary["w"], other.summary())
    assert np.isnan(one.summary()["speed"]["effort_mean_square"])
    assert "rotors_3" in summary["w"] and "rotors_1" in summary["w"]


def test_pairwise_gaps_subtract_both_radii():
    p = np.array([[[0, 0, 0], [3, 4, 0], [0, 0, 10]]], float)
    g = M.pairwise_gaps(p, np.array([1.0, 0.5, 0.5]))[0]
    assert g[0, 1] == pytest.approx(3.5) and g[0, 2] == pytest.approx(8.5)
    assert np.isinf(g[1, 1])


@pytest.mark.parametrize("cfg,edges", [
    ({"topology": "star", "hub": "a"}, {("a", "b"), ("a", "c"), ("b", "a"), ("c", "a")}),
    ({"topology": "star", "hub": "a", "directed": True}, {("a", "b"), ("a", "c")}),
    ({"topology": "chain"}, {("a", "b"), ("b", "c"), ("b", "a"), ("c", "b")}),
    ({"topology": "ring", "directed": True}, {("a", "b"), ("b", "c"), ("c", "a")}),
    ({"topology": "complete"}, {(x, y) for x in "abc" for y in "abc" if x != y}),
    ({"topology": "edges", "edges": [["c", "a"]]}, {("c", "a")}),
])
def test_named_topologies(cfg, edges):
    assert set(edges_for(S.CommunicationConfig(**cfg), ["a", "b", "c"], None)) == edges


def msg(sender, t):
    return Message(sender, t, np.array([t, 0, 0.0]), np.zeros(3), 0.0)


def test_delay_and_ordering():
    g = CommGraph(S.CommunicationConfig(topology="complete", delay=0.5), ["a", "b"], None,
                  np.random.default_rng(0))
    g.broadcast(msg("a", 0.0))
    g.deliver(0.4)
    assert "a" not in g.inbox["b"]
    g.deliver(0.5)
    assert g.inbox["b"]["a"].t_sent == 0.0
    g.broadcast(msg("a", 1.0))
    g.broadcast(msg("a", 0.8))  # an older message arriving later does not replace a newer one
    g.deliver(2.0)
    assert g.inbox["b"]["a"].t_sent == 1.0


def test_loss_rate_is_the_configured_probability():
    g = CommGraph(S.CommunicationConfig(topology="star", hub="a", directed=True, loss=0.2),
                  ["a", "b"], None, np.random.default_rng(5))
    for k in range(5000):
        g.broadcast(msg("a", k * 0.1))
    assert g.dropped / g.sent == pytest.approx(0.2, abs=0.02)  # binomial: sd 0.006


def test_modem_interval_and_acoustic_travel_time():
    cfg = S.CommunicationConfig(topology="star", hub="hub", delay=0.2, sound_speed=1500.0, interval=1.0)
    g = CommGraph(cfg, ["hub", "a", "b"], None, np.random.default_rng(0))
    pos = {"hub": np.zeros(3), "a": np.array([0.0, 0.0, -300.0]), "b": np.array([1200.0, 0.0, -900.0])}
    for k in range(20):  # ticks every 0.1 s for 2 s: one message per second gets out
        g.broadcast(msg("hub", 0.1 * k), pos)
    assert g.sent == 2 * 2
    g.deliver(0.2 + 300 / 1500 - 1e-6)
    assert "hub" not in g.inbox["a"]
    g.deliver(0.2 + 300 / 1500)  # 0.2 s processing + 0.2 s through 300 m of water
    assert g.inbox["a"]["hub"].t_sent == 0.0 and "hub" not in g.inbox["b"]
    g.deliver(0.2 + 1500 / 1500)  # 1500 m away: 1.2 s
    assert g.inbox["b"]["hub"].t_sent == 0.0


def test_segments_path_is_a_helix_in_closed_form():
    cfg = S.SegmentsReference(type="segments", start=(10.0, 20.0, -200.0), heading_deg=0.0,
                              segments=[{"until": 100, "speed": 1.5},
                                        {"until": 500, "speed": 1.5, "pitch": -0.1337, "yaw_rate": 0.005},
                                        {"speed": 1.0}])
    path = make_path(cfg)
    np.testing.assert_allclose(path(100.0).position, [160.0, 20.0, -200.0], atol=1e-9)
    R = 1.5 * np.cos(0.1337) / 0.005  # turn radius (m), centre to the left of the start of the turn
    centre = np.array([160.0, 20.0 + R])
    for t in (150.0, 300.0, 499.0):
        tg = path(t)
        assert np.linalg.norm(tg.position[:2] - centre) == pytest.approx(R, rel=1e-12)
        assert tg.position[2] == pytest.approx(-200.0 - 1.5 * np.sin(0.1337) * (t - 100.0))
        assert np.linalg.norm(tg.velocity) == pytest.approx(1.5)
        assert tg.heading == pytest.approx(np.arctan2(np.sin(0.005 * (t - 100)), np.cos(0.005 * (t - 100))))
        assert np.linalg.norm(tg.acceleration) == pytest.approx((1.5 * np.cos(0.1337)) ** 2 / R)
        h = 1e-4  # velocity and acceleration are the derivatives of the position
        np.testing.assert_allclose((path(t + h).position - path(t - h).position) / (2 * h), tg.velocity,
                                   atol=1e-6)
    end = path(500.0)
    later = path(520.0)  # the last leg: straight on at 1 m/s and level
    assert np.linalg.norm(end.velocity) == pytest.approx(1.0) and end.velocity[2] == 0.0
    np.testing.assert_allclose(later.position, end.position + 20.0 * end.velocity, atol=1e-9)
    shifted = make_path(cfg.model_copy(update={"time_offset": 250.0}))
    np.testing.assert_allclose(shifted(50.0).position, path(300.0).position)


def test_paths():
    line = make_path(S.LineReference(type="line", start=(1, 2, -3), heading_deg=90, speed=2.0))
    tg = line(3.0)
    np.testing.assert_allclose(tg.position, [1, 8, -3], atol=1e-12)
    assert tg.heading == pytest.approx(np.pi / 2)
    circle = make_path(S.CircleReference(type="circle", center=(0, 0, 5), radius=10, speed=2))
    tg = circle(np.pi * 10 / 2 / 2)  # a quarter turn at 2 m/s
    np.testing.assert_allclose(tg.position, [0, 10, 5], atol=1e-9)
    np.testing.assert_allclose(tg.velocity, [-2, 0, 0], atol=1e-9)
    np.testing.assert_allclose(tg.acceleration, [0, -0.4, 0], atol=1e-9)  # v^2 / r
    wp = make_path(S.WaypointsReference(type="waypoints", points=[(0, 0, 0), (10, 0, 0), (10, 10, 0)],
                                        speed=1.0))
    np.testing.assert_allclose(wp(15.0).position, [10, 5, 0], atol=1e-12)
    np.testing.assert_allclose(wp(100.0).position, [10, 10, 0])
    assert np.linalg.norm(wp(100.0).velocity) == 0.0
    hold = make_path(S.PointReference(type="point", position=(3, 4, 0), heading_deg=90))
    assert np.array_equal(hold(7.0).position, [3, 4, 0]) and hold(7.0).heading == pytest.approx(np.pi / 2)
    ex = make_path(S.ExpressionReference(type="expression", x="2*t", y="sin(t)", z=-5))
    tg = ex(1.0)
    np.testing.assert_allclose(tg.position, [2, np.sin(1), -5])
    np.testing.assert_allclose(tg.velocity, [2, np.cos(1), 0], atol=1e-6)


def test_formation_slots_rotate_with_the_leader():
    f = Formation(S.FormationConfig(leader="l", offsets={"f": (-10.0, "2 + t", 0.0)}))
    tg = f.slot("f", 1.0, np.array([5.0, 5, 0]), np.array([0.0, 1, 0]), np.pi / 2)
    # leader heading north: behind is south, left is west
    np.testing.assert_allclose(tg.position, [5 - 3, 5 - 10, 0], atol=1e-12)
    np.testing.assert_allclose(tg.velocity, [-1, 1, 0], atol=1e-6)  # offset grows 1 m/s to the left


def test_world_frame_slots_carry_the_leaders_heading():
    f = Formation(S.FormationConfig(leader="l", frame="world", offsets={"f": (1.0, "0.1*t", 0.0)}))
    tg = f.slot("f", 2.0, np.array([5.0, 5, 0]), np.array([0.0, 1, 0]), 0.7)
    np.testing.assert_allclose(tg.position, [6, 5.2, 0], atol=1e-12)  # not rotated
    assert tg.heading == 0.7


def test_linear_system_reference_is_expm_in_closed_form():
    # kappa' = A kappa with A a rotation generator: x, y on a circle, psi = psi_0 + int x dt
    cfg = S.LinearSystemReference(type="linear_system", A=((0, 1, 0), (-1, 0, 0), (1, 0, 0)),
                                  initial=(0.0, 2.0, 0.5), z=-1.0)
    path = make_path(cfg)
    for t in (0.0, 0.8, 4.0):
        tg = path(t)
        x, y = 2 * np.sin(t), 2 * np.cos(t)
        np.testing.assert_allclose(tg.position, [x, y, -1.0], atol=1e-12)
        np.testing.assert_allclose(tg.velocity, [y, -x, 0.0], atol=1e-12)
        np.testing.assert_allclose(tg.acceleration, [-x, -y, 0.0], atol=1e-12)
        psi = 0.5 + 2 * (1 - np.cos(t))
        assert tg.heading == pytest.approx(np.arctan2(np.sin(psi), np.cos(psi)), abs=1e-12)


def test_path_frame_slots_lie_on_the_path():
    wp = make_path(S.WaypointsReference(type="waypoints", points=[(0, 0, 0), (100, 0, 0)], speed=2.0))
    f = Formation(S.FormationConfig(leader="l", frame="path", source="reference",
                                    offsets={"f": (-12.0, 3.0, 0.0)}))
    np.testing.assert_allclose(f.slot_on_path("f", 10.0, wp).position, [8, 3, 0], atol=1e-12)
    # behind the start the path extends straight back
    np.testing.assert_allclose(f.slot_on_path("f", 0.0, wp).position, [-12, 3, 0], atol=1e-12)


def test_path_frame_slots_at_many_times_are_the_slots_on_the_path():
    # reference: the slot of the arc-length rule computed here one time at a time, the path
    # called at t + d_x / |v(t)| (or extended straight back from its start)
    from swarm_sim.api import Target

    def slot(f, t, path):
        d = np.array([e(t) for e in f.offsets["f"]])
        speed = float(np.linalg.norm(path(t).velocity)) or 1e-9
        ts = t + d[0] / speed
        p = path(ts) if ts >= 0 else Target(path(0.0).position + path(0.0).velocity * ts,
                                            path(0.0).velocity, path(0.0).heading)
        c, s = np.cos(p.heading or 0.0), np.sin(p.heading or 0.0)
        return p.position + [-s * d[1], c * d[1], d[2]], p.velocity

    times = np.linspace(0.0, 160.0, 1601)
    for loop in (False, True):
        wp = make_path(S.WaypointsReference(type="waypoints", loop=loop, speed=1.5,
                                            points=[(0, 0, 0), (60, 0, 0), (90, 30, 0), (90, 30, 4)]))
        f = Formation(S.FormationConfig(leader="l", frame="path", source="reference",
                                        offsets={"f": ("-12 + sin(t / 7)", 3.0, "0.1 * t")}))
        position, velocity = f.slots_on_path("f", times, wp)
        for j, t in enumerate(times.tolist()):
            want_p, want_v = slot(f, t, wp)
            np.testing.assert_allclose(position[j], want_p, rtol=0, atol=1e-12)
            np.testing.assert_array_equal(velocity[j], want_v)
    point = make_path(S.PointReference(type="point", position=(5.0, 1.0, 0.0)))  # no speed, no heading
    np.testing.assert_allclose(f.slots_on_path("f", np.array([0.0]), point)[0][0], [5.0, 4.0, 0.0])


def test_sensor_noise_and_bias():
    from swarm_sim.sensors.navigation import NavigationSensor

    class State:
        time = 0.0
        position = np.zeros(3)
        vel_world = np.zeros(3)
        rpy = np.zeros(3)
        omega_body = np.zeros(3)
        rotation = np.eye(3)

    sensor = NavigationSensor(S.SensorConfig(position_noise=0.5, position_bias=(1, 0, 0),
                                             heading_bias_deg=10), np.random.default_rng(3))
    obs = [sensor.observe(State()) for _ in range(4000)]
    p = np.array([o.position for o in obs])
    np.testing.assert_allclose(p.mean(0), [1, 0, 0], atol=0.05)  # 3 sd of the mean: 0.024
    np.testing.assert_allclose(p.std(0), 0.5, rtol=0.05)
    assert obs[0].heading == pytest.approx(np.deg2rad(10))


def test_sensor_delay_returns_the_measurement_from_delay_seconds_ago():
    from swarm_sim.sensors.navigation import NavigationSensor

    class State:
        def __init__(self, t):
            self.time = t
            self.position = np.array([t, 0.0, 0.0])  # moving at 1 m/s
            self.vel_world = np.array([1.0, 0, 0])
            self.rpy = np.zeros(3)
            self.omega_body = np.zeros(3)
            self.rotation = np.eye(3)

    sensor = NavigationSensor(S.SensorConfig(delay=0.3), np.random.default_rng(0))
    seen = [sensor.observe(State(k * 0.1)) for k in range(20)]
    assert seen[0].t == 0.0 and seen[2].t == 0.0  # nothing 0.3 s old yet: the oldest
    for k in range(3, 20):
        assert seen[k].t == pytest.approx((k - 3) * 0.1)  # exactly 0.3 s (three ticks) late
        assert seen[k].position[0] == pytest.approx((k - 3) * 0.1)


def test_disturbances():
    cfgs = [S.DisturbanceConfig(type="constant", vehicles=["b"], force=(1, 2, 3)),
            S.DisturbanceConfig(type="sinusoidal", force=(10, 0, 0), period=4.0, frame="world"),
            S.DisturbanceConfig(type="random", torque=(0, 0, 1), interval=1.0, start=5.0)]
    d = Disturbances(cfgs, ["a", "b"], seed=9)
    body, world = d(1.0)  # sin(2 pi / 4) = 1
    np.testing.assert_allclose(body[1, :3], [1, 2, 3])
    np.testing.assert_allclose(body[0], 0)
    np.testing.assert_allclose(world[:, 0], [10, 10])
    b1, _ = d(5.2)
    b2, _ = d(5.9)
    b3, _ = d(6.1)
    assert b1[0, 5] == b2[0, 5] != b3[0, 5]  # piecewise constant over 1 s intervals
    assert np.all(np.abs(b1[:, 5]) <= 1.0)
    again = Disturbances(cfgs, ["a", "b"], seed=9)
    assert again(6.1)[0][0, 5] == b3[0, 5]  # stateless per interval: same seed, same forces
    # many times at once (the samples' record of them): each time as called alone, bit for bit
    cfgs.append(S.DisturbanceConfig(type="sinusoidal", vehicles=["a"], torque=(0.0, 0.3, 0.5),
                                    period=12.566, phase_deg=30.0, start=2.0, end=9.0))
    d = Disturbances(cfgs, ["a", "b"], seed=9)
    times = np.concatenate([0.01 * np.arange(1200), [2.0, 9.0, 5.0]])
    body, world = d.rows(times)
    for j, t in enumerate(times.tolist()):
        b, w = d(t)
        assert np.array_equal(body[j], b) and np.array_equal(world[j], w), t


def test_seamount_is_a_closed_solid_with_the_cosine_profile():
    from swarm_sim.obstacles import make_obstacle

    cfg = S.SeamountObstacle(type="seamount", name="sm", center=(100.0, 50.0), height=90.0,
                             radius=60.0, base_depth=120.0)
    sm = make_obstacle(cfg, None)
    m = sm.mesh()
    assert m.is_watertight and m.is_winding_consistent and m.volume > 0
    assert sm.height_at(100.0, 50.0) == pytest.approx(-30.0)  # summit: -120 + 90
    assert sm.height_at(130.0, 50.0) == pytest.approx(-120 + 45.0)  # half-way: (1 + cos(pi/2))/2
    assert sm.height_at(300.0, 50.0) == pytest.approx(-120.0)
    # straight above the summit the clearance is the height difference; below the surface < 0
    d = sm.distance(np.array([[100.0, 50.0, -10.0], [100.0, 50.0, -40.0]]))
    assert d[0] == pytest.approx(20.0, abs=1e-6)  # straight above the summit: exact
    assert -10.0 < d[1] < -9.5  # 10 m under a summit of 8 m curvature radius: nearer to its flank


def test_seamount_distance_is_the_perpendicular_distance_to_the_cosine_surface():
    from scipy.optimize import minimize

    from swarm_sim.obstacles import make_obstacle

    cfg = S.SeamountObstacle(type="seamount", name="sm", center=(0.0, 0.0), height=300.0,
                             radius=250.0, base_depth=600.0, extent=400.0)
    sm = make_obstacle(cfg, None)
    rng = np.random.default_rng(3)
    p = np.column_stack([rng.uniform(-300, 300, 40), rng.uniform(-300, 300, 40), np.zeros(40)])
    p[:, 2] = sm.height_at(p[:, 0], p[:, 1]) + rng.uniform(-10, 40, 40)

    def exact(q):  # the nearest point of z = h(x, y) by direct minimisation
        f = lambda xy: np.sum((np.array([xy[0], xy[1], sm.height_at(xy[0], xy[1])]) - q) ** 2)  # noqa: E731
        r = minimize(f, q[:2], method="Nelder-Mead", options={"xatol": 1e-7, "fatol": 1e-12, "maxiter": 5000})
        return np.sign(q[2] - sm.height_at(q[0], q[1])) * np.sqrt(r.fun)

    ref = np.array([exact(q) for q in p])
    # on the flank, 45 degrees steep; the profile's polyline sagitta bounds the error at ~1e-5 m
    assert sm.distance(p) == pytest.approx(ref, abs=1e-4)


class _PerEdgeQueue:
    """The comms queue as first written (one heap entry per receiver, one loss draw per edge in
    a loop), on networks of its own: the reference the shared-entry queue of CommGraph must
    reproduce exactly."""

    def __init__(self, config, ids, rng):
        self.networks = CommGraph(config, ids, None, rng).networks  # its own slots
        self.rng, self.queue, self.count = rng, [], 0
        self.inbox = {vid: {} for vid in ids}

    def broadcast(self, m, positions):
        import heapq

        for net in self.networks:
            if not net.take_slot(m.sender, m.t_sent):
                continue
            for receiver in net.receivers[m.sender]:
                if net.loss and self.rng.random() < net.loss:
                    continue
                delay = net.delay
                if net.sound_speed:
                    gap = positions[receiver] - positions[m.sender]
                    delay += float(np.linalg.norm(gap)) / net.sound_speed
                self.count += 1
                heapq.heappush(self.queue, (m.t_sent + delay, self.count, receiver, m))

    def deliver(self, t):
        import heapq

        while self.queue and self.queue[0][0] <= t + 1e-12:
            _, _, receiver, m = heapq.heappop(self.queue)
            old = self.inbox[receiver].get(m.sender)
            if old is None or old.t_sent <= m.t_sent:
                self.inbox[receiver][m.sender] = m


@pytest.mark.parametrize("small", [0, 10**9], ids=["one-update", "one-by-one"])
def test_the_shared_queue_entries_deliver_what_one_entry_per_edge_delivered(small, monkeypatch):
    # reference: _PerEdgeQueue above, fed the same broadcasts and a generator in the same state:
    # a radio net (complete, 0.05 s, 20 % loss) and an acoustic one (star, range delay, 10 %
    # loss, 0.5 s slots), 8 vehicles broadcasting at jittered times for 30 s; the tables
    # updated in one vectorised pass per instant, or message by message (small deliveries);
    # each inbox lists its senders in the order they were first heard, as the reference's dicts
    import swarm_sim.comms.graph

    monkeypatch.setattr(swarm_sim.comms.graph, "SMALL_DELIVERY", small)
    radio = S.NetworkConfig(name="radio", topology="complete", delay=0.05, loss=0.2)
    sonar = S.NetworkConfig(name="acoustic", topology="star", hub="v0", delay=0.1, loss=0.1,
                            sound_speed=1500.0, interval=0.5)
    config = S.CommunicationConfig(networks=[radio, sonar])
    ids = [f"v{k}" for k in range(8)]
    g = CommGraph(config, ids, None, np.random.default_rng(3))
    ref = _PerEdgeQueue(config, ids, np.random.default_rng(3))
    rng = np.random.default_rng(11)
    pos = {v: rng.uniform(-500, 500, 3) for v in ids}
    delivered = 0
    for k in range(300):
        t = 0.1 * k
        for v in rng.permutation(ids):
            m = msg(v, t + rng.uniform(0, 0.01))
            g.broadcast(m, pos)
            ref.broadcast(m, pos)
        g.deliver(t)
        ref.deliver(t)
        assert {r: [(s, id(x)) for s, x in box.items()] for r, box in g.inbox.items()} == \
            {r: [(s, id(x)) for s, x in box.items()] for r, box in ref.inbox.items()}, t
        delivered += sum(len(b) for b in g.inbox.values())
    assert delivered > 10000 and 0 < g.dropped < g.sent
