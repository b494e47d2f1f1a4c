"""The compiled row loop of seed 004's law (:mod:`swarm_sim.controllers.pigeon_swarm`): one
tick of PHOAP, FTFCP and the ACSL for every row of a group, in the order of operations of the
module's equations (its docstring), each sum over neighbours or points taken in their order.
Its parts (the potential's push, the approach braking, the thrust's attitude, the terminal
sliding-mode formation, Levant's differentiator, the ACSL torque) are compiled functions of
their own, which the module's per-part classes call too (tested on their own)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_sim.controllers.row_math import clamp

# the columns of pigeon_rows' gains, in this order
GAINS = ("leader_gain", "neighbour_gain", "neighbour_feedforward", "neighbour_filter",
         "leader_acceleration_estimate", "beta", "p_over_q", "k1", "k2", "rho", "kp", "kd",
         "catch_up_speed", "detection_radius", "eta", "safety_radius", "eta_neighbour",
         "repulsion_max", "body_radius", "min_formation_weight", "fade_radius", "k_brake",
         "max_speed_near", "max_speed", "k_q", "k_w", "c_q", "gamma", "sigma", "diff_L", "yaw",
         "max_tilt_deg", "max_acceleration", "max_total_acceleration", "mass", "gravity",
         "omega_max")
(LEADER_GAIN, NEIGHBOUR_GAIN, FEEDFORWARD, FILTER, ESTIMATE, BETA, PQ, K1, K2, RHO, KP, KD,
 CATCH_UP, DETECTION, ETA, SAFETY, ETA_NB, REP_MAX, BODY, MIN_WEIGHT, FADE, K_BRAKE, MAX_SPEED_NEAR,
 MAX_SPEED, K_Q, K_W, C_Q, GAMMA, SIGMA, DIFF_L, YAW, MAX_TILT, MAX_ACC, MAX_TOTAL, MASS, GRAVITY,
 OMEGA_MAX) = range(len(GAINS))
W_MAX = 6.0  # rad/s: the ACSL's command rate limit (AttitudeTracker's)
# the columns of pigeon_rows' signals
SIGNALS = ("attitude_error", "surface_norm", "acc_norm", "k_hat", "thrust", "obstacles_seen")


@njit(cache=True)
def _norm3(x, y, z):
    return math.sqrt(x * x + y * y + z * z)


@njit(cache=True)
def _sig(x, power):
    """|x|^power sgn(x)."""
    return abs(x) ** power * (1.0 if x > 0 else (-1.0 if x < 0 else 0.0))


@njit(cache=True)
def _clip3(a, limit):
    """a (3,) scaled down in place to at most ``limit`` in magnitude."""
    n = _norm3(a[0], a[1], a[2])
    if n > limit:
        f = limit / n
        a[0], a[1], a[2] = a[0] * f, a[1] * f, a[2] * f


@njit(cache=True)
def push(points, count, p, radius, eta, a_max, body, out):
    """Adds the potential gradients -grad U of the first ``count`` points (k, 3) within radius of
    the surface (module docstring; each term capped at a_max) to out (3,), m/s^2."""
    for k in range(count):
        r0, r1, r2 = p[0] - points[k, 0], p[1] - points[k, 1], p[2] - points[k, 2]
        dist = _norm3(r0, r1, r2)
        d = dist - body
        if d >= radius or dist < 1e-9:
            continue
        mag = a_max if d <= 1e-3 else min(eta * (1.0 / d - 1.0 / radius) / (d * d), a_max)
        out[0] += mag * r0 / dist
        out[1] += mag * r1 / dist
        out[2] += mag * r2 / dist


@njit(cache=True)
def brake(points, count, p, v, radius, gain, out):
    """Adds the braking -gain (1 - d/R) (v . n) n against each approach within radius to out."""
    for k in range(count):
        r0, r1, r2 = p[0] - points[k, 0], p[1] - points[k, 1], p[2] - points[k, 2]
        d = _norm3(r0, r1, r2)
        if d >= radius or d < 1e-9:
            continue
        n0, n1, n2 = r0 / d, r1 / d, r2 / d
        closing = v[0] * n0 + v[1] * n1 + v[2] * n2
        if closing < 0:
            f = gain * (1.0 - d / radius) * closing
            out[0] -= f * n0
            out[1] -= f * n1
            out[2] -= f * n2


@njit(cache=True)
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def attitude_from_thrust(F, yaw, q):
    """q [w, x, y, z] (w >= 0) whose body z-axis is along F with heading yaw (rad); the
    rotation [x y z] to a quaternion by Shepperd's method, normalised."""
    n = _norm3(F[0], F[1], F[2])
    z = np.array([F[0] / n, F[1] / n, F[2] / n])
    heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    y = np.empty(3)
    _cross(z, heading, y)
    if _norm3(y[0], y[1], y[2]) < 1e-9:  # thrust along the heading: any perpendicular
        if abs(z[2]) < 0.9:
            _cross(z, np.array([0.0, 0.0, 1.0]), y)
        else:
            y[0], y[1], y[2] = 0.0, 1.0, 0.0
    ny = _norm3(y[0], y[1], y[2])
    y[0], y[1], y[2] = y[0] / ny, y[1] / ny, y[2] / ny
    x = np.empty(3)
    _cross(y, z, x)
    R = np.empty((3, 3))
    for r in range(3):
        R[r, 0], R[r, 1], R[r, 2] = x[r], y[r], z[r]
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    case, best = 0, tr
    for k in range(3):
        if R[k, k] > best:
            case, best = k + 1, R[k, k]
    if case == 0:
        s = 2 * math.sqrt(1 + tr)
        q[0], q[1] = s / 4, (R[2, 1] - R[1, 2]) / s
        q[2], q[3] = (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s
    elif case == 1:
        s = 2 * math.sqrt(1 + R[0, 0] - R[1, 1] - R[2, 2])
        q[0], q[1] = (R[2, 1] - R[1, 2]) / s, s / 4
        q[2], q[3] = (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s
    elif case == 2:
        s = 2 * math.sqrt(1 + R[1, 1] - R[0, 0] - R[2, 2])
        q[0], q[1] = (R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s
        q[2], q[3] = s / 4, (R[1, 2] + R[2, 1]) / s
    else:
        s = 2 * math.sqrt(1 + R[2, 2] - R[0, 0] - R[1, 1])
        q[0], q[1] = (R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s
        q[2], q[3] = (R[1, 2] + R[2, 1]) / s, s / 4
    if q[0] < 0:
        for k in range(4):
            q[k] = -q[k]
    nq = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    for k in range(4):
        q[k] = q[k] / nq


@njit(cache=True)
def tsm_acceleration(e, v, degree, nb, beta, pq, k1, k2, rho):
    """(s, a) of one component of the FTFCP: the nonsingular terminal sliding surface
    s = e + sig(v)^(p/q) / beta of the lumped errors e (m), v (m/s) and the command
    a = (nb + w) / degree, w = -(beta q/p) sig(v)^(2 - p/q) - k1 s - k2 sig(s)^rho (m/s^2),
    nb = sum_j a_ij a_j + b_i a_L, degree = sum_j a_ij + b_i."""
    s = e + _sig(v, pq) / beta
    w = -(beta / pq) * _sig(v, 2.0 - pq) - k1 * s - k2 * _sig(s, rho)
    return s, (nb + w) / degree


@njit(cache=True)
def levant_step(z0, z1, f, L, dt):
    """One step of Levant's robust exact differentiator (second order; Levant 2003) of each
    component of f, in place: z0 -> f, z1 -> df/dt, L the Lipschitz constant of d^2f/dt^2
    (z0 NaN: it starts at f)."""
    if math.isnan(z0[0]):
        for c in range(f.shape[0]):
            z0[c] = f[c]
        return
    for c in range(f.shape[0]):
        err = z0[c] - f[c]
        sign_e = 1.0 if err > 0 else (-1.0 if err < 0 else 0.0)
        v0 = -1.5 * math.sqrt(L) * math.sqrt(abs(err)) * sign_e + z1[c]
        dz = z1[c] - v0
        z1[c] = z1[c] + dt * (-1.1 * L * (1.0 if dz > 0 else (-1.0 if dz < 0 else 0.0)))
        z0[c] = z0[c] + dt * v0


@njit(cache=True)
def acsl_torque(q, qc, w, J, k_q, k_w, c_q, gamma, sigma, w_max, k_hat, z0, z1, L, dt, torque, qe):
    """The ACSL (module docstring): qe (4,) = q_c^* (x) q for the attitude q and command qc
    ([w, x, y, z]), the command rate w_c = -(k_q + k_hat) sgn q_ev (at most w_max rad/s), its
    derivative by Levant's differentiator (z0, z1, L) and the torque (3,) N m =
    J (w_c_dot - k_w (w - w_c)) + w x J w - c_q sgn q_ev for body rates w (rad/s) and principal
    inertia J (kg m^2); returns k_hat after k_hat_dot = gamma |q_ev|^2 - sigma k_hat (>= 0)."""
    aw, ax, ay, az = qc[0], -qc[1], -qc[2], -qc[3]
    bw, bx, by, bz = q[0], q[1], q[2], q[3]
    qe[0] = aw * bw - ax * bx - ay * by - az * bz
    qe[1] = aw * bx + ax * bw + ay * bz - az * by
    qe[2] = aw * by - ax * bz + ay * bw + az * bx
    qe[3] = aw * bz + ax * by - ay * bx + az * bw
    sgn = 1.0 if qe[0] >= 0 else -1.0  # the shorter way round
    wc = np.array([clamp(-(k_q + k_hat) * sgn * qe[1 + c], -w_max, w_max) for c in range(3)])
    k_hat = max(k_hat + dt * (gamma * (qe[1] * qe[1] + qe[2] * qe[2] + qe[3] * qe[3])
                              - sigma * k_hat), 0.0)
    levant_step(z0, z1, wc, L, dt)
    Jw = np.array([J[0] * w[0], J[1] * w[1], J[2] * w[2]])
    gyro = np.empty(3)
    _cross(w, Jw, gyro)
    for c in range(3):
        torque[c] = J[c] * (z1[c] - k_w * (w[c] - wc[c])) + gyro[c] - c_q * sgn * qe[1 + c]
    return k_hat


@njit(cache=True)
def pigeon_rows(dt, leader_row, gains, offset, inertia, mixer, pos, vel, rpy, omega, valid, tp, tv, ta,
                obstacles, counts, near, near_counts, m_pos, m_vel, m_acc, m_off, m_est, m_weight,
                m_lead, m_count, hears_leader, acc, nb_filtered, leader_acc, k_hat, z0, z1, speeds,
                signals):
    """One tick for every row i: observations (N, 3); the target (valid, tp, tv, ta); the
    sensed obstacle points (N, K, 3) and other drones' near sides (N, J, 3), the first counts[i]
    and near_counts[i] of each row real; the messages heard, carried to now, m_* (N, M, ...)
    with m_count[i] per row in inbox order. Updates the law's state (acc, nb_filtered,
    leader_acc, k_hat, Levant's z0, z1: z0 NaN until a row's first tick) in place;
    writes the rotor speeds (N, 4, rad/s) and the SIGNALS columns (N, 6)."""
    for i in range(pos.shape[0]):
        g, p, v = gains[i], pos[i], vel[i]
        a = np.zeros(3)
        s_norm = 0.0
        if leader_row[i]:  # the leader's linear tracking law, then the obstacles' push
            if valid[i]:
                e = np.array([(g[KP] / g[KD]) * (tp[i, k] - p[k]) for k in range(3)])
                _clip3(e, g[CATCH_UP])
                for k in range(3):
                    a[k] = ta[i, k] + g[KD] * ((tv[i, k] + e[k]) - v[k])
            _clip3(a, g[MAX_ACC])
            push(obstacles[i], counts[i], p, g[DETECTION], g[ETA], g[REP_MAX], g[BODY], a)
        else:  # FTFCP on the lumped errors (the module's e_i, v_i), PHOAP on top
            d_i = offset[i]
            e, ve, nb = np.zeros(3), np.zeros(3), np.zeros(3)
            nbn, est = np.zeros(3), np.zeros(3)
            degree = 0.0
            for k in range(m_count[i]):
                w = m_weight[i, k]
                for c in range(3):
                    if m_lead[i, k]:
                        e[c] += w * (p[c] - d_i[c] - m_pos[i, k, c])
                        nb[c] += w * m_acc[i, k, c]
                        est[c] += w * m_acc[i, k, c]
                    else:
                        e[c] += w * ((p[c] - d_i[c]) - (m_pos[i, k, c] - m_off[i, k, c]))
                        nbn[c] += w * m_acc[i, k, c]
                        est[c] += w * m_est[i, k, c]
                    ve[c] += w * (v[c] - m_vel[i, k, c])
                degree += w
            if degree > 0:
                for c in range(3):
                    leader_acc[i, c] = est[c] / degree
                if g[ESTIMATE] != 0.0:  # neighbours taken to accelerate as the leader
                    scale = degree - g[LEADER_GAIN] * (1.0 if hears_leader[i] else 0.0)
                    for c in range(3):
                        nb[c] = nb[c] + scale * leader_acc[i, c]
                a_n = 1.0 - math.exp(-dt / g[FILTER]) if g[FILTER] > 0 else 1.0
                s = np.empty(3)
                for c in range(3):
                    nb_filtered[i, c] = nb_filtered[i, c] + a_n * (nbn[c] - nb_filtered[i, c])
                    nb[c] = nb[c] + g[FEEDFORWARD] * nb_filtered[i, c]
                    s[c], a[c] = tsm_acceleration(e[c], ve[c], degree, nb[c], g[BETA], g[PQ],
                                                  g[K1], g[K2], g[RHO])
                _clip3(a, g[MAX_ACC])
                speed = _norm3(v[0], v[1], v[2])  # the governor
                if speed > (g[MAX_SPEED_NEAR] if counts[i] > 0 else g[MAX_SPEED]):
                    along = (a[0] * v[0] + a[1] * v[1] + a[2] * v[2]) / speed
                    if along > 0:
                        for c in range(3):
                            a[c] = a[c] - along * v[c] / speed
                if counts[i] > 0:  # the formation pull fades near an obstacle
                    nearest = math.inf
                    for k in range(counts[i]):
                        d = _norm3(obstacles[i, k, 0] - p[0], obstacles[i, k, 1] - p[1],
                                   obstacles[i, k, 2] - p[2])
                        nearest = min(nearest, d)
                    f = min(max((nearest - g[BODY]) / g[FADE], g[MIN_WEIGHT]), 1.0)
                    for c in range(3):
                        a[c] = a[c] * f
                away = np.zeros(3)
                push(obstacles[i], counts[i], p, g[DETECTION], g[ETA], g[REP_MAX], g[BODY], away)
                brake(obstacles[i], counts[i], p, v, g[DETECTION], g[K_BRAKE], away)
                push(near[i], near_counts[i], p, g[SAFETY], g[ETA_NB], g[REP_MAX], g[BODY], away)
                for c in range(3):
                    a[c] = a[c] + away[c]
                s_norm = _norm3(s[0], s[1], s[2])
        _clip3(a, g[MAX_TOTAL])
        for c in range(3):
            acc[i, c] = a[c]
        m, gr = g[MASS], g[GRAVITY]  # the thrust vector, tilt-limited
        F = np.array([m * a[0], m * a[1], m * (a[2] + gr)])
        horiz, tilt_max = math.hypot(F[0], F[1]), math.tan(math.radians(g[MAX_TILT]))
        F[2] = max(F[2], 0.2 * m * gr)
        if horiz > tilt_max * F[2]:
            f = tilt_max * F[2] / horiz
            F[0], F[1] = F[0] * f, F[1] * f
        # the attitude q from roll, pitch, yaw (w >= 0) and the command q_c
        cf, sf = math.cos(rpy[i, 0] / 2), math.sin(rpy[i, 0] / 2)
        ct, st = math.cos(rpy[i, 1] / 2), math.sin(rpy[i, 1] / 2)
        cp, sp = math.cos(rpy[i, 2] / 2), math.sin(rpy[i, 2] / 2)
        q = np.array([cf * ct * cp + sf * st * sp, sf * ct * cp - cf * st * sp,
                      cf * st * cp + sf * ct * sp, cf * ct * sp - sf * st * cp])
        if q[0] < 0:
            q = -q
        qc = np.empty(4)
        attitude_from_thrust(F, g[YAW], qc)
        # ACSL: q_e = q_c^* (x) q, the adaptive command rate, Levant's derivative, the torque
        wrench, qe = np.empty(4), np.empty(4)
        k_hat[i] = acsl_torque(q, qc, omega[i], inertia[i], g[K_Q], g[K_W], g[C_Q], g[GAMMA],
                               g[SIGMA], W_MAX, k_hat[i], z0[i], z1[i], g[DIFF_L], dt,
                               wrench[1:], qe)
        qev = qe[1:]
        zb = (2 * (q[1] * q[3] + q[0] * q[2]), 2 * (q[2] * q[3] - q[0] * q[1]),
              1 - 2 * (q[1] * q[1] + q[2] * q[2]))  # the body z-axis in the world
        thrust = max(F[0] * zb[0] + F[1] * zb[1] + F[2] * zb[2], 0.0)
        wrench[0] = thrust
        top = g[OMEGA_MAX] * g[OMEGA_MAX]
        for r in range(mixer.shape[1]):
            w2 = 0.0
            for c in range(4):
                w2 += mixer[i, r, c] * wrench[c]
            speeds[i, r] = math.sqrt(min(max(w2, 0.0), top))
        sig = signals[i]
        sig[0] = 2.0 * math.asin(min(_norm3(qev[0], qev[1], qev[2]), 1.0))
        sig[1], sig[2], sig[3] = s_norm, _norm3(a[0], a[1], a[2]), k_hat[i]
        sig[4], sig[5] = thrust, float(counts[i])


# the columns of potential_rows' gains (seed 004's potential-field baseline), in this order
POTENTIAL_GAINS = ("detection_radius", "eta", "safety_radius", "eta_neighbour", "repulsion_max",
                   "body_radius")


@njit(cache=True)
def potential_rows(obstacles, counts, near, near_counts, pos, valid, ta, gains, out):
    """The baseline's commanded acceleration per row i (m/s^2): the target's ta plus the push of
    every obstacle point within detection_radius and of every neighbour within safety_radius
    (:func:`push`, each term capped at repulsion_max; the obstacles' sum and the neighbours'
    added), for rows with a target; ta itself for the others."""
    for i in range(pos.shape[0]):
        g = gains[i]
        a, b = np.zeros(3), np.zeros(3)
        push(obstacles[i], counts[i], pos[i], g[0], g[1], g[4], g[5], a)
        push(near[i], near_counts[i], pos[i], g[2], g[3], g[4], g[5], b)
        for c in range(3):
            out[i, c] = ta[i, c] + (a[c] + b[c]) if valid[i] else ta[i, c]


@njit(cache=True)
def _quat(roll, pitch, yaw):
    """zyx Euler angles (rad) -> quaternion [w, x, y, z], w >= 0."""
    cf, sf = math.cos(roll / 2), math.sin(roll / 2)
    ct, st = math.cos(pitch / 2), math.sin(pitch / 2)
    cp, sp = math.cos(yaw / 2), math.sin(yaw / 2)
    w, x = cf * ct * cp + sf * st * sp, sf * ct * cp - cf * st * sp
    y, z = cf * st * cp + sf * ct * sp, cf * ct * sp - sf * st * cp
    s = -1.0 if w < 0 else 1.0
    return w * s, x * s, y * s, z * s


@njit(cache=True)
def attitude_errors(roll_cmd, pitch_cmd, yaw_cmd, rpy, out):
    """The angle (rad) of the rotation from each row's commanded attitude to its attitude rpy
    (N, 3): 2 asin |vec(q_c^* (x) q)|, capped at pi."""
    for i in range(rpy.shape[0]):
        aw, ax, ay, az = _quat(roll_cmd[i], pitch_cmd[i], yaw_cmd[i])
        ax, ay, az = -ax, -ay, -az  # q_c^*
        bw, bx, by, bz = _quat(rpy[i, 0], rpy[i, 1], rpy[i, 2])
        ex = aw * bx + ax * bw + ay * bz - az * by
        ey = aw * by - ax * bz + ay * bw + az * bx
        ez = aw * bz + ax * by - ay * bx + az * bw
        out[i] = 2.0 * math.asin(min(_norm3(ex, ey, ez), 1.0))
