"""Submerged volume and centre of buoyancy from hull meshes, against closed forms and trimesh."""

import numpy as np
import pytest
import trimesh

from swarm_sim.physics.hydrostatics import (
    HydrostaticTable,
    StackedTables,
    submerged_moments,
    up_axis_in_body,
)


@pytest.fixture(scope="module")
def box():
    return trimesh.creation.box(extents=[2.0, 0.5, 0.4])


def test_box_upright_matches_rectangle_formulas(box):
    # origin 0.1 m above the water: a 2 x 0.5 x 0.1 m slab is wet, centroid 0.15 m below origin
    V, S = submerged_moments(box.triangles, [[0, 0, 1]], [0.1])
    assert V[0] == pytest.approx(0.1, rel=1e-12)
    np.testing.assert_allclose(S[0] / V[0], [0, 0, -0.15], atol=1e-12)


def test_fully_dry_and_fully_wet(box):
    V, S = submerged_moments(box.triangles, [[0, 0, 1]] * 2, [1.0, -1.0])
    assert V[0] == pytest.approx(0.0, abs=1e-15)
    assert V[1] == pytest.approx(0.4, rel=1e-12)
    np.testing.assert_allclose(S[1], 0, atol=1e-12)


@pytest.mark.parametrize("roll,pitch,h", [(0.3, 0.2, 0.05), (-1.2, 0.4, -0.1), (2.5, -0.7, 0.12)])
def test_tilted_box_matches_trimesh_capped_slice(box, roll, pitch, h):
    # independent reference: trimesh cuts the rotated mesh at z = 0 and caps it
    pytest.importorskip("shapely")
    V, S = submerged_moments(box.triangles, up_axis_in_body(roll, pitch)[None], [h])
    R = trimesh.transformations.euler_matrix(roll, pitch, 0.0, "sxyz")
    m = box.copy()
    m.apply_transform(R)
    m.apply_translation([0, 0, h])
    wet = m.slice_plane([0, 0, 0], [0, 0, -1], cap=True)
    centroid_body = R[:3, :3].T @ (wet.center_mass - [0, 0, h])
    assert V[0] == pytest.approx(wet.volume, rel=1e-10)
    np.testing.assert_allclose(S[0] / V[0], centroid_body, atol=1e-10)


def test_sphere_cap_volume():
    # spherical cap of height a: V = pi a^2 (3 r - a) / 3; the icosphere is a polyhedron whose
    # volume is 0.3 % below the sphere's, so the cap is compared within 0.5 %
    sphere = trimesh.creation.icosphere(4, radius=0.5)
    V, _ = submerged_moments(sphere.triangles, [[0, 0, 1]] * 2, [0.0, 0.2])
    assert V[0] == pytest.approx(sphere.volume / 2, rel=1e-9)
    assert V[1] == pytest.approx(np.pi * 0.3**2 * (1.5 - 0.3) / 3, rel=5e-3)


def test_table_interpolates_the_exact_integrator(box):
    table = HydrostaticTable.from_triangles(box.triangles)
    stacked = StackedTables([table])
    rng = np.random.default_rng(1)
    h = rng.uniform(-0.15, 0.15, 20)
    roll = rng.uniform(-0.15, 0.15, 20)
    pitch = rng.uniform(-0.1, 0.1, 20)
    V, S = stacked.lookup(np.zeros(20, int), h, roll, pitch)
    Ve, Se = submerged_moments(box.triangles, up_axis_in_body(roll, pitch), h)
    # trilinear interpolation of piecewise-polynomial functions: errors of the order of the
    # squared grid spacing (2.6 cm in heave, 1-5 deg in angle here), largest where a deck edge
    # dips under (a kink): 0.3 % of the full volume, 1.5 % of the largest first moment
    np.testing.assert_allclose(V, Ve, atol=3e-3 * table.volume)
    np.testing.assert_allclose(S, Se, atol=1.5e-2 * np.abs(Se).max())
    assert table.volume == pytest.approx(0.4, rel=1e-12)


def test_table_clamps_heave_exactly(box):
    table = HydrostaticTable.from_triangles(box.triangles, heave_samples=21)
    V, S = StackedTables([table]).lookup(np.zeros(2, int), np.array([-50.0, 50.0]),
                                         np.zeros(2), np.zeros(2))
    assert V[0] == pytest.approx(0.4, rel=1e-12) and V[1] == 0.0


def test_a_hull_table_cached_by_its_mesh_file_is_found_without_loading_the_mesh(tmp_path, monkeypatch):
    # reference: the table built from the mesh itself (HydrostaticTable.for_mesh); the second
    # look-up, in a fresh memo, must come from the disk cache without calling load_mesh
    import io

    from swarm_sim.physics import hydrostatics as hs

    monkeypatch.setenv("SWARM_SIM_CACHE", str(tmp_path))
    monkeypatch.setattr(hs, "_MEMO", {})
    box = trimesh.creation.box(extents=(2.0, 1.0, 0.5))
    contents = box.export(file_type="stl")
    loads = []

    def load_mesh():
        loads.append(1)
        return trimesh.load(io.BytesIO(contents), file_type="stl", process=True)

    first = hs.HydrostaticTable.for_mesh_file(contents, ".stl", load_mesh)
    assert loads == [1] and first.volume == pytest.approx(1.0, rel=1e-9)  # 2 x 1 x 0.5 m
    monkeypatch.setattr(hs, "_MEMO", {})

    def must_not_load():
        raise AssertionError("the cached table was not found by the file's hash")

    again = hs.HydrostaticTable.for_mesh_file(contents, ".stl", must_not_load)
    np.testing.assert_array_equal(again.values, first.values)
    np.testing.assert_array_equal(again.heave, first.heave)
