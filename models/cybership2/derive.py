"""Derive the CyberShip II-class vessel's parameters from the published 3-DOF model and the hull.

Surge, sway and yaw are CyberShip II's (Skjetne, Smogeli and Fossen 2004: mass, inertia, x_g,
added mass and the damping polynomial). Heave, roll and pitch are not published; they come from
the hull mesh (buoyancy, metacentric heights) and the ratios Fossen uses for the Otter
(PythonVehicleSimulator ``otter.py``): Z_wdot = -m, K_pdot = -0.2 I_xx, M_qdot = -0.8 I_yy,
relative damping 0.3 in heave, 0.2 in roll, 0.4 in pitch. Thrusters are OWN estimates (README).

``derive()`` gives every number cybership2.xml carries (a test checks they agree);
``instance_overrides(...)`` the per-instance overrides of a vessel with other mass, inertia,
x_g and coefficients (seed 001's Table 1). Run: python models/cybership2/derive.py
"""

import importlib.util
from pathlib import Path

import numpy as np


def _load_hull():
    """assets/make_hull.py under its own module name (the USV's generator has the same file name)."""
    path = Path(__file__).parent / "assets" / "make_hull.py"
    spec = importlib.util.spec_from_file_location("cybership2_make_hull", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


hull = _load_hull()

G = 9.81
RHO = hull.DESIGN_DENSITY
M = hull.DESIGN_MASS  # kg
I_Z = 1.76  # kg m^2 about the origin (CyberShip II)
X_G = 0.046  # m (CyberShip II)
KG = 0.07  # m, CG above the keel: OWN (batteries and ballast low in the hull)
R44 = 0.4 * hull.BEAM  # m, roll radius of gyration (Otter ratio)

# CyberShip II damping and added mass in surge, sway and yaw (Skjetne et al. 2004), FRD names of
# this project's coefficient model ('Y_r|r|' is the paper's Y_|r|r, the coefficient of r|r|)
CS2 = {
    "X_udot": -2.0, "Y_vdot": -10.0, "Y_rdot": 0.0, "N_vdot": 0.0, "N_rdot": -1.0,
    "X_u": -0.72253, "X_u|u|": -1.32742, "X_uuu": -5.86643,
    "Y_v": -0.88965, "Y_v|v|": -36.47287, "Y_|r|v": -0.805, "Y_r": -7.250, "Y_|v|r": -0.845,
    "Y_r|r|": -3.450,
    "N_v": 0.03130, "N_v|v|": 3.95645, "N_|r|v": 0.130, "N_r": -1.900, "N_|v|r": 0.080,
    "N_r|r|": -0.750,
}

# thrusters (OWN, README): T = kT n|n| (N, rad/s), speed limit N_MAX rad/s (2000 rpm)
N_MAX = 209.44
MAIN_THRUST, MAIN_REVERSE = 1.5, 0.9  # N per main propeller at N_MAX, ahead / astern
TUNNEL_THRUST = 0.5  # N per tunnel thruster at N_MAX, either way


def _outline_moments():
    """Waterplane area (m^2), centroid x (m), I_T about the centreline and I_L about the centre
    of flotation (m^4), from the outline polygon (Green's theorem)."""
    outline = hull.waterplane_outline()
    xs = np.asarray(outline.exterior.coords)
    x, y = xs[:-1, 0], xs[:-1, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    I_T = abs(np.sum((y**2 + y * y1 + y1**2) * cross) / 12)
    I_xx_origin = abs(np.sum((x**2 + x * x1 + x1**2) * cross) / 12)
    A, xc = outline.area, outline.centroid.x
    return A, xc, I_T, I_xx_origin - A * xc**2


def hydrostatics(mass: float, kg: float = KG) -> dict:
    """Draft (m), metacentric heights (m) and restoring stiffnesses of the wall-sided hull at
    this mass, upright and level (KB = T/2, BM = I / V)."""
    A, xc, I_T, I_L = _outline_moments()
    V = mass / RHO
    T = V / A
    return {"draft": T, "volume": V, "KB": T / 2, "BM_T": I_T / V, "BM_L": I_L / V,
            "GM_T": T / 2 + I_T / V - kg, "GM_L": T / 2 + I_L / V - kg,
            "G33": RHO * G * A, "G44": RHO * G * V * (T / 2 + I_T / V - kg),
            "G55": RHO * G * V * (T / 2 + I_L / V - kg)}


def rigid_body(mass: float, I_z: float, x_g: float) -> dict:
    """Principal moments about the CG (kg m^2): I_zz = I_z - m x_g^2 (I_z is about the origin,
    as in the 3-DOF model), I_yy = I_zz, I_xx = m R44^2."""
    izz = I_z - mass * x_g**2
    return {"Ixx": mass * R44**2, "Iyy": izz, "Izz": izz}


def derive() -> dict[str, float]:
    A, xc, I_T, I_L = _outline_moments()
    hs = hydrostatics(M)
    rb = rigid_body(M, I_Z, X_G)
    Zwd, Kpd, Mqd = -M, -0.2 * rb["Ixx"], -0.8 * rb["Iyy"]
    M33, M44, M55 = M - Zwd, rb["Ixx"] - Kpd, rb["Iyy"] - Mqd
    w3, w4, w5 = (np.sqrt(hs["G33"] / M33), np.sqrt(hs["G44"] / M44), np.sqrt(hs["G55"] / M55))
    out = {"waterplane_area": A, "LCF": xc, "I_T": I_T, "I_L": I_L, **hs, "KG": KG,
           "mass": M, "com_x": X_G, "com_z": KG - hs["draft"], **rb,
           **CS2, "damping_depth": hs["draft"] / 2, "Z_wdot": Zwd, "K_pdot": Kpd, "M_qdot": Mqd,
           "Z_w": -2 * 0.3 * w3 * M33, "K_p": -2 * 0.2 * w4 * M44, "M_q": -2 * 0.4 * w5 * M55,
           "main.kT_pos": MAIN_THRUST / N_MAX**2, "main.kT_neg": MAIN_REVERSE / N_MAX**2,
           "tunnel.kT": TUNNEL_THRUST / N_MAX**2,
           # full hydrodynamics while half the design displacement is wet (fading to zero as
           # the hull leaves the water), as for the USV
           "wet_volume": 0.5 * hs["volume"]}
    return out


def instance_overrides(mass: float, I_z: float, x_g: float, **coefficients) -> dict:
    """Overrides of one instance: mass, CG (x_g; the CG height KG kept) and principal inertias
    about the CG from the 3-DOF model's I_z about the origin, plus any named coefficients."""
    rb = rigid_body(mass, I_z, x_g)
    T = hull.design_draft()
    return {"mass": mass, "com": [x_g, 0.0, KG - T], "inertia": [rb["Ixx"], rb["Iyy"], rb["Izz"]],
            **coefficients}


if __name__ == "__main__":
    for k, v in derive().items():
        print(f"{k:28s} {v: .6g}")
