"""One world's parameter block for the compiled passive step (:mod:`swarm_sim.native.step`).

The block is an int64 array: counts, then the address of every array the step reads or writes,
in the order of :data:`swarm_sim.native.step.ARRAYS`. The arrays are the world's own (MuJoCo's
data, the vehicle groups' coefficients) or copies made here in the dtype the step expects; the
block keeps a reference to each, so none is freed while the world lives.

Random disturbances are drawn in Python (:class:`swarm_sim.disturbances.Disturbances`, the same
draws as ever) into a window of intervals that :meth:`NativeBlock.prepare` keeps ahead of the
physics before each block of steps.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.native import kernels as K
from swarm_sim.native import step as S
from swarm_sim.physics import hydrodynamics as hd
from swarm_sim.physics import hydrostatics as hs

_DRAW_WINDOW = 64  # intervals of random draws prepared at a time (grown when a block needs more)


def _f(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def _i(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.int64)


def _deep_values(table) -> np.ndarray:
    """(V, S) at the table's lowest height if equal (to 1e-12) at every attitude, else NaN."""
    slab = table.values[0].reshape(-1, 4)
    if np.allclose(slab, slab[0], rtol=1e-12, atol=1e-15):
        return slab[0]
    return np.full(4, np.nan)


class NativeBlock:
    def __init__(self, world):
        m, d = world.model, world.data
        self.world = world
        self.data = d  # kept alive with the block, so __del__ can always clear its userdata
        self.header = np.zeros(S.HEADER + len(S.ARRAYS), np.int64)
        self.arrays: dict[str, np.ndarray] = {}
        env, vlist = world.environment, world._vlist
        n = len(vlist)
        h = self.header
        h[S.H_DATA], h[S.H_FACTOR] = d._address, S._factor_m_address()
        h[S.H_NBODY], h[S.H_NV], h[S.H_NA], h[S.H_NU], h[S.H_NM] = m.nbody, m.nv, m.na, m.nu, d.M.size
        h[S.H_N] = n
        for name in ("xpos", "xmat", "qvel", "act", "ctrl", "M"):
            self._set(name, getattr(d, name))
        self._set("qfrc", d.qfrc_passive)
        self._set("body", _i(world._body_ids))
        self._set("dof", _i([v.dof_adr for v in vlist]))
        self._set("wrench", np.zeros((n, 6)))
        self._set("world_force", np.zeros((n, 3)))
        self._set("disturbance_body", world.disturbance_body)
        self._set("disturbance_world", world.disturbance_world)
        wind_amp = np.asarray(env.wind.gust_amplitude, float)
        waves = env.waves
        depth = waves.depth if waves is not None and waves.depth is not None else 0.0
        crest = waves.crest_bound if waves is not None else 0.0
        slope = waves.slope_bound if waves is not None else 0.0
        self._set("scalars", _f([env.water_density, env.gravity, env.air_density,
                                 env.wind.gust_period, m.opt.timestep, depth, crest, slope,
                                 world.physics_options.wave_update_error]))
        if waves is not None:
            a = waves.arrays()
            h[S.H_NWAVE] = waves.amplitude.size
            self._set("waves", _f([a[k] for k in ("amplitude", "omega", "k", "cos", "sin", "phase")]))
        self._set("status", np.zeros(1, np.int64))
        h[S.H_NSCRATCH] = 128 + 16 * n
        self._set("scratch", np.zeros(h[S.H_NSCRATCH]))
        self._set("wind_velocity", _f(env.wind.velocity))
        self._set("gust_amplitude", _f(wind_amp))
        self._marine(world.marine, env.current)
        self._quadrotors(world.quadrotors)
        self._disturbances(world.disturbances, n)
        missing = [a for a in S.ARRAYS if a not in self.arrays]
        if missing:  # a family absent from this world: empty arrays keep every address valid
            for name in missing:
                self._set(name, np.zeros(1))

    def _set(self, name: str, array: np.ndarray) -> None:
        """Point the block at ``array`` (kept alive here); the step reads it as C-contiguous."""
        if not array.flags.c_contiguous:
            raise RuntimeError(f"native step: array {name!r} must be contiguous")
        if array.dtype not in (np.float64, np.int64, np.uint8):
            raise RuntimeError(f"native step: array {name!r} has dtype {array.dtype}")
        self.arrays[name] = array
        self.header[getattr(S.S, name)] = array.ctypes.data

    def _marine(self, g, current) -> None:
        if g is None:
            return
        h = self.header
        h[S.H_NMAR], h[S.H_NPROP] = len(g.vehicles), g.prop_act.size
        self._set("m_index", _i(g.index))
        self._set("m_body", _i([v.body_id for v in g.vehicles]))
        self._set("m_dof", _i([v.dof_adr for v in g.vehicles]))
        start, factors, value = K.sparse_coefficients(g.C, hd._TRIPLES)
        h[S.H_NTERMS] = value.size
        self._set("c_start", start)
        for name, a in (("c_factors", factors), ("c_value", value)):
            self._set(name, a if a.size else np.zeros(3, a.dtype))
        self._set("m_MA", _f(g.MA))
        self._set("m_volume_scale", _f(g.volume_scale))
        self._set("m_wet_volume", _f(g.wet_volume))
        self._set("m_fin_act", _i(g.fin_act))
        self._set("m_M_addr", _i(g.M_addr))
        for name, value in (("p_vehicle", g.prop_vehicle), ("p_act", g.prop_act)):
            self._set(name, _i(value if value.size else [0]))
        for name, value in (("p_pos", g.prop_pos), ("p_unit", g.prop_unit),
                            ("p_torque_unit", g.prop_torque_unit), ("p_kpos", g.prop_kpos),
                            ("p_kneg", g.prop_kneg), ("p_kq", g.prop_kq)):
            self._set(name, _f(value if value.size else [0.0]))
        tables = g.tables
        H, nz, nr, npch = tables.shape
        h[S.H_NR], h[S.H_NP], h[S.H_NROWS] = nr, npch, tables.flat.shape[0]
        self._set("t_flat", _f(tables.flat))
        self._set("t_shape", _i([nz, nr, npch]))
        base0, h0, inv_dh = g._lookup_constants
        self._set("m_base0", _i(base0))
        self._set("m_h0", _f(h0))
        self._set("m_inv_dh", _f(inv_dh))
        self._set("m_deep", _f([_deep_values(v.table) for v in g.vehicles]))
        self._set("roll_grid", _f(hs.ROLL_GRID))
        self._set("pitch_grid", _f(hs.PITCH_GRID))
        self._set("current_uniform", _f(current.velocity))
        self._set("m_fx", _f(g.fx))
        self._set("p_fx", _f(g.p_fx if g.p_fx.size else np.zeros((1, K.N_PX))))
        h[S.H_NVERT], h[S.H_NFACE] = len(g.hull_verts), len(g.hull_faces)
        self._set("hull_verts", _f(g.hull_verts if g.hull_verts.size else np.zeros((1, 3))))
        self._set("hull_faces", _i(g.hull_faces if g.hull_faces.size else np.zeros((1, 3))))
        self._set("m_head", np.zeros(max(len(g.hull_verts), 1)))
        self._set("m_deck", _f(g.deck))
        self._set("m_grid", _f(g.grids))
        h[S.H_NNODE] = max(int(2 * g.grids[:, 2].max() * g.grids[:, 5].max()), 1)
        self._set("m_nodes", np.zeros(h[S.H_NNODE]))
        h[S.H_NSAMPLE] = len(g.samples)
        self._set("m_samples", _f(g.samples if g.samples.size else np.zeros((1, 4))))
        self._set("m_sea", g.sea)  # the group's own: saved with the episode
        self._set("p_sea", g.prop_sea if g.prop_sea.size else np.zeros((1, 2)))
        if current.depths is not None:
            h[S.H_NDEPTH] = len(current.depths)
            self._set("current_depths", _f(current.depths))
            self._set("current_velocities", _f(current.velocities))

    def _quadrotors(self, g) -> None:
        if g is None:
            return
        self.header[S.H_NQUAD] = len(g.vehicles)
        self._set("q_index", _i(g.index))
        self._set("q_body", _i([v.body_id for v in g.vehicles]))
        self._set("q_dof", _i([v.dof_adr for v in g.vehicles]))
        for name in ("rotor_act", "rotor_ctrl"):
            self._set(f"q_{name}", _i(getattr(g, name)))
        for name in ("B", "rotor_axis", "c_rotor", "drag_area", "angular_drag", "wreck_volume",
                     "wreck_height", "water_damping", "mass", "inertia"):
            self._set(f"q_{name}", _f(getattr(g, name)))
        self._set("q_water_angular", _f(g.water_angular))
        for name in ("fx", "rotor_pos", "rotor_axes", "k_f"):
            self._set(f"q_{name}" if name != "k_f" else "q_kf", _f(getattr(g, name)))
        # the group's own state arrays: the step writes impacts where Python reads them
        self._set("q_crashed", g.crashed)
        self._set("q_impact_time", g.impact_time)
        self._set("q_impact_velocity", g.impact_velocity)

    def _disturbances(self, dist, n: int) -> None:
        self.disturbances = dist
        if not dist:
            return
        items = dist.items
        self.header[S.H_NDIST] = len(items)
        kinds = {"constant": K.CONSTANT, "sinusoidal": K.SINUSOIDAL, "random": K.RANDOM}
        self._set("d_kind", _i([kinds[c.type] for _, c, _, _ in items]))
        self._set("d_frame", _i([K.WORLD if c.frame == "world" else K.BODY for _, c, _, _ in items]))
        self._set("d_start", _f([c.start for _, c, _, _ in items]))
        self._set("d_end", _f([np.inf if c.end is None else c.end for _, c, _, _ in items]))
        self._set("d_period", _f([c.period for _, c, _, _ in items]))
        self._set("d_phase", _f([np.deg2rad(c.phase_deg) for _, c, _, _ in items]))
        self._set("d_interval", _f([c.interval for _, c, _, _ in items]))
        self._set("d_amplitude", _f([amp for _, _, _, amp in items]))
        self._set("d_mask", _f([mask[:, 0] for _, _, mask, _ in items]))
        self._set("d_draw_base", np.full(len(items), -1 << 40, np.int64))
        self._allocate_draws(_DRAW_WINDOW, n)

    def _allocate_draws(self, window: int, n: int) -> None:
        self.header[S.H_NDRAW] = window
        self._set("d_draws", np.zeros((len(self.disturbances.items), window, n, 6)))
        self.arrays["d_draw_base"][:] = -1 << 40  # nothing prepared

    def prepare(self, t0: float, t1: float) -> None:
        """Make the random draws of every interval in [t0, t1] (s) available to the step."""
        dist = self.disturbances
        if not dist:
            return
        base, draws = self.arrays["d_draw_base"], self.arrays["d_draws"]
        for k, c, _, _ in dist.items:
            if c.type != "random" or t1 < c.start or (c.end is not None and t0 > c.end):
                continue
            lo = int((max(t0, c.start) - c.start) // c.interval)
            hi = int((t1 - c.start) // c.interval)
            window = draws.shape[1]
            if base[k] <= lo and hi < base[k] + window:
                continue
            if hi - lo + 1 > window:
                self._allocate_draws(max(hi - lo + 1, 2 * window), draws.shape[2])
                base, draws = self.arrays["d_draw_base"], self.arrays["d_draws"]
                return self.prepare(t0, t1)
            base[k] = lo
            dist.draws_into(k, lo, draws[k])

    def rewind(self, world) -> None:
        """A new episode of the same world: its disturbances (a new seed), nothing drawn yet."""
        self.disturbances = world.disturbances
        if self.disturbances:
            self.arrays["d_draw_base"][:] = -1 << 40

    def set_waves(self, waves) -> None:
        """Another realisation of the sea state (same components), written in place."""
        a = waves.arrays()
        self.arrays["waves"][:] = [a[k] for k in ("amplitude", "omega", "k", "cos", "sin", "phase")]
        self.arrays["scalars"][6:8] = waves.crest_bound, waves.slope_bound

    def attach(self) -> None:
        """(Re)write the marker and the block's address into ``d.userdata``."""
        ud = self.data.userdata.view(np.int64)
        ud[0], ud[1] = S.MAGIC, self.header.ctypes.data

    def detach(self) -> None:
        """Clear ``d.userdata``: stepping this MjData later (the world gone) adds no forces
        instead of reading freed arrays."""
        self.data.userdata[:] = 0.0

    def __del__(self):
        self.detach()

    @property
    def status(self) -> np.ndarray:
        """[0]: 0, or 1 if a random draw was missing (a bug)."""
        return self.arrays["status"]
