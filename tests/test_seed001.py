"""Seed 001 (Wang: four heterogeneous vessels in a time-varying formation, distributed observer
and ADO-FISMC, against conventional SMC) in MuJoCo, and its controller's parts on their own.

The scenario tests run short CI variants of the shipped scenarios (docs/seed001.md): the scaled
case for 120 s (the paper's claims: errors in x, y and psi near zero, the coupling gains s_i
settling within seconds, no collisions, FISMC smoother than SMC) and the paper's own case for
15 s (where the printed 0.4 m square cannot hold 1.255 m hulls: they touch).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from swarm_sim.controllers.ado_fismc import AdoFismc
from swarm_sim.controllers.formation_observer import FormationObserver
from swarm_sim.controllers.sliding_mode import MODEL_DEFAULTS, DisturbanceObserver, FuzzyGain, PlanarModel
from swarm_sim.runtime import execute, prepare

A = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])  # the paper's leader
KAPPA0 = np.array([0.1, 1.0, 0.1])
START = np.array([[-0.6, 1.2, 0.1], [-0.2, 0.9, 0.0], [-0.5, 1.3, 0.15], [-0.4, 0.8, 0.1]])
SIGN = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]])
RING = {0: [3], 1: [0], 2: [1], 3: [2]}  # receiver: its senders (cs1 <- cs4, cs2 <- cs1, ...)
HEARS = {0: 1.0, 2: 1.0}  # b_i0: cs1 and cs3 hear the leader
VESSELS = ["cs1", "cs2", "cs3", "cs4"]


def offset(i, t):
    z = np.array([0.2 * SIGN[i, 0] + 0.1 * np.cos(t), 0.2 * SIGN[i, 1] + 0.1 * np.cos(t), 0.0])
    return z, np.array([-0.1 * np.sin(t), -0.1 * np.sin(t), 0.0])


def leader(t):
    c, s = np.cos(t), np.sin(t)
    x, y = KAPPA0[0] * c + KAPPA0[1] * s, -KAPPA0[0] * s + KAPPA0[1] * c
    return np.array([x, y, KAPPA0[2] + KAPPA0[0] * s + KAPPA0[1] * (1 - c)])  # psi = int x dt


def network_rhs(t, y):
    """Eq. 12 for the whole network at once (the independent, centralised reference)."""
    k, s = y[:12].reshape(4, 3), y[12:]
    dk, ds = np.zeros((4, 3)), np.zeros(4)
    for i in range(4):
        z, zdot = offset(i, t)
        d = np.zeros(3)
        for j in RING[i]:
            d += (k[i] - z) - (k[j] - offset(j, t)[0])
        if i in HEARS:
            d += HEARS[i] * (k[i] - z - leader(t))
        dd = d @ d
        dk[i] = A @ k[i] - s[i] * (1 + dd) ** 3 * d - A @ z + zdot
        ds[i] = dd
    return np.concatenate([dk.ravel(), ds])


def test_the_closed_form_leader_is_the_linear_system():
    # kappa_0(t) = expm(A t) kappa_0(0): the scenario's reference against the hand-derived form
    path = prepare("seed001_cs2_formation").leader_path
    for t in (0.0, 1.3, 7.0):
        target = path(t)
        k = leader(t)
        np.testing.assert_allclose(target.position[:2], k[:2], atol=1e-12)
        assert target.heading == pytest.approx(np.arctan2(np.sin(k[2]), np.cos(k[2])), abs=1e-12)


def _observers():
    """The four followers' compiled observers, their offsets as the scenario writes them."""
    return [FormationObserver(A, START[i], offset=[f"{0.2 * SIGN[i, 0]} + 0.1*cos(t)",
                                                   f"{0.2 * SIGN[i, 1]} + 0.1*cos(t)", 0.0])
            for i in range(4)]


def run_observers(obs, dt, t0, t1):
    """Each follower's eq. 12 between ticks of dt from its neighbours' messages at the tick."""
    for n in range(int(round((t1 - t0) / dt))):
        t = t0 + n * dt
        sent = [o.kappa_hat - offset(i, t)[0] for i, o in enumerate(obs)]
        for i, o in enumerate(obs):
            heard = [(1.0, sent[j], t) for j in RING[i]]
            lead = (HEARS[i], leader(t)) if i in HEARS else None
            o.advance(t, dt, heard, lead)


@pytest.mark.parametrize("dt,tol_kappa,tol_s", [(0.01, 6e-4, 1.5e-2), (0.002, 1.2e-4, 5e-4)])
def test_distributed_observers_match_the_centralised_network(dt, tol_kappa, tol_s):
    # each follower integrates its own eq. 12 between ticks from its neighbours' messages
    # (carried over the tick by the leader's dynamics); the reference integrates all four at
    # once (scipy, rtol 1e-9). The sampled exchange departs from it in proportion to the tick:
    # measured 4.5e-4 / 1.1e-2 in kappa_hat / s at 10 ms, 8e-5 / 3e-4 at 2 ms, after 8 s
    obs = _observers()
    T = 8.0
    ref = solve_ivp(network_rhs, (0, T), np.concatenate([START.ravel(), np.ones(4)]),
                    rtol=1e-9, atol=1e-11)
    run_observers(obs, dt, 0.0, T)
    y = ref.y[:, -1]
    for i, o in enumerate(obs):
        np.testing.assert_allclose(o.kappa_hat, y[3 * i:3 * i + 3], atol=tol_kappa)
        assert o.s == pytest.approx(y[12 + i], abs=tol_s)


def test_observers_reach_the_formation_at_the_graphs_rate():
    # epsilon_i = kappa_hat_i - z_i - kappa_0 -> 0 (the paper's Theorem 1). With s_i settled
    # near 1.1 the slowest mode decays like exp(-s lambda_min t), lambda_min = 0.382 the smallest
    # eigenvalue of L + B_0 of this graph: from 0.4-1.0 at t = 0 to below 1e-3 by 20 s
    H = np.array([[2, 0, 0, -1], [-1, 1, 0, 0], [0, -1, 2, 0], [0, 0, -1, 1]], float)
    assert min(np.linalg.eigvals(H).real) == pytest.approx((3 - np.sqrt(5)) / 2, abs=1e-12)
    obs = _observers()
    run_observers(obs, 0.01, 0.0, 3.0)
    s3 = [o.s for o in obs]
    run_observers(obs, 0.01, 3.0, 20.0)
    for i, o in enumerate(obs):
        err = o.kappa_hat - offset(i, 20.0)[0] - leader(20.0)
        assert np.linalg.norm(err) < 1e-3
        assert 1.0 < s3[i] <= o.s < 1.01 * s3[i] + 0.01  # s_i rose and had settled by 3 s


def test_fuzzy_gain_is_the_weighted_average_of_its_seven_rules():
    # eq. 34 by hand at S = 0.5: Gaussian sets at -2, -4/3, ..., 2 (sigma 0.5), singletons |c|/2
    f = FuzzyGain(0.5)
    c = np.linspace(-2, 2, 7)
    mu = np.exp(-(((0.5 - c) / 0.5) ** 2))
    assert f(0.5)[0] == pytest.approx(mu @ (np.abs(c) / 2) / mu.sum(), rel=1e-12)
    x = np.linspace(-3, 3, 121)
    k = f(x)
    assert np.all((k >= 0) & (k <= 1)) and np.allclose(k, k[::-1])  # in [0, 1], even
    assert np.all(np.diff(k[60:]) >= -1e-12)  # grows with |S|
    assert k[60] < 0.1 and k[-1] > 0.9  # near zero on the surface, near 1 at the domain edge


def test_the_controllers_planar_model_is_the_vessels():
    # the controller's M, C(nu) nu + D(nu) nu against the 3-DOF reference of tests/test_turning
    # (built from the MJCF by name) for the paper's 43 kg vessel
    from swarm_sim.trials.planar import planar_model, planar_rhs

    s = prepare("seed001_cs2_formation").scenario
    v = s.vehicles["cs4"]
    ref = planar_model("cybership2", dict(v.overrides))
    model = PlanarModel({**MODEL_DEFAULTS, **v.controller.params["model"]})
    np.testing.assert_allclose(model.M, ref.M, rtol=1e-5)
    rng = np.random.default_rng(1)
    for nu in rng.normal(0, 0.6, (5, 3)):
        tau = rng.normal(0, 5, 3)
        np.testing.assert_allclose(model.acceleration(nu, tau), planar_rhs(ref, nu, tau, 0.0),
                                   rtol=1e-6, atol=1e-9)


def test_disturbance_observer_finds_a_constant_disturbance():
    # exact planar model, a constant unknown force pi_w: the estimate converges to it (the loop
    # s^2 + lam s + gamma per channel, here 5 rad/s, damping 0.7)
    model = PlanarModel(MODEL_DEFAULTS)
    pi_w = np.array([1.5, -0.8, 0.3])
    ado = DisturbanceObserver(model, [25.0] * 3, [7.0] * 3, np.zeros(3))
    nu, dt = np.zeros(3), 0.001
    for k in range(5000):
        pi = np.array([2.0 * np.sin(0.5 * k * dt), 0.5, -0.1])
        ado.update(nu, pi, dt)
        nu = nu + dt * model.acceleration(nu, pi, pi_w)
    np.testing.assert_allclose(ado.estimate, pi_w, atol=2e-3)


def test_controller_parameters_are_checked():
    from swarm_sim.api import ParameterError

    with pytest.raises(ParameterError, match="model.X_uu"):
        AdoFismc.check_params({"model": {"X_uu": 1.0}})
    with pytest.raises(ParameterError, match="offset.1"):
        AdoFismc.check_params({"offset": [0.0, "cos(", 0.0]})
    with pytest.raises(ParameterError, match="s0"):
        AdoFismc.check_params({"s0": 0.5})  # the paper: s_i(0) >= 1


# -- the scenarios -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def scaled():
    return execute(prepare("seed001_cs2_formation_scaled", duration=120.0), record=False)


@pytest.fixture(scope="module")
def scaled_smc():
    return execute(prepare("seed001_cs2_formation_scaled_smc", duration=120.0), record=False)


@pytest.mark.slow
def test_scaled_case_errors_in_x_y_psi_go_to_near_zero(scaled):
    ts = scaled.timeseries
    late = ts["t"] >= 60.0
    for vid in VESSELS:
        fe, he = ts[f"{vid}/formation_error"], ts[f"{vid}/heading_error"]
        assert fe[0] > 0.3  # it starts off its slot (the printed initial errors, 0.4-1.0 m)
        # measured: 7-10 mm (1.3 % of the 0.5 m/s speed x 1 s) and 0.040-0.048 rad
        assert np.max(fe[late]) < 0.02, vid
        assert np.max(np.abs(he[late])) < 0.05, vid


@pytest.mark.slow
def test_scaled_case_coupling_gains_settle_within_seconds(scaled):
    # paper: s_i settle around t = 3 s. Measured: the 2 % settling time is 3.5-6.6 s; s_i rises
    # from 1 to 1.03-1.12 and stays there
    sig = scaled.summary["metrics"]["signals"]
    for vid in VESSELS:
        s = sig[vid]["s"]
        assert s["initial"] == pytest.approx(1.0, abs=0.05)
        assert 1.0 < s["final"] < 1.5
        assert 2.0 < s["settling_time"] < 8.0, vid


@pytest.mark.slow
def test_scaled_case_no_hull_touches_another(scaled):
    assert all(n == 0 for n in scaled.summary["metrics"]["hull_contacts"].values())


@pytest.mark.slow
def test_fismc_chatters_far_less_than_conventional_smc(scaled, scaled_smc):
    # the paper: ADO-FISMC is smoother than conventional SMC. Chattering index = total variation
    # of each command per second after evaluate_after. Measured: 50-300 times less
    a = scaled.summary["metrics"]["commands"]
    b = scaled_smc.summary["metrics"]["commands"]
    for vid in VESSELS:
        for channel in ("force_x", "force_y", "torque_z"):
            fismc, smc = a[vid][channel]["chattering_after_per_s"], b[vid][channel]["chattering_after_per_s"]
            assert fismc * 20 < smc, (vid, channel, fismc, smc)


@pytest.mark.slow
def test_smc_holds_positions_but_not_headings(scaled_smc):
    # what is seen: the conventional SMC's 100 Hz sign switching reaches the thrusters through
    # their 0.1 s speed lag, and thrust goes with n|n|, so a chattering speed gives less than the
    # thrust asked: positions hold (the strong surge and sway channels) but the yaw moment falls
    # short and the headings wander by most of a radian
    ts = scaled_smc.timeseries
    late = ts["t"] >= 60.0
    for vid in VESSELS:
        assert np.max(ts[f"{vid}/formation_error"][late]) < 0.02
    assert max(np.max(np.abs(ts[f"{v}/heading_error"][late])) for v in VESSELS) > 0.3


@pytest.mark.slow
def test_the_paper_case_hulls_collide():
    # the printed 0.4 m square and start cannot hold four 1.255 m hulls: they touch from the
    # first step and the errors stay far from zero
    run = execute(prepare("seed001_cs2_formation", duration=15.0), record=False)
    contacts = run.summary["metrics"]["hull_contacts"]
    assert sum(contacts.values()) > 10
    ts = run.timeseries
    late = ts["t"] >= 10.0
    assert max(np.max(ts[f"{v}/formation_error"][late]) for v in VESSELS) > 0.1
