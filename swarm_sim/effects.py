"""Which of the switchable physical effects a vehicle feels (scenario key ``effects:``, and
``vehicles.<id>.effects`` for one vehicle). Each effect's model, source and cost:
docs/sea-and-air.md.

A scenario that says nothing feels what it felt before these effects existed: the waves of its
sea state (if it gives ``environment.waves``) and nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

DESCRIPTIONS = {
    "waves": "the sea state's orbital velocity, pressure (Froude-Krylov) and diffraction on the "
             "hulls, and its surface under the drones' rotors (ground effect)",
    "hull_wind": "wind force and yaw moment on surface vessels (Fossen 2021, eqs. 10.10-10.16)",
    "propeller_inflow": "propeller thrust and torque from K_T(J), K_Q(J) with the advance speed",
    "fin_stall": "fin lift from the local angle of attack with stall, and induced drag",
    "downwash": "the vertical force of a drone's wake on the drones below it",
    "ground_effect": "extra rotor thrust near the water or a vessel's deck (Cheeseman-Bennett)",
}


@dataclass(frozen=True)
class Effects:
    """One flag per effect (see :data:`DESCRIPTIONS`)."""

    waves: bool = True
    hull_wind: bool = False
    propeller_inflow: bool = False
    fin_stall: bool = False
    downwash: bool = False
    ground_effect: bool = False

    def updated(self, changes: dict | None) -> Effects:
        """A copy with some flags changed (a vehicle's overrides of the scenario's)."""
        return replace(self, **(changes or {}))

    @classmethod
    def all(cls) -> Effects:
        return cls(**{f.name: True for f in fields(cls)})

    def on(self) -> list[str]:
        return [f.name for f in fields(self) if getattr(self, f.name)]
