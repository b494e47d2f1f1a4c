"""Seed 000 (one drone leading four USVs, adaptive fixed-time formation control) in MuJoCo.

The paper's claims (seed 000, docs/papers.md) checked on a 40 s CI horizon of
the shipped seed000_uav_usv_line scenario: formation errors below 1 m within 20 s and staying there;
smooth control after the transient; surge thrust inside the actuator limits. Where the claim
does not hold in this physics the test pins what does (see docs/seed000.md).
"""


import numpy as np
import pytest

from swarm_sim.controllers.adaptive_fixed_time import virtual_leader
from swarm_sim.runtime import execute, prepare

pytestmark = pytest.mark.slow  # a long reproduction: run by the README command too

FOLLOWERS = ["usv1", "usv2", "usv3", "usv4"]
MAX_SURGE_FORCE = 2 * 0.01108 * 103.93**2  # both Otter propellers at full speed: 239.4 N


@pytest.fixture(scope="module")
def run():
    return execute(prepare("seed000_uav_usv_line", duration=40.0), record=False)


def test_formation_forms_within_20_s_and_stays(run):
    ts = run.timeseries
    after = ts["t"] >= 20.0
    for vid in FOLLOWERS:
        err = ts[f"{vid}/formation_error"]
        assert err[0] > 5.0  # it starts well off its slot (7-12 m)
        assert np.max(err[after]) < 1.0, vid  # paper: near zero within 20 s
        assert run.summary["metrics"]["formation_error"][vid]["convergence_time"] < 20.0


def test_surge_thrust_is_smooth_inside_the_limits_and_is_the_hull_drag(run):
    for vid in FOLLOWERS:
        fx = run.summary["metrics"]["commands"][vid]["force_x"]
        assert fx["max_abs_after"] < MAX_SURGE_FORCE  # within what the propellers give
        assert fx["chattering_after_per_s"] < 1.0  # N/s: smooth (116 N steady)
        # steady surge thrust = linear surge damping x speed = 77.55 N s/m x 1.5 m/s = 116 N
        # (the paper reports ~200 N for its own, unstated, hull and speed)
        assert fx["mean_after"] == pytest.approx(77.5544 * 1.5, rel=0.03)


def test_yaw_moment_near_zero_but_it_chatters(run):
    # paper: yaw moment near 0 and no chattering. Seen: mean ~0, but at 0.1 s sampling the
    # |z2|^(beta - 1) term (unbounded gain at zero) keeps a +-4 N m limit cycle; bounded here to
    # 10 N m, about 10 % of the 94 N m the propellers can give
    for vid in FOLLOWERS:
        tz = run.summary["metrics"]["commands"][vid]["torque_z"]
        assert abs(tz["mean_after"]) < 0.5
        assert tz["max_abs_after"] < 10.0


def test_adaptive_gains_stay_bounded(run):
    ts = run.timeseries
    for vid in FOLLOWERS:
        for k in ("l0", "l1", "l2"):
            x = ts[f"{vid}/signal/{k}"]
            x = x[np.isfinite(x)]
            assert np.all(x >= 0) and x.max() < 10.0


def test_the_drone_leads_at_20_m(run):
    z = run.timeseries["uav/position"][:, 2]
    assert np.all(np.abs(z[run.timeseries["t"] > 5.0] - 20.0) < 0.5)


def test_virtual_leader_is_eq_16_and_matches_the_scenario_slots():
    # eta_id = eta_l - J1 rho_i, rho_i = [d sin b, d cos b] (NED, x fwd, y right): with
    # b = 90 deg the slot is d behind the drone; with b = 0 it is d to the drone's left
    np.testing.assert_allclose(virtual_leader([10, 0, 20], 0.0, 10.0, np.pi / 2), [0, 0], atol=1e-12)
    np.testing.assert_allclose(virtual_leader([0, 0, 20], np.pi / 2, 10.0, np.pi / 2), [0, -10],
                               atol=1e-12)
    np.testing.assert_allclose(virtual_leader([0, 0, 20], 0.0, 5.0, 0.0), [0, 5], atol=1e-12)
    s = prepare("seed000_uav_usv_line").scenario
    for k, vid in enumerate(FOLLOWERS, start=1):
        params = s.vehicles[vid].controller.params
        assert params["d"] == 10.0 * k and params["beta_i_deg"] == 90.0
        assert s.formation.offsets[vid] == (-10.0 * k, 0.0, 0.0)  # the same slot for the metrics
