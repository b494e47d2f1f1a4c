"""Frames and rotations: one convention, converted at the edges.

World frame: ENU (x east, y north, z up; the still-water surface is z = 0).
Body frame: FLU (x forward, y left, z up). Quaternions are MuJoCo's ``[w, x, y, z]`` and rotate
body vectors into the world (``v_world = R(q) v_body``).

Marine coefficients are published in SNAME/Fossen convention (world NED, body FRD). The one
tested place that converts is here:

* world ENU <-> NED: ``p_ned = ENU_TO_NED @ p_enu`` (swap x and y, negate z; an involution);
* body FLU <-> FRD: ``T = diag(1, -1, -1)`` on linear and on angular parts, so a 6-vector
  ``nu_frd = T6 nu_flu`` and a 6x6 matrix ``M_flu = T6 M_frd T6`` (Fossen 2021, Sec. 2.1);
* attitude: ``R_ned_frd = ENU_TO_NED @ R_enu_flu @ FLU_TO_FRD``; heading ``psi_ned = pi/2 - psi_enu``.

Euler angles are zyx (roll phi, pitch theta, yaw psi) with ``R = Rz(psi) Ry(theta) Rx(phi)``
(Fossen 2021, eq. 2.18), in whichever world/body pair the caller's vectors live in.
All functions accept stacked inputs (leading batch axes).
"""

from __future__ import annotations

import numpy as np

ENU_TO_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
NED_TO_ENU = ENU_TO_NED  # the map is its own inverse
FLU_TO_FRD = np.diag([1.0, -1.0, -1.0])
FRD_TO_FLU = FLU_TO_FRD
FLU_TO_FRD_6 = np.diag([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])


def enu_to_ned(v):
    """World vector(s) ENU -> NED (same map both ways)."""
    return np.asarray(v, dtype=float) @ ENU_TO_NED.T


ned_to_enu = enu_to_ned


def flu_to_frd(v):
    """Body 3-vector(s) or 6-vector(s) FLU -> FRD (T = diag(1, -1, -1) per 3-block)."""
    v = np.asarray(v, dtype=float)
    sign = np.array([1.0, -1.0, -1.0] * (v.shape[-1] // 3))
    return v * sign


frd_to_flu = flu_to_frd


def matrix_frd_to_flu(M):
    """6x6 (or 3x3) body matrix M_frd -> T M_frd T (added mass, damping; Fossen 2021, Sec. 2.1)."""
    M = np.asarray(M, dtype=float)
    n = M.shape[-1]
    sign = np.array([1.0, -1.0, -1.0] * (n // 3))
    return M * sign[:, None] * sign[None, :]


matrix_flu_to_frd = matrix_frd_to_flu


def yaw_enu_to_ned(psi_enu):
    """Heading ENU (from east, counter-clockwise) -> NED (from north, clockwise), wrapped to (-pi, pi]."""
    return wrap_angle(np.pi / 2 - np.asarray(psi_enu, dtype=float))


yaw_ned_to_enu = yaw_enu_to_ned


def wrap_angle(a):
    """Wrap angle(s) to (-pi, pi]."""
    a = np.asarray(a, dtype=float)
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def quat_to_rotmat(q):
    """Unit quaternion(s) [w, x, y, z] -> rotation matrix(ces) body -> world."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = np.moveaxis(q, -1, 0)
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def rotmat_to_quat(R):
    """Rotation matrix(ces) -> unit quaternion(s) [w, x, y, z] with w >= 0 (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    batch = R.shape[:-2]
    R = R.reshape(-1, 3, 3)
    q = np.empty((R.shape[0], 4))
    tr = np.trace(R, axis1=1, axis2=2)
    diag = np.diagonal(R, axis1=1, axis2=2)
    choice = np.argmax(np.concatenate([tr[:, None], diag], axis=1), axis=1)
    for k in range(4):  # branch over the four cases, vectorised within each
        idx = np.nonzero(choice == k)[0]
        if idx.size == 0:
            continue
        r = R[idx]
        if k == 0:
            s = 2 * np.sqrt(1 + tr[idx])
            q[idx] = np.stack([s / 4, (r[:, 2, 1] - r[:, 1, 2]) / s,
                               (r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 1, 0] - r[:, 0, 1]) / s], 1)
        elif k == 1:
            s = 2 * np.sqrt(1 + r[:, 0, 0] - r[:, 1, 1] - r[:, 2, 2])
            q[idx] = np.stack([(r[:, 2, 1] - r[:, 1, 2]) / s, s / 4,
                               (r[:, 0, 1] + r[:, 1, 0]) / s, (r[:, 0, 2] + r[:, 2, 0]) / s], 1)
        elif k == 2:
            s = 2 * np.sqrt(1 + r[:, 1, 1] - r[:, 0, 0] - r[:, 2, 2])
            q[idx] = np.stack([(r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 0, 1] + r[:, 1, 0]) / s,
                               s / 4, (r[:, 1, 2] + r[:, 2, 1]) / s], 1)
        else:
            s = 2 * np.sqrt(1 + r[:, 2, 2] - r[:, 0, 0] - r[:, 1, 1])
            q[idx] = np.stack([(r[:, 1, 0] - r[:, 0, 1]) / s, (r[:, 0, 2] + r[:, 2, 0]) / s,
                               (r[:, 1, 2] + r[:, 2, 1]) / s, s / 4], 1)
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.reshape(batch + (4,))


def euler_to_rotmat(roll, pitch, yaw):
    """zyx Euler angles (rad) -> R = Rz(yaw) Ry(pitch) Rx(roll) (Fossen 2021, eq. 2.18)."""
    roll, pitch, yaw = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (roll, pitch, yaw)))
    cf, sf = np.cos(roll), np.sin(roll)
    ct, st = np.cos(pitch), np.sin(pitch)
    cp, sp = np.cos(yaw), np.sin(yaw)
    R = np.empty(roll.shape + (3, 3))
    R[..., 0, 0] = cp * ct
    R[..., 0, 1] = -sp * cf + cp * st * sf
    R[..., 0, 2] = sp * sf + cp * cf * st
    R[..., 1, 0] = sp * ct
    R[..., 1, 1] = cp * cf + sf * st * sp
    R[..., 1, 2] = -cp * sf + st * sp * cf
    R[..., 2, 0] = -st
    R[..., 2, 1] = ct * sf
    R[..., 2, 2] = ct * cf
    return R


def rotmat_to_euler(R):
    """Rotation matrix(ces) -> (roll, pitch, yaw) zyx, pitch in [-pi/2, pi/2] (Fossen 2021, eq. 2.23)."""
    R = np.asarray(R, dtype=float)
    roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    pitch = -np.arcsin(np.clip(R[..., 2, 0], -1.0, 1.0))
    yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    return roll, pitch, yaw


def euler_to_quat(roll, pitch, yaw):
    """zyx Euler angles (rad) -> quaternion [w, x, y, z]."""
    roll, pitch, yaw = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (roll, pitch, yaw)))
    cf, sf = np.cos(roll / 2), np.sin(roll / 2)
    ct, st = np.cos(pitch / 2), np.sin(pitch / 2)
    cp, sp = np.cos(yaw / 2), np.sin(yaw / 2)
    q = np.stack([cf * ct * cp + sf * st * sp,
                  sf * ct * cp - cf * st * sp,
                  cf * st * cp + sf * ct * sp,
                  cf * ct * sp - sf * st * cp], axis=-1)
    return q * np.where(q[..., :1] < 0, -1.0, 1.0)


def quat_to_euler(q):
    """Quaternion(s) [w, x, y, z] -> (roll, pitch, yaw) zyx."""
    return rotmat_to_euler(quat_to_rotmat(q))


def J1(roll, pitch, yaw):
    """Linear-velocity transform J1(Theta) = R(Theta): body velocity -> world velocity (eq. 2.18)."""
    return euler_to_rotmat(roll, pitch, yaw)


def J2(roll, pitch):
    """Angular-velocity transform T(Theta): body rates (p, q, r) -> Euler rates (Fossen 2021, eq. 2.41).

    Singular at pitch = +-pi/2.
    """
    roll, pitch = np.broadcast_arrays(np.asarray(roll, dtype=float), np.asarray(pitch, dtype=float))
    cf, sf = np.cos(roll), np.sin(roll)
    ct, tt = np.cos(pitch), np.tan(pitch)
    T = np.zeros(roll.shape + (3, 3))
    T[..., 0, 0] = 1.0
    T[..., 0, 1] = sf * tt
    T[..., 0, 2] = cf * tt
    T[..., 1, 1] = cf
    T[..., 1, 2] = -sf
    T[..., 2, 1] = sf / ct
    T[..., 2, 2] = cf / ct
    return T


def rotmat_enu_flu_to_ned_frd(R_enu_flu):
    """Attitude ENU/FLU -> NED/FRD: R_ned_frd = A R_enu_flu T (A = ENU_TO_NED, T = FLU_TO_FRD)."""
    return ENU_TO_NED @ np.asarray(R_enu_flu, dtype=float) @ FLU_TO_FRD


rotmat_ned_frd_to_enu_flu = rotmat_enu_flu_to_ned_frd  # both factors are involutions


def skew(v):
    """Skew-symmetric matrix S(v) with S(v) w = v x w (Fossen 2021, eq. 2.10)."""
    v = np.asarray(v, dtype=float)
    S = np.zeros(v.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2] = -v[..., 2], v[..., 1]
    S[..., 1, 0], S[..., 1, 2] = v[..., 2], -v[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -v[..., 1], v[..., 0]
    return S
