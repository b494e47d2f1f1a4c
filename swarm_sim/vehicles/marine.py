"""Marine craft (surface vessels and torpedo AUVs): adapters and the vectorised force pass.

Per step, for all marine vehicles at once (:class:`MarineGroup`), in body FLU about the body
origin, with nu_r the velocity relative to the current:

    tau = w (M_A [omega x v_r; 0] - C_A(nu_r) nu_r + T C phi(T nu_r, fins))    (hydrodynamics)
          + rho g V_sub n_up, rho g S x n_up                                   (buoyancy)
          + sum_props (thrust along the site x-axis, torque about it)          (propulsion)

and M_A (times the wet fraction w) goes into the mass matrix. See
:mod:`swarm_sim.physics.hydrodynamics` and :mod:`swarm_sim.physics.hydrostatics`.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from swarm_sim.physics import hydrodynamics as hd
from swarm_sim.physics.hydrostatics import StackedTables
from swarm_sim.vehicles.base import Vehicle, register_adapter

# lower-triangle (row, col) pairs of a free joint's 6x6 block, in MuJoCo's sparse row order
_TRIL = np.array([(i, j) for i in range(6) for j in range(i + 1)])


class MarineCraft(Vehicle):
    """Shared setup of marine adapters: added mass, coefficient model, hull, propellers, fins."""

    family = "marine"

    def setup(self, site_pose, table, mesh_volume: float) -> None:
        mass_names = {k: float(v[0]) for k, v in self.params.items()
                      if hd.added_mass_name_to_index(k) is not None}
        coeff_names = {k: float(v[0]) for k, v in self.params.items()
                       if hd.coefficient_name_to_index(k) is not None}
        self.MA_frd = hd.added_mass_matrix(mass_names)
        self.MA = hd.added_mass_flu(self.MA_frd)
        self.C_frd = hd.coefficient_matrix(coeff_names)
        # <numeric name="damping_depth">: the named surge and sway forces act this far below the
        # origin (m, FRD z), so they also give K = -z Y and M = z X (r x F)
        z_c = float(self.param("damping_depth", [0.0])[0])
        self.C_frd[3] -= z_c * self.C_frd[1]
        self.C_frd[4] += z_c * self.C_frd[0]
        # the whole per-step polynomial in FLU: named terms plus the Kirchhoff terms, less those the
        # model omits (<text name="kirchhoff_omit" data="N_uv ..."/>), plus the whole frame term
        # (kinematics of MuJoCo's world-frame velocity: never omitted)
        kirchhoff = hd.kirchhoff_coefficients(self.MA)
        for name in self.texts.get("kirchhoff_omit", "").split():
            ij = hd.coefficient_name_to_index(name)
            if ij is None:
                raise ValueError(f"model {self.spec.model!r}: kirchhoff_omit entry {name!r} is not "
                                 "a coefficient name such as 'N_uv'")
            kirchhoff[ij] = 0.0
        self.C = hd.frd_to_flu_coefficients(self.C_frd) + kirchhoff + hd.frame_coefficients(self.MA)
        self.table = table
        self.volume_scale = float(self.param("displaced_volume", [mesh_volume])[0]) / mesh_volume
        # hydrodynamics at full strength while V_sub >= wet_volume (default: half the hull's
        # displaced volume), fading linearly to zero as the hull leaves the water
        self.wet_volume = float(self.param("wet_volume", [0.5 * mesh_volume * self.volume_scale])[0])
        # fins: <text name="fin.dr" data="rudder"/> maps a coefficient-model fin to an actuator
        self.fin_act = np.full(len(hd.FIN_NAMES), -1, int)
        for k, fin in enumerate(hd.FIN_NAMES):
            act_name = self.texts.get(f"fin.{fin}")
            if act_name is not None:
                self.fin_act[k] = self.act_adr[self.actuator_names.index(act_name)]
        # propellers: actuators with a '<name>.kT_pos' parameter; thrust along the site x-axis
        self.props = []
        for name in self.actuator_names:
            if f"{name}.kT_pos" in self.params:
                p, R = site_pose(name)
                self.props.append(dict(
                    name=name, act=int(self.act_adr[self.actuator_names.index(name)]),
                    ctrl=self.actuator(name), pos=p, axis=R[:, 0],
                    kT_pos=float(self.param(f"{name}.kT_pos")[0]),
                    kT_neg=float(self.param(f"{name}.kT_neg", self.param(f"{name}.kT_pos"))[0]),
                    kQ=float(self.param(f"{name}.kQ", 0.0)[0])))
        offdiag = self.model.dof_simplenum[self.dof_adr:self.dof_adr + 6]
        rownnz = self.model.M_rownnz[self.dof_adr:self.dof_adr + 6]
        if np.any(offdiag != 0) or not np.array_equal(rownnz, np.arange(1, 7)):
            raise RuntimeError(f"vehicle {self.id!r}: its free joint's mass block is stored "
                               "'simple' (diagonal); give the body an inertial quat, a CoM offset "
                               "or fullinertia so the added-mass cross terms have room in d.M")
        adr = self.model.M_rowadr[self.dof_adr + _TRIL[:, 0]] + _TRIL[:, 1]
        self.M_addr = adr.astype(int)

    def thrust_to_speed(self, prop: dict, thrust: np.ndarray) -> np.ndarray:
        """Propeller speed (rad/s) giving ``thrust`` (N) in steady state: T = k n|n|."""
        thrust = np.asarray(thrust, float)
        k = np.where(thrust >= 0, prop["kT_pos"], prop["kT_neg"])
        return np.sign(thrust) * np.sqrt(np.abs(thrust) / k)

    def relative_surge_speed(self) -> float:
        """Surge speed through the water (m/s): body-x velocity relative to the current."""
        s = self.state()
        cur = self.world.environment.current.velocity_at(s.position[None], s.time)[0]
        return float((s.rotation.T @ (s.vel_world - cur))[0])


class SurfaceCraft(MarineCraft):
    """A vessel on the surface: it floats to its equilibrium height and maps a planar wrench
    onto its propellers and thrusters by least squares, B T = tau (Fossen 2021, Sec. 11.2),
    with B's rows the ``ALLOCATED`` components of the wrench each unit thrust gives."""

    floats = True
    ALLOCATED: tuple[str, ...] = ()  # of "X", "Y", "N" (body FLU force x, y; moment z)
    COMMAND_KEYS: tuple[str, ...] = ()  # the command keywords of the same components

    @cached_property
    def _allocation(self):
        """B (rows ``ALLOCATED``, one column per thruster), thrust coefficients, speed ranges and
        the thrust range of each thruster (N)."""
        rows = {"X": lambda p: p["axis"][0], "Y": lambda p: p["axis"][1],
                "N": lambda p: p["pos"][0] * p["axis"][1] - p["pos"][1] * p["axis"][0]}
        B = np.array([[rows[c](p) for p in self.props] for c in self.ALLOCATED])
        ctrl = [p["ctrl"] for p in self.props]
        lo, hi = self.model.actuator_ctrlrange[ctrl, 0], self.model.actuator_ctrlrange[ctrl, 1]
        k_pos = np.array([p["kT_pos"] for p in self.props])
        k_neg = np.array([p["kT_neg"] for p in self.props])
        t_lo = np.where(lo < 0, -k_neg * lo * lo, k_pos * lo * lo)
        t_hi = np.where(hi > 0, k_pos * hi * hi, -k_neg * hi * hi)
        return B, k_pos, k_neg, lo, hi, t_lo, t_hi

    def allocate(self, *wrench: float) -> np.ndarray:
        """Propeller speeds (rad/s) for the ``ALLOCATED`` wrench components (N, N m): least-squares
        thrusts within each thruster's range, re-solving for the others while any saturates
        (a thruster at its limit is fixed there and the rest take up what it could not give),
        then T -> n. Sets :attr:`achieved`, the wrench they give."""
        B, k_pos, k_neg, lo, hi, t_lo, t_hi = self._allocation
        tau = np.array(wrench, float)
        T = np.zeros(B.shape[1])
        free = np.ones(B.shape[1], bool)
        for _ in range(B.shape[1]):
            T[free] = self._pinv(B, free) @ (tau - B[:, ~free] @ T[~free])
            over = free & ((T < t_lo) | (T > t_hi))
            if not over.any():
                break
            T = np.clip(T, t_lo, t_hi)
            free &= ~over
            if not free.any():
                break
        T = np.clip(T, t_lo, t_hi)
        self.achieved = dict(zip(self.COMMAND_KEYS, (B @ T).tolist()))
        n = np.sign(T) * np.sqrt(np.abs(T) / np.where(T >= 0, k_pos, k_neg))
        return np.clip(n, lo, hi)

    def _pinv(self, B: np.ndarray, free: np.ndarray) -> np.ndarray:
        """B^+ of the free thrusters' columns, cached per set of free thrusters."""
        cache = self.__dict__.setdefault("_pinv_cache", {})
        key = free.tobytes()
        if key not in cache:
            cache[key] = np.linalg.pinv(B[:, free])
        return cache[key]

    def _apply(self, speeds, speeds_name: str, force_x, *wrench_rest) -> None:
        """The shared body of the adapters' ``command``: either the speeds (rad/s, one per
        propeller or thruster) or the wrench ``COMMAND_KEYS`` (force_x given) by allocation."""
        keys = ", ".join(self.COMMAND_KEYS)
        if speeds is not None:
            if force_x is not None:
                raise ValueError(f"{self.id}: give {speeds_name} or {keys}, not both")
            n = np.asarray(speeds, float)
            if n.shape != (len(self.props),):
                names = ", ".join(p["name"] for p in self.props)
                raise ValueError(f"{self.id}: {speeds_name} needs {len(self.props)} values ({names})")
            self.achieved = None
        elif force_x is not None:
            n = self.allocate(float(force_x), *(float(x) for x in wrench_rest))
        else:
            raise ValueError(f"{self.id}: command needs {speeds_name} or {keys}")
        for prop, ni in zip(self.props, n):
            self.data.ctrl[prop["ctrl"]] = ni

    def initial_height(self, world) -> float:
        """Height of the origin (m) at which buoyancy carries the weight, upright (bisection)."""
        rho = world.environment.water_density
        lo, hi = self.table.heave[0], self.table.heave[-1]

        def excess(h):
            V, _ = world.hydrostatic_lookup(self, h, 0.0, 0.0)
            return rho * V - self.mass

        if excess(lo) < 0:
            raise ValueError(f"vehicle {self.id!r}: too heavy to float (sinks)")
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if excess(mid) > 0 else (lo, mid)
        return 0.5 * (lo + hi)


@register_adapter
class SurfaceVessel(SurfaceCraft):
    """Two-propeller catamaran: ``command(propeller_speeds=[n_left, n_right])`` (rad/s) or
    ``command(force_x=X, torque_z=N)`` (N, N m, body FLU) by thrust allocation
    [1 1; -y_l -y_r] [T_l; T_r] = [X; N] (Fossen 2021, Sec. 11.2), then T -> n per propeller."""

    adapter_name = "surface_vessel"
    ALLOCATED = ("X", "N")
    COMMAND_KEYS = ("force_x", "torque_z")

    def command(self, propeller_speeds=None, force_x=None, torque_z=0.0) -> None:
        self._apply(propeller_speeds, "propeller_speeds", force_x, torque_z)


@register_adapter
class FullyActuatedVessel(SurfaceCraft):
    """A vessel with propellers and tunnel thrusters that push in any planar direction:
    ``command(thruster_speeds=[...])`` (rad/s, in the model's actuator order) or
    ``command(force_x=X, force_y=Y, torque_z=N)`` (N, N m, body FLU) by least-squares allocation
    over all of them (B rows X, Y, N), then T -> n per thruster."""

    adapter_name = "fully_actuated_vessel"
    ALLOCATED = ("X", "Y", "N")
    COMMAND_KEYS = ("force_x", "force_y", "torque_z")

    def command(self, thruster_speeds=None, force_x=None, force_y=0.0, torque_z=0.0) -> None:
        self._apply(thruster_speeds, "thruster_speeds", force_x, force_y, torque_z)


@register_adapter
class TorpedoAUV(MarineCraft):
    """Propeller + rudder + stern planes: ``command(propeller_speed=n | rpm=..., rudder=dr,
    stern=ds)`` (rad/s or rev/min, rad; Prestero's signs: +dr turns to port, +ds pitches nose
    down) and/or ``command(force_x=X, torque_y=M, torque_z=N)`` (N, N m, body FLU): n from the
    propeller's T = k n|n|, fins from the fin lift at the current relative surge speed,
    M_frd = M_u|u|ds u|u| ds and N_frd = N_u|u|dr u|u| dr (Prestero 2001, eq. 4.49). Each channel
    takes one of its two forms (e.g. a thrust with fin angles), not both. What the clamped fins
    and propeller give of the general forms is :attr:`achieved` (steady state)."""

    adapter_name = "torpedo_auv"
    MIN_FIN_SPEED = 0.2  # m/s: below this the fins are treated as if at this speed

    def _clipped(self, actuator: int, value: float) -> float:
        """The setpoint MuJoCo will use: value clamped to the actuator's ctrlrange."""
        lo, hi = self.model.actuator_ctrlrange[actuator]
        return float(min(max(value, lo), hi))

    def command(self, propeller_speed=None, rpm=None, rudder=None, stern=None,
                force_x=None, torque_y=None, torque_z=None) -> None:
        if rpm is not None:
            propeller_speed = float(rpm) * 2 * np.pi / 60
        for direct, general, names in ((propeller_speed, force_x, "propeller_speed/rpm or force_x"),
                                       (stern, torque_y, "stern or torque_y"),
                                       (rudder, torque_z, "rudder or torque_z")):
            if direct is not None and general is not None:
                raise ValueError(f"{self.id}: give {names}, not both")
        self.achieved = None
        if any(v is not None for v in (force_x, torque_y, torque_z)):
            u = max(abs(self.relative_surge_speed()), self.MIN_FIN_SPEED)
            prop = self.props[0]
            self.achieved = {}
            if force_x is not None:
                propeller_speed = float(self.thrust_to_speed(prop, force_x))
                n = self._clipped(self.props[0]["ctrl"], propeller_speed)
                k = prop["kT_pos"] if n >= 0 else prop["kT_neg"]
                self.achieved["force_x"] = k * n * abs(n)
            if torque_y is not None:
                gain = -self.param("M_u|u|ds")[0] * u * u  # FLU moment per rad of stern plane
                stern = float(torque_y) / gain
                self.achieved["torque_y"] = gain * self._clipped(self.actuator("stern"), stern)
            if torque_z is not None:
                gain = -self.param("N_u|u|dr")[0] * u * u
                rudder = float(torque_z) / gain
                self.achieved["torque_z"] = gain * self._clipped(self.actuator("rudder"), rudder)
        if propeller_speed is not None:
            self.data.ctrl[self.props[0]["ctrl"]] = propeller_speed
        if rudder is not None:
            self.data.ctrl[self.actuator("rudder")] = rudder
        if stern is not None:
            self.data.ctrl[self.actuator("stern")] = stern


class MarineGroup:
    """Hydrodynamics, hydrostatics and propulsion of all marine vehicles in one vectorised pass."""

    def __init__(self, vehicles: list[MarineCraft], environment):
        self.vehicles = vehicles
        self.env = environment
        self.index = np.array([v.index for v in vehicles], int)
        tables = []
        self.table_index = np.empty(len(vehicles), int)
        for i, v in enumerate(vehicles):
            for k, t in enumerate(tables):
                if t is v.table:
                    self.table_index[i] = k
                    break
            else:
                tables.append(v.table)
                self.table_index[i] = len(tables) - 1
        self.tables = StackedTables(tables)
        self._lookup_constants = self.tables.prepare(self.table_index)
        self.MA = np.stack([v.MA for v in vehicles])
        self.C = np.stack([v.C for v in vehicles])
        self.volume_scale = np.array([v.volume_scale for v in vehicles])
        self.wet_volume = np.array([v.wet_volume for v in vehicles])
        self.fin_act = np.stack([v.fin_act for v in vehicles])  # (n, 2), -1 = none
        self.fin_mask = self.fin_act >= 0
        self.fin_act_safe = np.where(self.fin_mask, self.fin_act, 0)
        props = [(i, p) for i, v in enumerate(vehicles) for p in v.props]
        self.prop_vehicle = np.array([i for i, _ in props], int)
        self.prop_act = np.array([p["act"] for _, p in props], int)
        self.prop_pos = np.array([p["pos"] for _, p in props]).reshape(-1, 3)
        axis = np.array([p["axis"] for _, p in props]).reshape(-1, 3)
        self.prop_unit = np.concatenate([axis, np.cross(self.prop_pos, axis)], 1)  # per N thrust
        self.prop_torque_unit = np.concatenate([np.zeros_like(axis), axis], 1)  # per N m torque
        self.prop_kpos = np.array([p["kT_pos"] for _, p in props])
        self.prop_kneg = np.array([p["kT_neg"] for _, p in props])
        self.prop_kq = np.array([p["kQ"] for _, p in props])
        self.prop_sum = np.zeros((len(vehicles), len(props)))
        self.prop_sum[self.prop_vehicle, np.arange(len(props))] = 1.0
        self.M_addr = np.stack([v.M_addr for v in vehicles])  # (n, 21)

    def hydrostatics(self, h, roll, pitch):
        """Submerged volume (m^3) and first moment (m^4) of each vehicle, body frame."""
        V, S = self.tables.lookup_prepared(self._lookup_constants, h, roll, pitch)
        return V * self.volume_scale, S * self.volume_scale[:, None]

    def wrench(self, d, t, pos, R, v_world, omega_body) -> np.ndarray:
        """Body-frame wrench (n, 6) about each body origin; adds M_A to ``d.M`` (factor after)."""
        rho, g = self.env.water_density, self.env.gravity
        current = self.env.current.velocity_at(pos, t)
        v_r = np.einsum("nji,nj->ni", R, v_world - current)
        nu_r = np.concatenate([v_r, omega_body], 1)
        n_up = R[:, 2, :]  # world up-axis in body coordinates, R^T e_z
        roll = np.arctan2(n_up[:, 1], n_up[:, 2])
        pitch = np.arcsin(np.minimum(np.maximum(-n_up[:, 0], -1.0), 1.0))
        V, S = self.hydrostatics(pos[:, 2], roll, pitch)
        wet = np.minimum(np.maximum(V / self.wet_volume, 0.0), 1.0)
        MA = self.MA * wet[:, None, None]
        fins = np.where(self.fin_mask, d.act[self.fin_act_safe], 0.0)
        tau = wet[:, None] * hd.polynomial_wrench(self.C, nu_r, fins)
        tau[:, :3] += (rho * g) * V[:, None] * n_up
        tau[:, 3:] += (rho * g) * hd.cross(S, n_up)
        if self.prop_act.size:
            n = d.act[self.prop_act]
            nn = n * np.abs(n)
            depth_ok = pos[self.prop_vehicle, 2] + np.einsum(
                "pi,pi->p", n_up[self.prop_vehicle], self.prop_pos) < 0.0
            thrust = np.where(n >= 0, self.prop_kpos, self.prop_kneg) * nn * depth_ok
            torque = self.prop_kq * nn * depth_ok
            tau += self.prop_sum @ (thrust[:, None] * self.prop_unit
                                    + torque[:, None] * self.prop_torque_unit)
        Mg = hd.added_mass_generalized(MA, R)
        d.M[self.M_addr] += Mg[:, _TRIL[:, 0], _TRIL[:, 1]]
        return tau
