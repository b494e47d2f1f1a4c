"""Generate the CyberShip II-class hull mesh (a wall-sided monohull) as cybership2_hull.stl.

CyberShip II is a 1:70 model of a supply ship: L = 1.255 m, B = 0.29 m (Skjetne, Smogeli and
Fossen 2004). Its hull lines are not published, so this hull is OWN: a waterplane outline (a
transom stern, a parallel middle body and a parabolic bow) extruded vertically, so its
hydrostatics have closed forms to test against. It is placed so that its centre of flotation
(= centre of buoyancy, wall-sided) lies at CyberShip II's x_g = 0.046 m: at the design mass the
hull floats level.

Body frame FLU, origin on the centreline at the design waterline (the keel is at
z = -design_draft()). Run: python models/cybership2/assets/make_hull.py
"""

from pathlib import Path

import numpy as np
import trimesh
from shapely.geometry import Polygon

LENGTH = 1.255  # m, overall
BEAM = 0.29  # m
BOW_LENGTH = 0.40  # m, the parabolic bow
TRANSOM = 0.24  # m, width of the transom stern
STERN_LENGTH = 0.15  # m, over which the beam narrows to the transom
HEIGHT = 0.25  # m, keel to deck
LCF = 0.046  # m: the centre of flotation sits at CyberShip II's x_g (floats level)
DESIGN_MASS = 23.8  # kg, CyberShip II
DESIGN_DENSITY = 1025.0  # kg/m^3
_N_BOW = 24  # points along each side of the bow


def _outline_from_stern(x_stern: float) -> Polygon:
    """The waterplane outline with the transom at x_stern (m)."""
    xb = x_stern + LENGTH - BOW_LENGTH  # start of the bow
    xm = x_stern + STERN_LENGTH  # end of the stern taper
    s = np.linspace(0.0, 1.0, _N_BOW)
    bow_x = xb + BOW_LENGTH * s
    bow_y = 0.5 * BEAM * (1.0 - s**2)  # parabolic waterline: zero width at the stem
    starboard = [(x_stern, -TRANSOM / 2), (xm, -BEAM / 2)] + [(x, -y) for x, y in zip(bow_x, bow_y)]
    port = [(x, y) for x, y in zip(bow_x[::-1][1:], bow_y[::-1][1:])] + [(xm, BEAM / 2),
                                                                         (x_stern, TRANSOM / 2)]
    return Polygon(starboard + port)


def waterplane_outline() -> Polygon:
    """The outline (m) placed so its centroid is at x = LCF."""
    raw = _outline_from_stern(-LENGTH / 2)
    return _outline_from_stern(-LENGTH / 2 + LCF - raw.centroid.x)


def waterplane_area() -> float:
    """m^2"""
    return waterplane_outline().area


def design_draft() -> float:
    """Draft (m) at which the wall-sided hull displaces DESIGN_MASS."""
    return DESIGN_MASS / (DESIGN_DENSITY * waterplane_area())


def build_hull() -> trimesh.Trimesh:
    mesh = trimesh.creation.extrude_polygon(waterplane_outline(), HEIGHT)
    mesh.apply_translation([0.0, 0.0, -design_draft()])
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    return mesh


if __name__ == "__main__":
    hull = build_hull()
    out = Path(__file__).with_name("cybership2_hull.stl")
    hull.export(out)
    o = waterplane_outline()
    print(f"{out.name}: {len(hull.faces)} faces, volume {hull.volume:.5f} m^3, waterplane "
          f"{o.area:.4f} m^2 (centroid x {o.centroid.x:.4f} m), design draft {design_draft():.5f} m, "
          f"x from {o.bounds[0]:.4f} to {o.bounds[2]:.4f} m")
