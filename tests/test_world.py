"""World composition, the Python API, environment inputs, divergence and determinism."""

import mujoco
import numpy as np
import pytest

from swarm_sim import Current, Environment, PhysicsOptions, SimulationDiverged, VehicleSpec, World

RHO, M = 1030.0, 30.479
NEUTRAL = {"displaced_volume": M / RHO}


def fleet():
    return [VehicleSpec("uav", "quadrotor", pos=(0, 0, 20), keyframe="hover"),
            VehicleSpec("usv1", "usv", pos=(-10, 0, None)),
            VehicleSpec("usv2", "usv", pos=(-20, 0, None), overrides={"mass": 60.0, "X_u": -90.0}),
            VehicleSpec("auv1", "remus100", pos=(0, 5, -30))]


def test_vehicles_are_composed_under_their_ids():
    world = World(fleet())
    names = {mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_ACTUATOR, i)
             for i in range(world.model.nu)}
    assert {"uav/rotor_0", "usv1/prop_left", "usv2/prop_right", "auv1/rudder"} <= names
    assert world.model.njnt == 4 and all(world.model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
    assert world.vehicles["usv2"].mass == pytest.approx(60.0)
    assert world.vehicles["usv1"].mass == pytest.approx(50.0)


def _dm_control_model(specs) -> mujoco.MjModel:
    """The fleet composed as the world did before MjSpec, with dm_control's ``attach`` (the
    reference the composition is checked against): each model parsed and overridden, attached
    under its id with a free joint on the attachment frame, force-free site actuators moved onto
    that joint, the world's options as World sets them."""
    from dm_control import mjcf

    from swarm_sim import models

    root = mjcf.RootElement(model="swarm_world")
    root.option.timestep, root.option.integrator = 0.002, "implicitfast"
    root.option.gravity, root.option.density, root.option.viscosity = [0, 0, -9.81], 0.0, 0.0
    root.size.nuserdata = 2
    root.visual.headlight.ambient, root.visual.map.zfar = [0.4, 0.4, 0.4], 5000.0
    root.asset.add("texture", name="sky", type="skybox", builtin="gradient",
                   rgb1=[0.55, 0.7, 0.9], rgb2=[0.1, 0.15, 0.3], width=256, height=256)
    root.asset.add("material", name="water", rgba=[0.1, 0.35, 0.6, 0.35])
    root.asset.add("material", name="seabed", rgba=[0.45, 0.4, 0.3, 1.0])
    root.worldbody.add("light", name="sun", pos=[0, 0, 100], dir=[0, 0.2, -1], directional=True)
    root.worldbody.add("geom", name="water_surface", type="plane", size=[2000, 2000, 1],
                       material="water", contype=0, conaffinity=0, group=1)
    for spec in specs:
        vroot = models.load_model(spec.model)
        models.apply_overrides(vroot, spec.overrides)
        vroot.model = spec.id
        joint = root.worldbody.attach(vroot).add("freejoint")
        for actuator in vroot.find_all("actuator"):
            own = [p for p in (actuator.gainprm, actuator.biasprm) if p is not None]
            if actuator.site is not None and not any(np.any(p) for p in own):
                actuator.site, actuator.joint = None, joint
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())


def test_the_composed_model_is_dm_controls_array_for_array():
    # reference: the same fleet composed with dm_control (above); MuJoCo's MjSpec attach must
    # give the same compiled model (bodies, dofs, geoms, actuators, masses, meshes, names'
    # layout), so runs are bit for bit those of the dm_control worlds. Keyframes are left out:
    # dm_control wrote an attached model's keyframe at the world's first actuators
    world, ref = World(fleet()), _dm_control_model(fleet())
    compared = 0
    for name in dir(ref):
        value = getattr(ref, name)
        if name.startswith(("_", "key_")) or not isinstance(value, np.ndarray):
            continue
        compared += 1
        np.testing.assert_array_equal(getattr(world.model, name), value, err_msg=name)
    assert compared > 150 and world.model.names == ref.names


def test_a_model_is_parsed_once_per_set_of_overrides(monkeypatch):
    from swarm_sim import models

    parsed = []
    real = models.mjcf.from_path
    monkeypatch.setattr(models.mjcf, "from_path", lambda path: parsed.append(path) or real(path))
    monkeypatch.setattr(models, "_VARIANTS", {})  # nothing kept from earlier tests
    world = World(fleet())  # four variants: the quadrotor, usv, usv with overrides, remus100
    assert len(parsed) == 4 and world.vehicles["usv2"].mass == pytest.approx(60.0)
    again = World(fleet())
    assert len(parsed) == 4 and again.vehicles["usv1"].mass == pytest.approx(50.0)
    assert models.variant("usv") is models.variant("usv", {})
    assert models.variant("usv", {"mass": 60.0}) is not models.variant("usv")


def test_an_edited_model_file_is_parsed_again(monkeypatch, tmp_path):
    import shutil

    from swarm_sim import models

    shutil.copytree(models.model_dirs()["usv"], tmp_path / "myusv")
    (tmp_path / "myusv" / "usv.xml").rename(tmp_path / "myusv" / "myusv.xml")
    monkeypatch.setenv("SWARM_SIM_MODELS", str(tmp_path))
    xml = tmp_path / "myusv" / "myusv.xml"
    first = World([VehicleSpec("a", "myusv", pos=(0, 0, None))]).vehicles["a"].mass
    xml.write_text(xml.read_text().replace('mass="50"', 'mass="55"'))
    import os

    os.utime(xml, ns=(xml.stat().st_atime_ns, xml.stat().st_mtime_ns + 10**9))
    second = World([VehicleSpec("a", "myusv", pos=(0, 0, None))]).vehicles["a"].mass
    assert first == pytest.approx(50.0) and second == pytest.approx(55.0)


def test_overrides_make_a_heterogeneous_fleet():
    world = World(fleet())
    c1, c2 = world.vehicles["usv1"], world.vehicles["usv2"]
    assert c1.params["X_u"][0] == pytest.approx(-77.5544) and c2.params["X_u"][0] == -90.0
    # the heavier hull floats lower: 10 kg / (rho A_wp)
    dz = world.state("usv1").position[2] - world.state("usv2").position[2]
    assert dz == pytest.approx(10.0 / (1025.0 * 0.868), rel=2e-2)


def test_thruster_layout_override_moves_the_thrust():
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None),
                               overrides={"prop_left.pos": [-1.0, 0.6, -0.0562]})])
    prop = world.vehicles["usv"].props[0]
    np.testing.assert_allclose(prop["pos"], [-1.0, 0.6, -0.0562], atol=1e-9)


@pytest.mark.parametrize("overrides,match", [
    ({"Y_vv": 1.0}, r"vehicles\.bad\.overrides\.Y_vv: model 'remus100' has no parameter"),
    ({"mass": -1.0}, r"vehicles\.bad\.overrides\.mass: expected a positive mass"),
    ({"inertia": [1, 2]}, r"vehicles\.bad\.overrides\.inertia: expected 3 number"),
    ({"rudder.ctrlrange": [1, -1]}, r"low < high"),
])
def test_bad_overrides_name_the_key(overrides, match):
    with pytest.raises((KeyError, ValueError), match=match):
        World([VehicleSpec("bad", "remus100", pos=(0, 0, -5), overrides=overrides)])


def test_bad_specs_are_rejected():
    with pytest.raises(ValueError, match="unknown vehicle model 'submarine'"):
        World([VehicleSpec("x", "submarine")])
    with pytest.raises(ValueError, match="unique"):
        World([VehicleSpec("a", "usv", pos=(0, 0, None)), VehicleSpec("a", "usv", pos=(5, 0, None))])
    with pytest.raises(ValueError, match="vehicle id"):
        VehicleSpec("a/b", "usv")
    with pytest.raises(ValueError, match="physics.integrator"):
        PhysicsOptions(integrator="verlet")


def test_every_vehicle_gets_a_full_mass_block():
    # even with its CoM at the origin and a diagonal inertia (which MuJoCo stores 'simple' for a
    # lone body), the attachment frame keeps the free joint's 6x6 block full: room for M_A
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -5), overrides={"com": [0, 0, 0]})])
    v = world.vehicles["auv"]
    assert np.all(world.model.dof_simplenum[v.dof_adr:v.dof_adr + 6] == 0)
    assert np.array_equal(world.model.M_rownnz[v.dof_adr:v.dof_adr + 6], np.arange(1, 7))


def test_a_simple_mass_block_is_refused():
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -5))])
    v = world.vehicles["auv"]
    world.model.dof_simplenum[v.dof_adr] = 1  # what a 'simple' body would look like
    with pytest.raises(RuntimeError, match="simple"):
        v.setup(world._site_pose_fn(v), v.table, v.table.volume)


def test_a_uniform_current_is_a_galilean_shift():
    # at rest in a current c, or moving at -c through still water: the same motion relative to
    # the water at every step (the current enters only through nu_r, Fossen 2021 Sec. 10.3)
    c = np.array([0.3, -0.2, 0.0])
    env = Environment(water_density=RHO, current=Current(velocity=tuple(c)))
    drifting = World([VehicleSpec("auv", "remus100", pos=(0, 0, -40), overrides=NEUTRAL)],
                     environment=env)
    still = World([VehicleSpec("auv", "remus100", pos=(0, 0, -40), overrides=NEUTRAL,
                               vel_body=tuple(-c))], environment=Environment(water_density=RHO))
    for _ in range(20):
        drifting.step(250)
        still.step(250)
        a, b = drifting.state("auv"), still.state("auv")
        np.testing.assert_allclose(a.vel_world - c, b.vel_world, atol=1e-9)
        np.testing.assert_allclose(a.quat, b.quat, atol=1e-9)
    # and it is under way: the Munk moment has turned it towards broadside to the flow
    assert abs(drifting.state("auv").rpy[2]) > 0.1


def test_moving_with_the_water_feels_no_fluid_force():
    env = Environment(water_density=RHO, current=Current(velocity=(0.5, 0.2, 0.0)))
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -40), overrides=NEUTRAL,
                               vel_body=(0.5, 0.2, 0.0))], environment=env)
    world.step(2500)
    np.testing.assert_allclose(world.state("auv").vel_world, [0.5, 0.2, 0.0], atol=1e-7)


def test_depth_varying_current_is_interpolated():
    cur = Current(depths=[0.0, 100.0], velocities=[[1.0, 0, 0], [0.0, 0, 0]])
    v = cur.velocity_at(np.array([[0, 0, 0.0], [0, 0, -25.0], [0, 0, -500.0]]))
    np.testing.assert_allclose(v[:, 0], [1.0, 0.75, 0.0])
    with pytest.raises(ValueError, match="depths"):
        Current(depths=[10.0, 0.0], velocities=[[0, 0, 0], [0, 0, 0]])


def test_world_frame_disturbance_force():
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -40), overrides={
        **NEUTRAL, "com": [0, 0, -0.0196]}, rpy=(0, 0, np.pi / 2))], environment=Environment(
        water_density=RHO))
    world.set_disturbance("auv", force_world=(7.0, 0, 0))  # east = the AUV's starboard side
    world.forward()
    # pure sway of the rotated vehicle: body -y; the sway row of M couples to roll and yaw, so
    # compare the world-frame acceleration with M^-1 F computed in the body frame
    from tests.test_remus import prestero_mass_matrix_flu

    a_body = np.linalg.solve(prestero_mass_matrix_flu(), [0, -7.0, 0, 0, 0, 0])
    R = world.state("auv").rotation
    np.testing.assert_allclose(world.data.qacc[:3], R @ a_body[:3], atol=1e-6)


def test_divergence_names_the_vehicle_and_time():
    world = World([VehicleSpec("ok", "usv", pos=(0, 0, None)),
                   VehicleSpec("wild", "remus100", pos=(5, 0, -20))])
    world.step(100)
    world.set_disturbance("wild", force_body=(np.inf, 0, 0))
    with pytest.raises(SimulationDiverged) as err:
        world.step(10)
    assert err.value.vehicle_id == "wild"
    assert err.value.time == pytest.approx(0.2, abs=1e-9)
    assert "wild" in str(err.value) and "0.200" in str(err.value)


def test_same_inputs_give_bit_identical_results():
    def run():
        world = World(fleet())
        world.command("auv1", rpm=1200, rudder=0.05)
        world.command("usv1", force_x=60.0, torque_z=5.0)
        world.command("uav", thrust=15.5, torque=(0.0, 0.01, 0.0))
        world.step(1500)
        return np.concatenate([world.data.qpos, world.data.qvel, world.data.act])

    assert np.array_equal(run(), run())


def test_compiled_callback_stays_installed_and_the_python_one_only_while_stepping():
    from swarm_sim.native import step as native_step

    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None))])
    world.step(10)
    assert mujoco.get_mjcb_passive() is native_step.callback().ctypes
    # compiling another model works with it installed (it fails while a Python callback is)
    m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><body><freejoint/>"
                                       "<geom size='0.1'/></body></worldbody></mujoco>")
    assert m.nbody == 2
    reference = World([VehicleSpec("usv", "usv", pos=(0, 0, None))], native=False)
    reference.step(10)  # the numpy reference installs its dispatcher for the block only
    assert mujoco.get_mjcb_passive() is native_step.callback().ctypes


def test_two_worlds_step_independently():
    a = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20))], environment=Environment(water_density=RHO))
    b = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20), overrides=NEUTRAL)],
              environment=Environment(water_density=RHO))
    a.step(500)
    b.step(500)
    assert a.state("auv").vel_world[2] > 1e-3  # positively buoyant, rises
    assert abs(b.state("auv").vel_world[2]) < 1e-7  # neutral (mesh CB within 1e-8 m)


def test_state_in_ned_frames():
    world = World([VehicleSpec("auv", "remus100", pos=(3, 4, -20), rpy=(0, 0, 0.0),
                               vel_body=(1.0, 0, 0))])
    ned = world.state("auv").ned()
    np.testing.assert_allclose(ned["eta"][:3], [4, 3, 20])
    assert ned["eta"][5] == pytest.approx(np.pi / 2)  # heading east
    np.testing.assert_allclose(ned["nu"][:3], [1, 0, 0])


def test_mass_matrix_holds_the_added_mass():
    # the dense generalised mass matrix of a level REMUS: surge m - X_udot, sway m - Y_vdot
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20))],
                  environment=Environment(water_density=RHO))
    world.forward()
    Mf = world.mass_matrix()
    assert Mf[0, 0] == pytest.approx(M + 0.93, rel=1e-9)
    assert Mf[1, 1] == pytest.approx(M + 35.5, rel=1e-9)


def test_set_actuators_by_name_is_clamped_to_the_range():
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20))])
    v = world.vehicles["auv"]
    v.set_actuators(rudder=1.0, prop=100.0)
    world.step(2000)
    a = world.state("auv").actuators
    assert a["rudder"] == pytest.approx(0.2618, abs=1e-3)  # MuJoCo's ctrlrange: 15 deg
    assert a["prop"] == pytest.approx(100.0 * (1 - np.exp(-4.0)), rel=1e-3)  # 1 s lag, 4 s
    with pytest.raises(KeyError, match="no actuator 'flap'"):
        v.set_actuators(flap=0.1)


def test_hull_contacts_are_counted_per_vehicle():
    # two CyberShip II hulls (0.29 m beam) side by side 0.25 m apart overlap: MuJoCo's contacts
    # between their collision boxes count for both; a third, 3 m away, touches nothing
    world = World([VehicleSpec("a", "cybership2", pos=(0, 0, None)),
                   VehicleSpec("b", "cybership2", pos=(0, 0.25, None)),
                   VehicleSpec("c", "cybership2", pos=(3, 0, None))])
    world.step(1)
    n = world.vehicle_contacts()
    assert n[0] > 0 and n[0] == n[1] and n[2] == 0
    world.step(1000)  # the contact pushes them apart
    assert not world.vehicle_contacts().any()
    assert world.state("b").position[1] - world.state("a").position[1] > 0.29


def test_disturbance_wrenches_are_reported_in_the_body_frame():
    # a vessel yawed 90 degrees (nose north): a world force east is a force to its right
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None), rpy=(0, 0, np.pi / 2))])
    world.set_disturbance("usv", force_body=(0, 0, 1.0), torque_body=(0, 0, 0.5),
                          force_world=(2.0, 0, 0))
    np.testing.assert_allclose(world.disturbance_wrenches(), [[0, -2.0, 1.0, 0, 0, 0.5]], atol=1e-12)
