"""Derive the USV's parameters from Fossen's Otter formulas (Fossen PVS `otter.py`,
docs/references.md) and the hull mesh.

Prints every number that usv.xml carries, so the README's derivation can be re-run and a test
can check that the XML still matches it. Run: python models/usv/derive.py
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent / "assets"))
import make_hull as hull  # noqa: E402

G = 9.81
RHO = hull.DESIGN_DENSITY
M = hull.DESIGN_MASS  # kg (seed 000's 50 kg vessel)
BEAM = 2 * (hull.PONTOON_Y + hull.PONTOON_BEAM / 2)  # overall beam (m)
KG = 0.20  # CG height above the keel (m), OWN choice (batteries and electronics low in the hulls)
K_POS = 0.01108  # Otter forward thrust coefficient, N/(rad/s)^2
KT0 = 0.4566  # Wageningen B3-0.718 K_T at J = 0 (Fossen's remus100.py)
DECK = (0.60, 1.10, 0.051)  # deck box above the hulls: width, length, height (m), usv.xml
MAST = (0.04, 0.255)  # mast above the deck: diameter, height (m)


def derive() -> dict[str, float]:
    T0 = hull.design_draft()
    outline = hull.pontoon_outline()
    A1 = outline.area
    Awp = 2 * A1
    V = M / RHO
    # waterplane second moments of both pontoons (m^4): about the centreline (roll) and about
    # the centre of flotation (pitch)
    xs = np.asarray(outline.exterior.coords)
    x, y = xs[:-1, 0], xs[:-1, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    Iyy_own = np.sum((y**2 + y * y1 + y1**2) * cross) / 12  # int y^2 dA of one outline
    Ixx_own = np.sum((x**2 + x * x1 + x1**2) * cross) / 12  # int x^2 dA
    LCF = outline.centroid.x
    I_T = 2 * (Iyy_own + A1 * hull.PONTOON_Y**2)
    I_L = 2 * (Ixx_own - A1 * LCF**2)
    KB = T0 / 2
    GM_T = KB + I_T / V - KG
    GM_L = KB + I_L / V - KG
    G33 = RHO * G * Awp
    G44 = RHO * G * V * GM_T
    G55 = RHO * G * V * GM_L
    # rigid body: radii of gyration of the Otter, R44 = 0.4 B, R55 = R66 = 0.25 L
    Ixx = M * (0.4 * BEAM) ** 2
    Iyy = Izz = M * (0.25 * hull.LENGTH) ** 2
    # added mass, Otter formulas
    Xud, Yvd, Zwd = -0.1 * M, -1.5 * M, -1.0 * M
    Kpd, Mqd, Nrd = -0.2 * Ixx, -0.8 * Iyy, -1.7 * Izz
    M33, M44, M55, M66 = M - Zwd, Ixx - Kpd, Iyy - Mqd, Izz - Nrd
    w3, w4, w5 = np.sqrt(G33 / M33), np.sqrt(G44 / M44), np.sqrt(G55 / M55)
    return {
        "design_draft": T0, "waterplane_area": Awp, "displaced_volume_at_design": V,
        "LCF": LCF, "I_T": I_T, "I_L": I_L, "KB": KB, "KG": KG, "GM_T": GM_T, "GM_L": GM_L,
        "G33": G33, "G44": G44, "G55": G55,
        "mass": M, "com_z": KG - T0, "Ixx": Ixx, "Iyy": Iyy, "Izz": Izz,
        "X_udot": Xud, "Y_vdot": Yvd, "Z_wdot": Zwd, "K_pdot": Kpd, "M_qdot": Mqd, "N_rdot": Nrd,
        # linear damping, Otter: X_u from bollard thrust / max speed, T_sway = T_yaw = 1 s,
        # relative damping zeta = 0.3 heave, 0.2 roll, 0.4 pitch
        "X_u": -24.4 * G / (6 * 0.5144),
        "Y_v": -(M - Yvd) / 1.0,
        "Z_w": -2 * 0.3 * w3 * M33,
        "K_p": -2 * 0.2 * w4 * M44,
        "M_q": -2 * 0.4 * w5 * M55,
        "N_r": -M66 / 1.0,
        # nonlinear yaw damping, Otter: -10 |N_r| |r| r
        "N_r|r|": -10 * M66,
        # sway crossflow drag: 1/2 rho Cd (2 L T0), Cd = 1.0 (OWN, Hoerner's 2-D value for a
        # blunt section)
        "Y_v|v|": -0.5 * RHO * 1.0 * 2 * hull.LENGTH * T0,
        # propeller inflow: the diameter at which the Wageningen B3-0.718 bollard coefficient
        # K_T0 = 0.4566 (Fossen's remus100.py) gives the Otter's k_pos: k = rho D^4 K_T0 / (2 pi)^2
        "prop.diameter": (K_POS * (2 * np.pi) ** 2 / (RHO * KT0)) ** 0.25,
        # windage above the design waterline: both pontoons' fronts, the deck box and the mast
        # (frontal); one pontoon's side, the deck box and the mast (lateral)
        "wind.frontal_area": (2 * hull.PONTOON_BEAM * (hull.HEIGHT - T0) + DECK[0] * DECK[2]
                              + MAST[0] * MAST[1]),
        "wind.lateral_area": hull.LENGTH * (hull.HEIGHT - T0) + DECK[1] * DECK[2] + MAST[0] * MAST[1],
    }


if __name__ == "__main__":
    for k, v in derive().items():
        print(f"{k:28s} {v: .6g}")
