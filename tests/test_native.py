"""The compiled passive step against its references.

References: the golden trajectories written by the numpy implementation before the native step
existed (``tests/golden.py``), and the numpy implementation itself, kept as the oracle
(``World(..., native=False)``), evaluated on the same states.
"""

import mujoco
import numpy as np
import pytest

from swarm_sim import VehicleSpec, World
from swarm_sim.disturbances import Disturbances
from swarm_sim.native import step as native_step
from swarm_sim.scenario.schema import DisturbanceConfig
from tests.golden import GOLDEN, INTEGRATORS, golden_world, trajectories


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_trajectories_equal_the_numpy_implementation_after_10_s(integrator):
    golden = np.load(GOLDEN)
    t = trajectories(integrator)
    # 1e-9 m after 10 s for every vehicle type (USV, REMUS, flying and ditched quadrotor)
    assert np.abs(t["pos"] - golden[f"{integrator}_pos"]).max() < 1e-9
    assert np.abs(t["quat"] - golden[f"{integrator}_quat"]).max() < 1e-9


def _forces(world, qpos, qvel, act, t):
    d = world.data
    d.qpos[:], d.qvel[:], d.act[:], d.time = qpos, qvel, act, t
    world.forward()
    return d.qfrc_passive.copy(), d.M.copy(), d.qacc.copy()


def test_forces_and_mass_matrix_equal_the_numpy_reference_on_random_states():
    native = golden_world("euler")
    reference = World(native.specs, native.environment, native.physics_options,
                      disturbances=native.disturbances, native=False)
    rng = np.random.default_rng(3)
    base_q, base_v, base_a = native.data.qpos.copy(), native.data.qvel.copy(), native.data.act.copy()
    for trial in range(20):
        qpos = base_q + rng.normal(0, 0.3, base_q.shape) * (trial > 0)
        for v in native._vlist:  # a valid orientation, any attitude (capsized included)
            q = qpos[v.qpos_adr + 3:v.qpos_adr + 7]
            q /= np.linalg.norm(q)
        if trial >= 10:  # the falling quadrotor in the water: ditched, wreck forces
            qpos[native.vehicles["wreck"].qpos_adr + 2] = rng.uniform(-0.1, 0.05)
        qvel = base_v + rng.normal(0, 1.0, base_v.shape)
        act = base_a + rng.normal(0, 0.2, base_a.shape) * np.abs(base_a + 1)
        t = rng.uniform(0, 9)
        a = _forces(native, qpos, qvel, act, t)
        b = _forces(reference, qpos, qvel, act, t)
        for x, y, what in zip(a, b, ("qfrc_passive", "M", "qacc")):
            assert np.allclose(x, y, rtol=1e-11, atol=1e-9), (trial, what, np.abs(x - y).max())
    assert native.quadrotors.crashed.tolist() == reference.quadrotors.crashed.tolist() == [0, 1]


def test_long_block_of_random_disturbances_grows_its_window():
    """One block of 40 s with draws every 0.1 s needs 400 intervals (the window holds 64)."""
    cfg = [DisturbanceConfig(type="random", force=(2.0, 2.0, 0.0), interval=0.1)]
    specs = [VehicleSpec("usv", "usv", pos=(0, 0, None))]
    runs = []
    for native in (True, False):
        world = World(specs, disturbances=Disturbances(cfg, ["usv"], seed=4), native=native)
        world.step(20000 if native else 1)
        if not native:
            world.step(19999)
        runs.append(world.state("usv").position)
    assert np.abs(runs[0] - runs[1]).max() < 1e-9


def test_a_copied_mjdata_gets_no_forces_and_other_models_compile_and_step():
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -10), vel_body=(1.5, 0, 0))])
    copy = mujoco.MjData(world.model)
    mujoco.mj_copyData(copy, world.model, world.data)  # carries the world's userdata
    other = "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>"
    with native_step.installed():
        mujoco.mj_forward(world.model, copy)
        m = mujoco.MjModel.from_xml_string(other)
        d = mujoco.MjData(m)
        mujoco.mj_step(m, d, 10)
    assert not copy.qfrc_passive.any()  # the block belongs to world.data only
    assert d.qvel[2] == pytest.approx(-9.81 * 10 * m.opt.timestep)  # free fall, untouched
    world.forward()
    assert np.abs(world.data.qfrc_passive).max() > 1.0  # the world's own data still gets its forces


def test_data_outliving_its_world_gets_no_forces():
    import gc

    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -10), vel_body=(1.5, 0, 0))])
    m, d = world.model, world.data
    del world
    gc.collect()  # the world and its parameter block are gone; the MjData is not
    native_step.install()
    mujoco.mj_step(m, d, 10)  # would read freed arrays if the block's address were still there
    assert not d.qfrc_passive.any() and not d.userdata.any()


def test_struct_offsets_read_back_what_the_bindings_wrote():
    """The probed offsets of d->time, d->userdata and m->nuserdata, read with ctypes."""
    import ctypes

    from swarm_sim.native.layout import layout

    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None))])
    m, d, where = world.model, world.data, layout()
    d.time = 12.375
    assert ctypes.c_double.from_address(d._address + where.data_time).value == 12.375
    assert ctypes.c_uint64.from_address(d._address + where.data_userdata).value == d.userdata.ctypes.data
    # three slots: the marker, the passive step's block, the control block
    assert ctypes.c_int64.from_address(m._address + where.model_nuserdata).value == m.nuserdata == 3


def test_vehicle_actuators_transmit_through_the_free_joint_without_force():
    world = golden_world("euler")
    m = world.model
    assert (m.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT).all()
    assert (m.jnt_type[m.actuator_trnid[:, 0]] == mujoco.mjtJoint.mjJNT_FREE).all()
    assert not m.actuator_gainprm.any() and not m.actuator_biasprm.any()
    world.step(500)
    assert not world.data.qfrc_actuator.any()  # the filters carry no force; ours do
