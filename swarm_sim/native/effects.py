"""Compiled force models of the switchable effects (issue "sea and air that push back"), called
from the passive step (:mod:`swarm_sim.native.kernels`) per vehicle. Each is a small function
of plain numbers so its test can call it directly and compare with the stated formula.

* :func:`propeller_thrust`: K_T(J) linear in the advance ratio (Fossen's ``remus100.py``,
  Wageningen B3-0.718 linearised): T = k n^2 (1 - J / J0), J = 2 pi V_a / (n D),
  V_a = (1 - w) u_a; bollard (J = 0) unchanged; reverse thrust without inflow correction.
* :func:`lift_coefficient` / :func:`fin_force`: a fin's lift with stall, the blended
  linear / flat-plate curve of Beard & McLain (2012, eqs. 4.9-4.10), on the angle of attack of
  the local flow, plus the induced drag C_L^2 / (pi e AR) (Anderson, Fundamentals of
  Aerodynamics, eq. 5.62); scaled so that below stall it is the linear fin terms of the model.
* :func:`hull_wind`: wind force and yaw moment on a surface vessel (Fossen 2021, eqs.
  10.10-10.16): X = -c_x cos(g) q A_F, Y = c_y sin(g) q A_L, N = c_n sin(2 g) q A_L L,
  g = -atan2(v_rw, u_rw), q = rho_a V_rw^2 / 2 (FRD).
* :func:`downwash`: the vertical force on a drone below another (gym-pybullet-drones'
  model): F = c1 (R / (4 dz))^2 exp(-(dxy / b)^2 / 2), b = c2 dz + c3.
* :func:`ground_factor`: thrust in ground effect over thrust out of it (Cheeseman & Bennett
  1955): 1 / (1 - (R / (4 h))^2), h held at >= R / 2.
"""

from __future__ import annotations

import math

from numba import njit

TWO_PI = 2.0 * math.pi


@njit(cache=True, error_model="numpy")
def propeller_thrust(k, n, ua, diameter, wake, j0):
    """Thrust or torque (N or N m) of a propeller at speed n (rad/s) in an axial inflow ua (m/s):
    k n^2 - k n 2 pi (1 - w) ua / (D J0) for n >= 0 (k n|n| for n < 0)."""
    if n < 0.0:
        return -k * n * n
    return k * n * n - k * n * TWO_PI * (1.0 - wake) * ua / (diameter * j0)


@njit(cache=True, error_model="numpy")
def lift_coefficient(alpha, cla, stall, blend):
    """C_L(alpha) (Beard & McLain 2012, eq. 4.9): (1 - s) cla alpha + s 2 sign(a) sin^2 a cos a,
    s = (1 + e^{-M (a - a0)} + e^{M (a + a0)}) / ((1 + e^{-M (a - a0)}) (1 + e^{M (a + a0)})),
    alpha wrapped to (-pi, pi]; stall a0 (rad), blend M (1/rad)."""
    a = math.atan2(math.sin(alpha), math.cos(alpha))
    e1 = math.exp(-blend * (a - stall))
    e2 = math.exp(blend * (a + stall))
    s = (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2))
    plate = 2.0 * math.copysign(1.0, a) * math.sin(a) ** 2 * math.cos(a)
    return (1.0 - s) * cla * a + s * plate


@njit(cache=True, error_model="numpy")
def fin_force(c, u, vn, delta, cla, stall, blend, aspect, oswald):
    """(F_x, F_n) (N) of a fin set in the plane of its normal n (FRD components): c (kg/m) is
    the model's linear fin coefficient (c u^2 delta - |c| u v_n below stall, e.g. Y_uudr),
    u the surge and vn the normal velocity of the fin relative to the water (m/s), delta the
    deflection (rad). Angle of attack alpha = delta - sign(c) atan2(v_n, u); lift
    L = c U^2 C_L(alpha) / cla perpendicular to the flow, induced drag
    |c| U^2 C_L^2 / (cla pi e AR) along it."""
    U2 = u * u + vn * vn
    if U2 < 1e-12:
        return 0.0, 0.0
    U = math.sqrt(U2)
    beta = math.atan2(vn, u)
    alpha = delta - math.copysign(1.0, c) * beta
    cl = lift_coefficient(alpha, cla, stall, blend)
    lift = c * U2 * cl / cla
    drag = abs(c) * U2 * cl * cl / (cla * math.pi * oswald * aspect)
    cb, sb = u / U, vn / U  # flow direction (cos, sin of beta)
    return -lift * sb - drag * cb, lift * cb - drag * sb


@njit(cache=True, error_model="numpy")
def hull_wind(u_rw, v_rw, air_density, frontal, lateral, length, cx, cy, cn):
    """(X, Y, N) (N, N m, FRD) of the wind on a vessel from the relative wind velocity
    (u_rw, v_rw) = body velocity - wind velocity (m/s, FRD)."""
    q = 0.5 * air_density * (u_rw * u_rw + v_rw * v_rw)
    if q == 0.0:
        return 0.0, 0.0, 0.0
    gam = -math.atan2(v_rw, u_rw)
    return (-cx * math.cos(gam) * q * frontal, cy * math.sin(gam) * q * lateral,
            cn * math.sin(2.0 * gam) * q * lateral * length)


@njit(cache=True, error_model="numpy")
def downwash(dz, dxy, radius, c1, c2, c3, cap):
    """Downward force (N, >= 0) on a drone dz m below and dxy m beside another whose model has
    rotor radius R (m) and coefficients c1 (N), c2, c3 (m); zero unless dz > 0; the width b is
    held at >= R and the force at <= cap (the upper drone's thrust, its wake's momentum flux)."""
    if dz <= 0.0:
        return 0.0
    b = max(abs(c2 * dz + c3), radius)
    f = c1 * (radius / (4.0 * dz)) ** 2 * math.exp(-0.5 * (dxy / b) ** 2)
    return min(f, cap)


@njit(cache=True, error_model="numpy")
def ground_factor(h, radius):
    """T_IGE / T_OGE at height h (m) of the rotor above the surface, h >= R / 2 (a factor of
    4/3 at most); 1 far away."""
    h = max(h, 0.5 * radius)
    r = radius / (4.0 * h)
    return 1.0 / (1.0 - r * r)
