"""Generate the REMUS 100 hull mesh (Myring profile, Prestero 2001 Table 2.1) as remus100_hull.stl.

Body frame FLU, origin at the centre of buoyancy (= the mesh centroid, as Prestero puts his
origin at the CB), x forward. Run: python models/remus100/assets/make_hull.py
"""

from pathlib import Path

import numpy as np
import trimesh

# Myring profile parameters, Prestero (2001) Table 2.1 (m, rad)
A, A_OFF = 0.191, 0.0165  # nose length, nose offset
B = 0.654  # mid-body length
C, C_OFF = 0.541, 0.0368  # tail length, tail offset
N_EXP = 2.0  # nose exponent
THETA = 0.436  # tail half-angle (rad)
D = 0.191  # max diameter
L_F = A + B - A_OFF  # start of the tail section from the nose, 0.8285 m
LENGTH = L_F + C - C_OFF  # 1.3327 m
SECTIONS = 20  # facets around the axis
NOSE_POINTS, TAIL_POINTS = 10, 12


def myring_radius(x):
    """Hull radius (m) at distance x (m) aft of the nose tip (Prestero 2001, eqs. 2.1-2.2)."""
    x = np.asarray(x, float)
    nose = 0.5 * D * np.clip(1 - ((x + A_OFF - A) / A) ** 2, 0, 1) ** (1 / N_EXP)
    xt = x - L_F
    tail = (0.5 * D - (3 * D / (2 * C**2) - np.tan(THETA) / C) * xt**2
            + (D / C**3 - np.tan(THETA) / C**2) * xt**3)
    return np.where(x < A - A_OFF, nose, np.where(x <= L_F, 0.5 * D, tail))


def build_hull() -> trimesh.Trimesh:
    x_nose = (A - A_OFF) * (1 - np.cos(np.linspace(0, np.pi / 2, NOSE_POINTS)))
    x_tail = L_F + (LENGTH - L_F) * np.linspace(0, 1, TAIL_POINTS)[1:]
    x = np.concatenate([x_nose, x_tail])
    r = myring_radius(x)
    # (radius, axial) line from axis to axis; revolve about the axial coordinate
    line = np.column_stack([np.concatenate([[0.0], r, [0.0]]),
                            np.concatenate([[x[0]], x, [x[-1]]])])
    mesh = trimesh.creation.revolve(line[::-1], sections=SECTIONS)
    # revolve() spins about +z: map z (aft distance from the nose) onto body -x
    mesh.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [0, 1, 0]))
    mesh.apply_translation(-mesh.center_mass)  # origin at the centre of buoyancy
    if mesh.volume < 0:
        mesh.invert()
    assert mesh.is_watertight and mesh.is_winding_consistent
    return mesh


if __name__ == "__main__":
    hull = build_hull()
    out = Path(__file__).with_name("remus100_hull.stl")
    hull.export(out)
    nose_x = hull.vertices[:, 0].max()
    print(f"{out.name}: {len(hull.faces)} faces, volume {hull.volume:.5f} m^3, "
          f"length {np.ptp(hull.vertices[:, 0]):.4f} m, nose at x = {nose_x:+.4f} m")
