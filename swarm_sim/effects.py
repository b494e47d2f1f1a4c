"""Which of the switchable physical effects a vehicle feels (scenario key ``effects:``, and
``vehicles.<id>.effects`` for one vehicle). Each effect's model, source and cost:
docs/sea-and-air.md.

A scenario that says nothing feels what it felt before these effects existed: the waves of its
sea state (if it gives ``environment.waves``) and nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace


@dataclass(frozen=True)
class Effects:
    """One flag per effect."""

    # the sea state's pressure (Froude-Krylov), orbital velocity and diffraction on the hulls, and
    # its surface under the drones' rotors
    waves: bool = True
    hull_wind: bool = False  # wind force and yaw moment on surface vessels (Fossen 2021)
    propeller_inflow: bool = False  # thrust and torque from K_T(J), K_Q(J)
    fin_stall: bool = False  # fin lift from the local angle of attack with stall, induced drag
    downwash: bool = False  # a drone's wake pushing down on the drones below it
    ground_effect: bool = False  # extra rotor thrust near the water or a deck (Cheeseman-Bennett)

    def updated(self, changes: dict | None) -> Effects:
        """A copy with some flags changed (a vehicle's overrides of the scenario's)."""
        return replace(self, **(changes or {}))

    def on(self) -> list[str]:
        return [f.name for f in fields(self) if getattr(self, f.name)]
