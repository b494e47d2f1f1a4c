"""Navigation measurements of many vehicles in one compiled pass (see
:class:`swarm_sim.sensors.navigation.NavigationGroup` for what is measured)."""

from __future__ import annotations

import math

from numba import njit

from swarm_sim.native.kinematics import POS, ROT, RPY, V_WORLD, W_BODY


@njit(cache=True)
def measure_rows(rows, bias, heading_bias, noise, pos, vel, rpy, vel_body, omega):
    """From kinematic rows (N, 31): position + bias + noise[:, 0] (m), world velocity +
    noise[:, 1] (m/s), roll/pitch/yaw + heading bias + noise[:, 2] with yaw wrapped to
    (-pi, pi] (rad), body rates + noise[:, 3] (rad/s) and the body velocity R^T v of the noisy
    world velocity (m/s). noise (N, 4, 3), zeros where a quantity has none."""
    for i in range(rows.shape[0]):
        r = rows[i]
        for k in range(3):
            pos[i, k] = (r[POS + k] + bias[i, k]) + noise[i, 0, k]
            vel[i, k] = r[V_WORLD + k] + noise[i, 1, k]
            omega[i, k] = r[W_BODY + k] + noise[i, 3, k]
        rpy[i, 0] = r[RPY] + noise[i, 2, 0]
        rpy[i, 1] = r[RPY + 1] + noise[i, 2, 1]
        yaw = (r[RPY + 2] + heading_bias[i]) + noise[i, 2, 2]
        rpy[i, 2] = math.pi - (math.pi - yaw) % (2 * math.pi)
        for k in range(3):
            vel_body[i, k] = (r[ROT + k] * vel[i, 0] + r[ROT + 3 + k] * vel[i, 1]
                              + r[ROT + 6 + k] * vel[i, 2])
