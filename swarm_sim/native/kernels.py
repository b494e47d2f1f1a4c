"""The per-step physics in compiled code (numba, cached on disk): what MuJoCo's passive callback
evaluates for every vehicle, every physics step and every RK4 stage.

Each kernel takes plain arrays and mirrors, term by term, the numpy reference it replaces (kept
as the test oracle, ``tests/test_native.py``):

* :func:`marine_wrench`: :meth:`swarm_sim.vehicles.marine.MarineGroup.wrench`: relative velocity
  to the current, the coefficient polynomial (Fossen 2021 eq. 6.1 with Prestero's monomials,
  Kirchhoff and frame terms folded in), buoyancy from the hull table (trilinear), propellers
  T = k n|n| and Q = k_Q n|n|, and the added mass T^T M_A T into the sparse mass matrix ``d.M``;
* :func:`quadrotor_wrench`: :meth:`swarm_sim.vehicles.quadrotor.QuadrotorGroup.wrench`: rotor
  wrench B omega^2, rotor and airframe drag in the relative wind, ditching and the wreck's
  buoyancy and water drag;
* :func:`disturbance_wrench`: :class:`swarm_sim.disturbances.Disturbances` (constant, sinusoidal,
  piecewise-constant random draws prepared by Python before each block of steps).

Units: SI throughout; wrenches are (N, N m) in body FLU about the body origin, except the
world-frame disturbance force.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_sim.native import effects as fx
from swarm_sim.native import sea

# Disturbance kinds and frames (codes shared with swarm_sim.native.step)
CONSTANT, SINUSOIDAL, RANDOM = 0, 1, 2
BODY, WORLD = 0, 1


@njit(cache=True, error_model="numpy")
def wind_at(t, velocity, gust_amplitude, gust_period, out):
    """out (3,) = the wind at time t (m/s, world): velocity + gust_amplitude sin(2 pi t / period)
    (:class:`swarm_sim.physics.environment.Wind`), for the drones and the hulls alike."""
    gust = math.sin(2 * np.pi * t / gust_period)
    for k in range(3):
        out[k] = velocity[k] + gust_amplitude[k] * gust


@njit(cache=True, error_model="numpy")
def _world_point(xpos, xmat, b, p0, p1, p2):
    """World position (m) of the body-frame point (p0, p1, p2) of body b."""
    return (xpos[b, 0] + xmat[b, 0] * p0 + xmat[b, 1] * p1 + xmat[b, 2] * p2,
            xpos[b, 1] + xmat[b, 3] * p0 + xmat[b, 4] * p1 + xmat[b, 5] * p2,
            xpos[b, 2] + xmat[b, 6] * p0 + xmat[b, 7] * p1 + xmat[b, 8] * p2)


@njit(cache=True, error_model="numpy")
def _interp_index(x, grid):
    """np.interp(x, grid, arange(len(grid))): the fractional index of x in an increasing grid."""
    n = grid.shape[0]
    if x <= grid[0]:
        return 0.0
    if x >= grid[n - 1]:
        return float(n - 1)
    j = np.searchsorted(grid, x, side="right") - 1
    return (1.0 / (grid[j + 1] - grid[j])) * (x - grid[j]) + j


@njit(cache=True, error_model="numpy")
def hydrostatic_lookup(flat, shape, base0, h0, inv_dh, roll_grid, pitch_grid, h, roll, pitch, out):
    """Trilinear (V, S) of one hull table at (h m, roll, pitch rad) into out (4,):
    :meth:`swarm_sim.physics.hydrostatics.StackedTables.lookup_prepared` for one vehicle."""
    nz, nr, npch = shape[0], shape[1], shape[2]
    F0 = min(max((h - h0) * inv_dh, 0.0), nz - 1.0)
    F1 = min(max(_interp_index(roll, roll_grid), 0.0), nr - 1.0)
    F2 = min(max(_interp_index(pitch, pitch_grid), 0.0), npch - 1.0)
    i0, i1, i2 = min(int(F0), nz - 2), min(int(F1), nr - 2), min(int(F2), npch - 2)
    W0, W1, W2 = F0 - i0, F1 - i1, F2 - i2
    base = base0 + i0 * nr * npch + i1 * npch + i2
    out[:] = 0.0
    for a in range(2):
        wa = W0 if a else 1.0 - W0
        for b in range(2):
            wb = W1 if b else 1.0 - W1
            for c in range(2):
                w = wa * wb * (W2 if c else 1.0 - W2)
                row = base + a * nr * npch + b * npch + c
                for col in range(4):
                    out[col] += w * flat[row, col]


@njit(cache=True, error_model="numpy")
def _current_at(depth, uniform, depths, velocities, out):
    """Current (m/s, world) at a depth (m): uniform, or interpolated in a depth table."""
    if depths.shape[0] == 0:
        out[:] = uniform
    else:
        for k in range(3):
            out[k] = np.interp(depth, depths, velocities[:, k])


def sparse_coefficients(C: np.ndarray, triples: np.ndarray):
    """The non-zero terms of C (N, 6, K) grouped by vehicle and row: start (6 N + 1,) into the
    z factors (3, T) and values (T,), each row's terms in C's order of monomials, so every row
    sums as in the dense product."""
    start, factors, values = [0], [], []
    for Ci in C:
        for i in range(6):
            for k in np.nonzero(Ci[i])[0]:
                factors.append(triples[:, k])
                values.append(Ci[i, k])
            start.append(len(values))
    factors = np.array(factors, np.int64).reshape(-1, 3).T
    return np.array(start, np.int64), np.ascontiguousarray(factors), np.array(values, np.float64)


@njit(cache=True, error_model="numpy")
def _polynomial(start, vehicle, factors, values, nu, fins, z, out):
    """out (6,) = C phi(nu, fins), phi_k = z[f0] z[f1] z[f2] with z = [1, nu, |nu|, fins]
    (Prestero 2001, eq. 4.49), over the non-zero terms of one vehicle (rows 6 i .. 6 i + 5)."""
    z[0] = 1.0
    for k in range(6):
        z[1 + k] = nu[k]
        z[7 + k] = abs(nu[k])
    z[13], z[14] = fins[0], fins[1]
    for i in range(6):
        acc = 0.0
        for j in range(start[6 * vehicle + i], start[6 * vehicle + i + 1]):
            acc += values[j] * (z[factors[0, j]] * z[factors[1, j]] * z[factors[2, j]])
        out[i] = acc


# columns of the marine effects table m_fx (one row per marine vehicle)
(FX_WAVES, FX_WIND, FX_INFLOW, FX_FINS, FX_PRESSURE, FX_AREA_F, FX_AREA_L, FX_LENGTH, FX_CX, FX_CY,
 FX_CN, FX_RUDDER_C, FX_RUDDER_X, FX_STERN_C, FX_STERN_X, FX_CLA, FX_STALL, FX_BLEND, FX_ASPECT,
 FX_OSWALD, FX_V0, FX_V1, FX_F0, FX_F1, FX_S0, FX_S1, N_FX) = range(27)
# columns of the propeller inflow table p_fx
PX_DIAMETER, PX_WAKE, PX_J0_THRUST, PX_J0_TORQUE, N_PX = range(5)


@njit(cache=True, error_model="numpy")
def _wave_mean(pos, rm, s0, s1, samples, t, waves, wave_depth, wv, mean):
    """mean (8,) = the wave state (sea.wave_at's layout) at the body origin pos (3,) (s0 == s1)
    or averaged over the hull's sample points samples[s0:s1] (x, y, z body frame, weight) of a
    body at pos with attitude rm (9,: the rotation body to world, row by row)."""
    if s0 == s1:
        sea.wave_at(pos[0], pos[1], pos[2], t, waves[0], waves[1], waves[2],
                    waves[3], waves[4], waves[5], wave_depth, mean)
        return
    mean[:] = 0.0
    for j in range(s0, s1):
        p = samples[j]
        x = pos[0] + rm[0] * p[0] + rm[1] * p[1] + rm[2] * p[2]
        y = pos[1] + rm[3] * p[0] + rm[4] * p[1] + rm[5] * p[2]
        z = pos[2] + rm[6] * p[0] + rm[7] * p[1] + rm[8] * p[2]
        sea.wave_at(x, y, z, t, waves[0], waves[1], waves[2], waves[3], waves[4], waves[5],
                    wave_depth, wv)
        for c in range(8):
            mean[c] += p[3] * wv[c]


@njit(cache=True, error_model="numpy")
def _table_moments(i, height, roll, pitch, flat, table_shape, base0, h0, inv_dh, roll_grid,
                   pitch_grid, deep, vs):
    """vs (4,) = (V, S) of vehicle i's hull table at a height above the surface and attitude."""
    if height <= h0[i] and deep[i, 0] == deep[i, 0]:
        vs[:] = deep[i]  # below the table: the hull is wet whatever its attitude
    else:
        hydrostatic_lookup(flat, table_shape, base0[i], h0[i], inv_dh[i], roll_grid,
                           pitch_grid, height, roll, pitch, vs)


@njit(cache=True, error_model="numpy")
def _hull_sea_at(i, te, pos, R, row, d_at, k_at, col, prop_vehicle, prop_pos, prop_sea, m_fx,
                 waves, wave_depth, crest, slope, samples, hull_verts, hull_faces, head, grids,
                 nodes, flat, table_shape, base0, h0, inv_dh, roll_grid, pitch_grid, deep, rho, g,
                 rm, vs, hp, wv, poly):
    """row[k_at:k_at + 8] = the waves' mean state over hull i's wetted surface, and
    row[d_at:d_at + 6] = the wave pressure's wrench on its mesh (sea.hull_pressure) less the
    hydrostatic table's at the same height above that mean surface, prop_sea[p, col] = the
    elevation (m) over each of its propellers p, with the hull at pos (3,), attitude R (3, 3)
    and time te (s). rm (9,) is scratch."""
    for r in range(3):
        for c in range(3):
            rm[3 * r + c] = R[r, c]
    for p in range(prop_vehicle.shape[0]):
        if prop_vehicle[p] == i:
            q = prop_pos[p]
            prop_sea[p, col] = sea.elevation(
                pos[0] + rm[0] * q[0] + rm[1] * q[1] + rm[2] * q[2],
                pos[1] + rm[3] * q[0] + rm[4] * q[1] + rm[5] * q[2], te,
                waves[0], waves[1], waves[2], waves[3], waves[4], waves[5])
    mean = row[k_at:k_at + 8]
    _wave_mean(pos, rm, int(m_fx[i, FX_S0]), int(m_fx[i, FX_S1]), samples, te, waves, wave_depth,
               wv, mean)
    hp[:] = 0.0
    v0, v1 = int(m_fx[i, FX_V0]), int(m_fx[i, FX_V1])
    f0, f1 = int(m_fx[i, FX_F0]), int(m_fx[i, FX_F1])
    sea.hull_pressure(hull_verts[v0:v1], hull_faces[f0:f1], grids[i], pos, R, te,
                      waves[0], waves[1], waves[2], waves[3], waves[4], waves[5],
                      wave_depth, crest, slope, rho, g, head[v0:v1], nodes, poly, hp)
    up0, up1, up2 = R[2, 0], R[2, 1], R[2, 2]
    _table_moments(i, pos[2] - mean[sea.ETA], math.atan2(up1, up2),
                   math.asin(min(max(-up0, -1.0), 1.0)), flat, table_shape, base0, h0, inv_dh,
                   roll_grid, pitch_grid, deep, vs)
    rg = rho * g
    row[d_at] = hp[0] - rg * vs[0] * up0
    row[d_at + 1] = hp[1] - rg * vs[0] * up1
    row[d_at + 2] = hp[2] - rg * vs[0] * up2
    row[d_at + 3] = hp[3] - rg * (vs[2] * up2 - vs[3] * up1)
    row[d_at + 4] = hp[4] - rg * (vs[3] * up0 - vs[1] * up2)
    row[d_at + 5] = hp[5] - rg * (vs[1] * up1 - vs[2] * up0)


@njit(cache=True, error_model="numpy")
def _update_hull_sea(i, t, dt, error, xpos, xmat, qvel, body, dof, sea_rows, prop_vehicle,
                     prop_pos, prop_sea, m_fx, waves,
                     wave_depth, crest, slope, samples, hull_verts, hull_faces, head, grids, nodes,
                     flat, table_shape, base0, h0, inv_dh, roll_grid, pitch_grid, deep, rho, g,
                     scratch):
    """Keeps hull i's row of sea_rows (sea.SEA_* layout), and its propellers' rows of prop_sea
    (the elevation over each at t0 and t1), bracketing t: at the first call, after
    the clock went back or jumped beyond the next instant, both instants are evaluated anew (t0
    = t at the current pose); when t reaches t1 the later instant becomes the earlier one and
    the next is evaluated at the pose predicted from the current position, velocity and body
    rates (constant over the interval, sea.update_interval from the current speed)."""
    row = sea_rows[i]
    t0, t1 = row[sea.SEA_T0], row[sea.SEA_T1]
    fresh = row[sea.SEA_VALID] == 0.0 or t < t0 - 1e-9 * dt or t > 2 * t1 - t0
    if not fresh and t < t1 - 1e-6 * dt:
        return
    b, a = body[i], dof[i]
    R, pos, w = scratch[0:9].reshape((3, 3)), scratch[9:12], scratch[12:15]
    rm, vs, hp, wv = scratch[30:39], scratch[20:24], scratch[105:111], scratch[81:89]
    poly = scratch[89:105].reshape((4, 4))
    R0 = xmat[b].reshape((3, 3))
    args = (prop_vehicle, prop_pos, prop_sea, m_fx, waves, wave_depth, crest, slope, samples,
            hull_verts, hull_faces, head, grids, nodes, flat, table_shape, base0, h0, inv_dh,
            roll_grid, pitch_grid, deep, rho, g, rm, vs, hp, wv, poly)
    if fresh:
        _hull_sea_at(i, t, xpos[b], R0, row, sea.SEA_D0, sea.SEA_K0, 0, *args)
        row[sea.SEA_T0] = t
    else:
        row[sea.SEA_D0:sea.SEA_D0 + 6] = row[sea.SEA_D1:sea.SEA_D1 + 6]
        row[sea.SEA_K0:sea.SEA_K0 + 8] = row[sea.SEA_K1:sea.SEA_K1 + 8]
        for p in range(prop_vehicle.shape[0]):
            if prop_vehicle[p] == i:
                prop_sea[p, 0] = prop_sea[p, 1]
        row[sea.SEA_T0] = t1
    speed = math.hypot(qvel[a], qvel[a + 1])
    row[sea.SEA_T1] = row[sea.SEA_T0] + sea.update_interval(speed, dt, error, waves[0], waves[1],
                                                            waves[2])
    lead = row[sea.SEA_T1] - t
    for c in range(3):
        pos[c] = xpos[b, c] + qvel[a + c] * lead
        w[c] = qvel[a + 3 + c]
    sea.rotate_ahead(R0, w, lead, R)
    _hull_sea_at(i, row[sea.SEA_T1], pos, R, row, sea.SEA_D1, sea.SEA_K1, 1, *args)
    row[sea.SEA_VALID] = 1.0


@njit(cache=True, error_model="numpy")
def _relative_velocities(xpos, xmat, qvel, body, dof, m_fx, current_uniform, current_depths,
                         current_velocities, waves, wave_depth, samples, t, sea_rows, sea_error,
                         nu_all, acc_all, eta_all, cur, wv, mean):
    """nu_all (n, 6) = body velocity relative to the water (current and, where a vehicle feels
    the waves, their orbital velocity: at its origin, or for a surface hull averaged over its
    wetted surface, strip theory with equal sections); acc_all (n, 3) the waves' acceleration
    likewise (body frame), eta_all (n,) the elevation there. A surface hull on the update
    schedule (sea_error > 0) takes that mean interpolated between its rows' instants."""
    for i in range(body.shape[0]):
        b, a = body[i], dof[i]
        _current_at(-xpos[b, 2], current_uniform, current_depths, current_velocities, cur)
        acc_all[i, :] = 0.0
        eta_all[i] = 0.0
        if m_fx[i, FX_WAVES] != 0.0 and waves.shape[1] > 0:
            if sea_error > 0.0 and m_fx[i, FX_PRESSURE] != 0.0:
                row = sea_rows[i]
                f = sea.update_fraction(row, t)
                for c in range(8):
                    mean[c] = (1.0 - f) * row[sea.SEA_K0 + c] + f * row[sea.SEA_K1 + c]
            else:
                _wave_mean(xpos[b], xmat[b], int(m_fx[i, FX_S0]), int(m_fx[i, FX_S1]), samples,
                           t, waves, wave_depth, wv, mean)
            eta_all[i] = mean[sea.ETA]
            for c in range(3):
                cur[c] += mean[sea.VEL + c]
            for c in range(3):
                acc_all[i, c] = (xmat[b, c] * mean[sea.ACC] + xmat[b, 3 + c] * mean[sea.ACC + 1]
                                 + xmat[b, 6 + c] * mean[sea.ACC + 2])
        for c in range(3):
            nu_all[i, c] = (xmat[b, c] * (qvel[a] - cur[0]) + xmat[b, 3 + c] * (qvel[a + 1] - cur[1])
                            + xmat[b, 6 + c] * (qvel[a + 2] - cur[2]))
            nu_all[i, 3 + c] = qvel[a + 3 + c]


@njit(cache=True, error_model="numpy")
def _propellers(t, xpos, xmat, act, body, nu_all, m_fx, prop_vehicle, prop_act, prop_pos, prop_unit,
                prop_torque_unit, prop_kpos, prop_kneg, prop_kq, p_fx, waves, sea_rows, prop_sea,
                on_schedule, props):
    """props (n, 6) = each vehicle's propeller wrench: T = k n|n| (or K_T(J) with the inflow
    along the shaft where the vehicle feels it), zero for a propeller out of the water (above
    the mean surface, or above the wave surface where the vehicle feels the waves: for a hull
    on the update schedule, its propellers' elevations interpolated between the instants)."""
    props[:] = 0.0
    for p in range(prop_vehicle.shape[0]):
        i = prop_vehicle[p]
        b = body[i]
        x, y, s = _world_point(xpos, xmat, b, prop_pos[p, 0], prop_pos[p, 1], prop_pos[p, 2])
        if on_schedule and m_fx[i, FX_PRESSURE] != 0.0:
            f = sea.update_fraction(sea_rows[i], t)
            s -= (1.0 - f) * prop_sea[p, 0] + f * prop_sea[p, 1]
        elif m_fx[i, FX_WAVES] != 0.0 and waves.shape[1] > 0:
            s -= sea.elevation(x, y, t, waves[0], waves[1], waves[2], waves[3], waves[4], waves[5])
        if s >= 0.0:  # the propeller is out of the water
            continue
        rev = act[prop_act[p]]
        kt = prop_kpos[p] if rev >= 0 else prop_kneg[p]
        if m_fx[i, FX_INFLOW] != 0.0:
            om0, om1, om2 = nu_all[i, 3], nu_all[i, 4], nu_all[i, 5]
            r0, r1, r2 = prop_pos[p, 0], prop_pos[p, 1], prop_pos[p, 2]
            ua = ((nu_all[i, 0] + om1 * r2 - om2 * r1) * prop_unit[p, 0]
                  + (nu_all[i, 1] + om2 * r0 - om0 * r2) * prop_unit[p, 1]
                  + (nu_all[i, 2] + om0 * r1 - om1 * r0) * prop_unit[p, 2])
            d, w = p_fx[p, PX_DIAMETER], p_fx[p, PX_WAKE]
            thrust = fx.propeller_thrust(kt, rev, ua, d, w, p_fx[p, PX_J0_THRUST])
            torque = math.copysign(1.0, prop_kq[p]) * fx.propeller_thrust(
                abs(prop_kq[p]), rev, ua, d, w, p_fx[p, PX_J0_TORQUE])
        else:
            nn = rev * abs(rev)
            thrust = kt * nn
            torque = prop_kq[p] * nn
        for k in range(6):
            props[i, k] += thrust * prop_unit[p, k] + torque * prop_torque_unit[p, k]


@njit(cache=True, error_model="numpy")
def _fins_and_wind(i, nu, fins, m_fx, R, qvel, a, wind, air_density, wet, w):
    """Adds to w (6,) the stalling fins' lift and induced drag (times the wet fraction) and the
    wind on the hull of vehicle i (its linear velocity at qvel[a:a + 3]), where it feels them
    (FRD formulas, FLU result)."""
    if m_fx[i, FX_FINS] != 0.0:
        u, v, ww, q, r = nu[0], -nu[1], -nu[2], -nu[4], -nu[5]  # FRD
        cla, stall, blend = m_fx[i, FX_CLA], m_fx[i, FX_STALL], m_fx[i, FX_BLEND]
        ar, e = m_fx[i, FX_ASPECT], m_fx[i, FX_OSWALD]
        xr, xs = m_fx[i, FX_RUDDER_X], m_fx[i, FX_STERN_X]
        fxr, fy = fx.fin_force(m_fx[i, FX_RUDDER_C], u, v + xr * r, fins[0], cla, stall, blend, ar, e)
        fxs, fz = fx.fin_force(m_fx[i, FX_STERN_C], u, ww - xs * q, fins[1], cla, stall, blend, ar, e)
        w[0] += wet * (fxr + fxs)
        w[1] -= wet * fy
        w[2] -= wet * fz
        w[4] += wet * xs * fz  # M_frd = -x_s F_z, M_flu = -M_frd
        w[5] -= wet * xr * fy  # N_frd = x_r F_y
    if m_fx[i, FX_WIND] != 0.0:
        a0, a1, a2 = qvel[a] - wind[0], qvel[a + 1] - wind[1], qvel[a + 2] - wind[2]
        vb0 = R[0, 0] * a0 + R[1, 0] * a1 + R[2, 0] * a2  # air-relative velocity, body FLU
        vb1 = R[0, 1] * a0 + R[1, 1] * a1 + R[2, 1] * a2
        X, Y, N = fx.hull_wind(vb0, -vb1, air_density, m_fx[i, FX_AREA_F], m_fx[i, FX_AREA_L],
                               m_fx[i, FX_LENGTH], m_fx[i, FX_CX], m_fx[i, FX_CY], m_fx[i, FX_CN])
        w[0] += X
        w[1] -= Y
        w[5] -= N


@njit(cache=True, error_model="numpy")
def marine_wrench(t, xpos, xmat, qvel, act, M, wrench, world_index, body, dof,
                  c_start, c_factors, c_value, MA, volume_scale, wet_volume, fin_act, M_addr,
                  prop_vehicle, prop_act, prop_pos, prop_unit, prop_torque_unit,
                  prop_kpos, prop_kneg, prop_kq,
                  flat, table_shape, base0, h0, inv_dh, roll_grid, pitch_grid, deep,
                  rho, g, current_uniform, current_depths, current_velocities,
                  m_fx, p_fx, waves, wave_depth, crest, slope, hull_verts, hull_faces, head, samples,
                  grids, nodes, wind, air_density, sea_rows, prop_sea, sea_error, dt, scratch):
    """Adds each marine vehicle's body wrench to ``wrench[world_index[i]]`` and its added mass
    (times the wet fraction) to ``M`` (MuJoCo's sparse ``d.M``, factored afterwards).
    deep (N, 4): (V, S) of the whole hull, used below the table's lowest height (where the table
    holds those values at every attitude), NaN where the table does not. m_fx, p_fx: the
    switchable effects of each vehicle and propeller (columns FX_*, PX_*); waves (6, K): the
    sea's components (amplitude, omega, k, cos, sin, phase), crest and slope their sums of |a| and
    |a| k (m, 1), wind (3,) m/s; grids (N, 6) the
    pressure grid of each hull (sea.hull_pressure), nodes its scratch; sea_rows (N, sea.N_SEA)
    each hull's wave terms at its last two update instants and prop_sea (P, 2) the elevation over
    its propellers then, sea_error the interpolation's
    tolerance (sea.update_interval; 0: the waves on every hull evaluated at every call), dt the
    physics step (s).
    scratch: at least 128 + 16 N floats."""
    n = body.shape[0]
    R = scratch[0:9].reshape((3, 3))
    cur, fins, vs, tau = scratch[15:18], scratch[18:20], scratch[20:24], scratch[24:30]
    z, G, wv = scratch[30:45], scratch[45:81].reshape((6, 6)), scratch[81:89]
    poly = scratch[89:105].reshape((4, 4))
    hp, mean = scratch[105:111], scratch[115:123]
    props = scratch[128:128 + 6 * n].reshape((n, 6))
    nu_all = scratch[128 + 6 * n:128 + 12 * n].reshape((n, 6))
    acc_all = scratch[128 + 12 * n:128 + 15 * n].reshape((n, 3))
    eta_all = scratch[128 + 15 * n:128 + 16 * n]
    on_schedule = sea_error > 0.0 and waves.shape[1] > 0
    for i in range(n if on_schedule else 0):
        if m_fx[i, FX_PRESSURE] != 0.0:
            _update_hull_sea(i, t, dt, sea_error, xpos, xmat, qvel, body, dof, sea_rows,
                             prop_vehicle, prop_pos, prop_sea, m_fx, waves, wave_depth, crest,
                             slope, samples, hull_verts, hull_faces, head, grids, nodes, flat,
                             table_shape, base0, h0, inv_dh, roll_grid, pitch_grid, deep, rho, g,
                             scratch)
    _relative_velocities(xpos, xmat, qvel, body, dof, m_fx, current_uniform, current_depths,
                         current_velocities, waves, wave_depth, samples, t, sea_rows,
                         sea_error if on_schedule else 0.0, nu_all, acc_all, eta_all, cur, wv,
                         mean)
    if prop_vehicle.shape[0]:
        _propellers(t, xpos, xmat, act, body, nu_all, m_fx, prop_vehicle, prop_act, prop_pos,
                    prop_unit, prop_torque_unit, prop_kpos, prop_kneg, prop_kq, p_fx, waves,
                    sea_rows, prop_sea, on_schedule, props)
    else:
        props[:] = 0.0
    for i in range(n):
        b, a = body[i], dof[i]
        for r in range(3):
            for c in range(3):
                R[r, c] = xmat[b, 3 * r + c]
        nu = nu_all[i]
        up0, up1, up2 = R[2, 0], R[2, 1], R[2, 2]  # world up-axis in body coordinates
        roll = math.atan2(up1, up2)
        pitch = math.asin(min(max(-up0, -1.0), 1.0))
        height = xpos[b, 2] - eta_all[i]  # above the local surface (the mean one in calm water)
        _table_moments(i, height, roll, pitch, flat, table_shape, base0, h0, inv_dh, roll_grid,
                       pitch_grid, deep, vs)
        V = vs[0] * volume_scale[i]
        Sx, Sy, Sz = vs[1] * volume_scale[i], vs[2] * volume_scale[i], vs[3] * volume_scale[i]
        wet = min(max(V / wet_volume[i], 0.0), 1.0)
        for k in range(2):
            fins[k] = act[fin_act[i, k]] if fin_act[i, k] >= 0 else 0.0
        _polynomial(c_start, i, c_factors, c_value, nu, fins, z, tau)
        rg = rho * g
        w = wrench[world_index[i]]
        for k in range(6):
            w[k] += wet * tau[k] + props[i, k]
        if m_fx[i, FX_PRESSURE] != 0.0 and on_schedule:
            # the table's hydrostatics now, the mesh's correction interpolated (_update_hull_sea)
            row = sea_rows[i]
            f = sea.update_fraction(row, t)
            w[0] += rg * V * up0
            w[1] += rg * V * up1
            w[2] += rg * V * up2
            w[3] += rg * (Sy * up2 - Sz * up1)
            w[4] += rg * (Sz * up0 - Sx * up2)
            w[5] += rg * (Sx * up1 - Sy * up0)
            for k in range(6):
                w[k] += volume_scale[i] * ((1.0 - f) * row[sea.SEA_D0 + k] + f * row[sea.SEA_D1 + k])
        elif m_fx[i, FX_PRESSURE] != 0.0:  # hydrostatics and Froude-Krylov on the hull mesh
            hp[:] = 0.0
            v0, v1 = int(m_fx[i, FX_V0]), int(m_fx[i, FX_V1])
            f0, f1 = int(m_fx[i, FX_F0]), int(m_fx[i, FX_F1])
            sea.hull_pressure(hull_verts[v0:v1], hull_faces[f0:f1], grids[i], xpos[b], R, t,
                              waves[0], waves[1], waves[2], waves[3], waves[4], waves[5],
                              wave_depth, crest, slope, rho, g, head[v0:v1], nodes, poly, hp)
            for k in range(6):
                w[k] += volume_scale[i] * hp[k]
        else:
            w[0] += rg * V * up0 + rho * V * acc_all[i, 0]  # buoyancy; FK of a small body
            w[1] += rg * V * up1 + rho * V * acc_all[i, 1]
            w[2] += rg * V * up2 + rho * V * acc_all[i, 2]
            w[3] += rg * (Sy * up2 - Sz * up1)
            w[4] += rg * (Sz * up0 - Sx * up2)
            w[5] += rg * (Sx * up1 - Sy * up0)
        if m_fx[i, FX_WAVES] != 0.0:  # diffraction: the added mass times the water's acceleration
            for r in range(6):
                w[r] += wet * (MA[i, r, 0] * acc_all[i, 0] + MA[i, r, 1] * acc_all[i, 1]
                               + MA[i, r, 2] * acc_all[i, 2])
        if m_fx[i, FX_FINS] != 0.0 or m_fx[i, FX_WIND] != 0.0:
            _fins_and_wind(i, nu, fins, m_fx, R, qvel, a, wind, air_density, wet, w)
        _add_mass(M, M_addr[i], MA[i], wet, R, G)


@njit(cache=True, error_model="numpy")
def _add_mass(M, addr, MA, wet, R, RA):
    """M[addr] += lower triangle of T (wet M_A) T^T, T = blockdiag(R, I): the free joint's
    velocity is [v_world; omega_body], so the blocks are R A11 R^T, A21 R^T and A22
    (:func:`swarm_sim.physics.hydrodynamics.added_mass_generalized`). ``addr`` lists the 21
    entries row by row ((0,0), (1,0), (1,1), (2,0) ...); RA (3, 3) is scratch for R A11."""
    for r in range(3):
        for c in range(3):
            RA[r, c] = R[r, 0] * MA[0, c] + R[r, 1] * MA[1, c] + R[r, 2] * MA[2, c]
    k = 0
    for r in range(6):
        for c in range(r + 1):
            if r < 3:  # R A11 R^T
                g = RA[r, 0] * R[c, 0] + RA[r, 1] * R[c, 1] + RA[r, 2] * R[c, 2]
            elif c < 3:  # A21 R^T
                g = MA[r, 0] * R[c, 0] + MA[r, 1] * R[c, 1] + MA[r, 2] * R[c, 2]
            else:
                g = MA[r, c]
            M[addr[k]] += wet * g
            k += 1


@njit(cache=True, error_model="numpy")
def quadrotor_wrench(t, dt, xpos, xmat, qvel, act, ctrl, wrench, world_index, body, dof,
                     B, rotor_act, rotor_ctrl, rotor_axis, c_rotor, drag_area, angular_drag,
                     wreck_volume, wreck_height, water_damping, water_angular, mass, inertia,
                     crashed, impact_time, impact_velocity,
                     air_density, rho, g, wind, scratch):
    """Adds each quadrotor's body wrench to ``wrench[world_index[j]]``; a vehicle whose origin
    reaches z < 0 is marked crashed (impact time and velocity kept) and its rotors forced off.
    wind (3,): the wind now (m/s, :func:`wind_at`). scratch: at least 32 floats."""
    v, vb, om = scratch[3:6], scratch[6:9], scratch[9:13]
    R = scratch[16:25].reshape((3, 3))
    for j in range(body.shape[0]):
        b, a = body[j], dof[j]
        if xpos[b, 2] < 0.0 and not crashed[j]:
            crashed[j] = True
            impact_time[j] = t
            for k in range(3):
                impact_velocity[j, k] = qvel[a + k]
        for r in range(3):
            for c in range(3):
                R[r, c] = xmat[b, 3 * r + c]
        total = 0.0
        for k in range(4):
            if crashed[j]:
                ctrl[rotor_ctrl[j, k]] = 0.0
                om[k] = 0.0
            else:
                om[k] = act[rotor_act[j, k]]
            total += om[k]
        for c in range(3):
            v[c] = (R[0, c] * (qvel[a] - wind[0]) + R[1, c] * (qvel[a + 1] - wind[1])
                    + R[2, c] * (qvel[a + 2] - wind[2]))
        along = v[0] * rotor_axis[j, 0] + v[1] * rotor_axis[j, 1] + v[2] * rotor_axis[j, 2]
        w = wrench[world_index[j]]
        for i in range(6):
            acc = 0.0
            for k in range(4):
                acc += B[j, i, k] * (om[k] * om[k])
            w[i] += acc
        for c in range(3):
            w[c] += (-(c_rotor[j] * total) * (v[c] - along * rotor_axis[j, c])
                     - 0.5 * air_density * drag_area[j, c] * abs(v[c]) * v[c])
            w[3 + c] += -angular_drag[j, c] * qvel[a + 3 + c]
        if crashed[j]:
            _wreck(w, j, xpos[b, 2], R, qvel[a:a + 6], dt, wreck_volume, wreck_height,
                   water_damping, water_angular, drag_area, mass, inertia, rho, g, vb)


# columns of the quadrotor effects table q_fx
QX_DOWNWASH, QX_GROUND, QX_WAVES, QX_RADIUS, QX_C1, QX_C2, QX_C3, N_QX = range(8)
# columns of the decks table m_deck (a rectangle on each marine vehicle a rotor can be over)
DK_HAS, DK_X, DK_Y, DK_TOP, DK_HALF_L, DK_HALF_W, N_DK = range(7)


@njit(cache=True, error_model="numpy")
def _surface_below(x, y, z, t, waves_on, waves, m_body, m_deck, xpos, xmat):
    """Height (m) of the point (x, y, z) above what is under it: the water (its wave surface
    where the drone feels the waves) or the deck rectangle of a vessel it is over."""
    h = z
    if waves_on and waves.shape[1] > 0:
        h = z - sea.elevation(x, y, t, waves[0], waves[1], waves[2], waves[3], waves[4], waves[5])
    for m in range(m_body.shape[0]):
        if m_deck[m, DK_HAS] == 0.0:
            continue
        b = m_body[m]
        dx, dy, dz = x - xpos[b, 0], y - xpos[b, 1], z - xpos[b, 2]
        lx = xmat[b, 0] * dx + xmat[b, 3] * dy + xmat[b, 6] * dz  # the point in the vessel's frame
        ly = xmat[b, 1] * dx + xmat[b, 4] * dy + xmat[b, 7] * dz
        if (abs(lx - m_deck[m, DK_X]) > m_deck[m, DK_HALF_L]
                or abs(ly - m_deck[m, DK_Y]) > m_deck[m, DK_HALF_W]):
            continue
        deck_z = xpos[b, 2] + xmat[b, 6] * lx + xmat[b, 7] * ly + xmat[b, 8] * m_deck[m, DK_TOP]
        if z > deck_z:
            h = min(h, z - deck_z)
    return h


@njit(cache=True, error_model="numpy")
def rotor_interactions(t, xpos, xmat, act, wrench, world_force, world_index, body, crashed,
                       rotor_act, rotor_pos, rotor_axes, k_f, q_fx, waves, m_body, m_deck):
    """Adds the other drones' downwash (world -z force) and the ground / deck effect (extra
    thrust along each rotor's axis, times the Cheeseman-Bennett factor - 1) where a drone
    feels them."""
    nq = body.shape[0]
    for j in range(nq):
        if crashed[j]:
            continue
        b = body[j]
        w = wrench[world_index[j]]
        if q_fx[j, QX_DOWNWASH] != 0.0:
            for i in range(nq):
                if i == j or crashed[i] or q_fx[i, QX_C1] == 0.0:
                    continue  # itself, a wreck, or a drone whose model has no wake model
                bi = body[i]
                dz = xpos[bi, 2] - xpos[b, 2]
                if dz <= 0.0:
                    continue  # not above: no wake here
                thrust = 0.0
                for k in range(4):
                    thrust += k_f[i] * act[rotor_act[i, k]] ** 2
                dxy = math.hypot(xpos[bi, 0] - xpos[b, 0], xpos[bi, 1] - xpos[b, 1])
                world_force[world_index[j], 2] -= fx.downwash(
                    dz, dxy, q_fx[i, QX_RADIUS], q_fx[i, QX_C1], q_fx[i, QX_C2], q_fx[i, QX_C3], thrust)
        if q_fx[j, QX_GROUND] != 0.0 and xmat[b, 8] > 0.5:  # upright within 60 deg
            for k in range(4):
                r0, r1, r2 = rotor_pos[j, k, 0], rotor_pos[j, k, 1], rotor_pos[j, k, 2]
                x, y, z = _world_point(xpos, xmat, b, r0, r1, r2)
                h = _surface_below(x, y, z, t, q_fx[j, QX_WAVES] != 0.0, waves, m_body, m_deck, xpos, xmat)
                extra = k_f[j] * act[rotor_act[j, k]] ** 2 * (fx.ground_factor(h, q_fx[j, QX_RADIUS]) - 1.0)
                a0, a1, a2 = (rotor_axes[j, k, 0] * extra, rotor_axes[j, k, 1] * extra,
                              rotor_axes[j, k, 2] * extra)
                w[0] += a0
                w[1] += a1
                w[2] += a2
                w[3] += r1 * a2 - r2 * a1
                w[4] += r2 * a0 - r0 * a2
                w[5] += r0 * a1 - r1 * a0


@njit(cache=True, error_model="numpy")
def _wreck(w, j, z, R, vel, dt, wreck_volume, wreck_height, water_damping, water_angular,
           drag_area, mass, inertia, rho, g, vb):
    """Buoyancy rho g V f, water drag and damping of a ditched vehicle (each capped at
    m |v| / dt so an explicit step cannot reverse the motion)."""
    h = wreck_height[j]
    f = min(max((0.5 * h - z) / h, 0.0), 1.0)  # submerged fraction of the slab
    for c in range(3):
        vb[c] = R[0, c] * vel[0] + R[1, c] * vel[1] + R[2, c] * vel[2]
    for c in range(3):
        drag = -(0.5 * rho * drag_area[j, c] * abs(vb[c]) + water_damping[j]) * vb[c]
        cap = mass[j] * abs(vb[c]) / dt
        drag = math.copysign(min(abs(drag), cap), drag) if drag != 0.0 else 0.0
        w[c] += rho * g * wreck_volume[j] * f * R[2, c] + f * drag
        om = vel[3 + c]
        tq = -water_angular[j] * om
        cap = inertia[j, c] * abs(om) / dt
        tq = math.copysign(min(abs(tq), cap), tq) if tq != 0.0 else 0.0
        w[3 + c] += f * tq


@njit(cache=True, error_model="numpy")
def disturbance_wrench(t, wrench, world_force, kind, frame, start, end, period, phase,
                       interval, amplitude, mask, draw_base, draws, status):
    """Adds the disturbances active at t to the body wrench (N, 6) and world force (N, 3):
    amplitude, amplitude sin(2 pi t / period + phase), or amplitude times the draw of the
    current interval. A draw outside the prepared window sets status[0] = 1 (a bug)."""
    n = wrench.shape[0]
    for k in range(kind.shape[0]):
        if t < start[k] or t > end[k]:
            continue
        if kind[k] == CONSTANT:
            scale = 1.0
        elif kind[k] == SINUSOIDAL:
            scale = math.sin(2 * np.pi * t / period[k] + phase[k])
        else:
            idx = int((t - start[k]) // interval[k]) - draw_base[k]
            if idx < 0 or idx >= draws.shape[1]:
                status[0] = 1
                continue
        for i in range(n):
            if mask[k, i] == 0.0:
                continue
            for c in range(6):
                if kind[k] == RANDOM:
                    val = amplitude[k, c] * draws[k, idx, i, c]
                else:
                    val = amplitude[k, c] * scale
                if frame[k] == WORLD and c < 3:
                    world_force[i, c] += val
                else:
                    wrench[i, c] += val


@njit(cache=True, error_model="numpy")
def apply_wrench(wrench, world_force, xmat, body, dof, qfrc):
    """qfrc_passive += [R f_body + f_world; tau_body] per vehicle (free joint: world-frame force,
    body-frame torque)."""
    for i in range(body.shape[0]):
        b, a = body[i], dof[i]
        for r in range(3):
            qfrc[a + r] += (xmat[b, 3 * r] * wrench[i, 0] + xmat[b, 3 * r + 1] * wrench[i, 1]
                            + xmat[b, 3 * r + 2] * wrench[i, 2] + world_force[i, r])
            qfrc[a + 3 + r] += wrench[i, 3 + r]
