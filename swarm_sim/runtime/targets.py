"""Where each vehicle should be: one target source per vehicle, chosen when the run is built.

- :class:`OwnPath`: the vehicle knows its path (its own ``reference``, or the formation leader's).
- :class:`RelayedPath`: a hub computes the vehicle's path and sends it over the comms graph; the
  vehicle dead-reckons the newest relayed state over the delay (second order).
- :class:`FormationSlot`: a follower's slot, from the leader's state as heard over the comms
  graph (dead-reckoned over the delay), from the leader's reference (a virtual leader), or along
  the leader's path. :meth:`FormationSlot.true_slot` gives the slot from the leader's true state,
  for the metrics (free of sensing and comms).

Each source is called as ``source(t, inbox) -> Target | None`` (None: nothing heard yet, hold).
:class:`FormationSlotRows` gives a control group's slots from the leader's state in one pass.
"""

from __future__ import annotations

import numpy as np

from swarm_sim.api import Message, Target, TargetBatch
from swarm_sim.native.radio import MOVING_SPEED  # m/s: the slots' course or yaw (one value for both)
from swarm_sim.references import Formation


def formation_heading(velocity, yaw: float) -> float:
    """The leader's heading for its formation frame: its course when moving, else its yaw (rad)."""
    if np.linalg.norm(velocity[:2]) > MOVING_SPEED:
        return float(np.arctan2(velocity[1], velocity[0]))
    return float(yaw)


def time_only(target) -> bool:
    """Whether a target is a function of time alone (its own path, or a formation slot on the
    scenario's reference): what a native group prepares ahead, and one that reads no inbox."""
    return type(target) is OwnPath or (isinstance(target, FormationSlot) and target.mode != "state")


class OwnPath:
    def __init__(self, path):
        self.path = path

    def __call__(self, t: float, inbox: dict[str, Message]) -> Target:
        return self.path(t)

    def rows(self, times: np.ndarray):
        """The targets at T times (s) at once where the path gives them so (position,
        velocity, acceleration (T, 3), heading (T,)), as calls at each time would; else None."""
        rows_of = getattr(self.path, "rows", None)
        return rows_of(times) if rows_of is not None else None


class RelayedPath:
    def __init__(self, vehicle_id: str, hub: str):
        self.vehicle_id, self.hub = vehicle_id, hub

    def __call__(self, t: float, inbox: dict[str, Message]) -> Target | None:
        msg = inbox.get(self.hub)
        ref = msg.payload.get("references", {}).get(self.vehicle_id) if msg is not None else None
        if ref is None:
            return None
        dt = t - msg.t_sent
        return Target(ref.position + ref.velocity * dt + 0.5 * ref.acceleration * dt * dt,
                      ref.velocity + ref.acceleration * dt, ref.heading, ref.acceleration)


class FormationSlot:
    def __init__(self, formation: Formation, vehicle_id: str, leader_path):
        self.f, self.vehicle_id, self.leader_path = formation, vehicle_id, leader_path
        self.mode = "path" if formation.cfg.frame == "path" else formation.cfg.source

    def _from_reference(self, t: float) -> Target:
        if self.mode == "path":
            return self.f.slot_on_path(self.vehicle_id, t, self.leader_path)
        lt = self.leader_path(t)
        return self.f.slot(self.vehicle_id, t, lt.position, lt.velocity, lt.heading)

    def __call__(self, t: float, inbox: dict[str, Message]) -> Target | None:
        if self.mode != "state":
            return self._from_reference(t)
        msg = inbox.get(self.f.leader)
        if msg is None:
            return None
        pos = msg.position + msg.velocity * (t - msg.t_sent)
        return self.f.slot(self.vehicle_id, t, pos, msg.velocity,
                           formation_heading(msg.velocity, msg.heading))

    def rows(self, times: np.ndarray):
        """:meth:`OwnPath.rows` of a slot on the scenario's reference (along its path, or in
        the world frame where the reference gives many times at once); else None."""
        if self.mode == "path":
            position, velocity = self.f.slots_on_path(self.vehicle_id, times, self.leader_path)
            n = len(times)
            return position, velocity, np.zeros((n, 3)), np.full(n, np.nan)
        rows_of = getattr(self.leader_path, "rows", None)
        if self.mode != "reference" or self.f.cfg.frame != "world" or rows_of is None:
            return None
        position, velocity, _, heading = rows_of(times)
        d, dd = self.f.offsets_and_rates(self.vehicle_id, times.tolist())
        return position + d, velocity + dd, np.zeros((len(times), 3)), heading

    def true_slots(self, times: np.ndarray):
        """The slots (T, 3, m) and headings (T,, rad, NaN for none) at several times at once,
        as :meth:`true_slot` gives them one by one, where :meth:`rows` gives them; else None."""
        rows = self.rows(times)
        return None if rows is None else (rows[0], rows[3])

    def true_slot(self, t: float, leader_state) -> Target:
        """The slot (m, m/s; heading rad or None) from the leader's true state at t (None for a
        virtual leader, whose reference is its true state)."""
        if self.mode != "state":
            return self._from_reference(t)
        s = leader_state
        return self.f.slot(self.vehicle_id, t, s.position, s.vel_world,
                           formation_heading(s.vel_world, s.rpy[2]))


class FormationSlotRows:
    """The targets of a group's followers whose sources are :class:`FormationSlot` s of one
    formation from the leader's state as each heard it (``source: state``), computed together:
    the same numbers as each slot's ``__call__`` (the same operations row by row; the rotation
    as a stacked matrix product, which numpy evaluates as the single one), without a Target
    per vehicle."""

    def __init__(self, slots: list[FormationSlot]):
        self.f = slots[0].f
        self.slots = slots
        self._constant = None
        if all(e.constant for s in slots for e in self.f.offsets[s.vehicle_id]):
            self._constant = self._offsets(0.0)  # the same at every t

    @staticmethod
    def applies(sources) -> bool:
        """Whether every source is a ``state`` slot of one formation."""
        return bool(sources) and all(isinstance(s, FormationSlot) and s.mode == "state"
                                     and s.f is sources[0].f for s in sources)

    def _offsets(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The offsets d_i(t) and their rates, (N, 3) each (:meth:`Formation.offset_and_rate`)."""
        if self._constant is not None:
            return self._constant
        pairs = [self.f.offset_and_rate(s.vehicle_id, t) for s in self.slots]
        return np.array([d for d, _ in pairs]), np.array([dd for _, dd in pairs])

    def __call__(self, t: float, boxes: list[dict[str, Message]]) -> TargetBatch:
        """The slots from the leader's newest message in each follower's inbox, dead-reckoned
        to t (s); rows without one are not valid."""
        n = len(boxes)
        pos, vel = np.zeros((n, 3)), np.zeros((n, 3))
        sent, yaw = np.zeros(n), np.zeros(n)
        msgs = [box.get(self.f.leader) for box in boxes]
        valid = np.array([m is not None for m in msgs], bool)
        heard = [m for m in msgs if m is not None]
        if heard:
            pos[valid] = [m.position for m in heard]
            vel[valid] = [m.velocity for m in heard]
            sent[valid] = [m.t_sent for m in heard]
            yaw[valid] = [m.heading for m in heard]
        pos += vel * (t - sent)[:, None]
        return self._rows(t, valid, pos, vel, yaw)

    @property
    def frame_mode(self) -> int:
        """1: the slots in the world frame; 2: in the leader's heading frame
        (:func:`swarm_sim.native.radio.leader_slot`'s modes)."""
        return 2 if self.f.cfg.frame == "leader_heading" else 1

    def offsets_at(self, times) -> tuple[np.ndarray, np.ndarray]:
        """The offsets and their rates at each of T times (s): (T, N, 3) each, contiguous."""
        if self._constant is not None:
            d, dd = self._constant
            return np.repeat(d[None], len(times), axis=0), np.repeat(dd[None], len(times), axis=0)
        pairs = [self.f.offsets_and_rates(s.vehicle_id, times) for s in self.slots]
        return (np.ascontiguousarray(np.stack([d for d, _ in pairs], axis=1)),
                np.ascontiguousarray(np.stack([dd for _, dd in pairs], axis=1)))

    def _rows(self, t, valid, pos, vel, yaw) -> TargetBatch:
        n = len(valid)
        moving = np.linalg.norm(vel[:, :2], axis=1) > MOVING_SPEED
        heading = np.where(moving, np.arctan2(vel[:, 1], vel[:, 0]), yaw)
        d, dd = self._offsets(t)
        if self.f.cfg.frame == "leader_heading":
            c, s = np.cos(heading), np.sin(heading)
            R = np.zeros((n, 3, 3))
            R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
            d, dd = (R @ d[:, :, None])[:, :, 0], (R @ dd[:, :, None])[:, :, 0]
            heading = np.full(n, np.nan)
        out = TargetBatch(valid, pos + d, vel + dd, heading, np.zeros((n, 3)))
        out.position[~valid] = 0.0
        out.velocity[~valid] = 0.0
        out.heading[~valid] = np.nan
        return out
