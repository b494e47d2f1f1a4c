"""The forward-looking sonar against known geometry, and the log-odds occupancy grid."""

import pickle

import numpy as np
import pytest

from swarm_sim.occupancy import OccupancyGrid
from swarm_sim.runtime import Runner, prepare
from swarm_sim.scenario.schema import OccupancyConfig
from swarm_sim.sensors.sonar import SonarPing, beam_directions

SONAR_X = 0.60  # m: the REMUS model's sonar site ahead of the body origin (models/remus100)


def _sim(tmp_path, sonar, obstacles=(), depth=50.0, rpy=(0, 0, 0), seabed=None):
    data = {"name": "sonar_test", "duration": 1.0, "physics": {"timestep": 0.01},
            "environment": {"water_density": 1030.0, **({"seabed_depth": seabed} if seabed else {})},
            "vehicles": {"auv": {"model": "remus100", "overrides": {"displaced_volume": 0.029591},
                                 "initial": {"pos": [0.0, 0.0, -depth], "rpy_deg": list(rpy)},
                                 "sonar": sonar}},
            "obstacles": list(obstacles)}
    runner = Runner(prepare(data))
    runner.reset()
    return runner


def _grid(bounds, resolution, **kw):
    """A grid with the scenario schema's defaults for what is not given."""
    return OccupancyGrid.from_config(OccupancyConfig(bounds=bounds, resolution=resolution, **kw))


def test_beam_fan_is_symmetric_and_unit():
    d = beam_directions(120.0, 20.0, 31, 5, tilt_deg=0.0)
    assert d.shape == (155, 3)
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.allclose(d[:, 1].sum(), 0.0, atol=1e-12) and np.allclose(d[:, 2].sum(), 0.0, atol=1e-12)
    az = np.rad2deg(np.arctan2(d[:, 1], d[:, 0]))
    assert az.min() == pytest.approx(-60.0) and az.max() == pytest.approx(60.0)


def test_beams_against_a_wall_return_the_plane_range(tmp_path):
    # a wall (box face) at x = 40 m: a beam at azimuth a, elevation e from the site at x = 0.6 m
    # meets it after (40 - 0.6) / (cos a cos e) m
    wall = {"name": "wall", "type": "box", "pos": [45.0, 0.0, -50.0], "size": [10.0, 400.0, 400.0]}
    sim = _sim(tmp_path, {"range": 150.0, "horizontal_fov_deg": 90.0, "vertical_fov_deg": 20.0,
                          "beams_horizontal": 7, "beams_vertical": 3}, [wall])
    ping = sim.agents["auv"].sonar.ping(0.0)
    d = ping.directions
    expected = (40.0 - SONAR_X) / d[:, 0]
    assert np.allclose(ping.ranges, expected, atol=1e-6)
    assert np.allclose(ping.hits[:, 0], 40.0, atol=1e-6)


def test_seabed_range_when_looking_down_and_nothing_beyond_range(tmp_path):
    # straight down from 50 m depth onto a seabed at 80 m: 30 m; the water surface above and
    # the open water ahead return nothing (NaN)
    sim = _sim(tmp_path, {"range": 100.0, "horizontal_fov_deg": 1.0, "vertical_fov_deg": 0.0,
                          "beams_horizontal": 1, "beams_vertical": 1, "tilt_deg": -90.0}, seabed=80.0)
    assert sim.agents["auv"].sonar.ping(0.0).ranges[0] == pytest.approx(30.0, abs=1e-6)
    up = _sim(tmp_path, {"range": 100.0, "beams_horizontal": 1, "beams_vertical": 1, "tilt_deg": 90.0,
                         "horizontal_fov_deg": 1.0, "vertical_fov_deg": 0.0}, seabed=80.0, depth=20.0)
    assert np.isnan(up.agents["auv"].sonar.ping(0.0).ranges[0])  # the surface (group 1) is not terrain
    short = _sim(tmp_path, {"range": 25.0, "beams_horizontal": 1, "beams_vertical": 1,
                            "tilt_deg": -90.0, "horizontal_fov_deg": 1.0, "vertical_fov_deg": 0.0},
                 seabed=80.0)
    assert np.isnan(short.agents["auv"].sonar.ping(0.0).ranges[0])  # the seabed is 30 m away


def test_sonar_turns_with_the_vehicle(tmp_path):
    # yawed 90 degrees left, the forward beam points north and meets a wall at y = 30 m
    wall = {"name": "wall", "type": "box", "pos": [0.0, 35.0, -50.0], "size": [400.0, 10.0, 400.0]}
    sim = _sim(tmp_path, {"range": 150.0, "beams_horizontal": 1, "beams_vertical": 1,
                          "horizontal_fov_deg": 1.0, "vertical_fov_deg": 0.0}, [wall], rpy=(0, 0, 90))
    assert sim.agents["auv"].sonar.ping(0.0).ranges[0] == pytest.approx(30.0 - SONAR_X, abs=1e-6)


def test_range_noise_has_the_stated_spread(tmp_path):
    wall = {"name": "wall", "type": "box", "pos": [45.0, 0.0, -50.0], "size": [10.0, 400.0, 400.0]}
    sim = _sim(tmp_path, {"range": 150.0, "beams_horizontal": 1, "beams_vertical": 1,
                          "horizontal_fov_deg": 1.0, "vertical_fov_deg": 0.0, "range_noise": 0.5}, [wall])
    r = np.array([sim.agents["auv"].sonar.ping(0.0).ranges[0] for _ in range(2000)])
    assert r.mean() == pytest.approx(40.0 - SONAR_X, abs=0.05)  # 3 sigma of the mean: 0.034 m
    assert r.std() == pytest.approx(0.5, rel=0.08)


def test_seamount_height_field_is_where_its_formula_says(tmp_path):
    # a ray straight down over the seamount meets z = -base + h (1 + cos(pi r / R)) / 2, up to the
    # height field's linear facets: samples 0.75 m apart (201 over 150 m), curvature at most
    # h / 2 (pi / R)^2 = 0.118 /m, so facets sag at most 0.118 x 0.75^2 / 4 = 0.017 m
    import mujoco

    mount = {"name": "sm", "type": "seamount", "center": [0.0, 0.0], "height": 60.0, "radius": 50.0,
             "base_depth": 100.0, "resolution": 201}
    for x, depth in ((0.0, 30.0), (20.3, 30.0), (35.1, 20.0), (49.6, 20.0)):
        sim = _sim(tmp_path, {"range": 200.0, "beams_horizontal": 1, "beams_vertical": 1,
                              "tilt_deg": -90.0, "horizontal_fov_deg": 1.0, "vertical_fov_deg": 0.0},
                   [mount], depth=depth)
        sim.world.data.qpos[sim.world.vehicles["auv"].qpos_adr] = x - SONAR_X  # sonar above x
        mujoco.mj_kinematics(sim.world.model, sim.world.data)
        r = sim.agents["auv"].sonar.ping(0.0).ranges[0]
        assert -depth - r == pytest.approx(sim.plan.obstacles[0].height_at(x, 0.0), abs=0.017)


# -- the occupancy grid ---------------------------------------------------------------------------

def _ping(ranges, directions, max_range=50.0, origin=(0.5, 0.5, 0.5)):
    return SonarPing(0.0, np.asarray(origin, float), np.asarray(directions, float),
                     np.asarray(ranges, float), max_range)


def test_one_beam_marks_free_cells_and_the_hit():
    g = _grid([(0, -10, -10), (100, 10, 10)], 1.0)
    g.update(_ping([30.0], [[1, 0, 0]]))
    L = g.log_odds[:, 10, 10]
    assert np.all(L[:29] == pytest.approx(-0.4))  # crossed before the return
    assert L[30] == pytest.approx(0.85)  # the return at x = 30.5 m
    assert np.all(L[31:] == 0.0)  # behind the return: unknown
    assert np.allclose(g.occupied(), [[30.5, 0.5, 0.5]])
    assert g.probability(np.array([[30.5, 0.5, 0.5]]))[0] == pytest.approx(1 / (1 + np.exp(-0.85)))


def test_a_miss_clears_to_the_sonar_range_and_log_odds_clamp():
    g = _grid([(0, -10, -10), (100, 10, 10)], 1.0, clamp=(-1.0, 2.0))
    for _ in range(5):
        g.update(_ping([np.nan], [[1, 0, 0]], max_range=50.0))
    L = g.log_odds[:, 10, 10]
    assert np.all(L[:50] == pytest.approx(-1.0)) and np.all(L[51:] == 0.0)
    for _ in range(5):
        g.update(_ping([30.0], [[1, 0, 0]]))
    assert g.log_odds[30, 10, 10] == pytest.approx(2.0)


def test_a_cell_hit_and_crossed_in_one_ping_counts_as_hit():
    g = _grid([(0, -10, -10), (100, 10, 10)], 1.0)
    # beam 0 returns at x = 20.5; beam 1 passes through the same cell and returns farther
    g.update(_ping([20.0, 40.0], [[1, 0, 0], [1, 0, 0]]))
    assert g.log_odds[20, 10, 10] == pytest.approx(0.85)


def test_evidence_builds_over_pings_and_the_threshold_decides():
    g = _grid([(0, -10, -10), (100, 10, 10)], 1.0, threshold=1.0)
    g.update(_ping([30.0], [[1, 0, 0]]))
    assert len(g.occupied()) == 0  # 0.85 < 1.0: one return is not enough
    g.update(_ping([30.0], [[1, 0, 0]]))
    assert len(g.occupied()) == 1


def test_occupied_near_selects_by_distance_and_out_of_bounds_is_ignored():
    g = _grid([(0, -10, -10), (100, 10, 10)], 1.0)
    g.update(_ping([10.0, 60.0, 200.0], [[1, 0, 0], [1, 0, 0], [1, 0, 0]], max_range=300.0))
    assert len(g.occupied()) == 2  # the return at x = 200 lies outside the grid
    near = g.occupied_near([0.5, 0.5, 0.5], 20.0)
    assert np.allclose(near, [[10.5, 0.5, 0.5]])


def test_incremental_occupied_set_equals_a_full_scan():
    rng = np.random.default_rng(1)
    g = _grid([(-50, -50, -50), (50, 50, 50)], 2.0, threshold=1.0)
    for _ in range(40):
        d = rng.normal(size=(30, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        r = np.where(rng.random(30) < 0.7, rng.uniform(5, 45, 30), np.nan)
        g.update(_ping(r, d, max_range=45.0, origin=rng.uniform(-5, 5, 3)))
        full = g.centres(np.flatnonzero(g.log_odds.reshape(-1) > g.threshold))
        assert np.array_equal(g.occupied(), full)


def test_grid_errors_name_the_problem():
    with pytest.raises(ValueError, match="max must exceed"):
        _grid([(0, 0, 0), (-1, 1, 1)], 1.0)
    with pytest.raises(ValueError, match="too large"):
        _grid([(0, 0, 0), (1e4, 1e4, 1e3)], 1.0)


def test_sonar_rate_and_site_errors_name_the_key(tmp_path):
    from swarm_sim.scenario import ScenarioError

    with pytest.raises(ScenarioError, match="vehicles.auv.sonar.rate: 3 Hz is not a whole number"):
        _sim(tmp_path, {"rate": 3.0})
    with pytest.raises(ScenarioError, match="vehicles.auv.sonar.site: .*no site 'nose'"):
        _sim(tmp_path, {"site": "nose"})


def test_height_field_rays_equal_mujocos_own_ray_test():
    """Reference: mujoco.mj_rayHfield on the seed 002 seamount (81 x 81 samples), 4000 rays from
    all around, many grazing the terrain or entering through the field's side walls."""
    import mujoco

    from swarm_sim.sensors import hfield_ray

    runner = Runner(prepare("seed002_remus_school_seamount_ci"))
    runner.reset()
    m, d = runner.world.model, runner.world.data
    g = int(np.nonzero(m.geom_type == mujoco.mjtGeom.mjGEOM_HFIELD)[0][0])
    h = m.geom_dataid[g]
    data = m.hfield_data[m.hfield_adr[h]:m.hfield_adr[h] + m.hfield_nrow[h] * m.hfield_ncol[h]]
    rng = np.random.default_rng(5)
    centre, out, hits = d.geom_xpos[g], np.empty(1), 0
    for k in range(4000):
        origin = centre + rng.uniform([-500, -500, -50], [500, 500, 450])
        aim = centre + rng.uniform([-400, -400, 0], [400, 400, 300]) if k % 2 else origin + rng.normal(size=3)
        v = (aim - origin) / np.linalg.norm(aim - origin)
        expected = mujoco.mj_rayHfield(m, d, g, origin, v, None)
        hfield_ray.cast(origin, v[None], d.geom_xpos[g], d.geom_xmat[g], data.astype(float),
                        int(m.hfield_nrow[h]), int(m.hfield_ncol[h]), m.hfield_size[h], 1e9, out)
        assert (out[0] < 0) == (expected < 0), (k, out[0], expected)
        if expected >= 0:
            hits += 1
            assert out[0] == pytest.approx(expected, abs=1e-9)
    assert hits > 1000


def _update_reference(grid, ping):
    """The grid update written with numpy set operations (the first implementation): the
    oracle for the compiled one."""
    r = ping.ranges
    reach = np.where(np.isfinite(r), np.maximum(r - 0.5 * grid.res, 0.0), ping.max_range)
    step = 0.5 * grid.res
    s = np.arange(int(np.ceil(ping.max_range / step)) + 1) * step
    pts = ping.origin + ping.directions[:, None, :] * s[None, :, None]
    free_lin, free_in = grid.cell_of(pts[s[None, :] < reach[:, None]])
    occ_lin, occ_in = grid.cell_of(ping.hits)
    occ = np.unique(occ_lin[occ_in])
    free = np.setdiff1d(np.unique(free_lin[free_in]), occ, assume_unique=True)
    flat = grid.log_odds.reshape(-1)
    flat[free] = np.maximum(flat[free] + grid.miss, grid.clamp[0])
    flat[occ] = np.minimum(flat[occ] + grid.hit, grid.clamp[1])


def test_compiled_grid_update_equals_the_numpy_formulation():
    rng = np.random.default_rng(2)
    a = _grid([[0, 0, 0], [40, 30, 20]], 1.0)
    b = _grid([[0, 0, 0], [40, 30, 20]], 1.0)
    dirs = beam_directions(120.0, 30.0, 21, 5)
    for _ in range(30):
        origin = rng.uniform([5, 5, 5], [35, 25, 15])
        ranges = np.where(rng.random(len(dirs)) < 0.3, np.nan, rng.uniform(0.5, 25.0, len(dirs)))
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        ping = SonarPing(0.0, origin, dirs @ R.T, ranges, 25.0)
        a.update(ping)
        _update_reference(b, ping)
        assert np.array_equal(a.log_odds, b.log_odds)
        # the occupied cells (kept incrementally, from the cells whose state flipped) are
        # those above the threshold, after every ping and in a grid pickled midway
        full = np.nonzero(a.log_odds.reshape(-1) > a.threshold)[0]
        assert np.array_equal(a._occupied_index, full)
        if _ == 12:
            a = pickle.loads(pickle.dumps(a))
    assert full.size > 0
