"""Thrust allocation of surface craft for many commanded wrenches in one compiled call.

Least squares B T = tau (Fossen 2021, Sec. 11.2.2: T = B^+ tau for an unconstrained
allocation) with each thruster's thrust range: a thruster whose least-squares thrust leaves its
range is fixed at the limit and the others are solved again for what remains,
T_free = B_free^+ (tau - B_fixed T_fixed), until none leaves its range (at most one pass per
thruster). The pseudo-inverses of every set of free thrusters are computed once per vessel type
(:func:`pseudo_inverses`), so the kernel does only products and comparisons.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


def pseudo_inverses(B: np.ndarray) -> np.ndarray:
    """(2^m, m, k): entry ``mask`` holds B[:, free]^+ in the free thrusters' rows (zeros in
    the others), free = the bits set in ``mask``, for B (k components x m thrusters)."""
    k, m = B.shape
    out = np.zeros((1 << m, m, k))
    for mask in range(1, 1 << m):
        free = np.array([(mask >> j) & 1 == 1 for j in range(m)])
        out[mask][free] = np.linalg.pinv(B[:, free])
    return out


@njit(cache=True, error_model="numpy")
def thrusts(B, pinv, t_lo, t_hi, tau, out):
    """Fill out (N, m) with the thrusts (N) of each row of tau (N, k: wrench components, N and
    N m) within [t_lo, t_hi] (m,), by the active-set least squares of the module docstring."""
    k, m = B.shape
    r = np.empty(k)
    for i in range(tau.shape[0]):
        T = out[i]
        T[:] = 0.0
        mask = (1 << m) - 1  # the free thrusters
        for _ in range(m):
            for a in range(k):
                s = tau[i, a]
                for j in range(m):
                    if not (mask >> j) & 1:
                        s -= B[a, j] * T[j]
                r[a] = s
            over = 0
            for j in range(m):
                if (mask >> j) & 1:
                    s = 0.0
                    for a in range(k):
                        s += pinv[mask, j, a] * r[a]
                    T[j] = s
                    if s < t_lo[j] or s > t_hi[j]:
                        over |= 1 << j
            for j in range(m):
                T[j] = min(max(T[j], t_lo[j]), t_hi[j])
            if over == 0:
                break
            mask &= ~over
            if mask == 0:
                break


@njit(cache=True, error_model="numpy")
def speeds(B, pinv, t_lo, t_hi, k_pos, k_neg, n_lo, n_hi, tau, T, n, achieved):
    """:func:`thrusts` of each row of tau into T (N, m), then the propeller speeds (rad/s) that
    give them in still water, n = sgn(T) sqrt(|T| / k) (k = k_pos forward, k_neg astern; the
    quadratic thrust law T = k n |n|) within [n_lo, n_hi], into n (N, m), and the wrench the
    thrusts give, B T, into achieved (N, k)."""
    thrusts(B, pinv, t_lo, t_hi, tau, T)
    k, m = B.shape
    for i in range(tau.shape[0]):
        for j in range(m):
            t = T[i, j]
            x = np.sqrt(t / k_pos[j]) if t >= 0 else -np.sqrt(-t / k_neg[j])
            n[i, j] = min(max(x, n_lo[j]), n_hi[j])
        for a in range(k):
            s = 0.0
            for j in range(m):
                s += B[a, j] * T[i, j]
            achieved[i, a] = s


@njit(cache=True)
def rotor_speeds(mixer, thrust, torque, top, out):
    """Rotor speeds (rad/s) of rows of quadrotors: omega^2 = B^-1 [T, tau] through each row's
    mixer (N, 4, 4) from thrust (N,, N) and torques (N, 3, N m), clipped to [0, top] (N,,
    rad^2/s^2) before the root; out (N, 4)."""
    for i in range(thrust.shape[0]):
        for r in range(mixer.shape[1]):
            w2 = mixer[i, r, 0] * thrust[i]
            for c in range(3):
                w2 += mixer[i, r, 1 + c] * torque[i, c]
            out[i, r] = math.sqrt(min(max(w2, 0.0), top[i]))


@njit(cache=True, error_model="numpy")
def propeller_speed(X, kt_pos, kt_neg, lo, hi):
    """(n rad/s, thrust N): the propeller speed n = sgn(X) sqrt(|X| / k) of T = k n|n| (k by
    the thrust's sign) for the thrust X (N), and the thrust of n clamped to [lo, hi]."""
    k = kt_pos if X >= 0 else kt_neg
    sign = 1.0 if X > 0 else (-1.0 if X < 0 else 0.0)
    n = sign * math.sqrt(abs(X) / k)
    n_clipped = min(max(n, lo), hi)
    k = kt_pos if n_clipped >= 0 else kt_neg
    return n, k * n_clipped * abs(n_clipped)


@njit(cache=True, error_model="numpy")
def torpedo_thrust_rows(force_x, stern, rudder, kt_pos, kt_neg, lo, hi, ctrl, achieved):
    """A torpedo AUV's thrust with its fin angles given per row: the propeller speed
    n = sgn(X) sqrt(|X| / k) of T = k n|n| (k by the thrust's sign), the stern and rudder angles
    (rad) as given; writes the setpoints ctrl (N, 3: n rad/s, stern rad, rudder rad) and the
    thrust the clamped propeller gives, achieved (N,: N). The operations of
    :meth:`swarm_sim.vehicles.marine.TorpedoAUV.command` for ``force_x, stern, rudder`` (bit for bit)."""
    for i in range(force_x.shape[0]):
        n, achieved[i] = propeller_speed(force_x[i], kt_pos[i], kt_neg[i], lo[i, 0], hi[i, 0])
        ctrl[i, 0], ctrl[i, 1], ctrl[i, 2] = n, stern[i], rudder[i]


@njit(cache=True, error_model="numpy")
def torpedo_rows(force_x, torque_y, torque_z, surge, kt_pos, kt_neg, lo, hi, fin_moment,
                 min_fin_speed, ctrl, achieved):
    """A torpedo AUV's general command per row (one propeller, stern planes, rudder): the
    propeller speed n = sgn(X) sqrt(|X| / k) of T = k n|n| (k by the thrust's sign), the fin
    angles delta = moment / (m u^2) with m the fin moment per rad at unit speed (FLU) and u the
    surge speed through the water (m/s, at least min_fin_speed); writes the setpoints
    ctrl (N, 3: n rad/s, stern rad, rudder rad) and what they achieve within the actuators'
    ranges lo, hi (N, 3) as achieved (N, 3: N, N m, N m). The operations of
    :meth:`swarm_sim.vehicles.marine.TorpedoAUV.command`, in its order (bit for bit)."""
    for i in range(force_x.shape[0]):
        n, thrust = propeller_speed(force_x[i], kt_pos[i], kt_neg[i], lo[i, 0], hi[i, 0])
        u = max(abs(surge[i]), min_fin_speed)
        gain_y = fin_moment[i, 0] * u * u
        gain_z = fin_moment[i, 1] * u * u
        stern, rudder = torque_y[i] / gain_y, torque_z[i] / gain_z
        ctrl[i, 0], ctrl[i, 1], ctrl[i, 2] = n, stern, rudder
        achieved[i, 0] = thrust
        achieved[i, 1] = gain_y * min(max(stern, lo[i, 1]), hi[i, 1])
        achieved[i, 2] = gain_z * min(max(rudder, lo[i, 2]), hi[i, 2])
