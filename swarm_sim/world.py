"""World composition and stepping: any number of vehicles of any types in one MuJoCo model.

``World(vehicles, environment, physics)`` composes the vehicles with MuJoCo's ``MjSpec`` (each
model parsed once per process by :func:`swarm_sim.models.variant`, attached as a copy under its
id, ``<id>/...``, with a free joint on its attachment frame), adds the water surface
(visual only) and an optional seabed, compiles, and completes MuJoCo's dynamics in the passive
callback: the compiled step of :mod:`swarm_sim.native` (disturbances, each vehicle family's
forces, the added mass into ``d.M``, then ``mj_factorM``), or with ``native=False`` the numpy
reference, one vectorised pass per family (:mod:`swarm_sim.vehicles`), that it is tested against.

Example::

    from swarm_sim import World, VehicleSpec
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -20))])
    world.vehicles["auv"].command(rpm=1500)
    world.step(5000)                      # 10 s at 2 ms
    print(world.state("auv").vel_body)    # -> about [1.54, 0, 0]
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import mujoco
import numpy as np
from dm_control import mjcf

from swarm_sim import frames, models, passive
from swarm_sim.native import kinematics
from swarm_sim.native import step as native_step
from swarm_sim.native.block import NativeBlock
from swarm_sim.physics.environment import Environment
from swarm_sim.physics.hydrostatics import HydrostaticTable
from swarm_sim.scenario.schema import PhysicsConfig  # the one source of the defaults
from swarm_sim.vehicles import ADAPTERS, VehicleSpec, VehicleState
from swarm_sim.vehicles.hull_waves import pressure_mesh
from swarm_sim.vehicles.marine import MarineCraft, MarineGroup
from swarm_sim.vehicles.quadrotor import Quadrotor, QuadrotorGroup

INTEGRATORS = {"euler": mujoco.mjtIntegrator.mjINT_EULER,
               "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
               "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
               "rk4": mujoco.mjtIntegrator.mjINT_RK4}
# what mj_kinematics writes: the poses a sensor reads between steps (sonar rays from a site)
_KINEMATICS = ("xpos", "xquat", "xmat", "xipos", "ximat", "xanchor", "xaxis", "geom_xpos",
               "geom_xmat", "site_xpos", "site_xmat")
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION
# a checkpoint leaves out userdata: it holds this process's address of the native parameter block
_CHECKPOINT_STATE = int(mujoco.mjtState.mjSTATE_INTEGRATION) & ~int(mujoco.mjtState.mjSTATE_USERDATA)
_DIVERGENCE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS,
                        mujoco.mjtWarning.mjWARN_BADQVEL)


@dataclass
class PhysicsOptions:
    """timestep (s), integrator (``euler``, ``implicitfast``, ``implicit`` or ``rk4``) and
    the relative error to which the waves on a surface hull are interpolated between their
    updates (:func:`swarm_sim.native.sea.update_interval`; 0: evaluated at every step)."""

    timestep: float = PhysicsConfig().timestep
    integrator: str = PhysicsConfig().integrator
    wave_update_error: float = PhysicsConfig().wave_update_error

    def __post_init__(self):
        if not 0 < self.timestep <= 0.05:
            raise ValueError(f"physics.timestep: expected a step in (0, 0.05] s, got {self.timestep}")
        if self.integrator not in INTEGRATORS:
            raise ValueError(f"physics.integrator: expected one of {', '.join(INTEGRATORS)}, "
                             f"got {self.integrator!r}")
        if not 0 <= self.wave_update_error <= 0.05:
            raise ValueError("physics.wave_update_error: expected a fraction in [0, 0.05], got "
                             f"{self.wave_update_error}")


class SimulationDiverged(RuntimeError):
    """The physics blew up: names the vehicle and the last good time (s)."""

    def __init__(self, vehicle_id: str | None, time: float, reason: str):
        self.vehicle_id, self.time, self.reason = vehicle_id, time, reason
        who = f"vehicle {vehicle_id!r}" if vehicle_id else "the simulation"
        super().__init__(f"{who} diverged at t = {time:.3f} s: {reason}")


@dataclass
class Seabed:
    """A flat seabed (collision plane) at ``depth`` m below the surface."""

    depth: float = 100.0


def _transmit_through(actuators, joint: str) -> None:
    """Give a vehicle's force-free actuators (``mujoco.MjsActuator``) its free joint (named
    ``joint``) as transmission.

    The vehicles' actuators are first-order filters (``act`` is the lagged propeller speed or
    fin angle; the forces are ours), with zero gain and bias, so their transmission carries no
    force. A site transmission still costs O(nu nv) per step in MuJoCo's position stage (the
    actuator moment is a site Jacobian: 100 vehicles with 3 such actuators took 308 us per bare
    step against 107 us with joint transmissions); a joint transmission costs a fixed gear.
    """
    for actuator in actuators:
        if actuator.trntype != mujoco.mjtTrn.mjTRN_SITE or np.any(actuator.gainprm) \
                or np.any(actuator.biasprm):
            continue
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        actuator.target = joint


def to_body(rotations: np.ndarray, world: np.ndarray) -> np.ndarray:
    """World vectors (..., 3) in the body frames of ``rotations`` (..., 3, 3, body -> world):
    R^T w, summed in a fixed order (so one vehicle or many at once give the same numbers)."""
    return (rotations[..., 0, :] * world[..., 0:1] + rotations[..., 1, :] * world[..., 1:2]
            + rotations[..., 2, :] * world[..., 2:3])


class World:
    """A compiled MuJoCo world of vehicles, stepping with swarm-sim's physics."""

    def __init__(self, vehicles: list[VehicleSpec], environment: Environment | None = None,
                 physics: PhysicsOptions | None = None, seabed: Seabed | None = None,
                 scenery=(), disturbances=None, native: bool = True):
        """scenery: objects with ``add_to(mjcf_root)`` (obstacles); disturbances: a
        :class:`swarm_sim.disturbances.Disturbances` for the vehicles in order (every step).
        native: the compiled passive step (default); False runs the numpy reference
        (:meth:`passive`), the oracle the native step is tested against (slow). The environment
        and the vehicles' parameters are read here: the native step keeps its own copy, so
        changing them later has no effect (disturbances set with :meth:`set_disturbance` do)."""
        if not vehicles:
            raise ValueError("a world needs at least one vehicle")
        ids = [v.id for v in vehicles]
        dup = {i for i in ids if ids.count(i) > 1}
        if dup:
            raise ValueError(f"vehicle ids must be unique; repeated: {', '.join(sorted(dup))}")
        self.environment = environment or Environment()
        self.physics_options = physics or PhysicsOptions()
        self.specs = list(vehicles)
        self.disturbances = disturbances if disturbances else None
        self.spec, vehicle_roots = self._compose(seabed, scenery)
        self.vehicle_roots = dict(zip((v.id for v in self.specs), vehicle_roots))
        self.model = self.spec.compile()
        self.data = mujoco.MjData(self.model)
        self._check_force_free_actuators()
        self.vehicles: dict[str, object] = {}
        for index, (spec, root) in enumerate(zip(self.specs, vehicle_roots)):
            texts = models.texts(root)
            adapter = texts.get("adapter")
            if adapter not in ADAPTERS:
                raise ValueError(f"model {spec.model!r}: <custom><text name='adapter'> must be one "
                                 f"of {', '.join(sorted(ADAPTERS))}, got {adapter!r}")
            vehicle = ADAPTERS[adapter](spec, models.numerics(root), texts, self.model, index)
            vehicle.bind(self)
            self.vehicles[spec.id] = vehicle
        self._vlist = list(self.vehicles.values())
        self._body_ids = np.array([v.body_id for v in self._vlist], int)
        self._dof = np.array([np.arange(v.dof_adr, v.dof_adr + 6) for v in self._vlist], int)
        self._qpos_adr = np.array([v.qpos_adr for v in self._vlist], np.int64)
        self._dof_adr = np.array([v.dof_adr for v in self._vlist], np.int64)
        self.disturbance_body = np.zeros((len(self._vlist), 6))  # N, N m (body FLU)
        self.disturbances_set = 0  # counts the changes of the disturbances set by hand
        self.disturbance_world = np.zeros((len(self._vlist), 3))  # N (world ENU)
        self._setup_vehicles(vehicle_roots)
        in_use = self.effects_in_use()
        if not native and in_use:
            raise ValueError("the numpy reference step (native=False) models calm conditions only; "
                             f"it has none of the effects this world uses ({', '.join(in_use)}): "
                             "run it with the native step")
        self.native = NativeBlock(self) if native else None
        self.control = None  # the runner's native control groups (their ticks run in mj_step)
        if self.native is None:
            passive.register(self.model, self)
        else:
            self.native.attach()
        self._place_vehicles(vehicle_roots)
        self._warnings = np.zeros(len(_DIVERGENCE_WARNINGS), int)
        self._saved_state = np.empty(mujoco.mj_stateSize(self.model, _STATE))  # block start
        self._dt = float(self.model.opt.timestep)  # fixed for the world's life
        self._initial = np.empty_like(self._saved_state)  # for rewind()
        mujoco.mj_getState(self.model, self.data, self._initial, _STATE)

    def effects_in_use(self) -> list[str]:
        """The switchable effects (:mod:`swarm_sim.effects`) some vehicle of this world feels
        (waves only if the environment has a sea state)."""
        used = set()
        for spec in self.specs:
            for name in spec.effects.on():
                if name != "waves" or self.environment.waves is not None:
                    used.add(name)
        return sorted(used)

    # -- composition --------------------------------------------------------------------------
    def _compose(self, seabed: Seabed | None, scenery=()):
        env, opt = self.environment, self.physics_options
        root = mjcf.RootElement(model="swarm_world")
        root.option.timestep = opt.timestep
        root.option.integrator = opt.integrator
        root.option.gravity = [0.0, 0.0, -env.gravity]
        root.option.density = 0.0  # MuJoCo's fluid model stays off: our code applies the fluids
        root.option.viscosity = 0.0
        root.size.nuserdata = native_step.USERDATA_SLOTS  # where the native step finds the world
        root.visual.headlight.ambient = [0.4, 0.4, 0.4]
        root.visual.map.zfar = 5000.0
        root.asset.add("texture", name="sky", type="skybox", builtin="gradient",
                       rgb1=[0.55, 0.7, 0.9], rgb2=[0.1, 0.15, 0.3], width=256, height=256)
        root.asset.add("material", name="water", rgba=[0.1, 0.35, 0.6, 0.35])
        root.asset.add("material", name="seabed", rgba=[0.45, 0.4, 0.3, 1.0])
        root.worldbody.add("light", name="sun", pos=[0, 0, 100], dir=[0, 0.2, -1],
                           directional=True)
        root.worldbody.add("geom", name="water_surface", type="plane", size=[2000, 2000, 1],
                           material="water", contype=0, conaffinity=0, group=1)
        if seabed is not None:
            root.worldbody.add("geom", name="seabed", type="plane", size=[2000, 2000, 1],
                               pos=[0, 0, -seabed.depth], material="seabed")
        for item in scenery:
            item.add_to(root)
        assets = root.get_assets()  # the scenery's mesh files (an obstacle's STL)
        world = mujoco.MjSpec.from_string(root.to_xml_string(), assets)
        world.assets.update(assets)  # where compile() looks for them
        world.copy_during_attach = True  # the parsed model stays as it is for the next vehicle
        vehicle_roots = []
        for spec in self.specs:
            variant = models.variant(spec.model, spec.overrides,
                                     where=f"vehicles.{spec.id}.overrides")
            world.assets.update(variant.assets)
            body = world.worldbody.add_body(name=f"{spec.id}/")  # the attachment frame
            body.add_freejoint(name=f"{spec.id}/")
            before = len(world.actuators)
            body.add_frame().attach_body(variant.spec.worldbody.first_body(), f"{spec.id}/", "")
            _transmit_through(world.actuators[before:], f"{spec.id}/")
            vehicle_roots.append(variant.root)
        return world, vehicle_roots

    def _check_force_free_actuators(self) -> None:
        """Actuators moved onto a free joint (:func:`_transmit_through`) must carry no force:
        a gain or bias from a default class would otherwise push the vehicle's origin."""
        m = self.model
        joint = m.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT
        on_free = joint & (m.jnt_type[np.where(joint, m.actuator_trnid[:, 0], 0)]
                           == mujoco.mjtJoint.mjJNT_FREE)
        forced = on_free & (np.abs(m.actuator_gainprm).sum(1) + np.abs(m.actuator_biasprm).sum(1) > 0)
        if forced.any():
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, int(np.argmax(forced)))
            raise ValueError(f"actuator {name!r}: a site actuator without gain/bias in its own "
                             "element inherits a non-zero gain or bias from a default class; set "
                             "gainprm and biasprm on the element")

    def _site_pose_fn(self, vehicle):
        d = self.data
        Rb = d.xmat[vehicle.body_id].reshape(3, 3)
        pb = d.xpos[vehicle.body_id]

        def site_pose(name):
            sid = vehicle.site_id(name)
            return Rb.T @ (d.site_xpos[sid] - pb), Rb.T @ d.site_xmat[sid].reshape(3, 3)

        return site_pose

    def _setup_vehicles(self, vehicle_roots) -> None:
        mujoco.mj_kinematics(self.model, self.data)  # site poses in each body frame
        for vehicle, vroot in zip(self._vlist, vehicle_roots):
            site_pose = self._site_pose_fn(vehicle)
            if isinstance(vehicle, MarineCraft):
                table, volume, load_mesh = self._hull_table(vroot, vehicle.id)
                if vehicle.floats and self.environment.waves is not None:
                    vehicle.hull_mesh = pressure_mesh(load_mesh(), self.environment.waves)
                vehicle.setup(site_pose, table, volume)
            else:
                vehicle.setup(site_pose)
        quads = [v for v in self._vlist if isinstance(v, Quadrotor)]
        marine = [v for v in self._vlist if isinstance(v, MarineCraft)]
        self.groups = []
        self.marine = MarineGroup(marine, self.environment) if marine else None
        self.quadrotors = QuadrotorGroup(quads, self.environment) if quads else None
        if quads:
            self.groups.append(self.quadrotors)
        if self.marine is not None:
            self.groups.append(self.marine)

    @staticmethod
    def _hull_table(vroot, vid):
        geom = vroot.find("geom", "hull")
        if geom is None or geom.mesh is None:
            raise ValueError(f"vehicle {vid!r}: a marine model needs a mesh geom named 'hull'")
        if geom.pos is not None or geom.quat is not None or geom.mesh.scale is not None:
            raise ValueError(f"vehicle {vid!r}: the hull geom and mesh must not be moved or scaled")
        f = geom.mesh.file

        def load_mesh():
            import trimesh  # only where the mesh itself is needed: trimesh takes ~2 s to import

            return trimesh.load(io.BytesIO(f.contents), file_type=f.extension.lstrip("."),
                                process=True)

        table = HydrostaticTable.for_mesh_file(f.contents, f.extension, load_mesh)
        return table, table.volume, load_mesh

    def _place_vehicles(self, vehicle_roots) -> None:
        d = self.data
        for vehicle, vroot in zip(self._vlist, vehicle_roots):
            spec = vehicle.spec
            R = frames.euler_to_rotmat(*spec.rpy)
            z = spec.pos[2] if spec.pos[2] is not None else vehicle.initial_height(self)
            if spec.pos[2] is None and self.environment.waves is not None and spec.effects.waves:
                z += float(self.environment.waves.elevation(spec.pos[0], spec.pos[1], 0.0))
            d.qpos[vehicle.qpos_adr:vehicle.qpos_adr + 3] = [spec.pos[0], spec.pos[1], z]
            d.qpos[vehicle.qpos_adr + 3:vehicle.qpos_adr + 7] = frames.rotmat_to_quat(R)
            d.qvel[vehicle.dof_adr:vehicle.dof_adr + 3] = R @ np.asarray(spec.vel_body, float)
            d.qvel[vehicle.dof_adr + 3:vehicle.dof_adr + 6] = spec.omega_body
            if spec.keyframe is not None:
                key = vroot.find("key", spec.keyframe)
                if key is None:
                    raise ValueError(f"vehicles.{spec.id}.keyframe: model {spec.model!r} has no "
                                     f"keyframe {spec.keyframe!r}")
                if key.act is not None:
                    d.act[vehicle.act_adr] = key.act
                if key.ctrl is not None:
                    d.ctrl[vehicle.actuator_ids_arr] = key.ctrl
        self.forward()

    def rewind(self, disturbances=None, waves=None) -> None:
        """Back to the state the world was built in (time 0, the initial poses, velocities,
        actuator states and setpoints, no impacts, no disturbance set), with these
        disturbances and, if given, this realisation of the world's sea state (same number of
        components; a new seed's phases): a new episode without compiling again."""
        if waves is not None:
            own = self.environment.waves
            if own is None or waves.amplitude.size != own.amplitude.size:
                raise ValueError("rewind: the waves must be a realisation of the world's own sea state")
            self.environment.waves = waves
            if self.native is not None:
                self.native.set_waves(waves)
        mujoco.mj_setState(self.model, self.data, self._initial, _STATE)
        self.disturbance_body[:] = 0.0
        self.disturbances_set += 1
        self.disturbance_world[:] = 0.0
        self.disturbances = disturbances if disturbances else None
        if self.quadrotors is not None:
            self.quadrotors.rewind()
        for v in self._vlist:
            v.achieved = None
        if self.marine is not None:
            self.marine.set_sea_state(None)  # the waves on the hulls evaluated anew at the first step
        self._warnings[:] = self._warning_counts()
        if self.native is not None:
            self.native.rewind(self)
        self.forward()

    def episode_state(self) -> dict:
        """What a checkpoint needs of the world: MuJoCo's integration state (time, qpos, qvel,
        act, ctrl, warm start, applied forces; not ``userdata``, which holds this process's
        address of the native parameter block), the disturbances set by hand, the drones'
        ditching state, each vehicle's last achieved wrench, and the poses of bodies, geoms and
        sites as the last step left them (computed at its start, one step behind ``qpos``: a
        sonar pinging right after a resume reads what it would have read). The world itself
        (model, sea, native block) is rebuilt from its plan and seed."""
        state = np.empty(mujoco.mj_stateSize(self.model, _CHECKPOINT_STATE))
        mujoco.mj_getState(self.model, self.data, state, _CHECKPOINT_STATE)
        return {"mujoco": state, "disturbance_body": self.disturbance_body.copy(),
                "disturbance_world": self.disturbance_world.copy(),
                "quadrotors": self.quadrotors.episode_state() if self.quadrotors is not None else None,
                "achieved": {v.id: v.achieved for v in self._vlist},
                "sea": self.marine.sea_state() if self.marine is not None else None,
                "kinematics": {k: getattr(self.data, k).copy() for k in _KINEMATICS}}

    def set_episode_state(self, s: dict) -> None:
        """Put back what :meth:`episode_state` returned (into a world built from the same plan
        and seed); MuJoCo's warning counters start again from this data's own."""
        mujoco.mj_setState(self.model, self.data, s["mujoco"], _CHECKPOINT_STATE)
        self.disturbance_body[:] = s["disturbance_body"]
        self.disturbances_set += 1
        self.disturbance_world[:] = s["disturbance_world"]
        if self.quadrotors is not None:
            self.quadrotors.set_episode_state(s["quadrotors"])
        for vid, a in s["achieved"].items():
            self.vehicles[vid].achieved = a
        if self.marine is not None:
            self.marine.set_sea_state(s["sea"])
        self._warnings[:] = self._warning_counts()
        self.forward()
        for k, v in s["kinematics"].items():  # as the steps left them, not forward's
            getattr(self.data, k)[:] = v

    # -- physics --------------------------------------------------------------------------------
    def passive(self, d: mujoco.MjData) -> None:
        """The passive-force callback body: all families' forces, disturbances, added mass."""
        pos = d.xpos[self._body_ids]
        R = d.xmat[self._body_ids].reshape(-1, 3, 3)
        vel = d.qvel[self._dof]
        v_world, omega = vel[:, :3], vel[:, 3:]
        wrench = self.disturbance_body.copy()
        t = d.time
        extra_world = self.disturbance_world
        if self.disturbances is not None:
            body, world_force = self.disturbances(t)
            wrench += body
            extra_world = extra_world + world_force
        for group in self.groups:
            i = group.index
            wrench[i] += group.wrench(d, t, pos[i], R[i], v_world[i], omega[i])
        force_world = np.einsum("nij,nj->ni", R, wrench[:, :3]) + extra_world
        d.qfrc_passive[self._dof[:, :3]] += force_world
        d.qfrc_passive[self._dof[:, 3:]] += wrench[:, 3:]
        if self.marine is not None:
            mujoco.mj_factorM(self.model, d)

    def forward(self) -> None:
        """mj_forward with our physics (consistent accelerations and sensors)."""
        if self.native is None:
            with passive.installed():
                mujoco.mj_forward(self.model, self.data)
            return
        self.native.attach()
        self.native.prepare(self.data.time, self.data.time)
        native_step.install()
        mujoco.mj_forward(self.model, self.data)

    def step(self, n: int = 1) -> None:
        """Advance n physics steps (one ``mj_step(m, d, nstep=n)`` call with the native step);
        raises :class:`SimulationDiverged` naming the vehicle and the last good time."""
        m, d = self.model, self.data
        if self.native is None:
            with passive.installed():
                for _ in range(n):
                    t = d.time
                    mujoco.mj_step(m, d)
                    self._check(t)
            return
        native = self.native
        t0 = d.time
        if native.disturbances:
            native.prepare(t0, t0 + n * self._dt)
        mujoco.mj_getState(m, d, self._saved_state, _STATE)
        saved_group = self.quadrotors.save() if self.quadrotors is not None else None
        saved_sea = self.marine.sea_state() if self.marine is not None else None
        saved_control = self.control.save() if self.control is not None else None
        native_step.install()
        self._stepping(True)
        try:
            mujoco.mj_step(m, d, n)
        finally:
            self._stepping(False)
        if native.status[0]:
            raise RuntimeError("native step: a random disturbance fell outside its prepared window")
        # a bad block: MuJoCo's checks of positions, velocities and accelerations warn and reset
        # the data (so the clock fell behind), or the state is not finite
        if (self._reset_by_mujoco(t0, n) or not math.isfinite(d.qpos[0])
                or not math.isfinite(d.qacc[0])):
            if saved_control is not None:  # the native control ticks are replayed too
                self.control.restore(saved_control)
            self._replay(saved_group, saved_sea, n)

    def _stepping(self, on: bool) -> None:
        """The native control ticks run inside the steps that follow (on) or no more."""
        if self.control is not None:
            self.control.stepping(on)

    # -- divergence ---------------------------------------------------------------------------
    def _replay(self, saved_group, saved_sea, n: int) -> None:
        """A block of steps went bad: step it again one by one from its start to name the step
        and the vehicle (deterministic, so the same step fails)."""
        m, d = self.model, self.data
        self._warnings[:] = self._warning_counts()
        mujoco.mj_setState(m, d, self._saved_state, _STATE)
        if saved_group is not None:
            self.quadrotors.restore(saved_group)
        if saved_sea is not None:
            self.marine.set_sea_state(saved_sea)
        self.native.attach()
        self._stepping(True)
        try:
            for _ in range(n):
                t = d.time
                mujoco.mj_step(m, d)
                self._check(t)
        finally:
            self._stepping(False)
        raise SimulationDiverged(None, float(d.time), "non-finite state after a block of steps "
                                 "that did not diverge when stepped again")

    def _warning_counts(self) -> list[int]:
        """MuJoCo's counts of the divergence warnings so far in this data."""
        return [self.data.warning[w].number for w in _DIVERGENCE_WARNINGS]

    def _reset_by_mujoco(self, t_before: float, n: int) -> bool:
        """MuJoCo resets the data when an acceleration goes bad (and zeroes its warning counters
        before counting that warning): then the clock did not advance by n steps."""
        return self.data.time < t_before + (n - 0.5) * self._dt

    def _check(self, t_before: float) -> None:
        d = self.data
        counts = self._warning_counts()
        reset = self._reset_by_mujoco(t_before, 1)
        if reset or any(c > k for c, k in zip(counts, self._warnings)):
            w = next((w for w, c, k in zip(_DIVERGENCE_WARNINGS, counts, self._warnings)
                      if c > k or (reset and c > 0)), _DIVERGENCE_WARNINGS[0])
            dof = int(d.warning[w].lastinfo)
            self._warnings[:] = counts
            raise SimulationDiverged(self._vehicle_of_dof(dof), t_before,
                                     f"MuJoCo {w.name} (dof {dof}); state was reset by MuJoCo")
        if not np.isfinite(d.qacc[0]) or not np.isfinite(d.qpos[0]):
            bad = ~np.isfinite(d.qvel[self._dof]).all(1) | ~np.isfinite(d.qacc[self._dof]).all(1)
            vid = self._vlist[int(np.argmax(bad))].id if bad.any() else None
            raise SimulationDiverged(vid, t_before, "non-finite state")

    def _vehicle_of_dof(self, dof: int) -> str | None:
        for v in self._vlist:
            if v.dof_adr <= dof < v.dof_adr + 6:
                return v.id
        return None

    # -- user API -------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def command(self, vehicle_id: str, **kwargs) -> None:
        """Forward a command to a vehicle's adapter (see each adapter's ``command``)."""
        self.vehicle(vehicle_id).command(**kwargs)

    def vehicle(self, vehicle_id: str):
        try:
            return self.vehicles[vehicle_id]
        except KeyError:
            raise KeyError(f"no vehicle {vehicle_id!r}; vehicles: {', '.join(self.vehicles)}") \
                from None

    def state(self, vehicle_id: str) -> VehicleState:
        return self.vehicle(vehicle_id).state()

    def states(self) -> dict[str, VehicleState]:
        """Every vehicle's state, computed in one compiled pass."""
        return {v.id: v.state_from(row) for v, row in zip(self._vlist, self.state_table())}

    def state_table(self) -> np.ndarray:
        """Every vehicle's kinematic state now, one row per vehicle in world order (its
        ``index``), the columns of :func:`swarm_sim.native.kinematics.states` (N, 31)."""
        out = kinematics.allocate(len(self._vlist))
        kinematics.states(self.data.qpos, self.data.qvel, self._qpos_adr, self._dof_adr, out)
        return out

    def set_disturbance(self, vehicle_id: str, force_body=(0, 0, 0), torque_body=(0, 0, 0),
                        force_world=(0, 0, 0)) -> None:
        """Constant external wrench until changed: body force and torque (N, N m), world force (N)."""
        i = self.vehicle(vehicle_id).index
        self.disturbances_set += 1
        self.disturbance_body[i] = np.concatenate([np.asarray(force_body, float),
                                                   np.asarray(torque_body, float)])
        self.disturbance_world[i] = np.asarray(force_world, float)

    def hydrostatic_lookup(self, vehicle, h: float, roll: float, pitch: float):
        """Submerged volume (m^3) and first moment (m^4, body) of a marine vehicle at (h, roll, pitch)."""
        g = self.marine
        k = list(g.vehicles).index(vehicle)
        V, S = g.tables.lookup(g.table_index[k:k + 1], np.array([h]), np.array([roll]),
                               np.array([pitch]))
        return float(V[0] * g.volume_scale[k]), S[0] * g.volume_scale[k]

    def new_impacts(self) -> list[tuple[str, float, np.ndarray]]:
        """(vehicle id, time s, world velocity m/s) of aerial vehicles that reached the water
        since the last call; such a vehicle has ditched (see :mod:`swarm_sim.vehicles.quadrotor`)."""
        if self.quadrotors is None or not self.quadrotors.crashed.any():
            return []
        group = self.quadrotors
        return [(group.vehicles[i].id, t, v) for i, t, v in group.new_impacts()]

    def crashed(self) -> np.ndarray:
        """Per vehicle in world order: whether it has ditched (aerial vehicles in the water)."""
        out = np.zeros(len(self._vlist), bool)
        if self.quadrotors is not None:
            out[self.quadrotors.index] = self.quadrotors.crashed
        return out

    def disturbance_wrenches(self, t: float | None = None, rotations=None) -> np.ndarray:
        """Per vehicle in world order: the external disturbance acting at time t (s, default
        now) in body frame, (N, 6) in N and N m: the scenario's disturbances plus those set with
        :meth:`set_disturbance` (world forces rotated into the body by ``rotations``, (N, 3, 3)
        body -> world, default the current ones)."""
        t = self.time if t is None else t
        body = self.disturbance_body.copy()
        world = self.disturbance_world.copy()
        if self.disturbances is not None:
            b, w = self.disturbances(t)
            body += b
            world += w
        if world.any():
            if rotations is None:
                rotations = [s.rotation for s in self.states().values()]
            body[:, :3] += to_body(np.asarray(rotations), world)
        return body

    def vehicle_contacts(self) -> np.ndarray:
        """Per vehicle in world order: how many of MuJoCo's current contacts touch another
        vehicle (hull against hull; the contacts of the last step)."""
        if not hasattr(self, "_geom_vehicle"):
            owner = np.full(self.model.nbody, -1, int)
            for v in self._vlist:
                owner[v.body_id] = v.index
            self._geom_vehicle = owner[self.model.body_rootid[self.model.geom_bodyid]]
        out = np.zeros(len(self._vlist), int)
        n = self.data.ncon
        if n:
            g = self._geom_vehicle[self.data.contact.geom[:n]]
            pair = (g[:, 0] >= 0) & (g[:, 1] >= 0) & (g[:, 0] != g[:, 1])
            np.add.at(out, g[pair, 0], 1)
            np.add.at(out, g[pair, 1], 1)
        return out

    def mass_matrix(self) -> np.ndarray:
        """Dense generalised mass matrix (nv x nv) including the added mass (after forward())."""
        M = np.zeros((self.model.nv, self.model.nv))
        mujoco.mj_fullM(self.model, self.data, M)  # MuJoCo 4: (m, d, dst)
        return M

    def kinetic_energy(self) -> dict[str, float]:
        """1/2 qdot^T (M_RB + M_A) qdot per vehicle (J), the Kirchhoff-conserved energy."""
        self.forward()
        Mq = np.zeros(self.model.nv)
        mujoco.mj_mulM(self.model, self.data, Mq, self.data.qvel)
        e = 0.5 * self.data.qvel * Mq
        return {v.id: float(e[v.dof_adr:v.dof_adr + 6].sum()) for v in self._vlist}

    def close(self) -> None:
        if self.native is None:
            passive.unregister(self.model)
        else:
            self.native.detach()
