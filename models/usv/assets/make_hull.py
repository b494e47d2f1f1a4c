"""Generate the catamaran USV hull mesh (two wall-sided pontoons) as usv_hull.stl.

Otter-like (Fossen's Otter: L = 2.0 m, B = 1.08 m, pontoon beam 0.25 m at y = +-0.395 m),
scaled to a 50 kg vessel (Fossen PVS `otter.py`; docs/references.md). Each pontoon is its
waterplane outline (square transom, parallel middle body, a bow taper) extruded vertically, so
the hull is wall-sided and its hydrostatics have closed forms to test against.

Body frame FLU, origin amidships on the centreline at the design waterline (the keel sits at
z = -DESIGN_DRAFT, the draft of DESIGN_MASS in water of DESIGN_DENSITY).
Run: python models/usv/assets/make_hull.py
"""

from pathlib import Path

import trimesh
from shapely.geometry import Polygon

LENGTH = 2.0  # pontoon length (m)
PONTOON_BEAM = 0.25  # m
PONTOON_Y = 0.395  # centreline offset of each pontoon (m)
BOW_TAPER = 0.6  # length of the bow taper (m)
BOW_TIP = 0.03  # width at the stem (m)
HEIGHT = 0.30  # keel to pontoon top (m)
DESIGN_MASS = 50.0  # kg
DESIGN_DENSITY = 1025.0  # kg/m^3


def pontoon_outline() -> Polygon:
    """Waterplane outline of one pontoon centred on y = 0 (m)."""
    xs, xb, xe = -LENGTH / 2, LENGTH / 2 - BOW_TAPER, LENGTH / 2
    hb, ht = PONTOON_BEAM / 2, BOW_TIP / 2
    return Polygon([(xs, -hb), (xb, -hb), (xe, -ht), (xe, ht), (xb, hb), (xs, hb)])


def waterplane_area() -> float:
    """Total waterplane area of both pontoons (m^2)."""
    return 2 * pontoon_outline().area


def design_draft() -> float:
    """Draft (m) at which the wall-sided hull displaces DESIGN_MASS."""
    return DESIGN_MASS / (DESIGN_DENSITY * waterplane_area())


def build_hull() -> trimesh.Trimesh:
    outline = pontoon_outline()
    parts = []
    for side in (+1, -1):
        p = trimesh.creation.extrude_polygon(outline, HEIGHT)
        p.apply_translation([0.0, side * PONTOON_Y, -design_draft()])
        parts.append(p)
    mesh = trimesh.util.concatenate(parts)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    return mesh


if __name__ == "__main__":
    hull = build_hull()
    out = Path(__file__).with_name("usv_hull.stl")
    hull.export(out)
    print(f"{out.name}: {len(hull.faces)} faces, volume {hull.volume:.5f} m^3, "
          f"waterplane {waterplane_area():.4f} m^2, design draft {design_draft():.5f} m")
