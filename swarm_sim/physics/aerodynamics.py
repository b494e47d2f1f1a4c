"""Rotor and airframe aerodynamics of multirotors, vectorised over vehicles (body FLU, SI).

Rotor i at r_i with axis a_i and speed omega_i gives thrust T_i = k_f omega_i^2 along a_i and a
reaction torque -s_i k_m omega_i^2 a_i (s_i = +1 for a rotor spinning counter-clockwise about a_i),
so the body wrench is linear in omega^2: w = B omega^2 (:func:`rotor_wrench_matrix`).
Drag: PX4's rotor drag -c_rd omega_i v_perp per rotor, quadratic airframe drag
-1/2 rho CdA |v| v per body axis, and linear rotational drag.
"""

from __future__ import annotations

import numpy as np


def rotor_wrench_matrix(positions, axes, spins, k_f, k_m) -> np.ndarray:
    """B (6, R): body wrench per unit omega^2 of each rotor about the body origin."""
    positions = np.asarray(positions, float)
    axes = np.asarray(axes, float)
    f = k_f * axes  # (R, 3)
    torque = np.cross(positions, f) - (np.asarray(spins, float)[:, None] * k_m) * axes
    return np.concatenate([f, torque], axis=1).T


def rotor_wrench(B: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Wrench (N, 6) of all rotors: B (N, 6, R) times omega^2 (N, R)."""
    return np.einsum("nir,nr->ni", B, omega * omega)


def airframe_drag(v_rel_body, omega_body, rotor_speed_sum, rotor_axis, c_rotor, drag_area,
                  angular_drag, air_density) -> np.ndarray:
    """Drag wrench (N, 6) from the air-relative body velocity (m/s) and body rates (rad/s)."""
    v = v_rel_body
    along = np.einsum("ni,ni->n", v, rotor_axis)[:, None] * rotor_axis
    f = -(c_rotor * rotor_speed_sum)[:, None] * (v - along)
    f -= 0.5 * air_density * drag_area * np.abs(v) * v
    tau = -angular_drag * omega_body
    return np.concatenate([f, tau], axis=1)
