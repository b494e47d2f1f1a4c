"""Vehicle states from MuJoCo's generalized coordinates, all vehicles in one compiled call.

Per vehicle, from the free joint's qpos = [p, q] and qvel = [v_world, omega_body]: position (m),
quaternion [w x y z], R body -> world (the formula of :func:`swarm_sim.frames.quat_to_rotmat`),
zyx roll/pitch/yaw (Fossen 2021, eq. 2.23, as :func:`swarm_sim.frames.rotmat_to_euler`), world
and body velocities (m/s) and body and world rates (rad/s).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# columns of one row of :func:`states`
POS, QUAT, ROT, RPY, V_WORLD, V_BODY, W_BODY, W_WORLD, WIDTH = 0, 3, 7, 16, 19, 22, 25, 28, 31


@njit(cache=True)
def states(qpos, qvel, qpos_adr, dof_adr, out):
    """Fill out (N, 31) with each vehicle's kinematic state (columns above)."""
    for i in range(qpos_adr.shape[0]):
        a, b, o = qpos_adr[i], dof_adr[i], out[i]
        for k in range(3):
            o[POS + k] = qpos[a + k]
            o[V_WORLD + k] = qvel[b + k]
            o[W_BODY + k] = qvel[b + 3 + k]
        w, x, y, z = qpos[a + 3], qpos[a + 4], qpos[a + 5], qpos[a + 6]
        o[QUAT], o[QUAT + 1], o[QUAT + 2], o[QUAT + 3] = w, x, y, z
        R = o[ROT:ROT + 9]
        R[0] = 1 - 2 * (y * y + z * z)
        R[1] = 2 * (x * y - w * z)
        R[2] = 2 * (x * z + w * y)
        R[3] = 2 * (x * y + w * z)
        R[4] = 1 - 2 * (x * x + z * z)
        R[5] = 2 * (y * z - w * x)
        R[6] = 2 * (x * z - w * y)
        R[7] = 2 * (y * z + w * x)
        R[8] = 1 - 2 * (x * x + y * y)
        o[RPY] = math.atan2(R[7], R[8])
        o[RPY + 1] = -math.asin(min(max(R[6], -1.0), 1.0))
        o[RPY + 2] = math.atan2(R[3], R[0])
        for r in range(3):
            o[V_BODY + r] = R[r] * o[V_WORLD] + R[3 + r] * o[V_WORLD + 1] + R[6 + r] * o[V_WORLD + 2]
            o[W_WORLD + r] = (R[3 * r] * o[W_BODY] + R[3 * r + 1] * o[W_BODY + 1]
                              + R[3 * r + 2] * o[W_BODY + 2])


def allocate(n: int) -> np.ndarray:
    return np.empty((n, WIDTH))
