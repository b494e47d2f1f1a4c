"""Generate the quadrotor's central body mesh (a rounded hull) as quadrotor_body.stl.

Run: python models/quadrotor/assets/make_body.py
"""

from pathlib import Path

import numpy as np
import trimesh


def build_body() -> trimesh.Trimesh:
    """An ellipsoidal shell 0.20 x 0.12 x 0.06 m, the Iris's central hull envelope (visual only)."""
    body = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    body.apply_scale([0.10, 0.06, 0.03])
    body.apply_translation([0.0, 0.0, 0.01])
    return body


if __name__ == "__main__":
    mesh = build_body()
    out = Path(__file__).with_name("quadrotor_body.stl")
    mesh.export(out)
    print(f"{out.name}: {len(mesh.faces)} faces, extents {np.round(mesh.extents, 3)}")
