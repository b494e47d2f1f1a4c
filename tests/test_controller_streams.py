"""The shipped control laws replayed on the observation/command streams recorded from them
(tests/controller_streams.py): built anew from the recorded parameters and fed the recorded
inputs in order, every law gives the recorded command, signals and broadcast payload to 1e-12
relative (1e-12 absolute near zero). Reference: the streams themselves, written by the laws'
per-vehicle implementation before they were batched.

One exception, derived, not fitted: seed 001's laws differentiate their observer's rate over
one tick (kd_ddot = (d kappa_hat/dt - its last value) / dt, eq. 27) and multiply it by the mass
matrix, so a difference of a few units in the last place of kappa_hat's rate (the matrix
exponential that carries the neighbours' estimates is compiled now, not SciPy's: both exact to
the last bits, not in the same bits) reaches the forces as M delta / dt: with delta <= 8 ulp of
|d kappa_hat/dt| <= 2 m/s (3.5e-15), M <= 67 kg (the heaviest row's m - Y_vdot) and dt =
0.01 s, 2.4e-11 N. Their values are compared to that absolute bound (measured: 3.4e-12 N, on
one tick of the no-ADO case; 1e-15 relative elsewhere)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tests import controller_streams

STREAMS = controller_streams.load() if controller_streams.STREAMS.exists() else {}
DIFFERENTIATING = {"ado_fismc": 2.4e-11, "conventional_smc": 2.4e-11}  # law -> absolute bound


def _flatten(x, where: str, numbers: list, paths: list, exact: list) -> None:
    """The numbers of a nested value (dicts, sequences, dataclasses, arrays) with their paths;
    strings, booleans, None and the structure itself go to ``exact``."""
    if dataclasses.is_dataclass(x):
        exact.append((where, type(x).__name__))
        for f in dataclasses.fields(x):
            _flatten(getattr(x, f.name), f"{where}.{f.name}", numbers, paths, exact)
    elif isinstance(x, dict):
        exact.append((where, tuple(sorted(map(str, x)))))
        for k in sorted(x, key=str):
            _flatten(x[k], f"{where}[{k!r}]", numbers, paths, exact)
    elif isinstance(x, (list, tuple)):
        exact.append((where, len(x)))
        for k, v in enumerate(x):
            _flatten(v, f"{where}[{k}]", numbers, paths, exact)
    elif x is None or isinstance(x, (str, bool, np.bool_)):
        exact.append((where, x))
    else:
        a = np.asarray(x, float)
        exact.append((where, a.shape))
        numbers.extend(a.ravel().tolist())
        paths.extend([where] * a.size)


def assert_same(got, want, where: str = "", atol: float = 1e-12) -> None:
    """Nested dicts, sequences, dataclasses, arrays and numbers equal to 1e-12 relative (``atol``
    absolute near zero); the structure, strings and flags exactly."""
    g, w = ([], [], []), ([], [], [])
    _flatten(got, where, *g)
    _flatten(want, where, *w)
    assert g[2] == w[2], next((a, b) for a, b in zip(g[2] + [None], w[2] + [None]) if a != b)
    a, b = np.array(g[0]), np.array(w[0])
    close = np.isclose(a, b, rtol=1e-12, atol=atol) | (np.isnan(a) & np.isnan(b))
    if not close.all():
        k = int(np.argmin(close))
        raise AssertionError(f"{w[1][k]}: {a[k]!r} != {b[k]!r} (1e-12 relative)")


def replay(stream: dict) -> int:
    """Feed every recorded call to controllers built anew; returns the steps compared."""
    from swarm_sim import plugins

    controllers = {vid: plugins.controller_class(name)(vid, params, dt)
                   for vid, (name, params, dt) in stream["controllers"].items()}
    steps = 0
    for kind, vid, t, given, out in stream["calls"]:
        c, want = controllers[vid], out
        atol = DIFFERENTIATING.get(stream["controllers"][vid][0], 1e-12)
        if kind == "broadcast":
            assert_same(c.broadcast(t), want, f"{vid} broadcast at t = {t}", atol)
            continue
        obs, neighbours, target = given
        command = c.step(t, obs, neighbours, target)
        assert_same((command, c.signals), want, f"{vid} at t = {t}", atol)
        steps += 1
    return steps


def test_the_streams_cover_every_shipped_law():
    import swarm_sim.controllers  # noqa: F401  (registers the shipped laws)
    from swarm_sim.api import CONTROLLERS

    # the trials' helm programmes (swarm_sim.controllers.manoeuvres) are no paper's law and have
    # no batched form to guard; tests/test_trials.py checks them against closed forms
    shipped = {name for name, cls in CONTROLLERS.items()
               if cls.__module__.startswith("swarm_sim.controllers.")
               and cls.__module__ != "swarm_sim.controllers.manoeuvres"}
    recorded = {name for s in STREAMS.values() for name, _, _ in s["controllers"].values()}
    assert len(shipped) >= 10 and recorded == shipped, sorted(shipped ^ recorded)


@pytest.mark.parametrize("case", sorted(controller_streams.CASES))
def test_a_shipped_law_gives_the_recorded_commands(case):
    assert case in STREAMS, f"no stream for {case}: python -m tests.controller_streams --write"
    assert replay(STREAMS[case]) > 100


def replay_batched(stream: dict) -> int:
    """Feed the recorded calls, instant by instant, to the batched form of each law that has
    one (``cls.batched``), a group per (law, period, command keywords) in vehicle order;
    returns the rows compared. A batched law's signals are NaN where the per-vehicle law
    reports none."""
    from swarm_sim import plugins
    from swarm_sim.api import ObservationBatch, TargetBatch

    groups: dict[tuple, list[str]] = {}
    for vid, (name, params, dt) in stream["controllers"].items():
        cls = plugins.controller_class(name)
        if getattr(cls, "batched", None) is not None:  # a group shares its command keywords too
            groups.setdefault((name, dt, tuple(sorted(cls.command_keywords(params)))), []).append(vid)
    if not groups:
        return 0
    built = {key: plugins.controller_class(key[0]).batched(
        ids, [stream["controllers"][v][1] for v in ids], key[1]) for key, ids in groups.items()}
    member = {v: key for key, ids in groups.items() for v in ids}
    rows = 0

    def flush(pending: dict, broadcasts: dict) -> None:
        nonlocal rows
        for key, ids in groups.items():
            calls = [pending.get(v) for v in ids]
            if all(c is None for c in calls):
                continue
            assert all(c is not None for c in calls), f"{key}: not all of {ids} due together"
            t = calls[0][0]
            atol = DIFFERENTIATING.get(key[0], 1e-12)
            if any(v in broadcasts for v in ids):  # what the group sent before it acted
                for vid, got in zip(ids, built[key].broadcast(t)):
                    assert_same(got, broadcasts[vid], f"{vid} broadcast (batched) at t = {t}", atol)
            obs = ObservationBatch.stack(ids, [c[1][0] for c in calls])
            targets = TargetBatch.stack([c[1][2] for c in calls])
            law = built[key]
            command = law.step(t, obs, [c[1][1] for c in calls], targets)
            for i, (vid, c) in enumerate(zip(ids, calls)):
                want_command, want_signals = c[2]
                got = ({k: float(v[i]) if v.ndim == 1 else tuple(v[i].tolist())
                        for k, v in command.items()},
                       {k: float(v[i]) for k, v in law.signals.items() if not np.isnan(v[i])})
                assert_same(got, (want_command, want_signals), f"{vid} (batched) at t = {t}", atol)
                rows += 1

    pending, broadcasts = {}, {}
    for kind, vid, t, given, out in stream["calls"]:
        if vid not in member:
            continue
        if pending and next(iter(pending.values()))[0] != t:
            flush(pending, broadcasts)
            pending, broadcasts = {}, {}
        if kind == "broadcast":
            broadcasts[vid] = out
        else:
            pending[vid] = (t, given, out)
    flush(pending, broadcasts)
    return rows


# seed 002's stream has virtual-school rows holding (no target yet) and rows among sonar cells
BATCHED_CASES = ["seed000_uav_usv_line", "seed000_uav_usv_line_baseline",
                 "seed002_remus_school_seamount_ci", "seed004_quadrotor_swarm_ci",
                 "seed004_quadrotor_swarm_baseline", "remus_pair_seamount", "seed003_remus_line",
                 "seed003_remus_circle_no_observer", "seed001_cs2_formation",
                 "seed001_cs2_formation_scaled_no_ado", "seed001_cs2_formation_smc"]


@pytest.mark.parametrize("case", BATCHED_CASES)
def test_a_batched_law_gives_the_recorded_commands_of_its_group(case):
    assert replay_batched(STREAMS[case]) > 200


def _synthetic_ticks(law: str, params: list[dict], ticks: int, seed: int):
    """Run the law as first written per vehicle (tests/reference_laws.py, tests/reference_pigeon.py:
    independent implementations) and the shipped batched law side by side on random inputs that reach the
    branches a short recorded run does not: obstacle points within the detection radius (0 to
    7 per vehicle), sensed neighbours, speeds above the governor's, messages with the senders'
    own broadcasts, rows without a target. Yields (t, rows compared)."""
    from swarm_sim import plugins
    from swarm_sim.api import Message, Observation, ObservationBatch, Target, TargetBatch
    from tests import reference_laws, reference_pigeon

    reference = {"pigeon_swarm": reference_pigeon.PigeonSwarm,  # the law as first written, numpy
                 "quadrotor_pid_potential": reference_laws.PotentialFieldPID}[law]
    ids = [f"v{k}" for k in range(len(params))]
    dt = 0.004
    per = [reference(v, p, dt) for v, p in zip(ids, params)]
    batch = plugins.controller_class(law).batched(ids, params, dt)
    rng = np.random.default_rng(seed)
    sent: dict[str, Message] = {}
    for tick in range(ticks):
        t = tick * dt
        obs, targets, inboxes = [], [], []
        for k, v in enumerate(ids):
            pos = np.array([3.0 * k, 0.0, 10.0]) + rng.normal(0, 1.0, 3)
            o = Observation(t, pos, rng.normal(0, 4.0, 3), rng.normal(0, 0.2, 3), rng.normal(0, 1, 3),
                            rng.normal(0, 0.5, 3))
            count = int(rng.integers(0, 8))
            o.obstacles = pos + rng.normal(0, 2.5, (count, 3)) if count or k % 2 else None
            near = int(rng.integers(0, 3))
            o.vehicles_near = pos + rng.normal(0, 1.5, (near, 3)) if near else None
            obs.append(o)
            targets.append(None if rng.random() < 0.1 else
                           Target(rng.normal(0, 5, 3), rng.normal(0, 2, 3), None, rng.normal(0, 1, 3)))
            inboxes.append({s: m for s, m in sent.items() if s != v and rng.random() < 0.8})
        want_b = [c.broadcast(t) for c in per]
        got_b = batch.broadcast(t)
        for v, g, w in zip(ids, got_b, want_b):
            assert_same(g, w, f"{v} broadcast at t = {t}")
        commands = batch.step(t, ObservationBatch.stack(ids, obs), inboxes, TargetBatch.stack(targets))
        for i, (v, c) in enumerate(zip(ids, per)):
            want = c.step(t, obs[i], inboxes[i], targets[i])
            got = ({k: float(x[i]) if x.ndim == 1 else tuple(x[i].tolist()) for k, x in commands.items()},
                   {k: float(x[i]) for k, x in batch.signals.items() if not np.isnan(x[i])})
            assert_same(got, (want, c.signals), f"{v} at t = {t}")
        for k, v in enumerate(ids):
            sent[v] = Message(v, t, obs[k].position, obs[k].velocity, obs[k].heading, want_b[k])
        yield t, len(ids)


SYNTHETIC = {
    "pigeon_swarm": [{"role": "leader"}] + [
        {"role": "follower", "leader": "v0", "leader_gain": 1.0, "offset": [0.0, -3.0 * k, 0.0],
         "neighbour_feedforward": 0.5 * (k % 2), "neighbour_filter": 0.05 * k,
         "leader_acceleration_estimate": k != 2} for k in range(1, 5)],
    "quadrotor_pid_potential": [{}, {"yaw_mode": "fixed"}, {"detection_radius": 8.0}, {}],
}


@pytest.mark.parametrize("law", sorted(SYNTHETIC))
def test_a_batched_law_matches_its_per_vehicle_form_where_the_streams_do_not_reach(law):
    rows = sum(n for _, n in _synthetic_ticks(law, SYNTHETIC[law], 300, seed=4))
    assert rows == 300 * len(SYNTHETIC[law])
