"""The run's samples: taken by compiled code inside MuJoCo's step (between the runner's
wake-ups) or by the runner at its instants, into one ring, and handed to the observers in blocks.

References: the Python path of the same run (``Runner(plan, native=False)``, which takes every
sample at its own instants), the world's own numpy count of hull contacts
(``World.vehicle_contacts``), the recording trail's point-by-point rule, and the closed forms of
a slot error and a clearance.
"""

import numpy as np
import pytest

from swarm_sim.recording import Trail
from swarm_sim.runtime import Runner, prepare
from swarm_sim.runtime.execute import resolve
from swarm_sim.runtime.observers import Encounters, Observer, TimeSeries
from tests.test_native_control import _assert_same


def _two_boats_touching() -> dict:
    """Two USVs of ``usv_station_keeping`` steering for the same point with their compiled
    LOS/PID, the second from 3 m north: their hulls meet again and again; a buoy near the
    second's start."""
    data = resolve("usv_station_keeping").data
    u1 = data["vehicles"]["usv1"]
    u1["initial"] = {"pos": [0.0, 0.0, None], "rpy_deg": [0, 0, 0]}
    u2 = {**u1, "initial": {"pos": [0.0, 3.0, None], "rpy_deg": [0, 0, -90]}}
    data["vehicles"]["usv2"] = u2
    data["obstacles"] = [{"name": "buoy", "type": "sphere", "pos": [0.0, 6.0, 0.0], "radius": 0.5,
                          "detection_radius": 3.0, "safety_radius": 1.0}]
    data["duration"] = 20.0
    return data


class WorldContacts(Observer):
    """At each sample, the world's own count of hull contacts (the runner is then at snap.t)."""

    def start(self, runner):
        self.t, self.counts = [], []

    def sample(self, runner, snap):
        assert runner.time == snap.t
        self.t.append(snap.t)
        self.counts.append(runner.world.vehicle_contacts().copy())


def _runs(data, observers=()):
    out = []
    for native in (True, False):
        series, enc = TimeSeries(), Encounters()
        runner = Runner(prepare(data), [series, enc, *observers] if not native else [series, enc],
                        native=native)
        runner.reset()
        assert runner.run()[0] == "ok"
        out.append((runner, series.arrays()))
    return out


def test_samples_inside_the_step_are_the_runners_own():
    # the native run's samples (taken by MuJoCo's callback between wake-ups) equal the Python
    # path's (each taken by the runner at its instant): states, controls, contacts of hulls
    # touching at the start, clearances to a buoy, the encounters they make
    counter = WorldContacts()
    (native, a), (python, b) = _runs(_two_boats_touching(), [counter])
    assert native._samples_inside and native.native_loop is not None
    assert not python._samples_inside
    _assert_same(a, b)
    assert native.events == python.events and any("buoy" in text for _, text in native.events)
    # the contacts against the world's own numpy count at each sample
    contacts = np.stack([b["usv1/contacts"], b["usv2/contacts"]], 1)
    assert np.array_equal(contacts, np.array(counter.counts)[:, :2])
    inside = ~np.isin(b["t"], [0.0, b["t"][-1]])  # (most samples are taken inside the step)
    assert contacts[inside].max() > 0 and (contacts[inside] > 0).sum() > 10
    # clearance: the distance to the sphere's surface less the vehicle's radius (1.1 m)
    d = np.linalg.norm(a["usv1/position"] - [0.0, 6.0, 0.0], axis=1) - 0.5 - 1.1
    assert np.allclose(a["clearance/buoy"][:, 0], d, rtol=0, atol=1e-12)


def test_the_runner_wakes_for_samples_only_when_it_must():
    # with the samples inside the step, the runner wakes for its service every 128 samples
    # (and the ticks' rings), not at each sample; a per-sample observer brings every wake-up back
    data = _two_boats_touching()
    counts = {}
    for name, observers in (("blocks", [TimeSeries()]), ("per sample", [TimeSeries(), WorldContacts()])):
        runner = Runner(prepare(data), observers)
        runner.reset()
        n = 0
        while not runner.done:
            runner.step()
            n += 1
        counts[name] = n
    samples = 20.0 * 20 + 1
    assert counts["blocks"] < samples / 20 and counts["per sample"] >= samples


def test_a_trail_extended_in_blocks_keeps_the_points_added_one_by_one():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(1000, 3))
    one, many = Trail(16), Trail(16)
    for p in points:
        one.add(p)
    i = 0
    while i < len(points):
        k = int(rng.integers(1, 40))
        many.extend(points[i:i + k])
        i += k
    assert (one.stride, one.seen, one.n) == (many.stride, many.seen, many.n)
    assert np.array_equal(one.points(), many.points())


def test_the_formation_errors_are_the_slot_distances():
    # default's boats: the slot from the drone's true state (its course above 0.3 m/s, the
    # offset turned by it), the error horizontal (a boat stays at z = 0)
    runner = Runner(prepare("default", duration=6.0), [series := TimeSeries()])
    runner.reset()
    runner.run()
    a = series.arrays()
    v = a["uav/vel_world"]
    heading = np.where(np.hypot(v[:, 0], v[:, 1]) > 0.3, np.arctan2(v[:, 1], v[:, 0]),
                       a["uav/rpy"][:, 2])
    c, s = np.cos(heading), np.sin(heading)
    d = np.array([-10.0, 8.0])  # usv1's offset in the leader's heading frame
    slot = a["uav/position"][:, :2] + np.stack([c * d[0] - s * d[1], s * d[0] + c * d[1]], 1)
    err = np.linalg.norm(slot - a["usv1/position"][:, :2], axis=1)
    assert np.allclose(a["usv1/formation_error"], err, rtol=0, atol=1e-12)
    assert np.isnan(a["uav/formation_error"]).all() and np.isfinite(a["uav/tracking_error"]).all()


@pytest.mark.parametrize("name", ["default", "usv_station_keeping"])
def test_a_snapshot_is_the_sample_of_now(name):
    # Runner.snapshot (the learning environments' info) gives the sample the run takes then
    runner = Runner(prepare(name, duration=2.0), [series := TimeSeries()])
    runner.reset()
    runner.run()
    snap = runner.snapshot()
    a = series.arrays()
    assert snap.t == a["t"][-1]
    qpos = runner.world.data.qpos
    for vid, state in snap.states.items():  # the run's last sample, and MuJoCo's state now
        assert np.array_equal(state.position, a[f"{vid}/position"][-1])
        adr = runner.world.vehicles[vid].qpos_adr
        assert np.array_equal(state.position, qpos[adr:adr + 3])
        assert np.array_equal(state.quat, qpos[adr + 3:adr + 7])
    for vid, e in snap.formation_error.items():
        assert e == a[f"{vid}/formation_error"][-1]


def test_the_metrics_of_now_are_those_of_the_runs_last_sample():
    # Runner.metrics_now (the learning environments' info) against the series the run wrote at
    # its last sample (the same instant): the formation error where a vehicle has a slot, else
    # its tracking error; the gaps as sampled and, independently, the distances between the
    # vehicles' positions less their radii (1.1 m each); the clearances as sampled
    runner = Runner(prepare("usv_column_obstacles", duration=2.0), [series := TimeSeries()])
    runner.reset()
    runner.run()
    errors, gaps, clearance = runner.metrics_now()
    a = series.arrays()
    for vid in runner.world.vehicles:
        formation = a[f"{vid}/formation_error"][-1]
        want = formation if formation == formation else a[f"{vid}/tracking_error"][-1]
        assert errors[vid] == want, vid
    assert np.isnan(a["lead/formation_error"][-1]) and np.isfinite(a["usv2/formation_error"][-1])
    assert np.array_equal(gaps, a["separation"][-1])
    p = np.array([runner.world.state(v).position for v in runner.world.vehicles])
    apart = np.linalg.norm(p[:, None] - p[None], axis=2) - 2 * 1.1
    off = ~np.eye(len(p), dtype=bool)
    assert np.allclose(gaps[off], apart[off], rtol=0, atol=1e-12) and np.isinf(np.diag(gaps)).all()
    assert sorted(clearance) == ["buoy_north", "buoy_south", "pier"]
    for name, c in clearance.items():
        assert np.array_equal(c, a[f"clearance/{name}"][-1])


@pytest.mark.parametrize("name", ["seed002_remus_school_seamount_ci", "mission_search_ci"])
def test_samples_sent_in_blocks_are_those_sent_one_by_one(name):
    # Runner.run keeps the runner's own samples (a Python-path run) to send 64 at a time, with
    # each one's signals as they were then; stepping by hand sends each at once: the same
    # series, and the same events in the same order (encounters among the others)
    plan = prepare(name, duration=12.0)
    out = []
    for by_run in (True, False):
        series, enc = TimeSeries(), Encounters()
        runner = Runner(plan, [series, enc], native=False)  # (the Python path's own samples)
        runner.reset()
        if by_run:
            assert runner.run()[0] == "ok"
        else:
            while not runner.done:
                runner.step()
        out.append((series.arrays(), runner.events))
    (a, events_a), (b, events_b) = out
    assert not runner._samples_inside
    _assert_same(a, b)
    assert any(k.split("/")[1] == "signal" for k in a.keys() if k.count("/") >= 2)
    assert events_a == events_b


def test_held_signals_are_taken_row_for_row():
    # segments of kept signals (a number held over its rows, or an array per row), taken a
    # number of rows at a time: a segment cut where it has more, its rest taken next
    from swarm_sim.runtime.samples import HeldSignals

    held = HeldSignals()
    held.add(3, {"a": {"x": np.array([1.0, 2.0, 3.0]), "y": 7.0}})
    held.add(2, {"a": {"x": np.array([4.0, 5.0])}})
    first = held.take(2)
    assert [n for n, _ in first] == [2] and np.array_equal(first[0][1]["a"]["x"], [1.0, 2.0])
    rest = held.take(3)
    assert [n for n, _ in rest] == [1, 2] and rest[0][1]["a"] == {"x": np.array([3.0]), "y": 7.0}
    assert held.rows == 0 and held.take(1) is None


def test_encounters_of_a_block_are_those_found_sample_by_sample():
    # reference: the zones and near pairs followed one sample at a time, written out here
    # (a zone's event when a vehicle enters a deeper zone than it was in at the sample before;
    # a pair's when it comes within NEAR_VEHICLE_GAP), against blocks of 1 to 40 samples
    from types import SimpleNamespace

    from swarm_sim.runtime.observers import NEAR_VEHICLE_GAP

    rng = np.random.default_rng(3)
    n, T = 4, 400
    obstacles = [SimpleNamespace(name="buoy", safety_radius=1.0, detection_radius=3.0),
                 SimpleNamespace(name="pier", safety_radius=2.0, detection_radius=6.0)]
    clearance = {o.name: np.cumsum(rng.normal(0, 0.8, (T, n)), axis=0) % 9.0 for o in obstacles}
    clearance["buoy"][50:60, 2] = np.nan  # a vehicle without a clearance for a while
    gaps = np.abs(np.cumsum(rng.normal(0, 0.4, (T, n, n)), axis=0)) % 3.0
    gaps = np.minimum(gaps, gaps.transpose(0, 2, 1))
    gaps[:, np.arange(n), np.arange(n)] = np.inf
    pos, t = rng.normal(size=(T, n, 3)), 0.1 * np.arange(T)
    ids = [f"v{i}" for i in range(n)]

    want, zones, near_before = [], {}, np.zeros((n, n), bool)
    for j in range(T):
        for o in obstacles:
            for i in range(n):
                d = clearance[o.name][j, i]
                zone = 2 if d < o.safety_radius else 1 if d < o.detection_radius else 0
                if zone > zones.get((i, o.name), 0):
                    want.append((t[j], f"{ids[i]} inside the {'safety' if zone == 2 else 'detection'}"
                                       f" radius of {o.name} (clearance {d:.2f} m) at t = {t[j]:.2f} s",
                                 "WARN" if zone == 2 else "INFO"))
                zones[i, o.name] = zone
        near = (gaps[j] < NEAR_VEHICLE_GAP) & np.triu(np.ones((n, n), bool), 1)
        for a, b in zip(*np.nonzero(near & ~near_before)):
            want.append((t[j], f"{ids[a]} and {ids[b]} within {gaps[j, a, b]:.2f} m at t = {t[j]:.2f} s",
                         "WARN"))
        near_before = near

    events = []
    runner = SimpleNamespace(plan=SimpleNamespace(ids=ids, obstacles=obstacles),
                             emit_event=lambda tt, text, p, level: events.append((tt, text, level)))
    enc = Encounters()
    enc.start(runner)
    j = 0
    while j < T:
        k = min(T, j + int(rng.integers(1, 41)))
        enc.sample_many(runner, SimpleNamespace(
            t=t[j:k], positions=pos[j:k], gaps=gaps[j:k],
            clearance={name: c[j:k] for name, c in clearance.items()}))
        j = k
    assert len(want) > 100 and any("within" in e[1] for e in want)
    assert events == want
