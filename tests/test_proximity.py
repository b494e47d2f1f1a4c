"""The proximity sensor: closest surface points of obstacles (from their distance functions)
and the near sides of other vehicles, against the closed-form closest points of a sphere, a
vertical cylinder and a box, and its range and noise."""

import numpy as np
import pytest

from swarm_sim.obstacles import make_obstacle
from swarm_sim.scenario import schema as S
from swarm_sim.sensors.proximity import ProximitySensor


def _obstacles():
    return [make_obstacle(S.SphereObstacle(type="sphere", name="ball", pos=(10.0, 0.0, 5.0), radius=2.0),
                          None),
            make_obstacle(S.CylinderObstacle(type="cylinder", name="pillar", pos=(0.0, 8.0, 0.0),
                                             radius=1.5, height=30.0), None),
            make_obstacle(S.BoxObstacle(type="box", name="crate", pos=(-6.0, -6.0, 5.0),
                                        size=(1.0, 2.0, 3.0)), None)]


def test_closest_points_are_the_closed_form_ones():
    sensor = ProximitySensor(_obstacles(), range_m=100.0)
    p = np.array([2.0, 3.0, 6.0])
    got = sensor.nearest_points(p)
    # sphere: the centre plus the radius towards p
    c = np.array([10.0, 0.0, 5.0])
    ball = c + 2.0 * (p - c) / np.linalg.norm(p - c)
    # vertical cylinder (p's height within it): the axis point at p's height plus the radius
    # towards p in the horizontal plane
    axis = np.array([0.0, 8.0, 6.0])
    pillar = axis + 1.5 * (p - axis) / np.linalg.norm(p - axis)
    # box (edges 1, 2, 3 m about (-6, -6, 5)): p clipped to it (here its vertical edge nearest p)
    crate = np.clip(p, [-6.5, -7.0, 3.5], [-5.5, -5.0, 6.5])
    np.testing.assert_allclose(got, [ball, pillar, crate], atol=1e-6)


def test_only_obstacles_within_range_are_reported():
    sensor = ProximitySensor(_obstacles(), range_m=4.0)
    p = np.array([2.0, 8.0, 6.0])  # 0.5 m from the pillar's surface, ~8 m from the ball's
    got = sensor.nearest_points(p)
    np.testing.assert_allclose(got, [[1.5, 8.0, 6.0]], atol=1e-6)


def test_other_vehicles_are_seen_as_spheres_of_their_radius():
    others = [(np.array([3.0, 4.0, 0.0]), 0.5), (np.array([0.0, 0.0, 20.0]), 0.3)]
    sensor = ProximitySensor([], range_m=6.0, others=lambda: others)
    got = sensor.nearest_vehicles(np.zeros(3))
    # the near side of the first, 4.5 m away; the second is out of range
    np.testing.assert_allclose(got, [[3.0 * 4.5 / 5, 4.0 * 4.5 / 5, 0.0]], atol=1e-12)


def test_noise_is_gaussian_with_the_given_deviation():
    sensor = ProximitySensor(_obstacles()[:1], range_m=100.0, noise=0.1, rng=np.random.default_rng(1))
    p = np.array([2.0, 3.0, 6.0])
    exact = ProximitySensor(_obstacles()[:1], range_m=100.0).nearest_points(p)[0]
    samples = np.array([sensor.nearest_points(p)[0] for _ in range(4000)]) - exact
    assert np.abs(samples.mean(axis=0)).max() < 0.01
    assert samples.std(axis=0) == pytest.approx([0.1, 0.1, 0.1], rel=0.05)


def test_the_compiled_sensor_gives_the_python_sensors_numbers():
    # swarm_sim.native.proximity (what seed 004's native tick senses with) against
    # sense_rows, bit for bit, at random positions around a sphere and a cylinder (inside,
    # outside, above, beside), with other vehicles near and far
    from swarm_sim.native import proximity as NP
    from swarm_sim.sensors.proximity import sense_rows

    class Others:  # OtherVehicles' interface over fixed positions
        def __init__(self, pos, radii, index):
            self._pos, self.radii, self.index = pos, radii, index

        def positions(self):
            return self._pos

    rng = np.random.default_rng(7)
    obstacles = _obstacles()[:2]
    table = NP.obstacle_table(obstacles)
    assert NP.obstacle_table(_obstacles()) is None  # a box's distance stays Python's
    everyone = rng.uniform(-12.0, 12.0, (6, 3))
    radii = rng.uniform(0.2, 0.5, 6)
    for trial in range(200):
        p = rng.uniform(-12.0, 14.0, 3)
        everyone[2] = p  # the sensing vehicle is row 2
        sensor = ProximitySensor(obstacles, range_m=float(rng.uniform(1.0, 12.0)),
                                 others=Others(everyone, radii, 2))
        points, near = sense_rows([sensor], p[None, :].copy())[0]
        out_p, out_v = np.empty((2, 3)), np.empty((6, 3))
        k = NP.nearest_points(table, p, sensor.range, out_p)
        j = NP.nearest_vehicles(everyone, radii, 2, p, sensor.range, out_v)
        assert np.array_equal(out_p[:k], points) and np.array_equal(out_v[:j], near), trial
