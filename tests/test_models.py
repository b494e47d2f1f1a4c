"""Every model folder is complete, compiles, and steps cleanly under random in-range commands."""

import mujoco
import numpy as np
import pytest
import trimesh

from swarm_sim import VehicleSpec, World, models
from tests.scripts import load_script

MODELS = models.available_models()


def test_the_three_vehicle_types_exist():
    assert {"quadrotor", "usv", "remus100"} <= set(MODELS)


@pytest.mark.smoke
@pytest.mark.parametrize("name", MODELS)
def test_folder_layout(name):
    d = models.model_dirs()[name]
    for f in (f"{name}.xml", "scene.xml", "README.md"):
        assert (d / f).is_file(), f"{name}: {f} missing"
    assert (d / "assets").is_dir() and any((d / "assets").iterdir())
    text = (d / "README.md").read_text()
    for word in ("Source", "sign", "unit"):
        assert word.lower() in text.lower(), f"{name}/README.md says nothing about {word}"


@pytest.mark.smoke
@pytest.mark.parametrize("name", MODELS)
def test_scene_compiles_in_plain_mujoco(name):
    m = mujoco.MjModel.from_xml_path(str(models.model_dirs()[name] / "scene.xml"))
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d)
    assert np.isfinite(d.qpos).all()


@pytest.mark.smoke
@pytest.mark.parametrize("name", MODELS)
def test_steps_5s_under_random_commands_without_warnings(name, random_command_check):
    # Menagerie's check, with our physics (swarm_sim.smoke.random_commands, the pytest plugin's
    # fixture): random in-range actuator setpoints every 0.1 s for 5 s, no MuJoCo or numerical
    # warning, finite, within 50 m/s and 50 rad/s (the shipped models peak at 15 m/s, 7 rad/s)
    report = random_command_check(name, seconds=5.0, seed=7)
    assert report.passed, report.problems
    assert report.seconds == pytest.approx(5.0)
    assert report.max_speed > 0.0  # the commands moved it


@pytest.mark.parametrize("script,stl,builder", [
    ("usv/assets/make_hull.py", "usv/assets/usv_hull.stl", "build_hull"),
    ("cybership2/assets/make_hull.py", "cybership2/assets/cybership2_hull.stl", "build_hull"),
    ("remus100/assets/make_hull.py", "remus100/assets/remus100_hull.stl", "build_hull"),
    ("quadrotor/assets/make_body.py", "quadrotor/assets/quadrotor_body.stl", "build_body"),
])
def test_committed_meshes_match_their_generators(script, stl, builder):
    root = models.MODELS_DIR
    built = getattr(load_script(root / script), builder)()
    stored = trimesh.load(root / stl)
    assert stored.volume == pytest.approx(built.volume, rel=1e-5)
    np.testing.assert_allclose(stored.bounds, built.bounds, atol=1e-5)


def test_usv_xml_carries_the_derived_numbers():
    derive = load_script(models.MODELS_DIR / "usv" / "derive.py").derive()
    nums = models.numerics(models.load_model("usv"))
    for key in ("X_udot", "Y_vdot", "Z_wdot", "K_pdot", "M_qdot", "N_rdot", "X_u", "Y_v", "Z_w",
                "K_p", "M_q", "N_r", "N_r|r|", "Y_v|v|"):
        assert nums[key][0] == pytest.approx(derive[key], rel=1e-5), key
    for prop in ("prop_left", "prop_right"):
        assert nums[f"{prop}.diameter"][0] == pytest.approx(derive["prop.diameter"], rel=1e-5)
    np.testing.assert_allclose(nums["wind_areas"][:2], [derive["wind.frontal_area"],
                                                        derive["wind.lateral_area"]], rtol=1e-5)
    root = models.load_model("usv")
    inertial = models.root_body(root).inertial
    np.testing.assert_allclose(inertial.diaginertia, [derive["Ixx"], derive["Iyy"], derive["Izz"]],
                               rtol=1e-5)
    assert inertial.pos[2] == pytest.approx(derive["com_z"], abs=1e-5)
    assert inertial.pos[0] == pytest.approx(derive["LCF"], abs=1e-5)


def test_cybership2_xml_carries_the_derived_numbers():
    derive = load_script(models.MODELS_DIR / "cybership2" / "derive.py")
    D = derive.derive()
    nums = models.numerics(models.load_model("cybership2"))
    for key in list(derive.CS2) + ["Z_wdot", "K_pdot", "M_qdot", "Z_w", "K_p", "M_q", "wet_volume",
                                   "damping_depth"]:
        assert nums[key][0] == pytest.approx(D[key], rel=1e-5), key
    for name in ("prop_port", "prop_stbd"):
        assert nums[f"{name}.kT_pos"][0] == pytest.approx(D["main.kT_pos"], rel=1e-5)
        assert nums[f"{name}.kT_neg"][0] == pytest.approx(D["main.kT_neg"], rel=1e-5)
    for name in ("bow_thruster", "stern_thruster"):
        assert nums[f"{name}.kT_pos"][0] == pytest.approx(D["tunnel.kT"], rel=1e-5)
    inertial = models.root_body(models.load_model("cybership2")).inertial
    np.testing.assert_allclose(inertial.diaginertia, [D["Ixx"], D["Iyy"], D["Izz"]], rtol=1e-5)
    np.testing.assert_allclose(inertial.pos, [D["com_x"], 0.0, D["com_z"]], atol=1e-6)
    assert inertial.mass == pytest.approx(D["mass"])


def test_remus_hull_is_prestero_size_with_its_cb_at_the_origin():
    # Prestero Table 2.1: L = 1.3327 m, d = 0.191 m; displaced volume 3.15e-2 m^3 (App. A)
    mesh = trimesh.load(models.MODELS_DIR / "remus100" / "assets" / "remus100_hull.stl")
    ext = mesh.extents
    assert ext[0] == pytest.approx(1.3327, abs=1e-3)
    assert ext[1] == pytest.approx(0.191, rel=0.01)
    assert mesh.volume == pytest.approx(3.15e-2, rel=0.03)
    np.testing.assert_allclose(mesh.center_mass, 0, atol=1e-6)


@pytest.mark.smoke
def test_a_model_folder_outside_the_repo_is_found_and_simulates(tmp_path, monkeypatch):
    # a variant of the USV in its own folder, found through SWARM_SIM_MODELS
    import shutil

    src = models.MODELS_DIR / "usv"
    dst = tmp_path / "heavy_usv"
    shutil.copytree(src / "assets", dst / "assets")
    xml = (src / "usv.xml").read_text().replace('model="usv"', 'model="heavy_usv"')
    xml = xml.replace('mass="50"', 'mass="60"')
    (dst / "heavy_usv.xml").write_text(xml)
    (dst / "scene.xml").write_text((src / "scene.xml").read_text().replace("usv.xml", "heavy_usv.xml"))
    (dst / "README.md").write_text("heavy variant: source usv, units SI, sign conventions as usv\n")
    monkeypatch.setenv("SWARM_SIM_MODELS", str(tmp_path))
    assert "heavy_usv" in models.available_models()
    world = World([VehicleSpec("h", "heavy_usv", pos=(0, 0, None))])
    # 10 kg more than the 50 kg design sinks the wall-sided hull by 10 / (rho A_wp)
    assert world.state("h").position[2] == pytest.approx(-10.0 / (1025.0 * 0.868), abs=2e-4)
