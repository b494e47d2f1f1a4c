"""The search mission: detection models against their closed forms, the clustering rule, contact
books over messages, coverage grids, survey paths, several comms networks, and the CI mission,
whose checks are real detections of placed targets."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarm_sim.api import Message
from swarm_sim.comms import CommGraph
from swarm_sim.mission.camera import Camera, detection_probability, footprint, inside, polygon_area
from swarm_sim.mission.contacts import Clusterer, ContactBook
from swarm_sim.mission.coverage import CoverageGrid
from swarm_sim.mission.seabed_sonar import swath_directions
from swarm_sim.mission.targets import MissionTarget
from swarm_sim.references import RoundedPolyline, SurveyPath, expanding_square_corners, lawnmower_corners
from swarm_sim.scenario import schema as S


def rot_z(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_detection_probability_is_half_at_range_50():
    # p(s) = p_max / (1 + (s / r50)^k): p_max at s = 0, p_max / 2 at r50, p_max / 17 at 2 r50 (k = 4)
    p = detection_probability([0.0, 70.0, 140.0], 0.9, 70.0, 4.0)
    assert p == pytest.approx([0.9, 0.45, 0.9 / 17])


def test_level_camera_footprint_is_the_closed_form_rectangle():
    # level at h: 2 h tan(across / 2) wide (body y), 2 h tan(along / 2) long (body x), turned by yaw
    h, fov = 60.0, (100.0, 80.0)
    poly = footprint(np.array([10.0, -5.0, h]), rot_z(np.deg2rad(30.0)), fov)
    width, length = 2 * h * math.tan(math.radians(50)), 2 * h * math.tan(math.radians(40))
    assert polygon_area(poly) == pytest.approx(width * length)
    assert poly.mean(0) == pytest.approx([10.0, -5.0])
    along = poly[0] - poly[3]  # front edge less back edge: along the heading
    assert np.linalg.norm(along) == pytest.approx(length)
    assert math.atan2(along[1], along[0]) == pytest.approx(math.radians(30.0))
    # rolled 60 deg the left edge's rays point above the horizon: no footprint
    c, s = math.cos(1.05), math.sin(1.05)
    assert footprint(np.array([0, 0, h]), np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), fov) is None


def test_camera_detects_at_its_probability_and_false_alarms_stay_in_the_footprint():
    cfg = S.CameraConfig(p_max=0.9, range_50=70.0, exponent=4.0, false_alarms=0.5, position_noise=0.0)
    target = MissionTarget("raft", "surface", np.array([5.0, 0.0, 0.0]), 0.6)
    cam = Camera(cfg, "uav", [target], np.random.default_rng(3))
    pos, n = np.array([0.0, 0.0, 50.0]), 4000
    hits = false = 0
    for k in range(n):
        look = cam.look(float(k), pos, np.eye(3), np.zeros(3))
        hits += look.truth.count("raft")
        bad = [d for d, x in zip(look.detections, look.truth) if x is None]
        false += len(bad)
        if bad:
            assert inside(look.footprint, np.array(bad)[:, :2]).all()
    p = detection_probability(np.hypot(5.0, 50.0), 0.9, 70.0, 4.0)
    assert hits / n == pytest.approx(p, abs=4 * math.sqrt(p * (1 - p) / n))  # binomial, 4 sd
    assert false / n == pytest.approx(0.5, abs=4 * math.sqrt(0.5 / n))  # Poisson mean, 4 sd


def test_clusterer_confirms_on_enough_points_from_enough_looks():
    c = Clusterer(radius=2.0, min_points=3, min_looks=2, window=30.0)
    assert c.add(0.0, 1, np.array([[0, 0, 0], [0.5, 0, 0], [0.0, 0.5, 0]])) == []  # one look only
    new = c.add(1.0, 2, np.array([[0.2, 0.2, 0.0]]))
    assert len(new) == 1 and new[0] == pytest.approx([0.175, 0.175, 0.0])  # the centroid of four
    assert c.add(2.0, 3, np.array([[0.3, 0, 0]] * 5)) == []  # absorbed by the contact
    assert c.add(3.0, 4, np.array([[50.0, 0, 0]])) == []
    assert c.add(40.0, 5, np.array([[50.0, 0, 0]] * 2)) == []
    # the first point at 50 m was forgotten after 30 s: two points from one look are not enough


def test_contacts_travel_in_messages_and_are_learnt_once():
    auv, hub = ContactBook("auv1"), ContactBook("usv2")
    c = auv.confirm(10.0, [1.0, 2.0, -69.0], "seabed", "survey_sonar")
    msg = Message("auv1", 10.0, np.zeros(3), np.zeros(3), 0.0, {"contacts": auv.payload()})
    assert hub.merge({"auv1": msg}, 11.5) == [c]
    assert hub.merge({"auv1": msg}, 12.0) == []
    assert hub.known[c.key] == (c, 11.5)


def test_coverage_grid_fractions():
    g = CoverageGrid([[0.0, 0.0], [100.0, 50.0]], 10.0)
    assert (g.nx, g.ny) == (10, 5)
    g.mark_polygon(1.0, np.array([[0.0, 0.0], [50.0, 0.0], [50.0, 50.0], [0.0, 50.0]]))  # the west half
    assert g.fraction() == pytest.approx(0.5)
    g.mark_points(2.0, np.array([[55.0, 5.0], [56.0, 6.0], [95.0, 45.0], [500.0, 0.0]]))  # 2 new cells
    assert g.fraction() == pytest.approx(27 / 50)
    assert g.map()[0, 5] == 2.0 and g.map()[0, 0] == 1.0 and np.isnan(g.map()[0, 6])


def test_lawnmower_and_expanding_square_corners():
    pts = lawnmower_corners([[0.0, 0.0], [900.0, 900.0]], 150.0)
    assert len(pts) == 12 and set(np.round(pts[:, 1], 6)) == {75.0 + 150 * k for k in range(6)}
    assert pts[0].tolist() == [0.0, 75.0] and pts[1].tolist() == [900.0, 75.0]
    sq = expanding_square_corners([[-450.0, -450.0], [450.0, 450.0]], 150.0)
    legs = np.linalg.norm(np.diff(sq, axis=0), axis=1)
    assert legs[:6] == pytest.approx([150, 150, 300, 300, 450, 450])  # s, s, 2s, 2s, 3s, 3s
    assert np.abs(sq).max() == pytest.approx(450.0)


def test_rounded_lawnmower_length_and_parallel_speeds():
    # n legs of L joined by n - 1 U-turns of radius s / 2: length n L - (n - 1) s + (n - 1) pi s / 2
    s, L, n = 100.0, 400.0, 3
    line = RoundedPolyline(lawnmower_corners([[0.0, 0.0], [L, n * s]], s), s / 2)
    assert line.length == pytest.approx(n * L - (n - 1) * s + (n - 1) * math.pi * s / 2)
    assert line.min_radius == pytest.approx(s / 2)
    cfg = S.SurveyReference(type="survey", pattern="lawnmower", area=[[0.0, 0.0], [L, n * s]], spacing=s,
                            speed=2.0, z=10.0)
    centre, outer = SurveyPath(cfg), SurveyPath(cfg, lateral=-20.0, z=-5.0)
    t_turn = (L - s / 2 + math.pi * s / 4) / 2.0  # half-way round the first (left) U-turn
    assert np.linalg.norm(centre(t_turn).velocity) == pytest.approx(2.0)
    assert np.linalg.norm(outer(t_turn).velocity) == pytest.approx(2.0 * (1 + 20.0 / 50.0))  # v (1 - k l)
    assert np.linalg.norm(outer(t_turn).position[:2] - centre(t_turn).position[:2]) == pytest.approx(20.0)
    ts = np.arange(0.0, centre.duration, 0.25)
    steps = np.linalg.norm(np.diff([centre(t).position for t in ts], axis=0), axis=1)
    assert steps.max() == pytest.approx(0.5, abs=1e-6)  # continuous, at constant speed


def test_two_networks_have_their_own_members_delays_and_counts():
    cfg = S.CommunicationConfig(networks=[
        {"name": "radio", "topology": "star", "hub": "uav", "members": ["uav", "usv"], "delay": 0.05},
        {"name": "acoustic", "topology": "star", "hub": "usv", "members": ["usv", "auv"], "delay": 0.2,
         "sound_speed": 1500.0, "interval": 2.0}])
    g = CommGraph(cfg, ["uav", "usv", "auv"], None, np.random.default_rng(0))
    pos = {"uav": np.array([0, 0, 60.0]), "usv": np.zeros(3), "auv": np.array([0, 0, -300.0])}
    for k in range(3):  # the hub at 0, 1, 2 s: radio every time, acoustic at 0 and 2 s
        g.broadcast(Message("usv", float(k), np.zeros(3), np.zeros(3), 0.0), pos)
    stats = g.statistics()["networks"]
    assert stats["radio"]["sent"] == 3 and stats["acoustic"]["sent"] == 2
    g.deliver(0.05)
    assert "usv" in g.inbox["uav"] and "usv" not in g.inbox["auv"]
    g.deliver(0.2 + 300 / 1500)  # 0.2 s processing and 300 m of water
    assert g.inbox["auv"]["usv"].t_sent == 0.0
    with pytest.raises(ValueError, match="not a member"):
        S.Scenario(name="x", duration=1, vehicles={"a": {"model": "usv"}, "b": {"model": "usv"}},
                   communication={"networks": [{"name": "n", "members": ["a"], "topology": "star",
                                                 "hub": "b"}]})


def test_swath_beams_fan_about_straight_down():
    d = swath_directions(120.0, 5)
    assert np.linalg.norm(d, axis=1) == pytest.approx(np.ones(5))
    assert d[2] == pytest.approx([0, 0, -1]) and d[0] == pytest.approx([0, -math.sin(math.pi / 3), -0.5])


def test_multibeam_ranges_over_a_flat_seabed():
    """At altitude h over a flat seabed the beam at a off straight down returns at h / cos(a)."""
    from swarm_sim.runtime.execute import prepare
    from swarm_sim.runtime.loop import Runner

    sc = {"name": "mbes", "duration": 1.0, "environment": {"seabed_depth": 70.0},
          "vehicles": {"auv": {"model": "remus100", "initial": {"pos": [0.0, 0.0, -45.0]},
                               "survey_sonar": {"beams": 9, "swath_deg": 120.0, "range_noise": 0.0}}},
          "mission": {"area": [[-50.0, -50.0], [50.0, 50.0]], "hub": "auv",
                      "targets": [{"name": "t", "kind": "seabed", "pos": [40.0, 40.0]}]}}
    runner = Runner(prepare(sc))
    runner.reset()
    sensor = runner.agents["auv"].detectors["survey_sonar"][0]
    ping = sensor.sonar.ping(0.0)
    h = ping.origin[2] + 70.0
    a = np.deg2rad(np.linspace(-60.0, 60.0, 9))
    assert ping.ranges == pytest.approx(h / np.cos(a), abs=0.02)  # the site's height above its body
    runner.world.close()


@pytest.fixture(scope="module")
def ci_mission():
    from swarm_sim.runtime.execute import execute, prepare

    result = execute(prepare("mission_search_ci"), record=False)
    return result


def test_ci_mission_finds_every_placed_target(ci_mission):
    s = ci_mission.summary
    assert s["status"] == "ok", [c for c in s["checks"] if not c["passed"]]
    m = s["mission"]
    placed = {"raft": [-380.0, -350.0], "debris": [-230.0, -250.0], "crate": [-320.0, -400.0],
              "wreck": [-260.0, -200.0]}
    assert m["targets_found"] == 4 and m["false_contacts_at_hub"] == 0
    for tg in m["targets"]:
        f = tg["found"]
        assert f is not None and f["error"] < 3.0, tg  # the contact lies on the target
        assert f["sensor"] == ("camera" if tg["kind"] == "surface" else "survey_sonar")
        assert tg["position"][:2] == pytest.approx(placed[tg["name"]])
        if f["sensor"] == "survey_sonar":  # over the acoustic link: at least its 0.2 s + 25 m / 1500 m/s
            assert f["latency"] >= 0.2 + 20.0 / 1500.0
    assert s["metrics"]["messages"]["networks"]["acoustic"]["dropped"] > 0


def test_ci_mission_series_and_maps(ci_mission):
    ts = ci_mission.timeseries
    found = ts["mission/targets_found"]
    assert np.all(np.diff(found) >= 0) and found[0] == 0 and found[-1] == 4
    cov = ts["mission/coverage_seabed"]
    assert np.all(np.diff(cov) >= -1e-12) and cov[-1] > 0.85
    first = ts["mission/map/surface"]
    assert first.shape == (30, 30) and np.nanmax(first) <= ts["t"][-1]
    # the map and the series are one record: the share of cells seen is the final coverage
    assert np.isfinite(first).mean() == pytest.approx(ts["mission/coverage_surface"][-1])
    seabed = ts["mission/map/seabed"]
    assert np.isfinite(seabed).mean() == pytest.approx(cov[-1])


def test_the_recording_shows_the_mission(tmp_path):
    """A recorded 200-s run of the CI mission: targets, footprints, contacts, coverage maps and
    the mission's row of views in the blueprint."""
    import rerun.chunk as rc

    from swarm_sim.runtime.execute import execute, prepare

    result = execute(prepare("mission_search_ci", duration=200.0), tmp_path)
    assert result.summary["mission"]["targets_found"] >= 1  # the raft, at 153 s
    reader = rc.RrdReader(tmp_path / "recording.rrd")
    rows = {}
    for chunk in reader.stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    assert rows["/world/mission/targets"] >= 2  # at the start, and again when the raft is found
    assert rows["/world/mission/footprints/uav"] >= 150  # a camera frame a second
    assert rows["/world/mission/contacts"] >= 1
    assert rows["/mission/coverage/surface"] >= 6 and "/mission/coverage/seabed" in rows  # every 30 s
    assert "/telemetry/mission/coverage_seabed" in rows
    views = set()
    for chunk in reader.stream(store=reader.blueprints()[0]):
        rb = chunk.to_record_batch()
        if "ViewBlueprint:space_origin" in rb.schema.names:
            views.add(rb.column("ViewBlueprint:space_origin").to_pylist()[0][0])
    assert {"mission/coverage/surface", "mission/coverage/seabed", "telemetry/mission"} <= views
