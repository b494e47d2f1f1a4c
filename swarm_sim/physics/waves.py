"""Linear (Airy) waves from a spectrum: the sea state the vehicles move in (world ENU, SI).

The surface is a sum of N regular components (single summation: each frequency has one
direction, so no two components share a frequency and the sea does not repeat):

    eta(x, y, t) = sum_i a_i cos(psi_i),   psi_i = k_i (x cos th_i + y sin th_i) - w_i t + phi_i

with w_i^2 = g k_i tanh(k_i h) (finite depth h, or deep water), and below it the linear
kinematics (Newman 1977, Sec. 6.2; Faltinsen 1990, Table 2.1), per component, with
Z_c = cosh(k (z + h)) / sinh(k h), Z_s = sinh(k (z + h)) / sinh(k h) and
Z_p = cosh(k (z + h)) / cosh(k h) (all -> e^{k z} in deep water):

    horizontal velocity  a w Z_c cos(psi) along th,     vertical velocity  a w Z_s sin(psi)
    horizontal accel.    a w^2 Z_c sin(psi) along th,   vertical accel.  -a w^2 Z_s cos(psi)
    dynamic pressure     rho g a Z_p cos(psi)

Above the mean level (under a crest, z > 0) the values at z = 0 are used (constant
extrapolation), so the total pressure rho g (eta_p - z) vanishes near the surface to first
order. Spectra (omega in rad/s, S in m^2 s / rad):

* Pierson-Moskowitz in (Hs, Tp) form (ITTC / Bretschneider; DNV-RP-C205 eq. 3.5.5):
  S(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp / w)^4);
* JONSWAP (DNV-RP-C205 eq. 3.5.6): (1 - 0.287 ln gamma) S_PM(w) gamma^exp(-(w - wp)^2 /
  (2 sigma^2 wp^2)), sigma = 0.07 for w <= wp, 0.09 above;
* regular: one component of height H (a = H / 2) and period T.

Directions follow the cos-2s spreading law D(th) ~ cos^{2s}((th - th0) / 2) (Longuet-Higgins
et al. 1963): each component's direction is drawn from it. The components' frequencies sit at
a random point of N equal bins over [0.6, 4] wp (99.5 % of the PM energy), their phases are
uniform: all from the scenario seed's own stream, so a seed gives the same sea every time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SPECTRA = ("jonswap", "pierson_moskowitz", "regular")
BAND = (0.6, 4.0)  # frequency band sampled, in units of the peak frequency
STREAM = 0x3A7E5  # the sea's generator stream: default_rng([seed, STREAM])


def pierson_moskowitz(omega, hs: float, tp: float) -> np.ndarray:
    """S(w) (m^2 s/rad) of the two-parameter PM spectrum; m0 = Hs^2 / 16."""
    w = np.asarray(omega, float)
    wp = 2 * np.pi / tp
    return 5.0 / 16.0 * hs**2 * wp**4 * w**-5.0 * np.exp(-1.25 * (wp / w) ** 4)


def jonswap(omega, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """S(w) (m^2 s/rad) of JONSWAP with peak enhancement gamma (DNV's normalisation)."""
    w = np.asarray(omega, float)
    wp = 2 * np.pi / tp
    sigma = np.where(w <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-((w - wp) ** 2) / (2 * sigma**2 * wp**2))
    return (1 - 0.287 * np.log(gamma)) * pierson_moskowitz(w, hs, tp) * peak


def wavenumber(omega, depth: float | None, g: float = 9.81) -> np.ndarray:
    """k (rad/m) solving w^2 = g k tanh(k h) (Newton from the deep-water k = w^2 / g)."""
    w = np.asarray(omega, float)
    k = w**2 / g
    if depth is None:
        return k
    k = np.maximum(k, w / np.sqrt(g * depth))  # start above the shallow-water root
    for _ in range(50):
        th = np.tanh(k * depth)
        f = g * k * th - w**2
        df = g * th + g * k * depth * (1 - th**2)
        step = f / df
        k = k - step
        if np.all(np.abs(step) < 1e-12 * k):
            break
    return k


@dataclass(frozen=True)
class WaveField:
    """The components of a sea state: amplitude (m), angular frequency (rad/s), wavenumber
    (rad/m), direction of travel (rad, counter-clockwise from east), phase (rad); depth (m,
    None = deep water)."""

    amplitude: np.ndarray
    omega: np.ndarray
    k: np.ndarray
    direction: np.ndarray
    phase: np.ndarray
    depth: float | None
    gravity: float = 9.81

    @classmethod
    def from_spectrum(cls, spectrum: str, hs: float, tp: float, heading: float = 0.0,
                      spreading: float | None = None, components: int = 24, gamma: float = 3.3,
                      depth: float | None = None, seed: int = 0, g: float = 9.81) -> WaveField:
        """A seeded realisation (see the module docstring); heading in rad."""
        rng = np.random.default_rng([seed, STREAM])
        if spectrum == "regular":
            w = np.array([2 * np.pi / tp])
            a = np.array([hs / 2])
            dirs = np.array([heading])
            phase = rng.uniform(0, 2 * np.pi, 1)
            return cls(a, w, wavenumber(w, depth, g), dirs, phase, depth, g)
        wp = 2 * np.pi / tp
        edges = np.linspace(BAND[0] * wp, BAND[1] * wp, components + 1)
        dw = np.diff(edges)
        w = edges[:-1] + rng.uniform(0, 1, components) * dw
        S = jonswap(w, hs, tp, gamma) if spectrum == "jonswap" else pierson_moskowitz(w, hs, tp)
        a = np.sqrt(2 * S * dw)
        phase = rng.uniform(0, 2 * np.pi, components)
        dirs = heading + (spreading_draws(rng, spreading, components) if spreading else 0.0)
        return cls(a, w, wavenumber(w, depth, g), np.broadcast_to(dirs, w.shape).copy(),
                   phase, depth, g)

    @property
    def significant_height(self) -> float:
        """4 sqrt(m0) of the realised components (m): what the sampled sea carries."""
        return float(4 * np.sqrt(0.5 * np.sum(self.amplitude**2)))

    @property
    def crest_bound(self) -> float:
        """sum |a_i| (m): no crest is higher."""
        return float(np.sum(np.abs(self.amplitude)))

    @property
    def slope_bound(self) -> float:
        """sum |a_i| k_i: no slope of the surface is steeper."""
        return float(np.sum(np.abs(self.amplitude) * self.k))

    def _psi(self, x, y, t):
        x, y = np.asarray(x, float)[..., None], np.asarray(y, float)[..., None]
        return (self.k * (x * np.cos(self.direction) + y * np.sin(self.direction))
                - self.omega * t + self.phase)

    def elevation(self, x, y, t: float) -> np.ndarray:
        """eta (m) at horizontal positions (any shape)."""
        return np.sum(self.amplitude * np.cos(self._psi(x, y, t)), -1)

    def _decay(self, z):
        """Z_c, Z_s, Z_p per component at heights z (m, clamped to [-h, 0])."""
        z = np.minimum(np.asarray(z, float), 0.0)[..., None]
        k = self.k
        if self.depth is None:
            e = np.exp(k * z)
            return e, e, e
        h = self.depth
        z = np.maximum(z, -h)
        e, f, q = np.exp(k * z), np.exp(-k * (z + 2 * h)), np.exp(-2 * k * h)
        return (e + f) / (1 - q), (e - f) / (1 - q), (e + f) / (1 + q)

    def kinematics(self, points, t: float):
        """Velocity and acceleration (m/s, m/s^2, world ENU) of the water at points (..., 3)."""
        p = np.asarray(points, float)
        psi = self._psi(p[..., 0], p[..., 1], t)
        zc, zs, _ = self._decay(p[..., 2])
        aw, aww = self.amplitude * self.omega, self.amplitude * self.omega**2
        c, s = np.cos(psi), np.sin(psi)
        cd, sd = np.cos(self.direction), np.sin(self.direction)
        vel = np.stack([np.sum(aw * zc * c * cd, -1), np.sum(aw * zc * c * sd, -1),
                        np.sum(aw * zs * s, -1)], -1)
        acc = np.stack([np.sum(aww * zc * s * cd, -1), np.sum(aww * zc * s * sd, -1),
                        -np.sum(aww * zs * c, -1)], -1)
        return vel, acc

    def dynamic_pressure(self, points, t: float, rho: float = 1025.0) -> np.ndarray:
        """rho g sum a Z_p cos(psi) (Pa) at points (..., 3)."""
        p = np.asarray(points, float)
        _, _, zp = self._decay(p[..., 2])
        psi = self._psi(p[..., 0], p[..., 1], t)
        return rho * self.gravity * np.sum(self.amplitude * zp * np.cos(psi), -1)

    def arrays(self) -> dict[str, np.ndarray]:
        """The per-component arrays the native step reads (direction as cos, sin)."""
        return dict(amplitude=self.amplitude, omega=self.omega, k=self.k,
                    cos=np.cos(self.direction), sin=np.sin(self.direction), phase=self.phase)


def spreading_draws(rng, s: float, n: int) -> np.ndarray:
    """n angles (rad) from D(d) ~ cos^{2s}(d / 2) on (-pi, pi), by rejection."""
    out = np.empty(0)
    while out.size < n:
        d = rng.uniform(-np.pi, np.pi, 4 * n)
        keep = rng.uniform(0, 1, d.size) < np.cos(d / 2) ** (2 * s)
        out = np.concatenate([out, d[keep]])
    return out[:n]
