"""Marine hydrodynamics in body frame, vectorised over all vehicles: pure numpy, no MuJoCo.

Fossen's model (Fossen 2021, eq. 6.1 with the relative velocity of Sec. 10.3):

    M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r = tau_hydro,       nu_r = nu - nu_current.

How the pieces enter the MuJoCo step (docs/physics-in-mujoco.md):

* ``M_A nu_r_dot`` is implicit: M_A goes into the free joint's block of the mass matrix
  (:func:`added_mass_generalized`). The free joint's linear velocity is in world coordinates,
  so the body-frame derivative leaves the *frame term* ``M_A [omega x v_r; 0]``
  (:func:`frame_term`); with a uniform current it is the relative velocity that appears.
* ``C_A(nu_r) nu_r`` is the Kirchhoff/Munk term computed from the full 6x6 M_A
  (:func:`kirchhoff_wrench`, Fossen 2021 eq. 6.43); it is skew-symmetric, so it does no work.
* Viscous and lift terms are a polynomial in nu_r and the fin angles with named coefficients
  (Prestero 2001 notation: ``Y_v|v|`` multiplies v|v| in the sway force), published in
  SNAME/FRD axes.

Per step all of these are one polynomial: at build time the named FRD coefficients are turned
into FLU ones (:func:`frd_to_flu_coefficients`) and the Kirchhoff and frame terms, both bilinear
in nu_r, are compiled into coefficients of the same monomials (:func:`kirchhoff_coefficients`,
:func:`frame_coefficients`), so
the step evaluates ``C phi(nu_r, fins)`` for all vehicles with one gather and one einsum.

Added-mass names follow the literature's signs: ``Y_vdot = -35.5`` kg means M_A[1, 1] = +35.5.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.frames import FLU_TO_FRD_6, matrix_frd_to_flu

DOFS = "XYZKMN"  # force/moment components, SNAME names
VELOCITIES = "uvwpqr"
FIN_NAMES = ("dr", "ds")  # rudder (Prestero: +dr trailing edge to port), stern planes (+ds down)

# The monomials of the coefficient model. Each is a product of three entries of
# z = [1, u, v, w, p, q, r, |u|, |v|, |w|, |p|, |q|, |r|, dr, ds] (relative velocity, fin angles).
_Z_NAMES = ["1"] + list(VELOCITIES) + [f"|{c}|" for c in VELOCITIES] + list(FIN_NAMES)
_Z = {n: i for i, n in enumerate(_Z_NAMES)}


def _monomials():
    out = {}
    for c in VELOCITIES:  # linear: u ... r
        out[c] = (_Z[c], 0, 0)
    for i, a in enumerate(VELOCITIES):  # bilinear: uu, uv, ..., rr (Kirchhoff, lift)
        for b in VELOCITIES[i:]:
            out[a + b] = (_Z[a], _Z[b], 0)
    for c in VELOCITIES:  # quadratic drag: u|u| ... r|r|
        out[f"{c}|{c}|"] = (_Z[c], _Z[f"|{c}|"], 0)
    out["|v|r"] = (_Z["|v|"], _Z["r"], 0)  # CyberShip II cross terms
    out["|r|v"] = (_Z["|r|"], _Z["v"], 0)
    out["uuu"] = (_Z["u"], _Z["u"], _Z["u"])
    out["u|u|dr"] = (_Z["u"], _Z["|u|"], _Z["dr"])  # fin lift
    out["u|u|ds"] = (_Z["u"], _Z["|u|"], _Z["ds"])
    return out


MONOMIALS = _monomials()
BASIS = tuple(MONOMIALS)
BASIS_INDEX = {b: i for i, b in enumerate(BASIS)}
_TRIPLES = np.array(list(MONOMIALS.values())).T  # (3, K) indices into z
# sign of each monomial under FLU <-> FRD (velocity factors flip with T, |.| and fins do not)
_Z_SIGN = np.ones(len(_Z_NAMES))
_Z_SIGN[1:7] = np.diag(FLU_TO_FRD_6)
MONOMIAL_SIGN = _Z_SIGN[_TRIPLES].prod(0)


def canonical_term(term: str) -> str:
    """Normalise a bilinear term's letter order ('rp' -> 'pr'); other terms unchanged."""
    if len(term) == 2 and all(c in VELOCITIES for c in term):
        return "".join(sorted(term, key=VELOCITIES.index))
    return term


def coefficient_name_to_index(name: str) -> tuple[int, int] | None:
    """``'Y_v|v|'`` -> (1, index of 'v|v|'); None if the name is not a polynomial coefficient."""
    if len(name) < 3 or name[0] not in DOFS or name[1] != "_":
        return None
    term = canonical_term(name[2:])
    if term not in BASIS_INDEX:
        return None
    return DOFS.index(name[0]), BASIS_INDEX[term]


def added_mass_name_to_index(name: str) -> tuple[int, int] | None:
    """``'Y_rdot'`` -> (1, 5); None if the name is not an added-mass derivative."""
    if len(name) == 6 and name[0] in DOFS and name[1] == "_" and name[2] in VELOCITIES \
            and name[3:] == "dot":
        return DOFS.index(name[0]), VELOCITIES.index(name[2])
    return None


def added_mass_matrix(derivatives: dict[str, float]) -> np.ndarray:
    """M_A (6x6, FRD, kg and kg m^2) from derivatives such as ``{'Y_vdot': -35.5, 'Y_rdot': 1.93}``.

    M_A = -[X_udot ...]. A cross term given once is mirrored (M_A is symmetric for an ideal
    fluid); given twice it must agree.
    """
    MA = np.zeros((6, 6))
    given = np.zeros((6, 6), bool)
    for name, value in derivatives.items():
        ij = added_mass_name_to_index(name)
        if ij is None:
            raise KeyError(f"{name!r} is not an added-mass derivative such as 'Y_vdot'")
        MA[ij] = -float(value)
        given[ij] = True
    for i in range(6):
        for j in range(i + 1, 6):
            if given[i, j] and given[j, i]:
                if not np.isclose(MA[i, j], MA[j, i]):
                    raise ValueError(f"added mass is not symmetric: {DOFS[i]}_{VELOCITIES[j]}dot "
                                     f"= {-MA[i, j]} but {DOFS[j]}_{VELOCITIES[i]}dot = {-MA[j, i]}")
            elif given[j, i]:
                MA[i, j] = MA[j, i]
            else:
                MA[j, i] = MA[i, j]
    return MA


def coefficient_matrix(coefficients: dict[str, float]) -> np.ndarray:
    """(6, len(BASIS)) matrix of the polynomial model (FRD) from named coefficients."""
    C = np.zeros((6, len(BASIS)))
    for name, value in coefficients.items():
        ij = coefficient_name_to_index(name)
        if ij is None:
            raise KeyError(f"{name!r} is not a hydrodynamic coefficient; expected "
                           f"'<X|Y|Z|K|M|N>_<term>' with term one of {', '.join(BASIS)}")
        C[ij] = float(value)
    return C


def monomials(nu: np.ndarray, fins: np.ndarray) -> np.ndarray:
    """All monomials (N, len(BASIS)) of nu (N, 6) and fins (N, 2), in the frame nu is given in."""
    z = np.empty((nu.shape[0], len(_Z_NAMES)))
    z[:, 0] = 1.0
    z[:, 1:7] = nu
    np.abs(nu, out=z[:, 7:13])
    z[:, 13:15] = fins
    return z[:, _TRIPLES[0]] * z[:, _TRIPLES[1]] * z[:, _TRIPLES[2]]


def frd_to_flu_coefficients(C_frd: np.ndarray) -> np.ndarray:
    """Coefficients (6, K) published in FRD -> the same model in FLU velocities and wrench."""
    return C_frd * np.diag(FLU_TO_FRD_6)[:, None] * MONOMIAL_SIGN[None, :]


def polynomial_wrench(C: np.ndarray, nu: np.ndarray, fins: np.ndarray) -> np.ndarray:
    """Wrench (N, 6) = C phi(nu, fins), C (N, 6, K) in the frame of nu (Prestero 2001, eq. 4.49)."""
    return np.einsum("nik,nk->ni", C, monomials(nu, fins))


_PAIRS = [(i, j) for i in range(6) for j in range(i, 6)]


def _bilinear_coefficients(f) -> np.ndarray:
    """Coefficients (6, K) of a wrench f(nu) homogeneous quadratic in nu, by polarisation:
    f(e_i + e_j) - f(e_i) - f(e_j) for i < j, f(e_i) for i = j (exact). f maps rows of nu
    (n, 6) to rows of wrenches (n, 6); it is called twice, on every basis vector and pair."""
    e = np.eye(6)
    single = f(e)
    pairs = f(np.array([e[i] if i == j else e[i] + e[j] for i, j in _PAIRS]))
    C = np.zeros((6, len(BASIS)))
    for k, (i, j) in enumerate(_PAIRS):
        C[:, BASIS_INDEX[VELOCITIES[i] + VELOCITIES[j]]] = (
            pairs[k] if i == j else pairs[k] - single[i] - single[j])
    return C


def kirchhoff_coefficients(MA: np.ndarray) -> np.ndarray:
    """The Kirchhoff/Munk term -C_A(nu_r) nu_r of one M_A (6x6) as coefficients (6, K)."""
    return _bilinear_coefficients(lambda nu: kirchhoff_wrench(np.broadcast_to(MA, (len(nu), 6, 6)), nu))


def frame_coefficients(MA: np.ndarray) -> np.ndarray:
    """The frame term M_A [omega x v_r; 0] of one M_A as coefficients (6, K). It is kinematics
    (MuJoCo integrates the world-frame linear velocity), not hydrodynamics, so a model that omits
    Kirchhoff terms keeps all of it."""
    return _bilinear_coefficients(
        lambda nu: frame_term(np.broadcast_to(MA, (len(nu), 6, 6)), nu[:, :3], nu[:, 3:]))


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (N, 3) arrays (np.cross costs ~10x more for small N)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def kirchhoff_wrench(MA: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """-C_A(nu) nu for the full added-mass matrix (Fossen 2021, eq. 6.43), any body frame.

    With a = M_A nu split into linear a1 and angular a2 parts:
    force = a1 x omega, moment = a1 x v + a2 x omega (the Munk moment is a1 x v).
    """
    a = np.einsum("nij,nj->ni", MA, nu)
    v, w = nu[:, :3], nu[:, 3:]
    a1, a2 = a[:, :3], a[:, 3:]
    out = np.empty_like(a)
    out[:, :3] = cross(a1, w)
    out[:, 3:] = cross(a1, v) + cross(a2, w)
    return out


def frame_term(MA: np.ndarray, v_r: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """M_A [omega x v_r; 0]: what -M_A nu_r_dot leaves when the joint's q_ddot is world-frame (N, 6)."""
    return np.einsum("nij,nj->ni", MA[:, :, :3], cross(omega, v_r))


def added_mass_generalized(MA: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Added mass in free-joint coordinates: T^T M_A T with T = blockdiag(R^T, I) (N, 6, 6).

    The free joint's velocity is [v_world; omega_body], so the kinetic energy
    1/2 nu^T M_A nu with nu = [R^T v_world; omega] gives [[R A11 R^T, R A12], [A21 R^T, A22]].
    """
    T = np.zeros(MA.shape)
    T[:, :3, :3] = R
    T[:, 3, 3] = T[:, 4, 4] = T[:, 5, 5] = 1.0
    return T @ MA @ np.swapaxes(T, 1, 2)


def added_mass_flu(MA_frd: np.ndarray) -> np.ndarray:
    """M_A in FLU from the published FRD matrix: T M_A T (docs/conventions.md)."""
    return matrix_frd_to_flu(MA_frd)
