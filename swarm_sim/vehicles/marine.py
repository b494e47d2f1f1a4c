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

from swarm_sim.native import allocation, kernels, kinematics, sea
from swarm_sim.native.effects import propeller_thrust
from swarm_sim.physics import hydrodynamics as hd
from swarm_sim.physics.hydrostatics import StackedTables
from swarm_sim.vehicles.base import OneByOne, Vehicle, register_adapter
from swarm_sim.vehicles.hull_waves import pressure_grid, sample_bins, wetted_samples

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
        self.effects = self.spec.effects
        self.fin_model = self._fin_model() if self.effects.fin_stall else None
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
                    kQ=float(self.param(f"{name}.kQ", 0.0)[0]),
                    inflow=self._inflow(name) if self.effects.propeller_inflow else None))
        self.wind = self._wind() if self.effects.hull_wind and self.floats else None
        self.deck = self.param("landing_deck") if "landing_deck" in self.params else None
        offdiag = self.model.dof_simplenum[self.dof_adr:self.dof_adr + 6]
        rownnz = self.model.M_rownnz[self.dof_adr:self.dof_adr + 6]
        if np.any(offdiag != 0) or not np.array_equal(rownnz, np.arange(1, 7)):
            raise RuntimeError(f"vehicle {self.id!r}: its free joint's mass block is stored "
                               "'simple' (diagonal); give the body an inertial quat, a CoM offset "
                               "or fullinertia so the added-mass cross terms have room in d.M")
        adr = self.model.M_rowadr[self.dof_adr + _TRIL[:, 0]] + _TRIL[:, 1]
        self.M_addr = adr.astype(int)

    def _needs(self, effect: str, names: list[str]) -> list[np.ndarray]:
        missing = [n for n in names if n not in self.params]
        if missing:
            raise ValueError(f"vehicles.{self.id}.effects.{effect}: model {self.spec.model!r} has no "
                             f"{', '.join(missing)} (<numeric> in its XML); switch the effect off "
                             "for this vehicle or give the parameters as overrides")
        return [self.params[n] for n in names]

    def _fin_model(self) -> dict:
        """The fin sets as lifting surfaces (:func:`swarm_sim.native.effects.fin_force`): their
        linear coefficients and positions, taken out of the coefficient polynomial (which keeps
        the body's own lift), so that below stall the sum is the model's linear fin terms:
        rudder F_y = c_r u^2 dr - |c_r| u (v + x_r r), N = x_r F_y (x_r = N_uudr / Y_uudr);
        stern F_z = c_s u^2 ds - |c_s| u (w - x_s q), M = -x_s F_z (x_s = -M_uuds / Z_uuds)
        (Prestero 2001, eqs. 4.26-4.29, FRD)."""
        cr, nr, cs, ms = (float(v[0]) for v in self._needs(
            "fin_stall", ["Y_u|u|dr", "N_u|u|dr", "Z_u|u|ds", "M_u|u|ds"]))
        cla, stall_deg, blend, aspect, oswald = (float(v[0]) for v in self._needs(
            "fin_stall", ["fin.lift_slope", "fin.stall_deg", "fin.blend", "fin.aspect_ratio",
                          "fin.oswald"]))
        xr, xs = nr / cr, -ms / cs
        C = self.C_frd
        for name, delta in (("Y_u|u|dr", -cr), ("N_u|u|dr", -nr), ("Z_u|u|ds", -cs), ("M_u|u|ds", -ms),
                            ("Y_uv", abs(cr)), ("Y_ur", abs(cr) * xr), ("N_uv", abs(cr) * xr),
                            ("N_ur", abs(cr) * xr * xr), ("Z_uw", abs(cs)), ("Z_uq", -abs(cs) * xs),
                            ("M_uw", -abs(cs) * xs), ("M_uq", abs(cs) * xs * xs)):
            C[hd.coefficient_name_to_index(name)] += delta
        return dict(rudder_c=cr, rudder_x=xr, stern_c=cs, stern_x=xs, lift_slope=cla,
                    stall=np.deg2rad(stall_deg), blend=blend, aspect_ratio=aspect, oswald=oswald)

    def _inflow(self, name: str) -> tuple[float, float, float, float]:
        """(D m, wake fraction, J0 of K_T, J0 of K_Q) of propeller ``name``."""
        return tuple(float(v[0]) for v in self._needs(
            "propeller_inflow", [f"{name}.diameter", f"{name}.wake_fraction", f"{name}.J0_thrust",
                                 f"{name}.J0_torque"]))

    def _wind(self) -> tuple[float, ...]:
        """(A_F m^2, A_L m^2, L_oa m, c_x, c_y, c_n) of the hull's wind load."""
        areas, coeffs = self._needs("hull_wind", ["wind_areas", "wind_coefficients"])
        if areas.size != 3 or coeffs.size != 3:
            raise ValueError(f"model {self.spec.model!r}: wind_areas is (A_F, A_L, L_oa) and "
                             "wind_coefficients (c_x, c_y, c_n)")
        return tuple(areas.tolist()) + tuple(coeffs.tolist())

    def speed_for_thrust(self, prop: dict, thrust, inflow_speed: float = 0.0) -> np.ndarray:
        """Propeller speed (rad/s) giving ``thrust`` (N) in steady state: T = k n|n|, or with the
        propeller's inflow (:func:`swarm_sim.native.effects.propeller_thrust`) the positive root
        of k n^2 - b n = T, b = 2 pi k (1 - w) u_a / (D J0), at the axial inflow u_a (m/s)."""
        thrust = np.asarray(thrust, float)
        k = np.where(thrust >= 0, prop["kT_pos"], prop["kT_neg"])
        n = np.sign(thrust) * np.sqrt(np.abs(thrust) / k)
        if prop.get("inflow") is None:
            return n
        D, w, j0, _ = prop["inflow"]
        b = 2 * np.pi * prop["kT_pos"] * (1 - w) * inflow_speed / (D * j0)
        forward = (b + np.sqrt(np.maximum(b * b + 4 * prop["kT_pos"] * thrust, 0.0))) / (2 * prop["kT_pos"])
        return np.where(thrust >= 0, forward, n)

    def thrust_to_speed(self, prop: dict, thrust: np.ndarray) -> np.ndarray:
        """:meth:`speed_for_thrust` at the vehicle's present surge speed through the water."""
        u = self.relative_surge_speed() if prop.get("inflow") is not None else 0.0
        return self.speed_for_thrust(prop, thrust, u)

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
        """B (rows ``ALLOCATED``, one column per thruster), the pseudo-inverses of its free
        columns (:func:`swarm_sim.native.allocation.pseudo_inverses`), thrust coefficients, speed
        ranges (rad/s) and the thrust range of each thruster (N)."""
        rows = {"X": lambda p: p["axis"][0], "Y": lambda p: p["axis"][1],
                "N": lambda p: p["pos"][0] * p["axis"][1] - p["pos"][1] * p["axis"][0]}
        B = np.array([[rows[c](p) for p in self.props] for c in self.ALLOCATED])
        ctrl = [p["ctrl"] for p in self.props]
        lo, hi = self.model.actuator_ctrlrange[ctrl, 0], self.model.actuator_ctrlrange[ctrl, 1]
        k_pos = np.array([p["kT_pos"] for p in self.props])
        k_neg = np.array([p["kT_neg"] for p in self.props])
        t_lo = np.where(lo < 0, -k_neg * lo * lo, k_pos * lo * lo)
        t_hi = np.where(hi > 0, k_pos * hi * hi, -k_neg * hi * hi)
        return B, allocation.pseudo_inverses(B), k_pos, k_neg, lo, hi, t_lo, t_hi

    def allocate(self, *wrench: float) -> np.ndarray:
        """Propeller speeds (rad/s) for the ``ALLOCATED`` wrench components (N, N m): least-squares
        thrusts within each thruster's range (:func:`swarm_sim.native.allocation.thrusts`: a
        thruster at its limit is fixed there and the rest take up what it could not give),
        then T -> n. Sets :attr:`achieved`, the wrench they give."""
        B, pinv, k_pos, k_neg, lo, hi, t_lo, t_hi = self._allocation
        k, m = B.shape
        T, n, achieved = np.empty((1, m)), np.empty((1, m)), np.empty((1, k))
        allocation.speeds(B, pinv, t_lo, t_hi, k_pos, k_neg, lo, hi, np.array([wrench], float),
                          T, n, achieved)
        self.achieved = dict(zip(self.COMMAND_KEYS, achieved[0].tolist()))
        if self._has_inflow:  # the speeds at the present inflow instead of still water's
            u = self.relative_surge_speed()
            n = np.array([float(self.speed_for_thrust(p, Ti, u * p["axis"][0]))
                          for p, Ti in zip(self.props, T[0])])
            return np.clip(n, lo, hi)
        return n[0]

    @cached_property
    def _has_inflow(self) -> bool:
        return any(p.get("inflow") is not None for p in self.props)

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

    @classmethod
    def batch_commands(cls, vehicles: list) -> AllocatedCommands:
        return AllocatedCommands(vehicles)

    def initial_height(self, world) -> float:
        """Height of the origin (m) at which buoyancy carries the weight, upright (bisection);
        vessels of one hull table, scale and mass in water of one density share it (one search
        per kind per process)."""
        g = world.marine
        k = g.vehicles.index(self)
        key = (id(self.table), float(g.volume_scale[k]), self.mass,
               world.environment.water_density)
        found = _FLOATING_HEIGHTS.get(key)
        if found is None or found[0] is not self.table:
            found = _FLOATING_HEIGHTS[key] = (self.table, self._bisect_height(world))
        return found[1]

    def _bisect_height(self, world) -> float:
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


_FLOATING_HEIGHTS: dict = {}  # (hull table, volume scale, mass, water density) -> (table, height)


class AllocatedCommands:
    """:meth:`SurfaceCraft.command` for rows of vessels of one adapter at once: the wrench rows
    allocated in one compiled call per set of vessels with the same allocation (one model and
    overrides: :func:`swarm_sim.native.allocation.speeds`), the speeds written to the controls
    and each vessel's ``achieved`` set, as its own ``command`` does bit for bit. Speed commands,
    and vessels whose propellers see the inflow, go one by one."""

    def __init__(self, vehicles: list):
        self.vehicles = list(vehicles)
        self.keys = vehicles[0].COMMAND_KEYS
        self.one_by_one = OneByOne(vehicles)
        sets: dict = {}
        for i, v in enumerate(vehicles):
            key = None if v._has_inflow else tuple(np.asarray(a).tobytes() for a in v._allocation)
            sets.setdefault(key, []).append(i)
        self.by_inflow = np.array(sets.pop(None, []), int)
        self.sets = [(np.array(rows, int), vehicles[rows[0]]._allocation,
                      np.array([[p["ctrl"] for p in vehicles[i].props] for i in rows], int))
                     for rows in sets.values()]

    def __call__(self, **command) -> None:
        if "force_x" not in command:
            self.one_by_one(**command)
            return
        wrench = np.empty((len(self.vehicles), len(self.keys)))
        for j, k in enumerate(self.keys):
            wrench[:, j] = command.get(k, 0.0)  # a number for all, or one per vessel
        ctrl = self.vehicles[0].data.ctrl
        for rows, (B, pinv, k_pos, k_neg, lo, hi, t_lo, t_hi), ctrl_ids in self.sets:
            k, m = B.shape
            T, speeds, achieved = np.empty((len(rows), m)), np.empty((len(rows), m)), np.empty((len(rows), k))
            allocation.speeds(B, pinv, t_lo, t_hi, k_pos, k_neg, lo, hi, wrench[rows], T, speeds, achieved)
            vehicles, keys = self.vehicles, self.keys
            for j, i in enumerate(rows.tolist()):
                vehicles[i].achieve_row(keys, achieved, j)
            ctrl[ctrl_ids] = speeds
        for i in self.by_inflow.tolist():
            self.vehicles[i].command(**{k: float(wrench[i, j]) for j, k in enumerate(self.keys)})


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

    @classmethod
    def batch_commands(cls, vehicles: list) -> TorpedoCommands:
        return TorpedoCommands(vehicles)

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
                if prop["inflow"] is not None:  # K_T(J) at the present speed
                    D, w, j0, _ = prop["inflow"]
                    self.achieved["force_x"] = propeller_thrust(k, n, self.relative_surge_speed(), D, w, j0)
                else:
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


def _rows_of(value, n: int) -> np.ndarray:
    """A command keyword's value as a contiguous (n,) float array (a scalar: for every row)."""
    a = np.asarray(value, float)
    return np.ascontiguousarray(a) if a.shape == (n,) else np.ascontiguousarray(np.broadcast_to(a, (n,)))


class TorpedoCommands:
    """:meth:`TorpedoAUV.command` for rows of AUVs in the general forms (``force_x``,
    ``torque_y``, ``torque_z`` all given): the surge speeds through the water from the world's
    kinematic table, then propeller speeds, fin angles and what they achieve as array operations,
    bit for bit as each vehicle's own command (:func:`swarm_sim.native.allocation.torpedo_rows`);
    likewise a thrust with the fin angles (``force_x``, ``stern``, ``rudder``). Other keyword
    sets, and AUVs whose propeller sees the inflow, go one by one."""

    GENERAL = frozenset(("force_x", "torque_y", "torque_z"))
    THRUST_AND_FINS = frozenset(("force_x", "stern", "rudder"))

    def __init__(self, vehicles: list):
        self.vehicles = list(vehicles)
        self.one_by_one = OneByOne(vehicles)
        self.rows = [i for i, v in enumerate(vehicles) if v.props[0].get("inflow") is None]
        self.slow = [i for i in range(len(vehicles)) if i not in self.rows]
        self.slow_one_by_one = OneByOne([vehicles[i] for i in self.slow])
        fast = [vehicles[i] for i in self.rows]
        if not fast:
            return
        self.world_rows = np.array([v.index for v in fast], int)
        # the propellers' thrust coefficients as rows (T = k n|n|, k by the sign of n)
        self.propellers = {k: np.array([v.props[0][k] for v in fast], float)
                           for k in ("kT_pos", "kT_neg")}
        self.ctrl = np.array([[v.props[0]["ctrl"], v.actuator("stern"), v.actuator("rudder")]
                              for v in fast], int)
        ranges = fast[0].model.actuator_ctrlrange[self.ctrl]  # (n, 3, 2)
        self.lo, self.hi = ranges[:, :, 0], ranges[:, :, 1]
        self.fin_moment = np.array([[-v.param("M_u|u|ds")[0], -v.param("N_u|u|dr")[0]]
                                    for v in fast])  # FLU moment per rad / (u^2)

    def __call__(self, **command) -> None:
        keys = set(command)
        if keys not in (self.GENERAL, self.THRUST_AND_FINS) or not self.rows:
            self.one_by_one(**command)
            return
        n = len(self.vehicles)
        rows = {k: _rows_of(v, n) for k, v in command.items()}
        if keys == self.GENERAL:
            self._general(rows)
        else:
            self._thrust_and_fins(rows)
        if self.slow:
            self.slow_one_by_one(**{k: v[self.slow] for k, v in rows.items()})

    def _thrust_and_fins(self, rows: dict) -> None:
        """Thrust (N) to propeller speed, stern and rudder angles (rad) as given."""
        X, ds, dr = (rows[k] if not self.slow else rows[k][self.rows]
                     for k in ("force_x", "stern", "rudder"))
        ctrl, achieved = np.empty((len(self.rows), 3)), np.empty(len(self.rows))
        allocation.torpedo_thrust_rows(X, ds, dr, self.propellers["kT_pos"], self.propellers["kT_neg"],
                                       self.lo, self.hi, ctrl, achieved)
        for i, a in zip(self.rows, achieved.tolist()):
            self.vehicles[i].achieved = {"force_x": a}
        self.vehicles[0].data.ctrl[self.ctrl] = ctrl

    def _general(self, rows: dict) -> None:
        """Force and moments (N, N m, body FLU) to propeller speed and fin angles."""
        K = kinematics
        X, M, N = (rows[k] if not self.slow else rows[k][self.rows]
                   for k in ("force_x", "torque_y", "torque_z"))
        world = self.vehicles[0].world
        table = world.state_table()[self.world_rows]
        R = table[:, K.ROT:K.ROT + 9].reshape(-1, 3, 3)
        current = world.environment.current.velocity_at(table[:, K.POS:K.POS + 3], world.time)
        v_rel = table[:, K.V_WORLD:K.V_WORLD + 3] - current
        surge = (R.transpose(0, 2, 1) @ v_rel[:, :, None])[:, 0, 0]
        ctrl, achieved = np.empty((len(self.rows), 3)), np.empty((len(self.rows), 3))
        allocation.torpedo_rows(X, M, N, surge, self.propellers["kT_pos"],
                                self.propellers["kT_neg"], self.lo, self.hi, self.fin_moment,
                                TorpedoAUV.MIN_FIN_SPEED, ctrl, achieved)
        for i, a in zip(self.rows, achieved.tolist()):
            self.vehicles[i].achieved = dict(zip(("force_x", "torque_y", "torque_z"), a))
        self.vehicles[0].data.ctrl[self.ctrl] = ctrl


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
        self.tables = StackedTables.of(tables)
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
        self._effect_tables(vehicles, environment, [p for _, p in props])

    def _effect_tables(self, vehicles, env, props) -> None:
        """The switchable effects as the native step reads them: fx (n, N_FX) per vehicle,
        p_fx (props, N_PX), the hull meshes of the vessels whose wave pressure is integrated,
        and each vessel's landing deck (n, N_DK)."""
        K = kernels
        waves = env.waves is not None
        self.fx = np.zeros((len(vehicles), K.N_FX))
        self.deck = np.zeros((len(vehicles), K.N_DK))
        verts, faces, samples, nv, nf, ns = [], [], [], 0, 0, 0
        self.grids = np.zeros((len(vehicles), 6))
        for i, v in enumerate(vehicles):
            row = self.fx[i]
            row[K.FX_WAVES] = float(waves and v.effects.waves)
            if row[K.FX_WAVES] and v.floats:
                mv, mf = v.hull_mesh
                row[K.FX_PRESSURE] = 1.0
                row[K.FX_V0], row[K.FX_V1], row[K.FX_F0], row[K.FX_F1] = nv, nv + len(mv), nf, nf + len(mf)
                verts.append(mv)
                faces.append(mf)
                nv, nf = nv + len(mv), nf + len(mf)
                self.grids[i] = pressure_grid(mv, env.waves)
                pts = wetted_samples(mv, mf, sample_bins(mv, env.waves))
                row[K.FX_S0], row[K.FX_S1] = ns, ns + len(pts)
                samples.append(pts)
                ns += len(pts)
            row[K.FX_INFLOW] = float(any(p["inflow"] is not None for p in v.props))
            if v.wind is not None:
                row[K.FX_WIND] = 1.0
                row[[K.FX_AREA_F, K.FX_AREA_L, K.FX_LENGTH, K.FX_CX, K.FX_CY, K.FX_CN]] = v.wind
            if v.fin_model is not None:
                f = v.fin_model
                row[K.FX_FINS] = 1.0
                row[[K.FX_RUDDER_C, K.FX_RUDDER_X, K.FX_STERN_C, K.FX_STERN_X, K.FX_CLA, K.FX_STALL,
                     K.FX_BLEND, K.FX_ASPECT, K.FX_OSWALD]] = [
                    f["rudder_c"], f["rudder_x"], f["stern_c"], f["stern_x"], f["lift_slope"],
                    f["stall"], f["blend"], f["aspect_ratio"], f["oswald"]]
            if v.deck is not None:
                self.deck[i, K.DK_HAS] = 1.0
                self.deck[i, K.DK_X:K.DK_HALF_W + 1] = v.deck
        self.p_fx = np.array([p["inflow"] if p["inflow"] is not None else (1.0, 0.0, 1.0, 1.0)
                              for p in props], float).reshape(-1, K.N_PX)
        self.samples = np.concatenate(samples) if samples else np.zeros((0, 4))
        self.hull_verts = np.concatenate(verts) if verts else np.zeros((0, 3))
        self.hull_faces = np.concatenate(faces).astype(np.int64) if faces else np.zeros((0, 3), np.int64)
        # each hull's wave terms at its last two update instants, and the elevation over each
        # propeller then (the native step's state)
        self.sea = np.zeros((len(vehicles), sea.N_SEA))
        self.prop_sea = np.zeros((len(props), 2))

    def sea_state(self) -> tuple[np.ndarray, np.ndarray]:
        """A copy of the hulls' wave terms at their update instants (what a checkpoint saves)."""
        return self.sea.copy(), self.prop_sea.copy()

    def set_sea_state(self, state) -> None:
        """Put back :meth:`sea_state`'s arrays, or with None forget them (evaluated anew)."""
        if state is None:
            self.sea[:] = 0.0
            self.prop_sea[:] = 0.0
        else:
            self.sea[:], self.prop_sea[:] = state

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
