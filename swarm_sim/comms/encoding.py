"""How many bytes a message takes on the air: its fields and payload under a declared encoding.

Three encodings (bytes per number; the table is in docs/communication.md):

- ``float64``: every number as an IEEE double (8 bytes), the time too;
- ``float32``: every number as a single (4 bytes), the time as milliseconds in 4 bytes;
- ``compact``: the navigation fields in fixed point (position 3 bytes per axis at 1 cm, up to
  +-83.9 km; velocity 2 bytes at 1 cm/s, up to +-327 m/s; heading 2 bytes at 2 pi / 65536;
  acceleration 2 bytes at 1 mm/s^2) as acoustic modem packets do; other numbers as singles.

A message is a header (the sender as a 1-byte index, a 1-byte type and length, the send time),
position, velocity and heading, then its payload: every entry a 1-byte tag and its value; a
vehicle id inside a payload is a 1-byte index; a list or array a 1-byte count (2 above 255) and
its numbers; a relayed reference (:class:`~swarm_sim.api.Target`) a 1-byte flag set, position,
velocity, acceleration and, where it has one, heading; a contact (the search mission's) its
origin, a 2-byte number, its time, position and a 1-byte domain and sensor. The sizes count the
bits; the values are delivered as computed (the compact resolutions lie far below the
navigation errors the sensors model).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from swarm_sim.api import Message, Target


@dataclass(frozen=True)
class Encoding:
    """Bytes per field of one encoding."""

    name: str
    time: int  # the send time
    position: int  # per axis
    velocity: int  # per axis
    heading: int
    acceleration: int  # per axis
    number: int  # any other number

    @property
    def header(self) -> int:
        """Sender index (1), type and length (1), send time."""
        return 2 + self.time

    @cached_property
    def navigation(self) -> int:
        """A message without payload: header, position, velocity and heading (bytes)."""
        return self.header + 3 * self.position + 3 * self.velocity + self.heading

    def target(self, heading: bool) -> int:
        """A relayed reference: flags, position, velocity, acceleration, heading if it has one."""
        return (1 + 3 * self.position + 3 * self.velocity + 3 * self.acceleration
                + (self.heading if heading else 0))


ENCODINGS = {
    "float64": Encoding("float64", time=8, position=8, velocity=8, heading=8, acceleration=8, number=8),
    "float32": Encoding("float32", time=4, position=4, velocity=4, heading=4, acceleration=4, number=4),
    "compact": Encoding("compact", time=4, position=3, velocity=2, heading=2, acceleration=2, number=4),
}


def _count(n: int) -> int:
    return 1 if n <= 255 else 2


def value_bytes(value, enc: Encoding) -> int:
    """Bytes of one payload value (without its tag)."""
    if value is None or isinstance(value, (bool, np.bool_)):
        return 1
    if isinstance(value, (int, float, np.number)):
        return enc.number
    if isinstance(value, Target):
        return enc.target(value.heading is not None)
    if isinstance(value, np.ndarray):
        return _count(value.size) + value.size * enc.number
    if isinstance(value, str):
        return 1 + len(value.encode())
    if isinstance(value, dict):  # keys: vehicle ids or field names, a 1-byte index or tag each
        return _count(len(value)) + sum(1 + value_bytes(v, enc) for v in value.values())
    if isinstance(value, (list, tuple)):
        if value and hasattr(value[0], "origin") and hasattr(value[0], "number"):  # contacts
            return _count(len(value)) + len(value) * (1 + 2 + enc.time + 3 * enc.position + 1)
        return _count(len(value)) + sum(value_bytes(v, enc) for v in value)
    raise TypeError(f"a message payload holds a {type(value).__name__}, which has no declared "
                    "encoding (numbers, arrays, lists, dicts, strings, Targets and contacts do)")


def message_bytes(msg: Message, enc: Encoding) -> int:
    """The message's size (bytes) under the encoding: header, navigation fields, payload."""
    size = enc.navigation
    for value in msg.payload.values():
        size += 1 + value_bytes(value, enc)
    return size
