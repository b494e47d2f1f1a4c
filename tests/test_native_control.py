"""Native control groups: quadrotor_pid groups tick inside MuJoCo's step (the compiled
``mjcb_control``), the runner waking only for its other tasks.

Reference: the Python path of the same scenario and seed (``Runner(plan, native=False)``), whose
batched laws are checked against the recorded controller streams: the native runs must equal it
bit for bit (every sampled series, the command statistics, the comms counts), in the shipped
scenarios, with the law's own mixer, through a drone's ditching, across a checkpoint and when
stopped between wake-ups. The batched command statistics are checked against the per-tick ones.
"""

import mujoco
import numpy as np
import pytest

from swarm_sim.evaluation.metrics import GroupCommandStats
from swarm_sim.native import tick_common as TC
from swarm_sim.runtime import Runner, prepare
from swarm_sim.runtime.execute import resolve
from swarm_sim.runtime.native_groups import why_not_native
from swarm_sim.runtime.observers import CommandStatistics, TimeSeries
from tests.test_checkpoint import StopAt, _whole_and_resumed


def _variant(name: str, **changes) -> dict:
    """A shipped scenario's keys with some replaced (a mapping ``prepare`` takes)."""
    data = resolve(name).data
    data.update(changes)
    return data


def _run(plan, native: bool, stop_at: float | None = None):
    observers = [TimeSeries(), CommandStatistics()]
    if stop_at is not None:
        observers.append(StopAt(stop_at))
    runner = Runner(plan, observers, native=native)
    runner.reset()
    status = runner.run()[0]
    return runner, status, observers[0].arrays(), observers[1].summary()


FOLLOWER_TOLERANCE = 1e-9  # m, m/s, rad, N: a native follower against the Python path's


def _assert_same(a: dict, b: dict, followers=()) -> None:
    """Every series equal bit for bit, but the followers' (and the separations and clearances,
    which involve them): a native follower's slot takes the heard leader's course from the C library's atan2,
    the Python path's from numpy's, which differ in the last bit for some arguments (and the
    offset's rotation is written out where numpy multiplies matrices), so they agree to
    FOLLOWER_TOLERANCE (measured: 1.4e-14 m over the 90 s of ``default``)."""
    assert set(a.keys()) == set(b.keys())
    for k in a.keys():
        x, y = np.asarray(a[k]), np.asarray(b[k])
        if followers and (k.split("/")[0] in followers or k == "separation"
                          or k.startswith("clearance/")):
            assert np.allclose(x, y, rtol=0, atol=FOLLOWER_TOLERANCE, equal_nan=True), k
        else:
            assert np.array_equal(x, y, equal_nan=True), k


def _assert_same_stats(a: dict, b: dict, followers=()) -> None:
    """The command statistics: equal, the followers' to FOLLOWER_TOLERANCE (relative)."""
    assert a.keys() == b.keys()
    for vid in a:
        if vid in followers:
            assert _close(a[vid], b[vid]), vid
        else:
            assert a[vid] == b[vid], vid


def _close(x, y) -> bool:
    if isinstance(x, dict):
        return x.keys() == y.keys() and all(_close(x[k], y[k]) for k in x)
    if isinstance(x, (list, tuple)):
        return len(x) == len(y) and all(_close(u, v) for u, v in zip(x, y))
    if isinstance(x, float):
        return x == pytest.approx(y, rel=FOLLOWER_TOLERANCE, abs=FOLLOWER_TOLERANCE, nan_ok=True)
    return x == y


def _native_and_python(scenario, duration: float, **kw):
    plan = prepare(scenario, duration=duration)
    native = _run(plan, True, **kw)
    python = _run(prepare(scenario, duration=duration), False, **kw)
    assert native[0].native_loop is not None and python[0].native_loop is None
    return native, python


@pytest.mark.parametrize("name", ["seed000_uav_usv_line", "seed000_uav_usv_line_disturbed",
                                  "seed000_uav_usv_line_event_triggered"])
def test_a_native_drone_flies_the_python_paths_run_bit_for_bit(name):
    # the drone's cascade at 250 Hz inside mj_step and its star link (seed 000 disturbed:
    # random hull forces too; event-triggered: the drone broadcasts on events over a 9.6 kbit/s
    # modem); the boats' adaptive fixed-time law there too, each placing its virtual leader
    # from the drone's newest message (no delay: eq. 16)
    (r, status, series, stats), (rp, status_p, series_p, stats_p) = _native_and_python(name, 6.0)
    assert status == status_p == "ok"
    assert [type(g).__name__ for g in r.native_loop.groups] == [
        "NativeQuadrotorGroup", "NativeAdaptiveFixedTimeGroup"]
    _assert_same(series, series_p)
    assert stats == stats_p
    assert r.comms.sent == rp.comms.sent > 0
    assert r.comms.statistics(6.0) == rp.comms.statistics(6.0)
    # the runner woke far less often than the drone ticked: 250 Hz ticks, samples at the rate
    group = r.native_loop.groups[0]
    assert group.cursor[TC.CUR_DONE] == 6.0 * 250 + 1


def test_the_laws_own_mixer_and_a_ditching_drone_are_the_python_paths_too():
    # output: rotor_speeds (the law's nominal Iris mixer) and a line 3 m under the water: the
    # drone descends, hits the water near 11 s and ditches (rotors off whatever is commanded)
    scenario = _variant("default", reference={"type": "line", "start": [0.0, 0.0, -3.0],
                                              "heading_deg": 0.0, "speed": 1.5})
    scenario["vehicles"]["uav"]["controller"]["params"] = {"output": "rotor_speeds"}
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(scenario, 14.0)
    boats = ("usv1", "usv2", "usv3")  # native followers of the wreck's messages
    _assert_same(series, series_p, boats)  # the commanded speeds too, which the wreck ignores
    _assert_same_stats(stats, stats_p, boats)
    assert "uav" in r.crashes and r.crashes == rp.crashes and series["uav/crashed"][-1] == 1.0


def test_a_native_run_goes_on_exactly_from_a_checkpoint(tmp_path):
    # saved between two wake-ups with the drone's next tick prepared (its noise drawn), loaded
    # into a new runner (its world and control block made again), run to the end
    whole, resumed = _whole_and_resumed(
        prepare("seed000_uav_usv_line", duration=6.0), 2.33, tmp_path,
        lambda r: r.native_loop is not None and r.comms.radio is not None,
        lambda r: r.native_loop is not None and r.world.control is r.native_loop)
    assert whole["t"][-1] == pytest.approx(6.0)
    _assert_same(whole, resumed)


def test_a_stopped_native_run_counts_every_tick_it_ran():
    # stopped at a sample: the run ends at the Python path's next instant, and the command
    # statistics and comms counts hold every tick done (none is lost in the ring buffers)
    (r, status, series, stats), (rp, status_p, series_p, stats_p) = \
        _native_and_python("seed000_uav_usv_line", 5.0, stop_at=2.0)
    assert status == status_p == "interrupted"
    assert r.time == rp.time
    _assert_same(series, series_p)
    assert stats == stats_p and r.comms.sent == rp.comms.sent


def test_groups_that_need_python_say_why_and_still_run():
    plan = prepare(_variant("default", physics={"timestep": 0.002, "integrator": "rk4"}),
                   duration=0.2)
    runner = Runner(plan)
    runner.reset()
    assert runner.native_loop is None
    assert "once per step" in why_not_native(runner.groups[0], runner)
    assert runner.run()[0] == "ok"
    plan = prepare("quadrotor_circle_wind", duration=0.2)  # the wingman's slot is heard
    runner = Runner(plan)
    runner.reset()
    assert "depends on what it hears" in why_not_native(runner.groups[0], runner)


def test_a_tick_without_prepared_inputs_is_a_bug_the_runner_names():
    plan = prepare("default", duration=1.0)
    runner = Runner(plan)
    runner.reset()
    group = runner.native_loop.groups[0]
    runner.step()
    group.cursor[TC.CUR_PREPARED] = group.cursor[TC.CUR_DONE]  # as if nothing were prepared
    group.next_prepare = 10**9
    with pytest.raises(RuntimeError, match="no inputs were prepared"):
        runner.step()


def test_another_callers_mj_forward_runs_no_tick():
    # mujoco.viewer.launch_passive calls mj_forward on the world's data before the first step,
    # and the viewer does while paused: MuJoCo's callback ran the tick due then (the runner's
    # own next one) and `swarm-sim view` failed with "no inputs were prepared". The ticks run
    # only inside World.step. Reference: the same run without those calls, bit for bit.
    def run(forward: bool) -> dict:
        runner = Runner(prepare("default", duration=3.0), [TimeSeries()])
        runner.reset()
        assert runner.native_loop is not None
        while not runner.done:
            if forward:
                mujoco.mj_forward(runner.world.model, runner.world.data)
            runner.step()
        return runner.observers[0].arrays()

    _assert_same(run(True), run(False))


def test_models_that_are_not_native_worlds_are_left_alone_by_the_control_callback():
    # the callback is installed process-wide once a native runner exists: a plain MuJoCo model
    # (no userdata) still falls freely (reference: z(t) = z0 - g t^2 / 2, to the Euler step's
    # O(dt) error), and a Python-path runner's world (control slot 0) runs as before
    native = Runner(prepare("default", duration=0.5))
    native.reset()
    assert mujoco.get_mjcb_control() is not None
    m = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body pos='0 0 10'><freejoint/><geom size='0.1'/></body></worldbody></mujoco>")
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, 500)
    assert d.qpos[2] == pytest.approx(10.0 - 0.5 * 9.81 * d.time ** 2, rel=2e-3)
    plain = Runner(prepare("usv_station_keeping", duration=0.5), [TimeSeries()], native=False)
    plain.reset()
    assert plain.native_loop is None and plain.world.data.userdata.view(np.int64)[2] == 0
    assert plain.run()[0] == "ok"


def test_batched_command_statistics_are_the_per_tick_ones():
    # add_many over T ticks must give add's sums, squares, maxima (NaN propagating) and total
    # variation bit for bit, the steady window starting at its first tick
    rng = np.random.default_rng(3)
    times = np.arange(40) * 0.004
    thrust = rng.normal(size=(40, 3))
    torque = rng.normal(size=(40, 3, 3))
    thrust[17, 1] = np.nan
    one, many = GroupCommandStats(0.05), GroupCommandStats(0.05)
    for j, t in enumerate(times):
        one.add(float(t), {"thrust": thrust[j], "torque": torque[j]})
    many.add_many(times[:11], {"thrust": thrust[:11], "torque": torque[:11]})
    many.add_many(times[11:], {"thrust": thrust[11:], "torque": torque[11:]})
    for row in range(3):
        assert repr(one.summary(row)) == repr(many.summary(row))


def test_paths_tabulated_for_the_ticks_are_the_paths_called_at_each_time():
    # reference: the path called at each tick time (what the Python path does)
    from swarm_sim.references import (
        CirclePath,
        LinearSystemPath,
        LinePath,
        PointPath,
        SegmentsPath,
        SurveyPath,
        WaypointPath,
    )
    from swarm_sim.scenario import schema as S

    times = 0.004 * np.arange(1, 3000) + 1e-13 * np.arange(2999)
    circle = S.CircleReference(type="circle", center=[2.0, 1.0, 15.0], radius=12.0, speed=2.5,
                               clockwise=True, phase_deg=40.0)
    # the mission's patterns, small (held 1 s, then legs and turns, then stopped at the end
    # within the 12 s) and shifted beside the drone's (a parallel AUV's)
    lawnmower = SurveyPath(S.SurveyReference(
        type="survey", pattern="lawnmower", area=[[-6.0, -4.0], [6.0, 4.0]], spacing=2.0, speed=6.0,
        z=60.0, launch=[-9.0, -7.0], hold=1.0))
    square = SurveyPath(S.SurveyReference(type="survey", pattern="expanding_square",
                                          area=[[-8.0, -8.0], [8.0, 8.0]], spacing=3.0, speed=12.0))
    survey_paths = (lawnmower, lawnmower.shifted(1.5, -45.0), square)
    assert lawnmower.duration < 12.0 and square.duration < 12.0
    for path in (LinePath(S.LineReference(type="line", start=[1.0, -2.0, 20.0], heading_deg=33.0,
                                    speed=1.7, climb_rate=0.2)),
                 PointPath(S.PointReference(type="point", position=[3.0, 4.0, 5.0], heading_deg=10.0)),
                 CirclePath(circle),
                 SegmentsPath(S.SegmentsReference(  # a straight leg, a climbing turn, a right turn
                     type="segments", start=[0.0, 0.0, -10.0], heading_deg=45.0, time_offset=-0.5,
                     segments=[S.Segment(until=3.0, speed=2.0),
                               S.Segment(until=7.5, speed=1.5, pitch=0.1, yaw_rate=0.2),
                               S.Segment(speed=2.5, yaw_rate=-0.05)])),
                 LinearSystemPath(S.LinearSystemReference(  # seed 001's virtual leader
                     type="linear_system", A=[[0, 1, 0], [-1, 0, 0], [1, 0, 0]],
                     initial=[0.1, 1.0, 0.1])),
                 *(WaypointPath(S.WaypointsReference(  # held at its end, or looped (5.4 laps)
                     type="waypoints", points=[[0.0, 0.0, 0.0], [3.0, 0.0, 1.0], [3.0, 2.5, 1.0],
                                               [3.0, 2.5, 1.0], [-1.0, 4.0, 0.0]],
                     speed=1.3 if loop else 0.4, loop=loop)) for loop in (False, True)),
                 *survey_paths):
        pos, vel, acc, heading = path.rows(times)
        for j, t in enumerate(times):
            target = path(float(t))
            assert np.array_equal(pos[j], target.position) and np.array_equal(vel[j], target.velocity)
            assert np.array_equal(acc[j], target.acceleration) and heading[j] == target.heading


def test_offsets_tabulated_for_the_ticks_are_the_offsets_at_each_time():
    # quadrotor_circle_wind's wingman: its offsets are expressions of t, tabulated for the
    # ticks at once; reference: Formation.offset_and_rate at each tick time (the Python path)
    runner = Runner(prepare("quadrotor_circle_wind", duration=0.5))
    runner.reset()
    wing = runner.agents["wing"]
    f = wing.target.f
    assert not all(e.constant for e in f.offsets["wing"])
    times = (0.004 * np.arange(1, 3000) + 1e-13 * np.arange(2999)).tolist()
    d, dd = f.offsets_and_rates("wing", times)
    for j, t in enumerate(times):
        d_j, dd_j = f.offset_and_rate("wing", t)
        assert np.array_equal(d[j], d_j) and np.array_equal(dd[j], dd_j)


def _usv_fleet(n: int) -> dict:
    """Surface vessels each on a line of its own (usv_los_pid at 50 Hz), noisy navigation, all
    broadcasting over a lossy, delayed complete graph."""
    fleet = {f"usv{k}": {
        "model": "usv", "initial": {"pos": [6.0 * k, -3.0 * k, None], "rpy_deg": [0, 0, 20 * k]},
        "controller": {"type": "usv_los_pid", "rate": 50},
        "sensors": {"position_noise": 0.1, "velocity_noise": 0.05, "attitude_noise_deg": 0.5},
        "radius": 1.1,
        "reference": {"type": "line", "start": [6.0 * k, 4.0, 0.0], "heading_deg": 10.0 * k,
                      "speed": 1.2}} for k in range(n)}
    return {"name": "usv_lines", "seed": 3, "duration": 8.0, "vehicles": fleet,
            "environment": {"current": {"velocity": [0.1, 0.2, 0.0]}},
            "communication": {"topology": "complete", "delay": 0.1, "loss": 0.2}}


def test_native_vessels_on_their_lines_are_the_python_paths_run_bit_for_bit():
    # three USVs' LOS guidance and PID, their allocation to two propellers each, inside
    # mj_step; their messages to each other through the lossy, delayed links
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(_usv_fleet(3), 8.0)
    assert status == "ok" and type(r.native_loop.groups[0]).__name__ == "NativeUSVGroup"
    _assert_same(series, series_p)
    assert stats == stats_p and r.comms.sent == rp.comms.sent > 0
    for vid in ("usv0", "usv1", "usv2"):  # what the allocation achieved, kept on each vessel
        assert r.agents[vid].vehicle.achieved == rp.agents[vid].vehicle.achieved
    # the vessels follow their lines (reference: the line itself): within 3 m after 6 s
    assert np.nanmax(series["usv1/tracking_error"][series["t"] > 6.0]) < 3.0


def test_a_column_on_its_waypoints_flies_natively_as_the_python_path_does():
    # usv_column_obstacles: the followers' slots 12 and 24 m of arc behind the virtual leader
    # on the waypoints (frame 'path'), tabulated for the ticks at once; the Python path calls
    # the slot at each tick. Through the turn at 50 m (about 42 s).
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(
        "usv_column_obstacles", 60.0)
    assert status == "ok" and type(r.native_loop.groups[0]).__name__ == "NativeUSVGroup"
    _assert_same(series, series_p)
    assert stats == stats_p


def test_seed002s_school_flies_natively_as_the_python_path_does(monkeypatch):
    # the virtual school inside mj_step: each AUV's virtual leader from the hub's newest
    # message (the hub's references its payload, tabulated for its ticks; acoustic links with
    # loss), the occupied cells of its sonar-built map near it (pings and maps in Python at
    # their instants, the tables written after each), the thrust and fins onto its actuators.
    # Tables of 16 cells to start with: auv1's map outgrows them at 41 s and they grow.
    from swarm_sim.runtime.native_groups import NativeSchoolGroup

    monkeypatch.setattr(NativeSchoolGroup, "CELLS", 16)
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(
        "seed002_remus_school_seamount_ci", 60.0)
    assert status == "ok"
    assert [type(g).__name__ for g in r.native_loop.groups] == ["NativeSchoolGroup", "NativeUSVGroup"]
    school = r.native_loop.groups[0]
    assert school.cells.shape[1] > 16 and school.cell_count.max() > 16
    _assert_same(series, series_p)
    assert stats == stats_p and r.events == rp.events
    assert r.comms.statistics(60.0) == rp.comms.statistics(60.0)
    assert np.nanmax(series["auv1/signal/occupied_cells_near"]) > 16
    # the hub's messages carry the references the AUVs follow: within the scenario's 3 m of
    # their virtual leaders after 50 s (the paper's |p_e - c| bound, the CI variant's check)
    for vid in ("auv1", "auv2", "auv3"):
        assert np.nanmax(np.abs(series[f"{vid}/signal/distance_error"][series["t"] > 50.0])) < 3.0


def _search_near_the_launch(modems: bool) -> dict:
    """mission_search_ci with a raft and a crate placed on the drone's and the school's way
    from the launch point (found within 40 s instead of 150 s and more); ``modems``: the links
    of mission_search_event_triggered (a 64 kbit/s radio, a 1200 bit/s acoustic modem with
    collisions and half duplex), broadcasting at every tick as before."""
    scenario = _variant("mission_search_ci")
    scenario["mission"].update(
        random_targets=None, area=[[-600.0, -600.0], [-150.0, -150.0]],
        targets=[{"name": "raft", "kind": "surface", "pos": [-540.0, -495.0]},
                 {"name": "crate", "kind": "seabed", "pos": [-515.0, -500.0]}])
    if modems:
        radio, acoustic = scenario["communication"]["networks"]
        radio["bit_rate"] = 64000.0
        acoustic.update(bit_rate=1200.0, encoding="compact")
    return scenario


@pytest.mark.parametrize("modems", [False, True])
def test_the_missions_drone_flies_natively_as_the_python_path_does(modems, tmp_path):
    # the cross-domain search's drone at 250 Hz inside mj_step, the boats and AUVs in Python
    # (followers over the Python graph, acoustic links): its camera looks at 1 Hz where the runner
    # wakes, with the error of the drone's newest observation; its messages carry its contact
    # book; it learns auv2's crate from the hub's message at its first tick after the arrival
    # (the runner wakes there). Then a checkpoint at 36.42 s, with that message on its way,
    # resumed. Reference: the Python path, and the whole native run.
    plan = prepare(_search_near_the_launch(modems), duration=40.0)
    native = _run(plan, True)
    python = _run(prepare(_search_near_the_launch(modems), duration=40.0), False)
    (r, status, series, stats), (rp, status_p, series_p, stats_p) = native, python
    assert status == status_p == "ok" and rp.native_loop is None
    assert [type(g).__name__ for g in r.native_loop.groups] == ["NativeQuadrotorGroup"]
    _assert_same(series, series_p)
    assert stats == stats_p and r.events == rp.events
    assert r.comms.statistics(40.0) == rp.comms.statistics(40.0)
    assert r.mission.summary() == rp.mission.summary()
    book, book_p = r.agents["uav"].book.known, rp.agents["uav"].book.known
    assert book == book_p and list(book) == list(book_p)  # when each was learnt, in that order
    if modems:  # the AUVs' periodic messages meet at the hub: all lost by 40 s (why the shipped
        # variant with these modems broadcasts on events)
        causes = r.comms.statistics(40.0)["networks"]["acoustic"]["dropped_by_cause"]
        assert causes["collision"] + causes["half_duplex"] > 0
    else:
        assert ("auv2", 1) in book and r.mission.summary()["targets_found"] == 2
    whole, resumed = _whole_and_resumed(
        plan, 36.42, tmp_path, lambda r: r.native_loop is not None,
        lambda r: r.native_loop is not None and r.world.control is r.native_loop)
    _assert_same(whole, resumed)


def test_a_lost_sonar_keeps_the_school_native():
    # seed 002 with auv1's sonar lost once it is within 150 m of the seamount (at 34.05 s): the
    # runner looks at the condition at each of the Python path's instants, the ticks go on
    # inside the step, auv1's map keeps what it had; bit for bit with the Python path
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(
        "seed002_remus_school_seamount_sonar_lost", 45.0)
    assert type(r.native_loop.groups[0]).__name__ == "NativeSchoolGroup"
    assert any("fault: auv1: sonar dropout" in text for _, text in r.events)
    _assert_same(series, series_p)
    assert stats == stats_p and r.events == rp.events
    cells = series["auv1/signal/occupied_cells"]
    assert np.all(cells[series["t"] > 35.0] == cells[-1])  # no more pings into its map


def test_a_native_school_goes_on_exactly_from_a_checkpoint(tmp_path):
    # saved at 45 s (auv1's map filling), loaded into a new runner, run to 60 s
    whole, resumed = _whole_and_resumed(
        prepare("seed002_remus_school_seamount_ci", duration=60.0), 45.0, tmp_path,
        lambda r: r.native_loop is not None and r.comms.radio is not None,
        lambda r: type(r.native_loop.groups[0]).__name__ == "NativeSchoolGroup")
    _assert_same(whole, resumed)


def test_seed004s_swarm_flies_natively_as_the_python_path_does():
    # pigeon_swarm (ACSL + FTFCP + PHOAP) for all six drones inside mj_step: their proximity
    # sensors, their inboxes (the neighbours' payloads: acceleration, offset, the leader's
    # acceleration as estimated) and the law compiled; 30 s, through both pillars; bit for bit
    # (the law's own compiled rows, the sensors' operations in the Python sensor's order)
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(
        "seed004_quadrotor_swarm", 30.0)
    assert [type(g).__name__ for g in r.native_loop.groups] == ["NativePigeonGroup"]
    assert r.comms.radio is not None and status == "ok"
    _assert_same(series, series_p)
    assert stats == stats_p
    assert r.comms.series() == rp.comms.series()  # the payload's bits counted as the graph does
    assert max(series["f1/signal/obstacles_near"]) >= 1  # it sensed the pillars
    for vid in r.comms.ids:  # the inboxes, payloads and all, as the Python graph's
        a, b = r.comms.inbox[vid], rp.comms.inbox[vid]
        assert list(a) == list(b)
        for s in a:
            assert a[s].payload == b[s].payload and a[s].t_sent == b[s].t_sent


def test_a_native_pigeon_swarm_goes_on_exactly_from_a_checkpoint(tmp_path):
    whole, resumed = _whole_and_resumed(
        prepare("seed004_quadrotor_swarm", duration=4.0), 1.37, tmp_path,
        lambda r: r.native_loop is not None and r.comms.radio is not None,
        lambda r: r.native_loop is not None and r.world.control is r.native_loop)
    _assert_same(whole, resumed)


def test_noisy_proximity_sensors_draw_as_the_python_sensor_does(tmp_path):
    # seed 004 disturbed: 5 cm of noise on every point the sensors find (and wind): the draws
    # come from a stream filled ahead from each sensor's generator, three per point in the
    # Python sensor's order, so the run is the Python path's bit for bit (20 s, through the
    # first pillar), and across a checkpoint (the streams and their cursors saved)
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(
        "seed004_quadrotor_swarm_disturbed", 20.0)
    group = r.native_loop.groups[0]
    assert status == "ok" and group.prox_noise.all() and group.noise_cursor[:, 0].any()
    _assert_same(series, series_p)
    assert stats == stats_p
    whole, resumed = _whole_and_resumed(
        prepare("seed004_quadrotor_swarm_disturbed", duration=3.0), 1.21, tmp_path,
        lambda r: r.native_loop is not None, lambda r: r.native_loop is not None)
    _assert_same(whole, resumed)


def test_native_auvs_map_their_commands_as_the_adapter_does():
    # remus_pair_seamount: auv_los_pid for both REMUS (depth loop too) inside mj_step, their
    # force and moments mapped onto propeller, stern planes and rudder at the surge speed
    # through a depth-varying current (the passive step's current function); the leader bit for
    # bit, the follower (on a slot from what it hears) to the followers' tolerance
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(
        "remus_pair_seamount", 30.0)
    assert [type(g).__name__ for g in r.native_loop.groups] == ["NativeAUVGroup"]
    assert status == "ok" and r.native_loop.groups[0].followers
    _assert_same(series, series_p, ("follower",))
    _assert_same_stats(stats, stats_p, ("follower",))
    assert r.agents["leader"].vehicle.achieved == rp.agents["leader"].vehicle.achieved


@pytest.mark.parametrize("name", ["seed003_remus_line", "seed003_remus_circle_no_observer"])
def test_seed003s_auvs_fly_natively_over_their_acoustic_link_as_the_python_path_does(name, tmp_path):
    # cascade_backstepping for the three REMUS inside mj_step: the disturbance observers, the
    # followers' slots on the leader's messages (its yaw rate their payload) heard over the
    # acoustic star (0.1 s plus range / 1500 m/s, 0.5 s modem interval, 5 % loss) through
    # compiled radio, the torpedo mapping; bit for bit, and across a checkpoint
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(name, 40.0)
    assert [type(g).__name__ for g in r.native_loop.groups] == ["NativeBacksteppingGroup"]
    assert status == "ok" and r.comms.radio is not None and r.comms.acoustic
    _assert_same(series, series_p)
    assert stats == stats_p
    assert r.comms.statistics(40.0) == rp.comms.statistics(40.0)
    for vid in ("leader", "follower1", "follower2"):
        assert r.agents[vid].vehicle.achieved == rp.agents[vid].vehicle.achieved
    assert not [task for task in r._wake.tasks if task.kind == "control"]
    whole, resumed = _whole_and_resumed(prepare(name, duration=4.0), 2.13, tmp_path,
                                        lambda r: r.native_loop is not None,
                                        lambda r: r.native_loop is not None)
    _assert_same(whole, resumed)


def test_a_blackout_cuts_the_compiled_links_at_its_times(tmp_path):
    # seed 003 on its circle with the acoustic star cut from 40 s for 30 s: the runner wakes at
    # the blackout's start and clear, compiled radio sends nothing over the cut links meanwhile
    # (counted as blacked out) and the followers carry their last messages on; bit for bit with
    # the Python path, and resumed from a checkpoint taken during the blackout
    name = "seed003_remus_circle_blackout"
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(name, 75.0)
    assert r.comms.radio is not None and status == "ok"
    _assert_same(series, series_p)
    assert stats == stats_p
    assert r.comms.statistics(75.0) == rp.comms.statistics(75.0)
    assert r.comms.blacked_out == rp.comms.blacked_out > 0
    cuts = [e for e in r.events if "blackout" in e[1]]
    assert len(cuts) == 2 and cuts == [e for e in rp.events if "blackout" in e[1]]
    whole, resumed = _whole_and_resumed(prepare(name, duration=75.0), 45.3, tmp_path,
                                        lambda r: r.native_loop is not None,
                                        lambda r: r.native_loop is not None)
    _assert_same(whole, resumed)


@pytest.mark.parametrize("name", ["seed001_cs2_formation_scaled", "seed001_cs2_formation_smc"])
def test_seed001s_vessels_fly_natively_as_the_python_path_does(name, tmp_path):
    # ado_fismc (or the conventional SMC) for the four CyberShip II inside mj_step: each
    # observer's RK4 sub-steps on its compiled offsets, its neighbours' estimates (their
    # payloads, none before an observer starts) heard over the ring without delay (two phases:
    # what was sent at this instant is heard), the ADO, surface and allocation; bit for bit
    # with the Python path (which runs the same rows), and across a checkpoint
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(name, 20.0)
    assert [type(g).__name__ for g in r.native_loop.groups] == ["NativeAdoFismcGroup"]
    assert status == "ok" and r.comms.radio is not None
    assert r.native_loop.control.header[TC.CB_SPLIT] == 1  # two phases: no delay
    _assert_same(series, series_p)
    assert stats == stats_p
    assert r.comms.statistics(20.0) == rp.comms.statistics(20.0)
    assert not [task for task in r._wake.tasks if task.kind == "control"]
    whole, resumed = _whole_and_resumed(prepare(name, duration=2.0), 1.07, tmp_path,
                                        lambda r: r.native_loop is not None,
                                        lambda r: r.native_loop is not None)
    _assert_same(whole, resumed)


def test_the_ticks_current_is_the_environments():
    # the current an AUV tick reads (swarm_sim.native.kernels._current_at) against the
    # environment's own (np.interp in a depth table), bit for bit at random depths in and
    # beyond the table
    from swarm_sim.native.kernels import _current_at
    from swarm_sim.physics.environment import Current

    current = Current(depths=[0.0, 25.0, 60.0, 120.0],
                      velocities=[[0.15, 0.05, 0.0], [0.12, -0.02, 0.01], [0.1, 0.0, 0.0], [0.0, 0.0, 0.0]])
    d, v = current._table
    rng = np.random.default_rng(3)
    z = -rng.uniform(-10.0, 140.0, 500)  # m, ENU: up is +z
    expected = current.velocity_at(np.column_stack([np.zeros((500, 2)), z]))
    got, out = np.empty((500, 3)), np.empty(3)
    for i, zi in enumerate(z):
        _current_at(-zi, current._uniform, d, v, out)
        got[i] = out
    assert np.array_equal(got, expected)


@pytest.mark.parametrize("name, duration, fault_at", [
    ("seed004_quadrotor_swarm_rotor_lost", 28.0, 25.0),  # f3's rotor 2 stops (its range [0, 0])
    ("seed000_uav_usv_line_propeller_lost", 62.0, 60.0),  # usv2's left propeller pushes nothing
])
def test_faults_of_the_model_at_their_times_keep_the_ticks_native(name, duration, fault_at):
    # a thruster lost changes only the model the physics reads: the ticks go on inside the
    # step, the runner waking at the Python path's instant of the fault's time to start it
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(name, duration)
    assert status == "ok" and r.faults.items[0].onset == rp.faults.items[0].onset
    assert abs(r.faults.items[0].onset - fault_at) < 0.01
    assert [e for e in r.events if "fault" in e[1]] == [e for e in rp.events if "fault" in e[1]]
    _assert_same(series, series_p)
    assert stats == stats_p


def test_a_blackout_with_a_condition_keeps_the_ticks_native(tmp_path):
    # seed 004 with f3's rotor lost at 25 s and its links cut once it is in the water (a
    # blackout with a condition, ``below_depth: 0``): MuJoCo's callback looks at the condition
    # at each of the Python path's instants (as the Python path does) and cuts the links where
    # it holds, the runner starting the fault at its next wake-up; bit for bit with the Python
    # path, through the fall, the impact and the cut (their events in the same order), and
    # across a checkpoint taken while the condition is being watched
    name = "seed004_quadrotor_swarm_rotor_lost_silent"
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(name, 30.0)
    assert status == "ok" and r.comms.radio is not None
    cut = r.faults.items[1]
    assert cut.watched and r._watch is not None and not rp.faults.items[1].watched
    assert cut.onset is not None and cut.onset == rp.faults.items[1].onset > 25.0
    assert r.events == rp.events and any("hit the water" in e[1] for e in r.events)
    _assert_same(series, series_p)
    assert stats == stats_p
    assert r.comms.statistics(30.0) == rp.comms.statistics(30.0)
    assert r.comms.blacked_out == rp.comms.blacked_out > 0
    whole, resumed = _whole_and_resumed(prepare(name, duration=27.0), 25.51, tmp_path,
                                        lambda r: r.native_loop is not None,
                                        lambda r: r.native_loop is not None)
    _assert_same(whole, resumed)


def test_seed004s_potential_field_baseline_flies_natively_as_the_python_path_does():
    # the cascade on targets pushed by the proximity sensors' points (pillars, neighbours) and
    # the attitude error signal, inside mj_step: the leader bit for bit, the followers (their
    # slots from what they hear) to the followers' tolerance; 20 s, to the first pillar
    (r, status, series, stats), (rp, _, series_p, stats_p) = _native_and_python(
        "seed004_quadrotor_swarm_baseline", 20.0)
    assert [type(g).__name__ for g in r.native_loop.groups] == ["NativePotentialGroup"]
    followers = ("f1", "f2", "f3", "f4", "f5")
    _assert_same(series, series_p, followers)
    _assert_same_stats(stats, stats_p, followers)
    assert max(series["leader/signal/obstacles_near"]) >= 1
