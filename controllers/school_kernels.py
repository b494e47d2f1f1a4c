"""Seed 002's law as a compiled row loop (numba): the spherical coordinates of the velocity
(eqs. 3-6), the line of sight to the virtual leader (eqs. 11-14), the obstacle potential over a
row's occupied cells (eqs. 18-21), backstepping step 1 (eqs. 17, 23, 24) and step 2 (eqs.
29-31) and the sigma-modified adaptation (eqs. 37-39), one row per AUV, called by
:class:`controllers.virtual_school.VirtualSchoolBatch`. The equations and the choices made where
the paper is garbled are in :mod:`controllers.virtual_school`; here they are written out per row
in the same order. Inputs in the world's frames (ENU, body FLU), converted to the paper's NED /
FRD at the start of a row.

Sums are numpy's (pairwise with eight accumulators from eight terms on, as ``ndarray.sum``),
so that the batched law as first written in numpy and this loop agree to the last bits where
the elementary functions do.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_sim.controllers.row_math import wrap

# the columns of school_rows' gains, in this order
GAINS = ("c", "k_p", "k_u", "k_theta", "k_psi", "k_q", "k_r", "gamma_u", "gamma_theta",
         "gamma_psi", "gamma_ob", "gamma_q", "gamma_r", "Gamma_ul", "Gamma_q", "Gamma_r", "k_Wu",
         "k_Wq", "k_Wr", "c_o", "a", "h", "d_uM", "d_qM", "d_rM", "epsilon", "derivative_filter",
         "u_min", "u_max", "fin_limit_deg", "max_thrust", "min_fin_speed")
(G_C, G_KP, G_KU, G_KTH, G_KPS, G_KQ, G_KR, G_GU, G_GTH, G_GPS, G_GOB, G_GQ, G_GR, G_GAM_UL,
 G_GAM_Q, G_GAM_R, G_KWU, G_KWQ, G_KWR, G_CO, G_A, G_H, G_DU, G_DQ, G_DR, G_EPS, G_FILTER, G_UMIN,
 G_UMAX, G_FIN, G_TMAX, G_FIN_SPEED) = range(len(GAINS))
# the prior model's constants (Prestero's REMUS) the law needs, in this order
MODEL = ("m", "X_udot", "I_yy", "M_qdot", "I_zz", "N_rdot", "M_uuds", "N_uudr")
M_M, M_XUDOT, M_IYY, M_MQDOT, M_IZZ, M_NRDOT, M_UUDS, M_UUDR = range(len(MODEL))
# the numerically differentiated signals (filtered), in this order
DIFFERENTIATED = ("th_a", "ps_a", "u_ld_A_ld", "alpha_q", "alpha_r")
D_THA, D_PSA, D_ULD, D_AQ, D_AR = range(len(DIFFERENTIATED))
SIGNALS = ("distance_error", "theta_le", "psi_le", "u_le", "e_q", "e_r", "u_R", "alpha_q",
           "alpha_r", "W_ul_norm", "W_q_norm", "W_r_norm", "repulsion", "obstacle_cells",
           "potential_nearest", "Lambda_ob", "tau_u", "thrust", "stern", "rudder", "holding")
N_UL, N_Q, N_R = 20, 7, 5  # basis sizes of the surge-speed, pitch-rate and yaw-rate channels
KAPPA = 0.2785  # eta(xi) = tanh(kappa xi / eps) (Proposition 2)
POTENTIAL_POINTS = 400  # the trapezoidal rule's log-spaced points for f_p (recorded signal)


@njit(cache=True)
def numpy_sum(a, n):
    """a[0] + ... + a[n-1] in numpy's order (pairwise: eight accumulators per block of at most
    128 terms, blocks halved recursively), bit for bit as ``a[:n].sum()``."""
    if n < 8:
        s = 0.0
        for i in range(n):
            s += a[i]
        return s
    if n <= 128:
        r0, r1, r2, r3, r4, r5, r6, r7 = a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]
        i = 8
        while i < n - n % 8:
            r0 += a[i]
            r1 += a[i + 1]
            r2 += a[i + 2]
            r3 += a[i + 3]
            r4 += a[i + 4]
            r5 += a[i + 5]
            r6 += a[i + 6]
            r7 += a[i + 7]
            i += 8
        s = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
        while i < n:
            s += a[i]
            i += 1
        return s
    half = n // 2
    half -= half % 8
    return numpy_sum(a, half) + numpy_sum(a[half:], n - half)


@njit(cache=True, error_model="numpy")
def bump_at(xi, h):
    """rho(xi) of eq. 19: 1 on [0, h), exp(-(xi - h)^2 / (xi - 1)^2) on [h, 1], 0 beyond."""
    if xi < h:
        return 1.0
    if xi > 1.0:
        return 0.0
    mid = math.exp(-((xi - h) * (xi - h)) / ((xi - 1.0) * (xi - 1.0)))
    return 0.0 if math.isnan(mid) else mid


@njit(cache=True, error_model="numpy")
def slope_at(zeta, a, c_o, h):
    """df_p/dzeta = -c_o (a / zeta^2 - 1 / zeta) rho(zeta / a) (<= 0, eq. 18); zeta >= 1 mm."""
    zeta = max(zeta, 1e-3)
    return -c_o * (a / (zeta * zeta) - 1.0 / zeta) * bump_at(zeta / a, h)


@njit(cache=True, error_model="numpy")
def potential_at(zeta, a, c_o, h, tau, terms):
    """f_p(zeta, a) of eq. 18 by the trapezoidal rule on POTENTIAL_POINTS log-spaced points, as
    ``-numpy.trapezoid(slope, numpy.geomspace(zeta, a, n))``; tau, terms: scratch (n,)."""
    zeta = max(zeta, 1e-3)
    if not zeta < a:
        return 0.0
    n = tau.shape[0]
    lo, hi = math.log10(zeta), math.log10(a)
    step = (hi - lo) / (n - 1)
    for k in range(n):
        tau[k] = 10.0 ** (k * step + lo)
    tau[0], tau[n - 1] = zeta, a
    for k in range(n - 1):
        y0, y1 = slope_at(tau[k], a, c_o, h), slope_at(tau[k + 1], a, c_o, h)
        terms[k] = (tau[k + 1] - tau[k]) * (y1 + y0) / 2.0
    return -numpy_sum(terms, n - 1)


@njit(cache=True)
def spherical_of(u, v, w, theta, psi):
    """The velocity in spherical coordinates (eqs. 3-5, as corrected in Remark 2): speed u_l
    (m/s), theta_a = atan(w / u), psi_a = atan(v / sqrt(u^2 + w^2)), the polar angle theta_l
    (positive climbs) and the azimuth psi_l (rad), for FRD body velocities (u > 0) and NED
    pitch and yaw with roll neglected (5-DOF)."""
    ul = math.sqrt(u * u + v * v + w * w)
    th_a = math.atan(w / u)
    ps_a = math.atan(v / math.sqrt(u * u + w * w))
    th_l = math.asin(math.cos(ps_a) * math.sin(theta - th_a))
    ps_l = psi + math.atan(math.tan(ps_a) / math.cos(theta - th_a))
    return ul, th_a, ps_a, th_l, ps_l


@njit(cache=True)
def basis_into(u, v, w, q, r, theta, ds, dr, theta_a, psi_a, ul, fq, fr):
    """phi_ul (20), phi_q (7), phi_r (5) into ul, fq, fr: Prestero's surge, sway and heave terms
    projected on the velocity's direction as in eq. 3 (f_ul = f_u cos th_a cos ps_a + f_v sin ps_a
    + f_w sin th_a cos ps_a), then the pitch and the yaw terms; each with a bias term. FRD, SI;
    ds, dr the fin angles (rad)."""
    uu = u * abs(u)
    ca, sa = math.cos(psi_a), math.sin(psi_a)
    cu, cw = math.cos(theta_a) * ca, math.sin(theta_a) * ca
    st, ct = math.sin(theta), math.cos(theta)
    fu = (uu, w * q, q * q, v * r, r * r, st, 1.0)
    fv = (v * abs(v), r * abs(r), u * v, u * r, uu * dr, 1.0)
    fw = (w * abs(w), q * abs(q), u * w, u * q, ct, uu * ds, 1.0)
    for k in range(7):
        ul[k] = fu[k] * cu
    for k in range(6):
        ul[7 + k] = fv[k] * sa
    for k in range(7):
        ul[13 + k] = fw[k] * cw
    fq[0], fq[1], fq[2], fq[3], fq[4], fq[5], fq[6] = w * abs(w), q * abs(q), u * w, u * q, st, ct, 1.0
    fr[0], fr[1], fr[2], fr[3], fr[4] = v * abs(v), r * abs(r), u * v, u * r, 1.0


@njit(cache=True)
def _clip(x, lo, hi):
    """numpy's minimum(maximum(x, lo), hi): NaN stays NaN."""
    if math.isnan(x):
        return x
    return min(max(x, lo), hi)


@njit(cache=True)
def _dot(a, b, n, work):
    """sum(a[:n] * b[:n]) in numpy's order."""
    for k in range(n):
        work[k] = a[k] * b[k]
    return numpy_sum(work, n)


@njit(cache=True)
def _filtered(prev, rate, i, k, x, dt, T, update):
    """The filtered derivative of signal k of row i (per s): 0 at the first value, then
    rate += dt / (T + dt) ((x - x_prev) / dt - rate); changed only where ``update``."""
    if update:
        if math.isnan(prev[i, k]):
            rate[i, k] = 0.0
        else:
            rate[i, k] = rate[i, k] + dt / (T + dt) * ((x - prev[i, k]) / dt - rate[i, k])
        prev[i, k] = x
    return rate[i, k]


@njit(cache=True, error_model="numpy")
def obstacle_gradient(cells, px, py, pz, a, c_o, h, B, tau, terms):
    """B (3,) = sum over the cells within ``a`` of df_p/dzeta (p - p_k) / |p - p_k| (eq. 21), for
    the row's cells (k, 3: ENU, NaN rows skipped) and its position p (NED); returns (cells
    within a, f_p of the nearest)."""
    B[0] = B[1] = B[2] = 0.0
    near, nearest = 0, math.inf
    for k in range(cells.shape[0]):
        if math.isnan(cells[k, 0]):
            continue
        rx, ry, rz = px - cells[k, 1], py - cells[k, 0], pz + cells[k, 2]  # cells ENU -> NED
        d = math.sqrt((rx * rx + ry * ry) + rz * rz)
        if not d < a:
            continue
        near += 1
        s = slope_at(d, a, c_o, h)
        B[0] += s * rx / d
        B[1] += s * ry / d
        B[2] += s * rz / d
        nearest = min(nearest, d)
    f = potential_at(nearest, a, c_o, h, tau, terms) if near else 0.0
    return near, f


@njit(cache=True, error_model="numpy")
def school_rows(dt, gains, model, W_ul, W_q, W_r, W0_ul, W0_q, W0_r, prev, rate, fins, pos, vel,
                rpy, vel_body, omega, go, tpos, tvel, cells, out, signals):
    """One tick of the virtual-school law for every row: propeller thrust (N), stern and rudder
    (rad) into out (N, 3: force_x, stern, rudder) and SIGNALS into signals (N, 21; NaN where
    not reported). The state W_* (adaptive weights), prev / rate (DIFFERENTIATED) and fins (the
    last stern and rudder) is updated in place; rows without a target (``go`` false) hold:
    propeller stopped, fins centred, state kept. pos, vel, tpos, tvel (N, 3) ENU; rpy, vel_body,
    omega (N, 3) ENU / FLU; cells (N, M, 3) ENU, NaN rows past a row's own."""
    phi_ul, phi_q, phi_r = np.empty(N_UL), np.empty(N_Q), np.empty(N_R)
    work = np.empty(N_UL)
    B = np.empty(3)
    tau, terms = np.empty(POTENTIAL_POINTS), np.empty(POTENTIAL_POINTS)
    m11 = model[M_M] - model[M_XUDOT]
    for i in range(pos.shape[0]):
        g = gains[i]
        if not go[i]:
            out[i, 0] = out[i, 1] = out[i, 2] = 0.0
            signals[i, :] = np.nan
            signals[i, len(SIGNALS) - 1] = 1.0
            continue
        # -- the observation in NED / FRD (roll neglected)
        px, py, pz = pos[i, 1], pos[i, 0], -pos[i, 2]
        vx, vy, vz = vel[i, 1], vel[i, 0], -vel[i, 2]
        u, v, w = vel_body[i, 0], -vel_body[i, 1], -vel_body[i, 2]
        q, r = -omega[i, 1], -omega[i, 2]
        theta, psi = -rpy[i, 1], wrap(math.pi / 2 - rpy[i, 2])
        # -- spherical coordinates of the velocity (eqs. 3-6)
        ul, th_a, ps_a, th_l, ps_l = spherical_of(max(u, 1e-3), v, w, theta, psi)
        s = theta - th_a
        cps, sps, cs, ss = math.cos(ps_a), math.sin(ps_a), math.cos(s), math.sin(s)
        D = 1.0 - cps * cps * (ss * ss)
        th_a_dot = _filtered(prev, rate, i, D_THA, th_a, dt, g[G_FILTER], True)
        ps_a_dot = _filtered(prev, rate, i, D_PSA, ps_a, dt, g[G_FILTER], True)
        g_th = cps * cs / math.sqrt(D)
        f_th = -(th_a_dot * cps * cs + ps_a_dot * sps * ss) / math.sqrt(D)
        g_ps = 1.0 / math.cos(theta)
        f_ps = (ps_a_dot * cs + (q - th_a_dot) * sps * cps * ss) / D
        # -- the line of sight to the virtual leader (eqs. 11-14)
        dx, dy, dz = tpos[i, 1] - px, tpos[i, 0] - py, -tpos[i, 2] - pz
        wx, wy, wz = tvel[i, 1], tvel[i, 0], -tvel[i, 2]
        ddx, ddy, ddz = wx - vx, wy - vy, wz - vz
        pe = max(math.sqrt((dx * dx + dy * dy) + dz * dz), 1e-6)
        hor = max(math.hypot(dx, dy), 1e-6)
        th_b, ps_b = math.atan2(-dz, hor), math.atan2(dy, dx)
        hor_dot = (dx * ddx + dy * ddy) / hor
        th_b_dot = (-ddz * hor + dz * hor_dot) / (hor * hor + dz * dz)
        ps_b_dot = (dx * ddy - dy * ddx) / (hor * hor)
        uld = math.sqrt((wx * wx + wy * wy) + wz * wz)
        th_ld = math.asin(min(max(-wz / uld, -1.0), 1.0)) if uld > 1e-9 else 0.0
        ps_ld = math.atan2(wy, wx)
        A_ld = (math.cos(th_ld) * math.cos(th_b) * math.cos(ps_ld - ps_b)
                + math.sin(th_ld) * math.sin(th_b))
        th_le, ps_le = th_b - th_l, wrap(ps_b - ps_l)
        # -- the obstacle potential's gradient (eq. 21) over the row's cells
        n_cells, f_nearest = 0, 0.0
        B[0] = B[1] = B[2] = 0.0
        if g[G_GOB] > 0:
            n_cells, f_nearest = obstacle_gradient(cells[i], px, py, pz, g[G_A], g[G_CO], g[G_H],
                                                   B, tau, terms)
        g_ob = g[G_GOB]
        # -- step 1 (eqs. 17, 23, 24)
        c_ = g[G_C]
        u_R_free = uld * A_ld + g[G_KP] * (pe - c_)
        u_R = min(max(u_R_free, g[G_UMIN]), g[G_UMAX])
        cthl, sthl = math.cos(th_l), math.sin(th_l)
        el = (cthl * math.cos(ps_l), cthl * math.sin(ps_l), -sthl)
        th_m, ps_m = 0.5 * (th_l + th_b), ps_b - 0.5 * ps_le
        S_th = math.sin(th_le / 2) / (th_le / 2) if th_le != 0.0 else 1.0
        S_ps = math.sin(ps_le / 2) / (ps_le / 2) if ps_le != 0.0 else 1.0
        sthm = math.sin(th_m)
        Bm_th = (B[0] * (sthm * math.cos(ps_b)) + B[1] * (sthm * math.sin(ps_b))) + B[2] * math.cos(th_m)
        Bm_ps = (B[0] * math.sin(ps_m) + B[1] * -math.cos(ps_m)) + B[2] * 0.0
        lam_th = (pe - c_) * ul * S_th * math.sin(th_le / 2) + g_ob * u_R * S_th * Bm_th
        lam_ps = ((pe - c_) * ul * cthl * math.cos(th_b) * S_ps * math.sin(ps_le / 2)
                  + g_ob * u_R * cthl * S_ps * Bm_ps)
        lam_ul = (pe - c_) - g_ob * ((B[0] * el[0] + B[1] * el[1]) + B[2] * el[2])
        cthb = math.cos(th_b)
        lam_ob = g_ob * u_R * ((B[0] * (cthb * math.cos(ps_b)) + B[1] * (cthb * math.sin(ps_b)))
                               + B[2] * -math.sin(th_b))
        alpha_q = (th_b_dot - f_th + (lam_th + g[G_KTH] * th_le) / g[G_GTH]) / g_th
        alpha_r = (ps_b_dot - f_ps + (lam_ps + g[G_KPS] * ps_le) / g[G_GPS]) / g_ps
        u_le, e_q, e_r = u_R - ul, alpha_q - q, alpha_r - r
        # -- step 2 (eqs. 29-31)
        basis_into(u, v, w, q, r, theta, fins[i, 0], fins[i, 1], th_a, ps_a, phi_ul, phi_q, phi_r)
        g_u = math.cos(th_a) * cps / m11
        uf = max(abs(u), g[G_FIN_SPEED])
        g_q = model[M_UUDS] * uf * uf / (model[M_IYY] - model[M_MQDOT])
        g_r = model[M_UUDR] * uf * uf / (model[M_IZZ] - model[M_NRDOT])
        eps = g[G_EPS]
        pe_dot = ((ddx * dx + ddy * dy) + ddz * dz) / pe
        free = g[G_UMIN] < u_R_free < g[G_UMAX]
        ld = _filtered(prev, rate, i, D_ULD, uld * A_ld, dt, g[G_FILTER], free)
        u_R_dot = ld + g[G_KP] * pe_dot if free else 0.0
        tau_u = (u_R_dot - _dot(W_ul[i], phi_ul, N_UL, work)
                 + g[G_DU] * math.tanh(KAPPA * (g[G_GU] * u_le * g[G_DU]) / eps)
                 + (g[G_KU] * u_le + lam_ul) / g[G_GU]) / g_u
        tau_q = (_filtered(prev, rate, i, D_AQ, alpha_q, dt, g[G_FILTER], True)
                 - _dot(W_q[i], phi_q, N_Q, work)
                 + g[G_DQ] * math.tanh(KAPPA * (g[G_GQ] * e_q * g[G_DQ]) / eps)
                 + (g[G_KQ] * e_q + g[G_GTH] * th_le * g_th) / g[G_GQ]) / g_q
        tau_r = (_filtered(prev, rate, i, D_AR, alpha_r, dt, g[G_FILTER], True)
                 - _dot(W_r[i], phi_r, N_R, work)
                 + g[G_DR] * math.tanh(KAPPA * (g[G_GR] * e_r * g[G_DR]) / eps)
                 + (g[G_KR] * e_r + g[G_GPS] * ps_le * g_ps) / g[G_GR]) / g_r
        fin = math.radians(g[G_FIN])
        stern, rudder = _clip(tau_q, -fin, fin), _clip(tau_r, -fin, fin)
        fins[i, 0], fins[i, 1] = stern, rudder
        thrust = _clip(tau_u, 0.0, g[G_TMAX])
        # -- adaptation (eqs. 37-39); it stops while the input sits on a limit
        learns = u >= g[G_FIN_SPEED]
        _adapt(W_ul[i], W0_ul[i], phi_ul, N_UL, learns and thrust == tau_u, g[G_GU] * u_le,
               g[G_KWU], dt / g[G_GAM_UL])
        _adapt(W_q[i], W0_q[i], phi_q, N_Q, learns and not abs(tau_q) > fin, g[G_GQ] * e_q,
               g[G_KWQ], dt / g[G_GAM_Q])
        _adapt(W_r[i], W0_r[i], phi_r, N_R, learns and not abs(tau_r) > fin, g[G_GR] * e_r,
               g[G_KWR], dt / g[G_GAM_R])
        sig = signals[i]
        sig[0], sig[1], sig[2], sig[3], sig[4], sig[5] = pe - c_, th_le, ps_le, u_le, e_q, e_r
        sig[6], sig[7], sig[8] = u_R, alpha_q, alpha_r
        sig[9] = math.sqrt(_dot(W_ul[i], W_ul[i], N_UL, work))
        sig[10] = math.sqrt(_dot(W_q[i], W_q[i], N_Q, work))
        sig[11] = math.sqrt(_dot(W_r[i], W_r[i], N_R, work))
        sig[12] = math.sqrt((B[0] * B[0] + B[1] * B[1]) + B[2] * B[2])
        sig[13], sig[14], sig[15], sig[16] = n_cells, f_nearest, lam_ob, tau_u
        sig[17], sig[18], sig[19], sig[20] = thrust, stern, rudder, np.nan
        out[i, 0], out[i, 1], out[i, 2] = thrust, stern, rudder


@njit(cache=True)
def _adapt(W, W0, phi, n, learns, gain_e, k_W, dt_over_Gamma):
    """W' = -Gamma^-1 (gamma e phi + k_W (W - W0)) (eqs. 37-39), one Euler step of dt."""
    for k in range(n):
        learn = gain_e * phi[k] if learns else 0.0
        W[k] = W[k] - dt_over_Gamma * (learn + k_W * (W[k] - W0[k]))
