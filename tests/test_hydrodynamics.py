"""The marine force model: Kirchhoff terms, coefficient names, frame conversion, dissipation."""

import numpy as np
import pytest

from swarm_sim.physics import hydrodynamics as hd

# Prestero (2001) App. B added mass (Prestero 2001, App. B)
PRESTERO_MA = {"X_udot": -0.93, "Y_vdot": -35.5, "Z_wdot": -35.5, "K_pdot": -0.0704,
               "M_qdot": -4.88, "N_rdot": -4.88, "Y_rdot": 1.93, "N_vdot": 1.93,
               "Z_qdot": -1.93, "M_wdot": -1.93}


def coefficient_of(f, force, a, b):
    """Coefficient of the monomial a*b in component ``force`` of a quadratic wrench f(nu)."""
    i = hd.DOFS.index(force)
    e = np.eye(6)
    ea, eb = e[hd.VELOCITIES.index(a)], e[hd.VELOCITIES.index(b)]
    if a == b:
        return f(ea)[i]
    return f(ea + eb)[i] - f(ea)[i] - f(eb)[i]


@pytest.mark.parametrize("name,value", [
    # Prestero App. B added-mass cross terms (Prestero 2001, App. B); M_rp and N_pq in his table used
    # the Ch. 4 K_pdot = -0.0141 (N_rdot - K_pdot = 4.8659, printed 4.86), so they are checked against that
    ("X_wq", -35.5), ("X_qq", -1.93), ("X_vr", 35.5), ("X_rr", -1.93), ("Y_wp", 35.5),
    ("Y_pq", 1.93), ("Z_vp", -35.5), ("Z_rp", 1.93), ("M_vp", -1.93), ("N_wp", -1.93),
    # added-mass parts of the mixed terms: Y_ura = X_udot, Z_uqa = -X_udot, M_uqa = -Z_qdot,
    # N_ura = Y_rdot, and the Munk moments M_uwa = -(Z_wdot - X_udot), N_uva = -(X_udot - Y_vdot)
    ("Y_ur", -0.93), ("Z_uq", 0.93), ("M_uq", 1.93), ("N_ur", 1.93),
    ("M_uw", 34.57), ("N_uv", -34.57),
])
def test_kirchhoff_reproduces_prestero_cross_terms(name, value):
    MA = hd.added_mass_matrix(PRESTERO_MA)

    def f(nu):
        return hd.kirchhoff_wrench(MA[None], nu[None])[0]

    force, a, b = name[0], name[2], name[3]
    assert coefficient_of(f, force, a, b) == pytest.approx(value, abs=1e-9)


def test_rp_terms_with_chapter4_roll_added_mass():
    MA = hd.added_mass_matrix({**PRESTERO_MA, "K_pdot": -0.0141})

    def f(nu):
        return hd.kirchhoff_wrench(MA[None], nu[None])[0]

    assert coefficient_of(f, "M", "r", "p") == pytest.approx(4.8659, abs=1e-9)  # table: 4.86
    assert coefficient_of(f, "N", "p", "q") == pytest.approx(-4.8659, abs=1e-9)  # table: -4.86


def test_kirchhoff_and_frame_terms_do_no_work():
    # C_A is skew-symmetric (Fossen 2021, eq. 6.43): nu^T C_A(nu) nu = 0 for any nu
    MA = hd.added_mass_matrix(PRESTERO_MA)
    rng = np.random.default_rng(2)
    nu = rng.normal(size=(100, 6))
    MA_n = np.broadcast_to(MA, (100, 6, 6))
    power = np.einsum("ni,ni->n", hd.kirchhoff_wrench(MA_n, nu), nu)
    np.testing.assert_allclose(power, 0, atol=1e-10)


def test_compiled_polynomial_equals_direct_terms():
    # the per-step polynomial (FLU) equals frame term + Kirchhoff + named FRD terms evaluated
    # separately; this is the identity the engine relies on
    MA_frd = hd.added_mass_matrix(PRESTERO_MA)
    MA = hd.added_mass_flu(MA_frd)
    named = {"X_u|u|": -1.62, "Y_v|v|": -1310, "N_uv": 10.57, "Y_ur": 6.15, "Y_u|u|dr": 9.64,
             "M_u|u|ds": -6.15, "Y_|v|r": -0.845, "X_uuu": -5.87, "Z_rp": 0.3}
    C_frd = hd.coefficient_matrix(named)
    C = hd.frd_to_flu_coefficients(C_frd) + hd.kirchhoff_coefficients(MA) + hd.frame_coefficients(MA)
    rng = np.random.default_rng(3)
    nu = rng.normal(size=(20, 6))
    fins = rng.uniform(-0.2, 0.2, size=(20, 2))
    got = hd.polynomial_wrench(np.broadcast_to(C, (20,) + C.shape), nu, fins)
    MA_n = np.broadcast_to(MA, (20, 6, 6))
    sign = np.array([1, -1, -1, 1, -1, -1.0])
    nu_frd = nu * sign
    u, v, w, p, q, r = nu_frd.T
    direct_frd = np.zeros((20, 6))
    direct_frd[:, 0] = -1.62 * u * abs(u) - 5.87 * u**3
    direct_frd[:, 1] = -1310 * v * abs(v) + 6.15 * u * r + 9.64 * u * abs(u) * fins[:, 0] \
        - 0.845 * abs(v) * r
    direct_frd[:, 2] = 0.3 * r * p
    direct_frd[:, 4] = -6.15 * u * abs(u) * fins[:, 1]
    direct_frd[:, 5] = 10.57 * u * v
    want = (hd.frame_term(MA_n, nu[:, :3], nu[:, 3:]) + hd.kirchhoff_wrench(MA_n, nu)
            + direct_frd * sign)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-9)


def test_damping_is_dissipative():
    C = hd.coefficient_matrix({"X_u": -77.5, "Y_v": -125, "N_r|r|": -337.5, "Y_v|v|": -115,
                               "X_u|u|": -1.62, "Z_w|w|": -131, "K_p|p|": -0.13})
    C = hd.frd_to_flu_coefficients(C)
    nu = np.random.default_rng(4).normal(size=(200, 6))
    tau = hd.polynomial_wrench(np.broadcast_to(C, (200,) + C.shape), nu, np.zeros((200, 2)))
    assert np.all(np.einsum("ni,ni->n", tau, nu) <= 1e-12)


def test_names_are_checked():
    with pytest.raises(KeyError, match="Y_vv|"):
        hd.coefficient_matrix({"Y_vv|": 1.0})  # a typo of Y_v|v| is an error, not a zero
    with pytest.raises(KeyError):
        hd.added_mass_matrix({"Y_vdott": 1.0})
    with pytest.raises(ValueError, match="symmetric"):
        hd.added_mass_matrix({"Y_rdot": 1.0, "N_vdot": 2.0})
    # bilinear names are accepted in either letter order
    assert hd.coefficient_name_to_index("Z_rp") == hd.coefficient_name_to_index("Z_pr")


def test_added_mass_generalized_matches_kinetic_energy():
    # 1/2 nu^T M_A nu with nu = [R^T v_world; omega] equals 1/2 qdot^T (T^T M_A T) qdot
    from swarm_sim.frames import euler_to_rotmat
    MA = hd.added_mass_flu(hd.added_mass_matrix(PRESTERO_MA))
    R = euler_to_rotmat(0.4, -0.3, 1.2)
    qdot = np.array([0.5, -0.2, 0.1, 0.3, -0.1, 0.2])
    nu = np.concatenate([R.T @ qdot[:3], qdot[3:]])
    Mg = hd.added_mass_generalized(MA[None], R[None])[0]
    assert qdot @ Mg @ qdot == pytest.approx(nu @ MA @ nu, rel=1e-12)
