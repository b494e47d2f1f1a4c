"""Seed 002 (a REMUS virtual school that sees a seamount with its sonar and goes around it).

The paper's claims on the shipped seed002_remus_school_seamount_ci scenario, the CI
variant (640 s from the full run's t = 640 s, both encounters): the obstacle is avoided, each
AUV follows its leader with bounded errors outside the avoidance and re-converges after it, the
adaptive weights stay bounded; and the same run without the avoidance term hits the seamount.
Numbers and the full run: docs/seed002.md.
"""


import numpy as np
import pytest

from swarm_sim.runtime import execute, prepare
from swarm_sim.scenario import merge, read_scenario_data
from swarm_sim.scenarios import SCENARIOS_DIR

pytestmark = pytest.mark.slow  # a long reproduction: run by the README command too

CI = SCENARIOS_DIR / "seed002_remus_school_seamount_ci.yaml"
AUVS = ["auv1", "auv2", "auv3"]
C = 15.0  # m: the paper's c, the distance kept behind the virtual leader


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("seed002")
    res = execute(prepare(CI), out)
    return res, res.runner


@pytest.fixture(scope="module")
def ablation():
    data = merge(read_scenario_data(CI), {"vehicles": {v: {"controller": {"params": {"gamma_ob": 0.0}}}
                                                      for v in AUVS}})
    return execute(prepare(data), record=False)


def test_the_run_passes_its_checks(run):
    res, _ = run
    failed = [c["name"] for c in res.summary["checks"] if not c["passed"]]
    assert res.status == "ok" and res.exit_code == 0, failed


def test_no_auv_touches_the_seamount(run):
    res, _ = run
    clearance = res.summary["metrics"]["obstacle_clearance"]["seamount"]
    assert clearance["min"] > 10.0  # the stated margin; the hull radius is already subtracted


def test_the_avoidance_is_a_real_detour_seen_by_the_sonar(run):
    res, sim = run
    ts = res.timeseries
    for vid in ("auv1", "auv3"):  # the two whose leaders' paths cross the seamount
        rep = ts[f"{vid}/signal/repulsion"]
        assert np.nanmax(rep) > 1.0  # occupied cells inside the potential's 200 m
        assert np.nanmax(np.abs(ts[f"{vid}/signal/distance_error"])) > 20.0  # pushed off its slot
        assert len(sim.agents[vid].grid.occupied()) > 100  # the grid mapped the seamount's face
    # every occupied cell lies on the terrain: within a cell diagonal of the seamount surface
    cells = np.vstack([sim.agents[v].grid.occupied() for v in AUVS])
    d = np.abs(sim.plan.obstacles[0].distance(cells))
    assert np.max(d) < np.sqrt(3) * 5.0


def test_errors_bounded_before_and_reconverged_after(run):
    res, _ = run
    ts, t = res.timeseries, res.timeseries["t"]
    for vid in AUVS:
        e = np.abs(ts[f"{vid}/signal/distance_error"])
        assert np.nanmax(e[t <= 35.0]) < 3.0, vid  # on its slot before the encounter
        assert np.nanmax(e[t >= 610.0]) < 3.0, vid  # and back on it at the end
        track = ts[f"{vid}/tracking_error"]
        assert abs(np.median(track[t >= 610.0]) - C) < 1.0  # p_e -> c, the trajectory-following goal


def test_adaptive_weights_move_and_stay_bounded(run):
    res, _ = run
    ts = res.timeseries
    for vid in AUVS:
        for name, start in (("W_q_norm", 11.38), ("W_r_norm", 5.65)):
            w = ts[f"{vid}/signal/{name}"]
            first = int(np.argmax(np.isfinite(w)))  # before the first relayed reference: holding
            assert first <= 2 and np.all(np.isfinite(w[first:]))
            assert w[first] == pytest.approx(start, rel=0.02)  # W_0 = 0.5 W (the paper)
            assert np.nanmax(w) < 5 * start  # bounded (sigma-modification), as the scenario checks
            assert np.nanmax(np.abs(w - w[first])) > 1e-4 * start  # not frozen
        w = ts[f"{vid}/signal/W_r_norm"]
        assert np.nanmax(w) > 1.02 * 5.65  # the yaw estimates learn most (seen: 3-13 %)


def test_recording_shows_sonar_hits_cells_and_encounters(run):
    import rerun.chunk as rc

    res, _ = run
    rows = {}
    for chunk in rc.RrdReader(res.out_dir / "recording.rrd").stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    for vid in AUVS:
        assert rows[f"/world/sonar/{vid}/hits"] > 600  # one per ping, 1 Hz over 640 s
        assert rows[f"/world/occupancy/{vid}"] > 600
        assert f"/telemetry/{vid}/signals/repulsion" in rows and f"/telemetry/{vid}/signals/W_q_norm" in rows
    assert "/world/obstacles/seamount" in rows
    assert any("seamount" in e["text"] for e in res.summary["events"])


def test_without_the_avoidance_term_the_school_hits_the_seamount(ablation):
    clearance = ablation.summary["metrics"]["obstacle_clearance"]["seamount"]
    assert clearance["min"] < 1.0  # hull contact (a clearance of 0 is touching)
    assert ablation.status == "checks_failed"
