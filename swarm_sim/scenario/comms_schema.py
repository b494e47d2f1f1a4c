"""The scenario schema's communication keys: who hears whom over which medium, at what bit rate
and under which encoding, and when each vehicle broadcasts (periodic or event-triggered).

The rules behind the keys (airtime, half duplex, collisions, TDMA slots, loss with range, the
encoding's bytes per field) are in docs/communication.md.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from swarm_sim.scenario.common import Strict

DEFAULT_SOUND_SPEED = 1500.0  # m/s: sea water (an acoustic network that does not give its own)


class LinkConfig(Strict):
    """Who hears whom over one medium. Named topologies are symmetric unless ``directed``;
    ``edges`` are [sender, receiver] pairs."""

    topology: Literal["complete", "star", "chain", "ring", "edges"] = "complete"
    hub: str | None = None  # star centre (default: the formation leader)
    order: list[str] | None = None  # chain/ring order (default: vehicles in file order)
    edges: list[tuple[str, str]] | None = None
    directed: bool = False  # named topologies: only hub->others / along the order
    delay: float = Field(0.0, ge=0)  # s: a modem's processing, from a message's arrival to the inbox
    loss: float = Field(0.0, ge=0, le=1)  # probability a message is dropped (within reliable_range)
    # radio: no travel time, a modem per vehicle; acoustic: travel time range / sound_speed, half
    # duplex, collisions where arrivals overlap at a receiver (default: acoustic if sound_speed)
    medium: Literal["radio", "acoustic"] | None = None
    sound_speed: float | None = Field(None, gt=0)  # m/s (acoustic; default 1500, sea water)
    interval: float = Field(0.0, ge=0)  # s: a sender broadcasts at most this often (modem slots)
    bit_rate: float | None = Field(None, gt=0)  # bit/s of each modem; unset: no airtime
    encoding: Literal["float64", "float32", "compact"] = "float32"  # bytes per field: the docs
    tdma: bool = False  # the interval is a TDMA frame, one slot per sender in member order
    reliable_range: float | None = Field(None, ge=0)  # m: loss is ``loss`` up to here
    max_range: float | None = Field(None, gt=0)  # m: loss rises linearly to 1 at this range

    @model_validator(mode="after")
    def _consistent(self):
        if self.topology == "edges" and not self.edges:
            raise ValueError("topology 'edges' needs a list of [sender, receiver] edges")
        if self.medium == "radio" and self.sound_speed is not None:
            raise ValueError("sound_speed: a radio network has no acoustic travel time (medium "
                             "'acoustic', or leave sound_speed out)")
        if self.tdma and self.interval <= 0:
            raise ValueError("tdma: the TDMA frame is the 'interval' (s): give interval > 0")
        if self.reliable_range is not None and self.max_range is None:
            raise ValueError("reliable_range: give max_range too (m, where loss reaches 1)")
        if self.max_range is not None and (self.reliable_range or 0.0) >= self.max_range:
            raise ValueError(f"reliable_range ({self.reliable_range} m) must be below max_range "
                             f"({self.max_range} m)")
        return self

    @property
    def kind(self) -> str:
        """'acoustic' or 'radio': the medium given, else acoustic when sound_speed is given."""
        return self.medium or ("acoustic" if self.sound_speed is not None else "radio")

    @property
    def speed_of_sound(self) -> float | None:
        """m/s for an acoustic network (its own or sea water's), None for radio."""
        if self.kind != "acoustic":
            return None
        return self.sound_speed if self.sound_speed is not None else DEFAULT_SOUND_SPEED


class NetworkConfig(LinkConfig):
    """One of several networks (a radio net in the air and on the surface, an acoustic one under
    water): its own members, topology, delay, loss, modem slots and bit rate."""

    name: str
    members: list[str] | Literal["all"] = "all"


class BroadcastConfig(Strict):
    """When a vehicle broadcasts. ``periodic``: at every control tick (each network's
    ``interval`` still limits it). ``event_triggered``: when its state has drifted more than
    ``threshold`` m from what its receivers predict from its last message (position dead-reckoned
    at the message's velocity; a hub's relayed references at theirs), or its velocity more than
    ``velocity_threshold`` m/s from the message's, but never sooner than ``min_interval`` s after
    its last message (no Zeno behaviour) and at the latest ``max_interval`` s after it."""

    policy: Literal["periodic", "event_triggered"] = "periodic"
    threshold: float | None = Field(None, gt=0)  # m
    velocity_threshold: float | None = Field(None, gt=0)  # m/s
    min_interval: float = Field(0.0, ge=0)  # s
    max_interval: float | None = Field(None, gt=0)  # s: a heartbeat

    @model_validator(mode="after")
    def _rule(self):
        given = [k for k in ("threshold", "velocity_threshold", "max_interval")
                 if getattr(self, k) is not None] + (["min_interval"] if self.min_interval else [])
        if self.policy == "periodic":
            if given:
                raise ValueError(f"{', '.join(given)}: the periodic policy broadcasts at every tick; "
                                 "these keys belong to policy 'event_triggered'")
            return self
        if self.threshold is None and self.velocity_threshold is None:
            raise ValueError("event_triggered needs a 'threshold' (m) or a 'velocity_threshold' (m/s)")
        if self.min_interval <= 0:
            raise ValueError("min_interval: event_triggered needs a minimum time between messages "
                             "(s, > 0), or its events may accumulate (Zeno behaviour)")
        if self.max_interval is not None and self.max_interval < self.min_interval:
            raise ValueError(f"max_interval ({self.max_interval} s) is below min_interval "
                             f"({self.min_interval} s)")
        return self


class CommunicationConfig(LinkConfig):
    """One network over every vehicle (the link keys here), or several (``networks``); a vehicle
    in several broadcasts on each and hears on each. ``broadcast``: every vehicle's policy (a
    vehicle's own ``broadcast`` key overrides it)."""

    networks: list[NetworkConfig] = []
    broadcast: BroadcastConfig = BroadcastConfig()

    @model_validator(mode="after")
    def _one_or_several(self):
        if self.networks:
            top = sorted(self.model_fields_set - {"networks", "broadcast"})
            if top:
                raise ValueError(f"with 'networks', give the link keys in each network, not here "
                                 f"({', '.join(top)})")
            names = [n.name for n in self.networks]
            if len(set(names)) != len(names):
                raise ValueError("networks: names must be unique")
        return self

    def all_networks(self) -> list:
        """The networks, the top-level one named 'comms' when none are listed."""
        if self.networks:
            return list(self.networks)
        return [NetworkConfig(name="comms", **self.model_dump(exclude={"networks", "broadcast"},
                                                              exclude_unset=True))]
