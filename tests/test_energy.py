"""Without thrust the fluid only takes energy: total mechanical energy never increases.

Energy = 1/2 qdot^T (M_RB + M_A) qdot (the Kirchhoff energy, conserved by the C_A terms,
Fossen 2021 Sec. 6.4) + the potential of gravity at the CG and buoyancy at the CB.
"""

import numpy as np
import pytest

from swarm_sim import Environment, PhysicsOptions, VehicleSpec, World

RHO, M, ZG = 1030.0, 30.479, 0.0196
LIFT = ["Y_uv", "Z_uw", "M_uw", "N_uv", "Y_ur", "Z_uq", "M_uq", "N_ur"]


def remus_energy(world):
    s = world.state("auv")
    # B = W acting at the CB (origin): the potential is m g (height of the CG above the CB)
    return world.kinetic_energy()["auv"] + M * 9.81 * (s.rotation @ [0, 0, -ZG])[2]


@pytest.mark.parametrize("lift", [False, True], ids=["damping-only", "with-lift"])
def test_coasting_remus_loses_energy_every_step(lift):
    overrides = {"displaced_volume": M / RHO}
    if not lift:
        overrides.update({k: 0.0 for k in LIFT})
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -50), vel_body=(1.5, 0.3, -0.2),
                               omega_body=(0.5, 0.2, -0.3), overrides=overrides)],
                  environment=Environment(water_density=RHO),
                  physics=PhysicsOptions(integrator="rk4"))
    energy = [remus_energy(world)]
    for _ in range(600):
        world.step(5)
        energy.append(remus_energy(world))
    energy = np.array(energy)
    assert np.all(np.diff(energy) <= 1e-9)
    assert energy[-1] < 0.25 * energy[0]  # and most of it is gone after 6 s (22 % left with lift)


def test_kirchhoff_terms_alone_conserve_energy():
    # no damping, no lift, CG at the CB: the added-mass (Kirchhoff) dynamics conserve energy
    # exactly; RK4 at 2 ms keeps it to 1e-6 relative over 5 s of tumbling
    zero = {k: 0.0 for k in LIFT + ["X_u|u|", "Y_v|v|", "Y_r|r|", "Z_w|w|", "Z_q|q|", "K_p|p|",
                                    "M_w|w|", "M_q|q|", "N_v|v|", "N_r|r|"]}
    world = World([VehicleSpec("auv", "remus100", pos=(0, 0, -50), vel_body=(1.0, 0.4, -0.3),
                               omega_body=(0.6, 0.3, -0.4),
                               overrides={"displaced_volume": M / RHO, "com": [0, 0, 0], **zero})],
                  environment=Environment(water_density=RHO),
                  physics=PhysicsOptions(integrator="rk4"))
    e0 = world.kinetic_energy()["auv"]
    world.step(2500)
    assert world.kinetic_energy()["auv"] == pytest.approx(e0, rel=1e-6)


def test_coasting_usv_kinetic_energy_never_increases():
    world = World([VehicleSpec("usv", "usv", pos=(0, 0, None), vel_body=(2.0, 0.5, 0.0),
                               omega_body=(0, 0, 0.5))], physics=PhysicsOptions(integrator="rk4"))
    ke = [world.kinetic_energy()["usv"]]
    for _ in range(600):
        world.step(5)
        ke.append(world.kinetic_energy()["usv"])
    ke = np.array(ke)
    assert np.all(np.diff(ke) <= 1e-9)
    assert ke[-1] < 1e-3 * ke[0]
