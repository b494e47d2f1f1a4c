extends: seed004_quadrotor_swarm.yaml
name: seed004_quadrotor_swarm_rotor_effects
description: >
  Seed 004's scenario 2 (a leader and five quadrotors from +-45 deg attitudes through two
  pillars) with the rotor effects switched on: each drone's wake pushes down on the drones below
  it (gym-pybullet-drones' downwash model) and the rotors gain thrust near the water (ground
  effect). Results: docs/seed004.md, docs/sea-and-air.md.
effects: {downwash: true, ground_effect: true}
