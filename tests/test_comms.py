"""Communication you can count: message sizes under the declared encodings, airtime at a bit
rate, busy modems, TDMA slots, acoustic collisions and half duplex, loss with range, the
per-link counts, and event-triggered broadcasting.

References: the byte tables of docs/communication.md (sums written out in each test); airtime
b / R and arrival t0 + delay + d / c in closed form; the loss-with-range law's binomial
statistics; the event-triggered rule's first event time under a velocity step in closed form
(||dv|| tau > threshold)."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from swarm_sim.api import Message, Target
from swarm_sim.comms import CommGraph
from swarm_sim.comms.encoding import ENCODINGS, message_bytes
from swarm_sim.comms.policy import EventTriggered
from swarm_sim.scenario import schema as S


def msg(sender, t, payload=None, pos=None, vel=None):
    return Message(sender, t, np.zeros(3) if pos is None else np.asarray(pos, float),
                   np.zeros(3) if vel is None else np.asarray(vel, float), 0.0, payload or {})


def graph(ids, rng=0, policies=None, **link):
    return CommGraph(S.CommunicationConfig(**link), ids, None, np.random.default_rng(rng), policies)


# -- sizes ----------------------------------------------------------------------------------------
def test_navigation_message_sizes_follow_the_encoding_tables():
    # header (sender 1 + type/length 1 + time) + 3 position + 3 velocity + heading
    assert message_bytes(msg("a", 0.0), ENCODINGS["float64"]) == 2 + 8 + 3 * 8 + 3 * 8 + 8 == 66
    assert message_bytes(msg("a", 0.0), ENCODINGS["float32"]) == 2 + 4 + 12 + 12 + 4 == 34
    assert message_bytes(msg("a", 0.0), ENCODINGS["compact"]) == 2 + 4 + 3 * 3 + 3 * 2 + 2 == 23


def test_payload_sizes_count_tags_counts_and_numbers():
    f32 = ENCODINGS["float32"]
    # a scalar: tag 1 + 4
    assert message_bytes(msg("a", 0, {"yaw_rate": 0.1}), f32) == 34 + 1 + 4
    # seed 001's formation estimate (3,): tag 1 + count 1 + 3 x 4
    assert message_bytes(msg("a", 0, {"formation_estimate": np.zeros(3)}), f32) == 34 + 1 + 1 + 12 == 48
    # the pigeon law's dict of three 3-lists: tag 1 + count 1 + 3 x (key 1 + count 1 + 3 x 4)
    swarm = {"acc": [0.0] * 3, "offset": [0.0] * 3, "leader_acc": [0.0] * 3}
    assert message_bytes(msg("a", 0, {"swarm": swarm}), f32) == 34 + 2 + 3 * 14
    # two relayed references, one with a heading: tag 1 + count 1 + 2 x key 1 + flags 1 +
    # 9 x 4 (position, velocity, acceleration) + 4 for the heading
    refs = {"b": Target(np.zeros(3), np.zeros(3), 0.5), "c": Target(np.zeros(3))}
    assert message_bytes(msg("a", 0, {"references": refs}), f32) == 34 + 2 + 2 * (1 + 1 + 36) + 4
    compact = ENCODINGS["compact"]  # 1 + 3 x 3 + 3 x 2 + 3 x 2 (+ 2 for a heading)
    assert message_bytes(msg("a", 0, {"references": refs}), compact) == 23 + 2 + 2 * (1 + 1 + 21) + 2


def test_a_payload_without_an_encoding_is_refused_by_name():
    with pytest.raises(TypeError, match="set"):
        message_bytes(msg("a", 0, {"x": {1, 2}}), ENCODINGS["float32"])


# -- bit rate, airtime, busy modems -------------------------------------------------------------
def test_radio_delivery_waits_for_the_airtime():
    g = graph(["a", "b"], topology="complete", delay=0.05, bit_rate=2720.0)  # 34 B = 272 bits: 0.1 s
    g.broadcast(msg("a", 0.0))
    g.deliver(0.05 + 0.1 - 1e-6)
    assert "a" not in g.inbox["b"]
    g.deliver(0.05 + 0.1)
    assert g.inbox["b"]["a"].t_sent == 0.0
    st = g.statistics(duration=1.0)["networks"]["comms"]
    assert st["bits_transmitted"] == 272 and st["bits_delivered"] == 272
    assert st["busiest_modem_utilisation"] == pytest.approx(0.1)


def test_a_busy_modem_sends_late_and_the_newest_message_replaces_a_waiting_one():
    g = graph(["a", "b"], topology="star", hub="a", directed=True, bit_rate=2720.0)  # 0.1 s each
    for k in range(10):  # made every 0.04 s for 0.4 s
        g.broadcast(msg("a", 0.04 * k))
    g.deliver(10.0)
    st = g.statistics()["networks"]["comms"]
    # on the air: 0.00-0.10 (made 0.00), 0.10-0.20 (made 0.08, late), 0.20-0.30 (made 0.16,
    # late), 0.30-0.40 (made 0.28, late), 0.40-0.50 (made 0.36, late); the others were
    # replaced while waiting
    assert st["transmissions"] == 5 and st["superseded"] == 5
    assert st["delivered"] == 5 and st["late"] == 4
    assert g.inbox["b"]["a"].t_sent == pytest.approx(0.36)


def test_tdma_slots_in_member_order_and_a_message_that_overruns_its_slot_is_late():
    ids = ["a", "b", "c"]
    g = graph(ids, topology="complete", interval=3.0, tdma=True, bit_rate=272 / 0.5)  # 0.5 s each
    g.broadcast(msg("c", 0.2))  # c's slot starts at 2 s (a: 0, b: 1)
    g.deliver(2.49)
    assert "c" not in g.inbox["a"]
    g.deliver(2.5)
    assert g.inbox["a"]["c"].t_sent == 0.2
    g.broadcast(msg("b", 3.5))
    g.broadcast(msg("b", 3.9))  # the newer replaces the waiting one before b's slot at 4 s
    g.deliver(4.5)
    assert g.inbox["a"]["b"].t_sent == 3.9
    st = g.statistics()["networks"]["comms"]
    assert st["superseded"] == 1 and st["late"] == 0
    big = graph(ids, topology="complete", interval=3.0, tdma=True, bit_rate=272 / 0.5)
    big.broadcast(msg("a", 0.0, {"state": np.zeros(20)}))  # 34 + 82 B = 1.7 s > its 1 s slot
    big.deliver(10.0)
    assert big.statistics()["networks"]["comms"]["late"] == 2


def test_validation_refuses_a_message_that_cannot_fit_its_slot():
    base = {"name": "x", "duration": 1.0,
            "vehicles": {v: {"model": "usv"} for v in ("a", "b", "c", "d")}}
    ok = {"topology": "complete", "interval": 4.0, "tdma": True, "bit_rate": 272.0}  # 1 s slots
    S.Scenario(**base, communication=ok)
    with pytest.raises(ValidationError, match=r"communication\.bit_rate: a message from a is at "
                                              r"least 34 bytes under 'float32' \(272 bits\)"):
        S.Scenario(**base, communication={**ok, "bit_rate": 200.0})
    S.Scenario(**base, communication={**ok, "bit_rate": 200.0, "encoding": "compact"})  # 184 bits


# -- acoustic: collisions, half duplex, travel time ---------------------------------------------
def acoustic(ids, **kw):
    return graph(ids, topology="complete", sound_speed=1500.0, bit_rate=272.0, **kw)  # 1 s each


def test_overlapping_arrivals_collide_and_separated_ones_do_not():
    pos = {"r": np.zeros(3), "a": np.array([1500.0, 0, 0]), "b": np.array([-1500.0, 0, 0])}
    g = acoustic(["r", "a", "b"])
    g.broadcast(msg("a", 0.0), pos)  # both reach r over 1-2 s: both lost there
    g.broadcast(msg("b", 0.5), pos)  # (arrives at r 1.5-2.5 s)
    g.deliver(10.0)
    st = g.statistics()["networks"]["comms"]
    assert st["dropped_by_cause"]["collision"] == 2
    assert "a" not in g.inbox["r"] and "b" not in g.inbox["r"]
    # a and b hear each other 3000 m apart: a's message reaches b at 2-3 s, after b sent at
    # 0.5-1.5 s; b's reaches a at 2.5-3.5 s: both delivered
    assert g.inbox["b"]["a"].t_sent == 0.0 and g.inbox["a"]["b"].t_sent == 0.5
    h = acoustic(["r", "a", "b"])
    h.broadcast(msg("a", 0.0), pos)
    h.broadcast(msg("b", 1.0), pos)  # arrives at r at 2-3 s, right after a's 1-2 s
    h.deliver(10.0)
    assert h.inbox["r"]["a"].t_sent == 0.0 and h.inbox["r"]["b"].t_sent == 1.0


def test_a_receiver_transmitting_is_deaf_half_duplex():
    pos = {"r": np.zeros(3), "a": np.array([750.0, 0, 0])}
    g = acoustic(["r", "a"])
    g.broadcast(msg("a", 0.0), pos)  # reaches r over 0.5-1.5 s
    g.broadcast(msg("r", 1.0), pos)  # r on the air 1-2 s
    g.deliver(10.0)
    c = g.statistics()["networks"]["comms"]
    assert c["dropped_by_cause"]["half_duplex"] == 1 and "a" not in g.inbox["r"]
    assert g.inbox["a"]["r"].t_sent == 1.0  # a was quiet by then
    # the modems' processing delay comes after the arrival: it does not move the arrival at the
    # hydrophone (0.5-1.5 s) into r's transmission at 1.6-2.6 s
    h = acoustic(["r", "a"], delay=0.5)
    h.broadcast(msg("a", 0.0), pos)
    h.broadcast(msg("r", 1.6), pos)
    h.deliver(1.5 + 0.5 - 1e-6)
    assert "a" not in h.inbox["r"]
    h.deliver(1.5 + 0.5)
    assert h.inbox["r"]["a"].t_sent == 0.0


# -- loss with range --------------------------------------------------------------------------
def test_loss_rises_linearly_with_range_and_nothing_arrives_beyond_max_range():
    ids = ["hub"] + [f"v{k}" for k in range(3)]
    pos = {"hub": np.zeros(3), "v0": np.array([100.0, 0, 0]), "v1": np.array([600.0, 0, 0]),
           "v2": np.array([1200.0, 0, 0])}
    g = graph(ids, rng=3, topology="star", hub="hub", directed=True, loss=0.1,
              reliable_range=200.0, max_range=1000.0)
    n = 4000
    for k in range(n):
        g.broadcast(msg("hub", 0.1 * k), pos)
    links = g.statistics()["networks"]["comms"]["links"]
    sd = lambda p: np.sqrt(p * (1 - p) / n)  # noqa: E731
    p0, p1 = 0.1, 0.1 + 0.9 * (600 - 200) / 800  # 0.55 at 600 m
    assert links["hub->v0"]["dropped"] / n == pytest.approx(p0, abs=4 * sd(p0))
    assert links["hub->v1"]["dropped"] / n == pytest.approx(p1, abs=4 * sd(p1))
    assert links["hub->v2"]["dropped"] == n and links["hub->v2"]["delivered"] == 0
    assert g.statistics()["networks"]["comms"]["dropped_by_cause"]["range"] == n


def test_every_link_message_sent_is_delivered_dropped_or_still_on_its_way():
    pos = {v: np.array([400.0 * k, 50.0 * k, 0]) for k, v in enumerate("abcd")}
    g = acoustic(list("abcd"), loss=0.2, interval=2.0)
    rng = np.random.default_rng(1)
    for k in range(200):
        g.broadcast(msg("abcd"[rng.integers(4)], 0.3 * k), pos)
        g.deliver(0.3 * k)
    g.deliver(1e6)
    for name, link in g.statistics()["networks"]["comms"]["links"].items():
        assert link["sent"] == link["delivered"] + link["dropped"], name


# -- event-triggered broadcasting ---------------------------------------------------------------
def test_event_triggered_rule_first_event_after_a_velocity_step():
    cfg = S.BroadcastConfig(policy="event_triggered", threshold=0.5, min_interval=0.2)
    p = EventTriggered(cfg)
    dt, v0, v1 = 0.1, np.array([1.0, 0, 0]), np.array([1.0, 0.4, 0])
    pos, sent_at = np.zeros(3), []
    for k in range(100):
        t = k * dt
        vel = v0 if t < 3.0 else v1
        if p.due(t, pos, vel, None):
            p.sent(t, pos, vel, None)
            sent_at.append(t)
        pos = pos + vel * dt
    # the first message at 0; constant velocity is predicted exactly; from 3 s the lateral
    # drift 0.4 (t - 3) exceeds 0.5 m after 1.25 s: the tick at 4.3 s (then every 1.3 s, the
    # new velocity being predicted exactly from there on: none)
    assert sent_at[0] == 0.0
    assert sent_at[1:] == pytest.approx([4.3])


def test_event_triggered_needs_a_minimum_inter_event_time():
    with pytest.raises(ValidationError, match="Zeno"):
        S.BroadcastConfig(policy="event_triggered", threshold=0.5)
    with pytest.raises(ValidationError, match="belong to policy 'event_triggered'"):
        S.BroadcastConfig(threshold=0.5)


# -- in a run: the summary, the time series, the recording, a checkpoint ------------------------
def _rows(path):
    """entity -> its scalar values in file order (the recording's telemetry)."""
    import warnings

    from rerun.chunk import RrdReader

    values = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for chunk in RrdReader(str(path)).stream():
            if chunk.is_static:
                continue
            batch = chunk.to_record_batch()
            if "Scalars:scalars" in batch.schema.names:
                col = batch.column("Scalars:scalars").to_pylist()
                values.setdefault(chunk.entity_path, []).extend(v[0] for v in col)
    return values


def test_the_event_triggered_scenario_counts_its_link_in_summary_series_and_recording(tmp_path):
    import json
    import os
    import subprocess
    import sys

    out = tmp_path / "run"
    # as a user runs it, at its defaults but for a shorter horizon
    done = subprocess.run([sys.executable, "-m", "swarm_sim.cli", "run",
                           "seed000_uav_usv_line_event_triggered", "--duration", "20", "--out", str(out)],
                          capture_output=True, text=True, env={**os.environ, "MUJOCO_GL": "disable"})
    assert done.returncode in (0, 1), done.stderr
    m = json.loads((out / "summary.json").read_text())["metrics"]["messages"]
    net = m["networks"]["comms"]
    assert net["medium"] == "radio" and net["bit_rate"] == 9600.0 and net["encoding"] == "float32"
    uav = m["event_triggered"]["uav"]
    # the drone's 250 Hz ticks over 20 s: 5001 chances; it spoke at a few of them, each message
    # 34 bytes to each of the four boats; at least at its 5 s heartbeats (0, 5, 10, 15, 20 s)
    assert uav["messages"] + uav["held"] == 5001 and 5 <= uav["messages"] < 200
    assert net["transmissions"] == uav["messages"] and net["bits_transmitted"] == 272 * uav["messages"]
    assert net["sent"] == 4 * uav["messages"] == net["delivered"] and net["dropped"] == 0
    for boat in ("usv1", "usv2", "usv3", "usv4"):
        assert net["links"][f"uav->{boat}"]["bits_delivered"] == 272 * uav["messages"]
    assert net["messages_per_second"] == pytest.approx(uav["messages"] / 20.0)
    with np.load(out / "timeseries.npz") as ts:
        sent = ts["comms/comms/sent"]  # cumulative; the last sample is at the run's end
        assert sent[-1] == net["sent"] and np.all(np.diff(sent) >= 0) and sent[0] == 4  # the first
        assert ts["comms/comms/bits_transmitted"][-1] == net["bits_transmitted"]
        assert ts["comms/comms/delivered"][-1] == net["delivered"]
    rows = _rows(out / "recording.rrd")
    assert rows["/telemetry/comms/comms/messages/delivered"][-1] == net["delivered"]
    assert max(rows["/telemetry/comms/comms/bits_per_second"]) > 0


def test_timed_acoustic_links_and_events_go_on_exactly_from_a_checkpoint(tmp_path):
    from swarm_sim.runtime import Runner, prepare
    from swarm_sim.runtime import checkpoint as C
    from swarm_sim.runtime.observers import TimeSeries

    # seed 002 over a 1200 bit/s acoustic modem, events: transmissions waiting, on the air and
    # arriving at 17.3 s; saved then, loaded into a new runner, run to 40 s: every sample and
    # every count equals the uninterrupted run's
    p = prepare("seed002_remus_school_seamount_event_triggered", duration=40.0)
    runs = []
    for cut in (None, 17.3):
        r = Runner(p, observers=[TimeSeries()])
        r.reset()
        while not r.done and (cut is None or r.time < cut):
            r.step()
        if cut is not None:
            C.save(r, tmp_path / "ck.pkl", r.observers)
            r = Runner(p)
            r.observers, _ = C.load(r, tmp_path / "ck.pkl")
            while not r.done:
                r.step()
        runs.append((r.observers[0].arrays(), r.comms.statistics(40.0)))
    (a, sa), (b, sb) = runs
    assert sa == sb and sa["transmissions"] > 0
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k


def test_event_triggered_heartbeat_and_a_rule_per_network():
    cfg = S.BroadcastConfig(policy="event_triggered", threshold=0.5, min_interval=0.2, max_interval=2.0)
    p = EventTriggered(cfg)
    v, nets, sent = np.array([1.5, 0, 0]), ("radio", "acoustic"), {"radio": [], "acoustic": []}
    for k in range(61):  # 0.1 s ticks on a straight line: predicted exactly, so only heartbeats
        t = round(0.1 * k, 10)
        due = p.due(t, v * t, v, None, 0, nets)
        took = [n for n in due if n == "radio" or k % 10 == 0]  # acoustic takes one tick a second
        p.sent(t, v * t, v, None, 0, took)
        for n in took:
            sent[n].append(t)
    assert sent["radio"] == pytest.approx([0.0, 2.0, 4.0, 6.0])
    assert sent["acoustic"] == pytest.approx([0.0, 2.0, 4.0, 6.0])  # its whole seconds hold them
    q = EventTriggered(cfg)
    q.sent(0.0, np.zeros(3), v, None, 0, ["radio", "acoustic"])
    assert q.due(2.05, v * 2.05, v, None, 0, nets) == ["radio", "acoustic"]
    q.sent(2.05, v * 2.05, v, None, 0, ["radio"])  # the acoustic modem's interval refused it
    assert q.due(2.15, v * 2.15, v, None, 0, nets) == ["acoustic"]
    # three new contacts: the radio not before its minimum 0.2 s after 2.05 s
    assert q.due(2.15, v * 2.15, v, None, 3, nets) == ["acoustic"]
    assert q.due(2.3, v * 2.3, v, None, 3, nets) == ["radio", "acoustic"]


def test_a_bulk_broadcast_leaves_the_graph_of_one_broadcast_after_another():
    # reference: the same messages through broadcast() one by one, on two lossy radio networks
    # (one with a modem interval) in a complete graph: the same queue entries, losses (the
    # generator's draws in the same order), counts and, after delivery, inboxes and series
    def networks():
        return {"networks": [{"name": "a", "loss": 0.3, "delay": 0.05},
                             {"name": "b", "loss": 0.1, "delay": 0.01, "interval": 0.05}]}

    ids = ["u", "v", "w"]
    one, bulk = graph(ids, rng=4, **networks()), graph(ids, rng=4, **networks())
    rng = np.random.default_rng(1)
    msgs = [msg(ids[j % 2], 0.02 * (j // 2), pos=rng.normal(size=3), vel=rng.normal(size=3))
            for j in range(60)]
    for m in msgs:
        one.broadcast(m)
    assert bulk.plain("u")
    bulk.broadcast_many(msgs)
    assert len(one._queue) == len(bulk._queue) > 0
    for e, f in zip(one._queue, bulk._queue):  # (arrival, order, receivers, message, network)
        assert (e[0], e[1], e[2].tolist(), e[3], e[4]) == (f[0], f[1], f[2].tolist(), f[3], f[4])
    assert one.rng.random() == bulk.rng.random()
    for g in (one, bulk):
        g.deliver(2.0)
    assert one.series() == bulk.series() and one.statistics(1.2) == bulk.statistics(1.2)
    for r in ids:
        assert {k: m.t_sent for k, m in one.inbox[r].items()} == \
            {k: m.t_sent for k, m in bulk.inbox[r].items()}


def test_the_sampled_totals_are_the_tables_sums():
    # the series' running totals (kept as events are logged) against the per-link tables
    # filled from the logs, after lossy broadcasts over two networks and deliveries between
    g = graph(["a", "b", "c"], rng=5, networks=[{"name": "n1", "loss": 0.4, "delay": 0.02},
                                                {"name": "n2", "loss": 0.1, "delay": 0.0}])
    for j in range(50):
        g.broadcast(msg("abc"[j % 3], 0.01 * j))
        if j % 7 == 0:
            g.deliver(0.01 * j)
    g.deliver(1.0)
    for net in g.networks:
        c, total = net.counts, net.counts.total
        c.flush()
        assert total == {"sent": c.sent.sum(), "delivered": c.delivered.sum(),
                         "dropped": sum(d.sum() for d in c.dropped.values()), "late": c.late.sum(),
                         "bits_transmitted": c.bits_transmitted.sum()}
        assert total["sent"] > total["delivered"] > 0 and total["dropped"] > 0
