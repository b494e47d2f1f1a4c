"""Compiled plain radio (swarm_sim.comms.radio): when every sender is a native control group
and every network is plain radio, the messages, losses, arrivals, inboxes and counts are arrays
and compiled loops.

Reference: the Python comms graph of the same scenario and seed (``Runner(plan, native=False)``,
its queue of Message objects, tested on its own in test_comms.py): the compiled radio must leave
the same inboxes (sender, send time, every field, the order first heard), the same counts per
link and network, and the same runs, bit for bit.
"""

import pickle

import numpy as np
import pytest

from swarm_sim.comms.radio import why_not_compiled
from swarm_sim.runtime import Runner, prepare
from swarm_sim.runtime.observers import TimeSeries
from tests.test_native_control import _assert_same, _usv_fleet, _variant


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


def _same_comms(native, python, duration: float) -> None:
    assert native.comms.radio is not None and python.comms.radio is None
    assert native.comms.statistics(duration) == python.comms.statistics(duration)
    assert native.comms.series() == python.comms.series()
    assert _inboxes(native) == _inboxes(python)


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
    native, series = _run(scenario, True, T)
    python, series_p = _run(scenario, False, T)
    _same_comms(native, python, T)
    _assert_same(series, series_p)
    stats = native.comms.statistics(T)
    assert stats["delivered"] > 0 and stats["dropped"] > 0  # losses were drawn and applied
    if case != "default":
        wide = stats["networks"]["wide"]
        # the interval: each vessel ticks at 50 Hz and its modem takes every third tick (0.06 s)
        assert wide["transmissions"] == 4 * len(np.arange(0.0, T + 1e-9, 0.06))
        assert native.comms.radio.cap > 64  # the chain's pending arrivals outgrew the first ring


def test_a_vehicle_sending_from_python_keeps_the_python_graph():
    # an undirected star: the boats (Python laws) talk back to the drone
    scenario = _variant("default", communication={"topology": "star", "hub": "uav",
                                                  "delay": 0.05, "loss": 0.02})
    runner = Runner(prepare(scenario, duration=0.5))
    runner.reset()
    assert runner.native_loop is not None and runner.comms.radio is None
    assert why_not_compiled(runner.comms, runner.native_loop.ids) == "usv1 sends on comms from Python"
    assert runner.run()[0] == "ok"


def test_a_pickled_radio_keeps_its_counts_on_the_networks():
    # pickled with a checkpoint: the networks' count tables are views of the radio's again
    runner, _ = _run("default", True, 2.0)
    copy = pickle.loads(pickle.dumps(runner.comms))
    copy.radio.tables["sent"][0, 1, 0] += 1
    assert copy.networks[0].counts.sent[1, 0] == runner.comms.networks[0].counts.sent[1, 0] + 1
    assert copy.series() == runner.comms.series()
