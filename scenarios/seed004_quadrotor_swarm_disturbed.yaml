extends: seed004_quadrotor_swarm.yaml
name: seed004_quadrotor_swarm_disturbed
description: >
  seed004_quadrotor_swarm in wind and with imperfect sensing and links: a 3 m/s mean wind with
  2 m/s gusts (8 s period), navigation noise (0.1 m, 0.05 m/s, 0.5 deg, 0.01 rad/s), proximity
  points with 0.1 m noise, 20 ms link delay and 5 % loss. Results: docs/seed004.md.

environment:
  wind: {velocity: [0.0, 3.0, 0.0], gust_amplitude: [2.0, 2.0, 0.5], gust_period: 8.0}

vehicles:
  leader: &noisy {sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.5,
                            rate_noise: 0.01}, proximity: {range: 6.0, noise: 0.1}}
  f1: *noisy
  f2: *noisy
  f3: *noisy
  f4: *noisy
  f5: *noisy

communication: {delay: 0.02, loss: 0.05}
