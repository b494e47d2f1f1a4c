"""Compiled plain radio (swarm_sim.comms.radio, swarm_sim.native.radio): when every sender is
a native control group and every network is plain radio, the messages, losses, arrivals,
inboxes and counts are arrays and compiled loops, run inside MuJoCo's step; native followers
take their formation slots from those inboxes there.

Reference: the Python comms graph of the same scenario and seed (``Runner(plan, native=False)``,
its queue of Message objects, tested on its own in test_comms.py): the compiled radio must leave
the same inboxes (sender, send time, every field, the order first heard), the same counts per
link and network, and the same runs, bit for bit; a native follower's slot is the Python
FormationSlot's to the last bits (atan2 from the C library, not numpy: see
tests.test_native_control._assert_same).
"""

import math
import pickle

import numpy as np
import pytest

from swarm_sim.api import BatchController, Controller, RowView, register, wrap
from swarm_sim.comms.radio import why_not_compiled
from swarm_sim.native import radio as NR
from swarm_sim.runtime import Runner, prepare
from swarm_sim.runtime.loop import plain_senders
from swarm_sim.runtime.observers import TimeSeries
from tests.test_checkpoint import _whole_and_resumed
from tests.test_native_control import FOLLOWER_TOLERANCE, _assert_same, _usv_fleet, _variant

BOATS = ("usv1", "usv2", "usv3")  # default's followers


def _run(scenario, native: bool, duration: float):
    series = TimeSeries()
    runner = Runner(prepare(scenario, duration=duration), [series], native=native)
    runner.reset()
    assert runner.run()[0] == "ok"
    return runner, series.arrays()


def _inboxes(runner) -> dict:
    """Every receiver's inbox as plain values, in its order."""
    return {r: [(s, m.t_sent, m.position.tolist(), m.velocity.tolist(), m.heading)
                for s, m in runner.comms.inbox[r].items()] for r in runner.comms.ids}


def _same_comms(native, python, duration: float, followers=()) -> None:
    """The same counts and inboxes; what followers sent (their own state: see _assert_same) to
    FOLLOWER_TOLERANCE."""
    assert native.comms.radio is not None and python.comms.radio is None
    assert native.comms.statistics(duration) == python.comms.statistics(duration)
    assert native.comms.series() == python.comms.series()
    a, b = _inboxes(native), _inboxes(python)
    assert a.keys() == b.keys()
    for r in a:
        assert [m[:2] for m in a[r]] == [m[:2] for m in b[r]]  # who, sent when, in that order
        for x, y in zip(a[r], b[r]):
            if x[0] in followers:
                assert np.allclose(x[2] + x[3] + [x[4]], y[2] + y[3] + [y[4]], rtol=0,
                                   atol=FOLLOWER_TOLERANCE)
            else:
                assert x == y


def _carried_alike(scenario, T: float, followers=(), loose_senders=()):
    """The scenario run for T s natively and on the Python path: the same counts and inboxes
    (:func:`_same_comms`; what ``loose_senders`` sent to the followers' tolerance) and the same
    runs (``_assert_same``, the ``followers`` to their tolerance); returns (native runner, its
    series, Python runner)."""
    native, series = _run(scenario, True, T)
    python, series_p = _run(scenario, False, T)
    _same_comms(native, python, T, loose_senders)
    _assert_same(series, series_p, followers)
    return native, series, python


def _two_networks(fleet: dict) -> dict:
    """The fleet on two networks: a lossy complete one whose modems take a message at most every
    0.05 s, and a chain with a long delay (0.5 s: hundreds of arrivals pending at once)."""
    ids = list(fleet["vehicles"])
    fleet["communication"] = {"networks": [
        {"name": "wide", "topology": "complete", "delay": 0.1, "loss": 0.3, "interval": 0.05},
        {"name": "chain", "topology": "chain", "order": ids, "delay": 0.5, "loss": 0.1}]}
    return fleet


@pytest.mark.parametrize("case", ["default", "fleet_two_networks"])
def test_compiled_radio_carries_what_the_python_graph_carries(case):
    # default: the drone's 250 Hz messages over a lossy, delayed star to the boats (Python
    # receivers, reading inboxes made from the tables); the fleet: four native senders on two
    # networks with different delays, a modem interval and losses (arrivals merged by time)
    scenario = "default" if case == "default" else _two_networks(_usv_fleet(4))
    T = 6.0
    native, series, python = _carried_alike(scenario, T, BOATS if case == "default" else ())
    stats = native.comms.statistics(T)
    assert stats["delivered"] > 0 and stats["dropped"] > 0  # losses were drawn and applied
    if case != "default":
        wide = stats["networks"]["wide"]
        # the interval: each vessel ticks at 50 Hz and its modem takes every third tick (0.06 s)
        assert wide["transmissions"] == 4 * len(np.arange(0.0, T + 1e-9, 0.06))
        assert native.comms.radio.cap > 64  # the chain's pending arrivals outgrew the first heap


def test_busy_modems_and_tdma_slots_carry_what_the_python_graph_carries():
    # the fleet's 50 Hz messages over two timed networks: a TDMA frame of 0.2 s (a 0.05 s slot
    # per sender, 17 ms on the air at 19.2 kbit/s: each message waits for its slot and most are
    # replaced by a newer one first) and a modem at 4.8 kbit/s without slots (67 ms on the air:
    # busy for three ticks, the waiting message replaced, the rest late); losses on both.
    # Every count (superseded, late, airtime, the busiest modem's share) and inbox as the
    # Python graph's, the runs bit for bit
    fleet = _usv_fleet(4)
    fleet["communication"] = {"networks": [
        {"name": "slots", "topology": "complete", "delay": 0.01, "loss": 0.1, "bit_rate": 19200.0,
         "tdma": True, "interval": 0.2},
        {"name": "busy", "topology": "chain", "delay": 0.02, "loss": 0.1, "bit_rate": 4800.0}]}
    T = 6.0
    native, series, python = _carried_alike(fleet, T)
    assert native.native_loop is not None
    stats = native.comms.statistics(T)["networks"]
    for name in ("slots", "busy"):
        assert stats[name]["superseded"] > 0 and stats[name]["delivered"] > 0
    # (its utilisation, 1.001 here, counts time on the air past the run's end: issue 42's item 4,
    # the Python graph's rule, which compiled radio keeps)
    assert stats["busy"]["late"] > 0 and stats["busy"]["busiest_modem_utilisation"] > 0.5


def test_event_triggered_senders_broadcast_when_the_python_graph_has_them_broadcast():
    # the fleet broadcasting on events (its receivers predict each sender's position from its
    # last message; a new one when it has drifted 0.3 m or its velocity 0.2 m/s, not within
    # 0.1 s of the last, at the latest after 2 s) over a lossy, delayed complete graph: the
    # rule runs in compiled radio's send, per network, with the Python policy's operations
    fleet = _usv_fleet(4)
    fleet["communication"]["broadcast"] = {"policy": "event_triggered", "threshold": 0.3,
                                           "velocity_threshold": 0.2, "min_interval": 0.1,
                                           "max_interval": 2.0}
    T = 8.0
    native, series, python = _carried_alike(fleet, T)
    assert native.native_loop is not None and native.comms.policies
    events = native.comms.statistics(T)["event_triggered"]
    assert events == python.comms.statistics(T)["event_triggered"]
    ticks = int(T * 50) + 1
    for vid, counts in events.items():  # every tick either sent or held, and most held
        assert vid in native.comms.ids
        assert counts["messages"] + counts["held"] == ticks and counts["held"] > counts["messages"] > 4


def test_acoustic_links_arrive_after_their_travel_times_as_the_python_graph_has_them():
    # the fleet on an acoustic network (no bit rate): each copy is due delay + range / c after
    # sending, the range between the true positions then; with c = 50 m/s the travel times
    # (the vessels some 7-20 m apart: 0.13-0.4 s) exceed the ticks, so copies of one message
    # arrive at different receivers at different steps and later messages overtake earlier
    # ones on the shorter links: the heap must pop them as the Python graph's queue does
    fleet = _usv_fleet(4)
    fleet["communication"] = {"networks": [
        {"name": "sea", "topology": "complete", "delay": 0.02, "loss": 0.2, "interval": 0.04,
         "medium": "acoustic", "sound_speed": 50.0}]}
    T = 6.0
    native, series, python = _carried_alike(fleet, T)
    assert native.native_loop is not None and native.comms.acoustic
    stats = native.comms.statistics(T)["networks"]["sea"]
    assert stats["delivered"] > 0 and stats["dropped"] > 0
    # the last arrival's age at a receiver: at least the delay plus its range over c
    here = native.world.state_table()[:, :3]
    index = native.comms.index
    for r in native.comms.ids:
        for s_id, m in native.comms.inbox[r].items():
            d = float(np.linalg.norm(here[index[r]] - here[index[s_id]]))
            assert T - m.t_sent >= 0.02 + 0.8 * d / 50.0  # (they move < 20 % of the range meanwhile)


def test_native_followers_take_their_slots_from_what_they_hear():
    # default: the boats' LOS/PID ticks inside mj_step too, each slot from the drone's newest
    # message in the boat's compiled inbox (50 ms delay, 2 % loss); the runner no longer wakes
    # for their 10 Hz ticks
    T = 20.0
    native, series, python = _carried_alike("default", T, BOATS)
    groups = {type(g).__name__: g for g in native.native_loop.groups}
    assert groups["NativeUSVGroup"].group.ids == BOATS and groups["NativeUSVGroup"].followers
    assert not [task for task in native._wake.tasks if task.kind == "control"]
    # and they fly the wedge: within 3 m of their slots from 15 s (reference: the slots)
    late = series["t"] > 15.0
    assert max(np.nanmax(series[f"{b}/formation_error"][late]) for b in BOATS) < 3.0


def test_a_follower_the_runner_ticks_hears_what_arrived_by_then():
    # quadrotor_circle_wind: the lead's 250 Hz messages reach the wingman 20 ms later, at the
    # wingman's own ticks, some of which the runner runs itself (at the samples' instants): it
    # must deliver what is due first, as MuJoCo's callback does (the Python path delivers
    # before any law acts); without it the wingman's rotor speeds at those ticks were 70 rad/s
    # off, flown from the message before
    T = 6.0
    native, series, python = _carried_alike("quadrotor_circle_wind", T, ("wing",), ("wing",))
    assert [g.followers for g in native.native_loop.groups] == [True]


@pytest.mark.parametrize("frame", ["leader_heading", "world"])
def test_a_heard_slot_is_the_python_formation_slots(frame):
    # the compiled slot from a receiver's inbox tables against FormationSlot called on the same
    # inbox (reference: its numpy formulas), for leaders moving and nearly still (below 0.3 m/s
    # the frame follows the leader's yaw), and nothing heard (not valid: hold)
    scenario = _variant("default")
    scenario["formation"]["frame"] = frame
    runner = Runner(prepare(scenario, duration=1.0))
    runner.reset()
    radio, index = runner.comms.radio, runner.comms.index
    rng = np.random.default_rng(7)
    leader, boats = index["uav"], [index[b] for b in BOATS]
    modes = np.full(3, 2 if frame == "leader_heading" else 1, np.int64)
    for trial in range(200):
        t = 5.0 + trial * 0.01
        for r in boats:
            radio.heard[r, leader] = trial > 0  # heard (so in its inbox) from trial 1
            radio.heard_order[r, 0], radio.n_heard[r] = leader, int(trial > 0)
            radio.sent_at[r, leader] = t - rng.uniform(0.0, 0.2)
            speed = rng.choice([0.1, 2.0])
            course = rng.uniform(-np.pi, np.pi)
            radio.fields[r, leader] = [*rng.normal(0, 20, 3), speed * np.cos(course),
                                       speed * np.sin(course), rng.normal(), rng.uniform(-3, 3)]
        valid, th = np.zeros(3, np.uint8), np.zeros(3)
        tp, tv, ta = np.zeros((3, 3)), np.zeros((3, 3)), np.ones((3, 3))
        for i, b in enumerate(BOATS):
            tp[i], tv[i] = runner.agents[b].target.f.offset_and_rate(b, t)
        NR.heard_slots(radio._header, np.array(boats, np.int64), np.full(3, leader, np.int64),
                       modes, t, valid, tp, tv, ta, th)
        for i, b in enumerate(BOATS):
            target = runner.agents[b].target(t, radio.inbox(boats[i]))
            if trial == 0:
                assert target is None and valid[i] == 0 and not tp[i].any() and np.isnan(th[i])
                continue
            assert valid[i] == 1 and not ta[i].any()
            assert np.allclose(tp[i], target.position, rtol=0, atol=1e-12)
            assert np.allclose(tv[i], target.velocity, rtol=0, atol=1e-12)
            if target.heading is None:
                assert np.isnan(th[i])
            else:
                assert abs(th[i] - target.heading) < 1e-15


def test_followers_hear_a_message_the_instant_it_is_sent_as_the_python_path_does():
    # no delay: a message sent at a tick is due at that tick, and the Python path's vehicles
    # broadcast while observing, so a follower acts on its leader's message of the same
    # instant; the native ticks observe, send and deliver, then act, inside the step and at the
    # runner's instants alike (the boats tick natively, 2 % loss)
    T = 8.0
    scenario = _variant("default", communication={"topology": "star", "hub": "uav",
                                                  "directed": True, "loss": 0.02})
    native, series, python = _carried_alike(scenario, T, BOATS)
    assert [g.group.ids for g in native.native_loop.groups] == [("uav",), BOATS]
    assert native.comms.radio is not None
    # the inboxes hold the drone's messages of the very instant the boats last ticked (10 Hz)
    assert {m.t_sent for r in BOATS for m in native.comms.inbox[r].values()} == {native.world.time}


def test_native_followers_go_on_exactly_from_a_checkpoint(tmp_path):
    # saved with messages pending in the rings and draws left in the stream
    whole, resumed = _whole_and_resumed(
        prepare("default", duration=6.0), 2.33, tmp_path,
        lambda r: r.comms.radio is not None and len(r.native_loop.groups) == 2,
        lambda r: r.comms.radio is not None and r.world.control is r.native_loop)
    _assert_same(whole, resumed)


def _toward_heard(t, position, heading, neighbours, gain):
    """Surge force (N) and yaw moment (N m) towards the mean of the heard neighbours' positions,
    each carried to now from its send time."""
    if not neighbours:
        return 0.0, 0.0
    p = np.mean([m.position + m.velocity * (t - m.t_sent) for m in neighbours.values()], axis=0)
    d = p - position
    err = wrap(math.atan2(d[1], d[0]) - heading)
    return gain * min(float(np.hypot(d[0], d[1])), 10.0), 2.0 * err


@register("test_toward_heard")
class TowardHeard(Controller):
    """A user's law that reads its inbox (:func:`_toward_heard`)."""

    outputs = ("force_x", "torque_z")
    defaults = {"gain": 4.0}

    def step(self, t, obs, neighbours, target) -> dict:
        fx, tz = _toward_heard(t, obs.position, obs.heading, neighbours, self.p["gain"])
        return {"force_x": fx, "torque_z": tz}


class TowardHeardBatch(BatchController):
    """:class:`TowardHeard` for a group: one call per tick, the inboxes as a list."""

    outputs = ("force_x", "torque_z")
    defaults = {"gain": 4.0}

    def step(self, t, obs, inbox, targets) -> dict:
        out = np.array([_toward_heard(t, obs.position[i], float(obs.heading[i]), box, self.p["gain"][i])
                        for i, box in enumerate(inbox)]).reshape(-1, 2)
        return {"force_x": out[:, 0], "torque_z": out[:, 1]}


@register("test_toward_heard_batch")
class TowardHeardRows(RowView):
    batched = TowardHeardBatch


@pytest.mark.parametrize("law", ["test_toward_heard", "test_toward_heard_batch"])
@pytest.mark.parametrize("case", ["two_networks", "acoustic", "event_triggered", "tdma"])
def test_python_senders_on_compiled_radio_carry_what_the_python_graph_carries(law, case):
    # a user's Python law (per vehicle, and batched: one group) reading its inbox at every
    # tick: with nothing to add to their messages, the vessels send on compiled radio from
    # Python; every count, inbox and run as the Python graph's, bit for bit
    fleet = _two_networks(_usv_fleet(4))
    nets = {"acoustic": [{"name": "sea", "topology": "complete", "delay": 0.02, "loss": 0.2,
                          "interval": 0.04, "medium": "acoustic", "sound_speed": 50.0}],
            "tdma": [{"name": "slots", "topology": "complete", "delay": 0.01, "loss": 0.1,
                      "bit_rate": 19200.0, "tdma": True, "interval": 0.2}]}
    if case in nets:
        fleet["communication"] = {"networks": nets[case]}
    if case == "event_triggered":
        fleet["communication"] = {"topology": "complete", "delay": 0.1, "loss": 0.2, "broadcast": {
            "policy": "event_triggered", "threshold": 0.3, "min_interval": 0.1, "max_interval": 2.0}}
    for v in fleet["vehicles"].values():
        v["controller"] = {"type": law, "rate": 50}
    T = 5.0
    native, series, python = _carried_alike(fleet, T)
    assert native.native_loop is None and native.comms.radio.python_senders
    stats = native.comms.statistics(T)
    assert stats["delivered"] > 0 and stats["dropped"] > 0
    if case == "event_triggered":
        assert stats["event_triggered"] == python.comms.statistics(T)["event_triggered"]


@register("test_toward_heard_late")
class TowardLastHeard(Controller):
    """A user's law that keeps its inbox and steers by it at its next tick (reading it only
    then: compiled radio's inbox is filled when first read, as the tables were at its tick)."""

    outputs = ("force_x", "torque_z")
    defaults = {"gain": 4.0}

    def reset(self) -> None:
        self.kept = {}

    def step(self, t, obs, neighbours, target) -> dict:
        fx, tz = _toward_heard(t, obs.position, obs.heading, self.kept, self.p["gain"])
        self.kept = neighbours
        return {"force_x": fx, "torque_z": tz}


def test_an_inbox_read_a_tick_late_is_the_one_of_its_tick():
    # the law reads at tick k + 1 the inbox it was given at tick k, after the tables have
    # changed: the same runs as on the Python graph (whose inboxes are copies made at the tick)
    fleet = _two_networks(_usv_fleet(4))
    for v in fleet["vehicles"].values():
        v["controller"] = {"type": "test_toward_heard_late", "rate": 50}
    native, _, _ = _carried_alike(fleet, 3.0)
    assert native.comms.radio is not None and native.comms.radio.python_senders


def test_an_inbox_filled_when_read_is_the_dict_it_reads():
    # LazyInbox against the plain dict its rows give: every way a law might look at it
    import copy
    import pickle

    from swarm_sim.comms.radio import LazyInbox

    class Rows:
        reads = 0

        def __getitem__(self, k):
            Rows.reads += 1
            return {"a": 1.0, "b": 2.0} if k == 0 else {}

    rows = Rows()
    box, empty = LazyInbox(rows, 0), LazyInbox(rows, 1)
    assert Rows.reads == 0  # made, not read
    assert isinstance(box, dict) and box == {"a": 1.0, "b": 2.0} and Rows.reads == 1
    assert len(box) == 2 and list(box) == ["a", "b"] and "a" in box and box.get("c") is None
    assert dict(box) == {**box} == box.copy() == {"a": 1.0, "b": 2.0}
    assert list(box.items()) == [("a", 1.0), ("b", 2.0)] and Rows.reads == 1  # read once
    assert not empty and len(empty) == 0 and empty == {}
    fresh = LazyInbox(rows, 0)
    assert {} != fresh and fresh == {"a": 1.0, "b": 2.0}  # the reflected comparison fills it
    for made in (LazyInbox(rows, 0), LazyInbox(rows, 0)):
        assert type(pickle.loads(pickle.dumps(made))) is dict
        assert copy.deepcopy(made) == {"a": 1.0, "b": 2.0}
    mutated = LazyInbox(rows, 0)
    mutated["c"] = 3.0  # the law's own: filled first, then changed
    del mutated["a"]
    assert mutated == {"b": 2.0, "c": 3.0} and mutated.pop("b") == 2.0
    assert repr(LazyInbox(rows, 0)) == repr({"a": 1.0, "b": 2.0})

    def keywords(**kw):
        return kw

    assert keywords(**LazyInbox(rows, 0)) == {"a": 1.0, "b": 2.0}
    merged = {"z": 0.0}
    merged.update(LazyInbox(rows, 0))
    assert merged == {"z": 0.0, "a": 1.0, "b": 2.0}


@pytest.mark.parametrize("law, duration, at", [("test_toward_heard", 4.0, 1.73),
                                               ("test_toward_heard_late", 3.0, 1.37)])
def test_python_senders_on_compiled_radio_go_on_exactly_from_a_checkpoint(law, duration, at,
                                                                           tmp_path):
    # saved mid-run with copies pending on a delayed acoustic network; resumed in a new runner
    # (the inbox Messages are a cache made again from the tables): the same run, bit for bit;
    # the late reader's kept inbox is pickled with its law (as the plain dict it reads)
    fleet = _usv_fleet(4)
    fleet["communication"] = {"networks": [{"name": "sea", "topology": "complete", "delay": 0.02,
                                            "loss": 0.2, "medium": "acoustic", "sound_speed": 50.0}]}
    for v in fleet["vehicles"].values():
        v["controller"] = {"type": law, "rate": 50}
    whole, resumed = _whole_and_resumed(
        prepare(fleet, duration=duration), at, tmp_path,
        lambda r: r.comms.radio is not None and r.comms.radio.python_senders,
        lambda r: r.comms.radio is not None and r.comms.radio.python_senders)
    _assert_same(whole, resumed)


def test_python_senders_with_a_payload_keep_the_python_graph():
    # seed 002's hub relays the AUVs' references in its messages: with every law in Python
    # (its native ticks carry them on compiled radio), the Python graph carries them
    runner = Runner(prepare("seed002_remus_school_seamount_ci", duration=0.5), native=False)
    runner.reset()
    assert runner.native_loop is None and runner.comms.radio is None
    plain = plain_senders(runner.agents)
    assert "usv" not in plain and {"auv1", "auv2", "auv3"} <= plain
    assert why_not_compiled(runner.comms, set(), plain) == "usv sends on comms a payload"


def test_a_vehicle_sending_from_python_keeps_the_python_graph():
    # an undirected star: the boats talk back to the drone, and their law stays in Python (its
    # navigation is delayed)
    scenario = _variant("default", communication={"topology": "star", "hub": "uav",
                                                  "delay": 0.05, "loss": 0.02})
    for boat in BOATS:
        scenario["vehicles"][boat]["sensors"]["delay"] = 0.1
    runner = Runner(prepare(scenario, duration=0.5))
    runner.reset()
    assert runner.native_loop is not None and runner.comms.radio is None
    assert why_not_compiled(runner.comms, runner.native_loop.ids) == "usv1 sends on comms from Python"
    assert runner.run()[0] == "ok"


def test_a_pickled_radio_keeps_its_counts_on_the_networks():
    # pickled with a checkpoint: the networks' count tables are views of the radio's again
    runner, _ = _run("default", True, 2.0)
    copy = pickle.loads(pickle.dumps(runner.comms))
    copy.radio.links[0, 0, 1, 0] += 1  # the sent table of network 0, link uav -> usv1
    assert copy.networks[0].counts.sent[1, 0] == runner.comms.networks[0].counts.sent[1, 0] + 1
    assert copy.series() == runner.comms.series()


def test_an_observer_with_a_per_vehicle_command_hook_hears_every_tick_of_every_law():
    # an Observer overriding only ``command``: the per-vehicle laws' commands of a tick come to
    # it one by one in vehicle order (Observer.commands), a group's row by row; reference: the
    # ticks of a 50 Hz law over 1 s (51) for each vehicle, each the law's own command
    from swarm_sim.runtime.observers import Observer

    class Heard(Observer):
        def __init__(self):
            self.calls = []

        def command(self, runner, vehicle_id, t, command):
            self.calls.append((vehicle_id, t, dict(command)))

    fleet = _two_networks(_usv_fleet(4))
    ids = list(fleet["vehicles"])
    for k, v in enumerate(fleet["vehicles"].values()):
        v["controller"] = {"type": "test_toward_heard" if k < 3 else "test_toward_heard_batch",
                           "rate": 50}
    heard = Heard()
    runner = Runner(prepare(fleet, duration=1.0), [heard])
    runner.reset()
    assert runner.run()[0] == "ok"
    for vid in ids:
        mine = [(t, c) for v, t, c in heard.calls if v == vid]
        assert [round(t, 6) for t, _ in mine] == [round(0.02 * k, 6) for k in range(51)]
        assert all(set(c) == {"force_x", "torque_z"} for _, c in mine)
    first = [v for v, t, _ in heard.calls if t == 0.0]
    assert first == ids  # in vehicle order at a tick
    last = runner.agents[ids[0]].vehicle.achieved
    assert last is not None


def test_a_groups_achieved_rows_are_its_vehicles_dicts():
    # the batched applier keeps the achieved wrench as its rows; the group's observation takes
    # them as they are. Reference: api.achieved_rows of each vehicle's achieved dict (the
    # per-vehicle path's), bit for bit; vehicles out of the applier's order fall back to it
    from swarm_sim.api import achieved_rows
    from swarm_sim.vehicles.base import achieved_block

    fleet = _two_networks(_usv_fleet(4))
    for v in fleet["vehicles"].values():
        v["controller"] = {"type": "test_toward_heard_batch", "rate": 50}
    runner = Runner(prepare(fleet, duration=1.0))
    runner.reset()
    for _ in range(30):
        runner.step()
    vehicles = [a.vehicle for a in runner.groups[0].agents]
    block = achieved_block(vehicles)
    dicts = achieved_rows([v.achieved for v in vehicles])  # read: each a dict now
    assert block is not None and list(block) == list(dicts) == ["force_x", "torque_z"]
    assert all(np.array_equal(block[k], dicts[k]) for k in dicts)
    assert not np.allclose(block["force_x"], block["force_x"][0])  # rows of their own
    runner.step()
    assert achieved_block(vehicles[::-1]) is None and achieved_block(vehicles[:2]) is None
