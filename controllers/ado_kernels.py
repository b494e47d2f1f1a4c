"""Seed 001's law as compiled row loops (numba): the formation observer (eq. 12), the adaptive
disturbance observer (eqs. 21-24), the integral sliding surface (eq. 25), the fuzzy switching
gain (eqs. 32-34) and the control (eqs. 27-29), one row per vessel, called by
:class:`controllers.ado_fismc.AdoFismcBatch` and by the native tick
(:mod:`swarm_sim.native.ado_tick`) alike. The equations are in :mod:`controllers.ado_fismc`,
:mod:`controllers.formation_observer` and :mod:`controllers.sliding_mode`; here they are
written out per row in the same order.

A row's formation offset z_i(t) is three expression programs
(:func:`swarm_sim.compiled_math.evaluate`), dz_i/dt their central difference over ``H``; a
neighbour's estimate heard at t_s is carried to t by exp(A (t - t_s))
(:func:`swarm_sim.compiled_math.expm3`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_sim.compiled_math import EXPM_WORK, STACK, evaluate_on, expm3_in
from swarm_sim.controllers.row_math import wrap

H = 1e-4  # s: central difference for dz/dt
MAX_SUBSTEPS = 100000  # RK4 sub-steps of one tick before the observer gives up (stiff)
MEMO = 8  # exp(A tau) kept per row: a tick's stages carry messages over the same few ages
AGE_STEPS = 1e9  # per s: a message's age is rounded to whole ns before it is carried
# the planar model's coefficients (controllers.sliding_mode.MODEL_DEFAULTS), in this order
MODEL = ("m", "I_z", "x_g", "X_udot", "Y_vdot", "Y_rdot", "N_vdot", "N_rdot", "X_u", "X_u|u|",
         "X_uuu", "Y_v", "Y_v|v|", "Y_|r|v", "Y_r", "Y_|v|r", "Y_|r|r", "N_v", "N_v|v|",
         "N_|r|v", "N_r", "N_|v|r", "N_|r|r")
(C_M, C_IZ, C_XG, C_XUDOT, C_YVDOT, C_YRDOT, C_NVDOT, C_NRDOT, C_XU, C_XUU, C_XUUU, C_YV, C_YVV,
 C_YRV, C_YR, C_YVR, C_YRR, C_NV, C_NVV, C_NRV, C_NR, C_NVR, C_NRR) = range(len(MODEL))
# the columns of the law's gains per row
GAINS = ("s0", "max_substep", "chi_x", "chi_y", "chi_psi", "k_max_x", "k_max_y", "k_max_psi",
         "scale_x", "scale_y", "scale_psi", "fuzzy_sigma", "fuzzy", "tanh", "ado", "tau_max_x",
         "tau_max_y", "tau_max_psi", "lag", "gamma_x", "gamma_y", "gamma_psi", "lam_x", "lam_y",
         "lam_psi", "leader_gain", "neighbour_gain", "init_x", "init_y", "init_psi")
(G_S0, G_MAX_SUBSTEP, G_CHI, _, _, G_K_MAX, _, _, G_SCALE, _, _, G_SIGMA, G_FUZZY, G_TANH, G_ADO,
 G_LIMIT, _, _, G_LAG, G_GAMMA, _, _, G_LAM, _, _, G_LEADER, G_NEIGHBOUR, G_INIT, _, _) = range(len(GAINS))
SIGNALS = ("s", "delta_norm", "e_x", "e_y", "e_psi", "S_x", "S_y", "S_psi", "k_x", "k_y", "k_psi",
           "pi_w_x", "pi_w_y", "pi_w_n", "tau0_norm", "saturated", "pi_given_x", "pi_given_y",
           "pi_given_n", "kappa_hat_x", "kappa_hat_y", "kappa_hat_psi")
CENTRES = tuple(np.linspace(-2.0, 2.0, 7).tolist())  # the fuzzy sets' centres
RULES = tuple(np.abs(np.linspace(-1.0, 1.0, 7)).tolist())  # their output singletons


@njit(cache=True)
def offset_at(ops, args, lens, constant, t, z, zdot):
    """z_i(t) (m, m, rad) and dz_i/dt from the row's three programs (``constant``: a number)."""
    offset_on(ops, args, lens, constant, t, z, zdot, np.empty(STACK))


@njit(cache=True)
def offset_on(ops, args, lens, constant, t, z, zdot, stack):
    """:func:`offset_at` on a scratch stack (STACK,)."""
    for c in range(3):
        o, a = ops[c, :lens[c]], args[c, :lens[c]]
        z[c] = evaluate_on(o, a, t, stack)
        zdot[c] = 0.0 if constant[c] else (
            evaluate_on(o, a, t + H, stack) - evaluate_on(o, a, t - H, stack)) / (2 * H)


@njit(cache=True)
def _mv(A, x, out):
    for i in range(3):
        out[i] = A[i, 0] * x[0] + A[i, 1] * x[1] + A[i, 2] * x[2]


@njit(cache=True)
def _rates(A, k, s, z, zdot, nb_b, nb_xi, n_nb, b0, k0, dk, d):
    """Eq. 12's d kappa_hat/dt (into dk) and delta (into d) at one instant; returns
    ds/dt = delta^T delta. nb_xi: the neighbours' estimates and k0 the leader's state (b0 > 0)
    at that instant."""
    for c in range(3):
        own = k[c] - z[c]
        acc = 0.0
        for j in range(n_nb):
            acc += nb_b[j] * (own - nb_xi[j, c])
        if b0 > 0.0:
            acc += b0 * (own - k0[c])
        d[c] = acc
    d[2] = wrap(d[2])
    dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    gain = s * (1.0 + dd) ** 3
    for i in range(3):
        ak = A[i, 0] * k[0] + A[i, 1] * k[1] + A[i, 2] * k[2]
        az = A[i, 0] * z[0] + A[i, 1] * z[1] + A[i, 2] * z[2]
        dk[i] = (ak - gain * d[i]) + (-az + zdot[i])  # A k - s (1 + d'd)^3 d + phi
    return dd


@njit(cache=True)
def carried(A, tau, x, out, memo_tau, memo_phi, memo_n, work):
    """out = exp(A tau') x, tau' = tau rounded to whole ns (AGE_STEPS) (the ages of one tick's stages
    recur tick after tick but for their last bits); exp(A tau') looked up in the row's memo of
    the last MEMO ages (memo_tau, memo_phi (MEMO, 3, 3), memo_n (1,): how many were made),
    else made (in the scratch ``work``) and kept."""
    tau = math.floor(tau * AGE_STEPS + 0.5) / AGE_STEPS  # the double nearest a whole ns
    phi = memo_phi[0]
    found = False
    for m in range(min(memo_n[0], MEMO)):
        if memo_tau[m] == tau:
            phi, found = memo_phi[m], True
            break
    if not found:
        m = memo_n[0] % MEMO
        expm3_in(A, tau, memo_phi[m], work)
        memo_tau[m] = tau
        memo_n[0] += 1
        phi = memo_phi[m]
    for i in range(3):
        out[i] = phi[i, 0] * x[0] + phi[i, 1] * x[1] + phi[i, 2] * x[2]


@njit(cache=True)
def _stage(A, tt, t, ops, args, lens, constant, nb_xi, nb_ts, n_nb, b0, k0, z, zdot, xi, lead,
           memo_tau, memo_phi, memo_n, stack, work):
    """The inputs of eq. 12 at tt: the offset and its rate, the neighbours' estimates and the
    leader's state (given at t) carried there."""
    offset_on(ops, args, lens, constant, tt, z, zdot, stack)
    for j in range(n_nb):
        carried(A, tt - nb_ts[j], nb_xi[j], xi[j], memo_tau, memo_phi, memo_n, work)
    if b0 > 0.0:
        carried(A, tt - t, k0, lead, memo_tau, memo_phi, memo_n, work)


@njit(cache=True)
def observer_advance(A, kappa_hat, s, max_substep, t, dt, ops, args, lens, constant, nb_b,
                     nb_xi, nb_ts, n_nb, b0, k0, first, memo_tau, memo_phi, memo_n, scratch):
    """Eq. 12 integrated from t to t + dt (s) by RK4 sub-steps short enough for the coupling
    gain s (1 + delta^T delta)^3 sum(b) (h gain <= 1, at most max_substep): kappa_hat (3,) and
    s (1,) in place; ``first`` (2, 3) gets delta and d kappa_hat/dt at t. neighbours: gains
    nb_b, estimates nb_xi (at their send times nb_ts), n_nb of them; the leader's state k0 at t
    with gain b0 (0: not heard); memo_*: the row's exponentials (:func:`carried`); scratch: an
    :func:`observer_scratch` (no allocation here). Returns the sub-steps taken, or -1 past
    MAX_SUBSTEPS."""
    weight = b0 if b0 > 0.0 else 0.0
    for j in range(n_nb):
        weight += nb_b[j]
    vecs, nbs, stack, work = scratch
    za, zda, la, zm, zdm, lm, zb, zdb, lb = (vecs[0], vecs[1], vecs[2], vecs[3], vecs[4], vecs[5],
                                             vecs[6], vecs[7], vecs[8])
    k1, k2, k3, k4, d, tmp, k = vecs[9], vecs[10], vecs[11], vecs[12], vecs[13], vecs[14], vecs[15]
    xa, xm, xb = nbs[0], nbs[1], nbs[2]
    k[:] = kappa_hat
    sv = s[0]
    t0, t1 = t, t + dt
    memo = (memo_tau, memo_phi, memo_n, stack, work)
    _stage(A, t0, t, ops, args, lens, constant, nb_xi, nb_ts, n_nb, b0, k0, za, zda, xa, la, *memo)
    for n in range(MAX_SUBSTEPS):
        s1 = _rates(A, k, sv, za, zda, nb_b, xa, n_nb, b0, la, k1, d)
        if n == 0:
            for c in range(3):
                first[0, c], first[1, c] = d[c], k1[c]
        gain = sv * (1.0 + s1) ** 3 * weight
        h = min(max_substep, 1.0 / gain if gain > 0 else max_substep, t1 - t0)
        _stage(A, t0 + 0.5 * h, t, ops, args, lens, constant, nb_xi, nb_ts, n_nb, b0, k0, zm, zdm,
               xm, lm, *memo)
        _stage(A, t0 + h, t, ops, args, lens, constant, nb_xi, nb_ts, n_nb, b0, k0, zb, zdb, xb, lb,
               *memo)
        for c in range(3):
            tmp[c] = k[c] + 0.5 * h * k1[c]
        s2 = _rates(A, tmp, sv + 0.5 * h * s1, zm, zdm, nb_b, xm, n_nb, b0, lm, k2, d)
        for c in range(3):
            tmp[c] = k[c] + 0.5 * h * k2[c]
        s3 = _rates(A, tmp, sv + 0.5 * h * s2, zm, zdm, nb_b, xm, n_nb, b0, lm, k3, d)
        for c in range(3):
            tmp[c] = k[c] + h * k3[c]
        s4 = _rates(A, tmp, sv + h * s3, zb, zdb, nb_b, xb, n_nb, b0, lb, k4, d)
        for c in range(3):
            k[c] = k[c] + h / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c])
        sv = sv + h / 6 * (s1 + 2 * s2 + 2 * s3 + s4)
        t0 = t0 + h
        za[:] = zb
        zda[:] = zdb
        xa[:, :] = xb
        la[:] = lb
        if t0 >= t1 - 1e-12:
            kappa_hat[:] = k
            s[0] = sv
            return n + 1
    return -1


@njit(cache=True)
def observer_scratch(neighbours):
    """The scratch arrays of :func:`observer_advance` for up to ``neighbours`` senders."""
    return (np.empty((16, 3)), np.empty((3, max(neighbours, 1), 3)), np.empty(STACK),
            np.empty((EXPM_WORK, 3, 3)))


@njit(cache=True)
def coriolis_damping(c, u, v, r, out):
    """C(nu) nu + D(nu) nu (N, N, N m) of the planar model with coefficients c (MODEL order)
    (:func:`coriolis_and_damping`)."""
    cor, damp = np.empty(3), np.empty(3)
    coriolis_and_damping(c, u, v, r, cor, damp)
    for k in range(3):
        out[k] = cor[k] + damp[k]


@njit(cache=True)
def coriolis_and_damping(c, u, v, r, cor, damp):
    """C(nu) nu and D(nu) nu (N, N, N m) of the planar model with coefficients c (MODEL order):
    Fossen 2021, eqs. 6.99-6.100, and the CyberShip II damping polynomial (Skjetne et al. 2004,
    eq. 8)."""
    m, xg = c[C_M], c[C_XG]
    a1 = -c[C_XUDOT] * u
    a2 = -c[C_YVDOT] * v - 0.5 * (c[C_YRDOT] + c[C_NVDOT]) * r
    au, av, ar = abs(u), abs(v), abs(r)
    d11 = -c[C_XU] - c[C_XUU] * au - c[C_XUUU] * u * u
    d22 = -c[C_YV] - c[C_YVV] * av - c[C_YRV] * ar
    d23 = -c[C_YR] - c[C_YVR] * av - c[C_YRR] * ar
    d32 = -c[C_NV] - c[C_NVV] * av - c[C_NRV] * ar
    d33 = -c[C_NR] - c[C_NVR] * av - c[C_NRR] * ar
    cor[0], damp[0] = -m * (xg * r + v) * r - a2 * r, d11 * u
    cor[1], damp[1] = m * u * r + a1 * r, d22 * v + d23 * r
    cor[2], damp[2] = m * xg * u * r + a2 * u - a1 * v, d32 * v + d33 * r


@njit(cache=True)
def fuzzy_gain(x, sigma):
    """F(x) of eqs. 32-34: the weighted average of the seven rules' singletons, x clipped to
    [-2, 2]."""
    x = min(max(x, -2.0), 2.0)
    num = den = 0.0
    for j in range(7):
        q = (x - CENTRES[j]) / sigma
        mu = math.exp(-(q * q))
        num += mu * RULES[j]
        den += mu
    return num / den


@njit(cache=True)
def ado_update(c, M, M_inv, gamma, lam, sigma, estimate, u, v, r, given, dt, tau0, vecs):
    """One forward-Euler step of the ADO (eqs. 21-24) for one row: sigma and estimate (3,) in
    place; tau0 (3,) = sigma - nu before the step (vecs: five scratch 3-vectors)."""
    nu = (u, v, r)
    cor, damp, f, pred, push = vecs[0], vecs[1], vecs[2], vecs[3], vecs[4]
    coriolis_and_damping(c, u, v, r, cor, damp)
    for k in range(3):
        tau0[k] = sigma[k] - nu[k]
        f[k] = ((given[k] - cor[k]) - damp[k]) + estimate[k]
    _mv(M_inv, f, pred)
    alpha = math.sqrt(tau0[0] * tau0[0] + tau0[1] * tau0[1] + tau0[2] * tau0[2])
    for k in range(3):
        f[k] = alpha * (math.copysign(1.0, tau0[k]) if tau0[k] != 0 else 0.0)
    _mv(M, f, push)
    for k in range(3):
        sigma[k] = sigma[k] + dt * (pred[k] - lam[k] * tau0[k])
        estimate[k] = estimate[k] - dt * gamma[k] * push[k]


@njit(cache=True)
def ado_fismc_rows(dt, t, pos, heading, vel_body, omega, achieved, nb_count, nb_b, nb_xi, nb_ts,
                   leader_on, leader_k, ops, args, lens, constant, A, gains, model, M, M_inv,
                   started, kappa_hat, s, sigma, estimate, integral, kd_prev, has_prev, pi,
                   pi_applied, saturated, memo_tau, memo_phi, memo_n, out, sig):
    """One tick of seed 001's law for every row i (world x, y, psi; body u, v, r): the observed
    position (N, 3, m), heading (rad), body velocity (m/s) and rates (rad/s); achieved (N, 3)
    the force the vessel's allocation reports of its last command (NaN: none); each row's
    neighbours' messages (nb_count, gains, estimates xi_j, send times) and the leader's state
    (leader_on, leader_k) at t; its offset programs (ops, args, lens, constant: (N, 3, L),
    (N, 3, L), (N, 3), (N, 3)), leader matrix A (N, 3, 3), gains (GAINS), model coefficients
    (MODEL), M and M^-1. Updates the states in place (started, kappa_hat, s, the ADO's sigma
    and estimate, the surface's integral, the last d kappa_hat/dt, the last command pi, its
    lagged pi_applied, saturated) and the rows' memos of exp(A tau) (:func:`carried`: (N, MEMO),
    (N, MEMO, 3, 3), (N, 1)); writes the command (force_x, force_y, torque_z) into out and
    the SIGNALS into sig. Returns the first row whose observer gave up (stiff), or -1."""
    vecs = np.empty((20, 3))
    first = np.empty((2, 3))
    tau0, given, e, e_dot, S, kk, sw = vecs[0], vecs[1], vecs[2], vecs[3], vecs[4], vecs[5], vecs[6]
    kdd, jdn, acc, body, cd, piv = vecs[7], vecs[8], vecs[9], vecs[10], vecs[11], vecs[12]
    ado_vecs, damp = vecs[13:18], vecs[18]
    scratch = observer_scratch(nb_b.shape[1])
    for i in range(pos.shape[0]):
        g = gains[i]
        u, v, r = vel_body[i, 0], vel_body[i, 1], omega[i, 2]
        psi = heading[i]
        kappa = (pos[i, 0], pos[i, 1], psi)
        nu = (u, v, r)
        if not started[i]:  # the observer starts at the vessel's pose (or its given start)
            for c in range(3):
                kappa_hat[i, c] = kappa[c] if math.isnan(g[G_INIT]) else g[G_INIT + c]
                sigma[i, c], estimate[i, c] = nu[c], 0.0
            s[i, 0] = g[G_S0]
            started[i], saturated[i] = 1, 0
        # what the thrusters gave since the last tick (reported, else the command), lagged
        reported = False
        for c in range(3):
            reported = reported or not math.isnan(achieved[i, c])
        moving = g[G_ADO] != 0.0 or reported
        cut = False
        for c in range(3):
            given[c] = (0.0 if math.isnan(achieved[i, c]) else achieved[i, c]) if reported else pi[i, c]
            cut = cut or abs(given[c] - pi[i, c]) > 1e-6 * (1 + abs(pi[i, c]))
        if reported and cut and moving:
            saturated[i] = 1
        a = 1.0 - math.exp(-dt / g[G_LAG]) if g[G_LAG] > 0 else 1.0
        if moving:
            for c in range(3):
                pi_applied[i, c] = pi_applied[i, c] + a * (given[c] - pi_applied[i, c])
        tau0_norm = 0.0
        if g[G_ADO] != 0.0:
            ado_update(model[i], M[i], M_inv[i], g[G_GAMMA:G_GAMMA + 3], g[G_LAM:G_LAM + 3],
                       sigma[i], estimate[i], u, v, r, pi_applied[i], dt, tau0, ado_vecs)
            tau0_norm = math.sqrt(tau0[0] * tau0[0] + tau0[1] * tau0[1] + tau0[2] * tau0[2])
        # the formation observer (eq. 12) from what the row heard
        kappa_d = (kappa_hat[i, 0], kappa_hat[i, 1], kappa_hat[i, 2])
        s_now = s[i, 0]
        b0 = g[G_LEADER] if leader_on[i] else 0.0
        steps = observer_advance(A[i], kappa_hat[i], s[i], g[G_MAX_SUBSTEP], t, dt, ops[i],
                                 args[i], lens[i], constant[i], nb_b[i], nb_xi[i], nb_ts[i],
                                 nb_count[i], b0, leader_k[i], first, memo_tau[i], memo_phi[i],
                                 memo_n[i], scratch)
        if steps < 0:
            return i
        for c in range(3):
            kdd[c] = (first[1, c] - kd_prev[i, c]) / dt if has_prev[i] else 0.0
            kd_prev[i, c] = first[1, c]
        has_prev[i] = 1
        # the integral sliding surface and the control (eqs. 25-29)
        cs, sn = math.cos(psi), math.sin(psi)
        jnu = (cs * u - sn * v, sn * u + cs * v, r)
        for c in range(3):
            e[c] = kappa_d[c] - kappa[c]
        e[2] = wrap(e[2])
        for c in range(3):
            e_dot[c] = first[1, c] - jnu[c]
            if not saturated[i]:  # anti-windup: the integral holds while the command is cut
                integral[i, c] = integral[i, c] + e[c] * dt
            chi = g[G_CHI + c]
            S[c] = e_dot[c] + 2 * chi * e[c] + chi ** 2 * integral[i, c]
            if g[G_FUZZY] != 0.0:
                kk[c] = g[G_K_MAX + c] * fuzzy_gain(S[c] / g[G_SCALE + c], g[G_SIGMA])
            else:
                kk[c] = g[G_K_MAX + c]
            sw[c] = math.tanh(S[c]) if g[G_TANH] != 0.0 else (
                math.copysign(1.0, S[c]) if S[c] != 0 else 0.0)
            acc[c] = kdd[c] + 2 * chi * e_dot[c] + chi ** 2 * e[c] + kk[c] * sw[c]
        jdn[0], jdn[1], jdn[2] = r * (cs * -v - sn * u), r * (sn * -v + cs * u), 0.0
        for c in range(3):
            acc[c] = acc[c] - jdn[c]
        body[0] = cs * acc[0] + sn * acc[1]  # J^T (kappa_dd - J_dot nu)
        body[1] = -sn * acc[0] + cs * acc[1]
        body[2] = acc[2]
        _mv(M[i], body, piv)
        coriolis_and_damping(model[i], u, v, r, cd, damp)
        cut = False
        for c in range(3):
            pw = estimate[i, c] if g[G_ADO] != 0.0 else 0.0
            value = ((piv[c] + cd[c]) + damp[c]) - pw
            lim = g[G_LIMIT + c]
            cut = cut or abs(value) > lim
            pi[i, c] = min(max(value, -lim), lim)
            out[i, c] = pi[i, c]
            sig[i, 11 + c] = pw
        saturated[i] = 1 if cut else 0
        o = sig[i]
        o[0] = s_now
        o[1] = math.sqrt(first[0, 0] ** 2 + first[0, 1] ** 2 + first[0, 2] ** 2)
        for c in range(3):
            o[2 + c], o[5 + c], o[8 + c] = e[c], S[c], kk[c]
            o[16 + c], o[19 + c] = pi_applied[i, c], kappa_d[c]
        o[14], o[15] = tau0_norm, float(saturated[i])
    return -1
