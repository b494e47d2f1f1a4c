# Written by benchmarks/make_swarm100.py: edit that script, not this file.
name: swarm100
description: >
  100 vehicles in one formation: a quadrotor leads along a line east at 10 m and 1.5 m/s, three
  drones fly a wedge behind it, 48 USVs follow in a 6 x 8 grid on the surface and 48 REMUS in a
  staggered 6 x 8 grid at 15 m depth; every follower steers for its slot from the leader's state
  as heard over a directed star link (50 ms delay, 2 % loss). Cascaded PID on the drones, LOS
  guidance + PID on the vessels. The speed benchmark's large scenario, at 4 ms physics steps (a
  USV and a REMUS turning for 20 s end within 6 mm of where 2 ms steps put them).
seed: 3
duration: 60.0
physics: {timestep: 0.004, integrator: implicitfast}
environment:
  current: {velocity: [0.0, 0.05, 0.0]}
  wind: {velocity: [1.0, 0.0, 0.0]}

reference: {type: line, start: [0.0, 0.0, 10.0], heading_deg: 0.0, speed: 1.5}

vehicles:
  uav0: &drone {model: quadrotor, keyframe: hover, controller: {type: quadrotor_pid, rate: 125},
      sensors: {position_noise: 0.05, velocity_noise: 0.02, attitude_noise_deg: 0.2}, radius: 0.3,
      initial: {pos: [0.0, 0.0, 10.0]}}
  uav1: {<<: *drone, initial: {pos: [-5.00, 6.29, 9.81], vel_body: [0.0, 0.0, 0.0]}}
  uav2: {<<: *drone, initial: {pos: [-7.37, -4.58, 10.09], vel_body: [0.0, 0.0, 0.0]}}
  uav3: {<<: *drone, initial: {pos: [-11.13, 1.23, 10.17], vel_body: [0.0, 0.0, 0.0]}}
  usv1: &usv {model: usv, controller: {type: usv_los_pid, rate: 10},
      sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.5}, radius: 1.1,
      initial: {pos: [-20.93, -33.56, null], vel_body: [1.5, 0.0, 0.0]}}
  auv1: &auv {model: remus100, controller: {type: auv_los_pid, rate: 10},
      sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.2}, radius: 0.9,
      initial: {pos: [-24.61, -29.76, -14.91], vel_body: [1.5, 0.0, 0.0]}}
  usv2: {<<: *usv, initial: {pos: [-19.89, -23.51, null], vel_body: [1.5, 0.0, 0.0]}}
  auv2: {<<: *auv, initial: {pos: [-24.19, -20.02, -14.55], vel_body: [1.5, 0.0, 0.0]}}
  usv3: {<<: *usv, initial: {pos: [-18.56, -15.32, null], vel_body: [1.5, 0.0, 0.0]}}
  auv3: {<<: *auv, initial: {pos: [-23.91, -9.10, -14.83], vel_body: [1.5, 0.0, 0.0]}}
  usv4: {<<: *usv, initial: {pos: [-20.27, -5.33, null], vel_body: [1.5, 0.0, 0.0]}}
  auv4: {<<: *auv, initial: {pos: [-24.62, -1.25, -15.20], vel_body: [1.5, 0.0, 0.0]}}
  usv5: {<<: *usv, initial: {pos: [-19.53, 3.54, null], vel_body: [1.5, 0.0, 0.0]}}
  auv5: {<<: *auv, initial: {pos: [-26.28, 10.07, -14.96], vel_body: [1.5, 0.0, 0.0]}}
  usv6: {<<: *usv, initial: {pos: [-20.82, 16.37, null], vel_body: [1.5, 0.0, 0.0]}}
  auv6: {<<: *auv, initial: {pos: [-24.99, 21.10, -14.86], vel_body: [1.5, 0.0, 0.0]}}
  usv7: {<<: *usv, initial: {pos: [-20.35, 23.79, null], vel_body: [1.5, 0.0, 0.0]}}
  auv7: {<<: *auv, initial: {pos: [-24.73, 30.25, -14.91], vel_body: [1.5, 0.0, 0.0]}}
  usv8: {<<: *usv, initial: {pos: [-21.05, 35.18, null], vel_body: [1.5, 0.0, 0.0]}}
  auv8: {<<: *auv, initial: {pos: [-24.76, 39.05, -14.81], vel_body: [1.5, 0.0, 0.0]}}
  usv9: {<<: *usv, initial: {pos: [-31.29, -35.53, null], vel_body: [1.5, 0.0, 0.0]}}
  auv9: {<<: *auv, initial: {pos: [-34.26, -30.00, -15.03], vel_body: [1.5, 0.0, 0.0]}}
  usv10: {<<: *usv, initial: {pos: [-31.28, -25.17, null], vel_body: [1.5, 0.0, 0.0]}}
  auv10: {<<: *auv, initial: {pos: [-35.59, -20.32, -14.81], vel_body: [1.5, 0.0, 0.0]}}
  usv11: {<<: *usv, initial: {pos: [-29.14, -15.43, null], vel_body: [1.5, 0.0, 0.0]}}
  auv11: {<<: *auv, initial: {pos: [-34.97, -9.49, -15.15], vel_body: [1.5, 0.0, 0.0]}}
  usv12: {<<: *usv, initial: {pos: [-28.80, -4.51, null], vel_body: [1.5, 0.0, 0.0]}}
  auv12: {<<: *auv, initial: {pos: [-34.77, 0.75, -14.75], vel_body: [1.5, 0.0, 0.0]}}
  usv13: {<<: *usv, initial: {pos: [-30.19, 4.33, null], vel_body: [1.5, 0.0, 0.0]}}
  auv13: {<<: *auv, initial: {pos: [-34.31, 10.02, -15.28], vel_body: [1.5, 0.0, 0.0]}}
  usv14: {<<: *usv, initial: {pos: [-29.66, 15.78, null], vel_body: [1.5, 0.0, 0.0]}}
  auv14: {<<: *auv, initial: {pos: [-33.52, 19.60, -14.72], vel_body: [1.5, 0.0, 0.0]}}
  usv15: {<<: *usv, initial: {pos: [-29.43, 26.42, null], vel_body: [1.5, 0.0, 0.0]}}
  auv15: {<<: *auv, initial: {pos: [-33.92, 30.01, -15.19], vel_body: [1.5, 0.0, 0.0]}}
  usv16: {<<: *usv, initial: {pos: [-28.62, 34.35, null], vel_body: [1.5, 0.0, 0.0]}}
  auv16: {<<: *auv, initial: {pos: [-36.32, 38.50, -15.14], vel_body: [1.5, 0.0, 0.0]}}
  usv17: {<<: *usv, initial: {pos: [-40.69, -34.32, null], vel_body: [1.5, 0.0, 0.0]}}
  auv17: {<<: *auv, initial: {pos: [-43.83, -29.05, -14.63], vel_body: [1.5, 0.0, 0.0]}}
  usv18: {<<: *usv, initial: {pos: [-39.20, -24.53, null], vel_body: [1.5, 0.0, 0.0]}}
  auv18: {<<: *auv, initial: {pos: [-43.86, -18.94, -15.21], vel_body: [1.5, 0.0, 0.0]}}
  usv19: {<<: *usv, initial: {pos: [-38.64, -13.52, null], vel_body: [1.5, 0.0, 0.0]}}
  auv19: {<<: *auv, initial: {pos: [-44.66, -9.66, -14.83], vel_body: [1.5, 0.0, 0.0]}}
  usv20: {<<: *usv, initial: {pos: [-38.78, -5.57, null], vel_body: [1.5, 0.0, 0.0]}}
  auv20: {<<: *auv, initial: {pos: [-45.55, 0.67, -15.42], vel_body: [1.5, 0.0, 0.0]}}
  usv21: {<<: *usv, initial: {pos: [-40.29, 4.71, null], vel_body: [1.5, 0.0, 0.0]}}
  auv21: {<<: *auv, initial: {pos: [-44.79, 9.24, -14.65], vel_body: [1.5, 0.0, 0.0]}}
  usv22: {<<: *usv, initial: {pos: [-40.37, 16.37, null], vel_body: [1.5, 0.0, 0.0]}}
  auv22: {<<: *auv, initial: {pos: [-45.46, 19.61, -14.89], vel_body: [1.5, 0.0, 0.0]}}
  usv23: {<<: *usv, initial: {pos: [-40.31, 23.82, null], vel_body: [1.5, 0.0, 0.0]}}
  auv23: {<<: *auv, initial: {pos: [-45.94, 29.76, -14.65], vel_body: [1.5, 0.0, 0.0]}}
  usv24: {<<: *usv, initial: {pos: [-40.10, 33.64, null], vel_body: [1.5, 0.0, 0.0]}}
  auv24: {<<: *auv, initial: {pos: [-43.92, 41.15, -15.07], vel_body: [1.5, 0.0, 0.0]}}
  usv25: {<<: *usv, initial: {pos: [-50.61, -33.58, null], vel_body: [1.5, 0.0, 0.0]}}
  auv25: {<<: *auv, initial: {pos: [-54.83, -28.56, -14.68], vel_body: [1.5, 0.0, 0.0]}}
  usv26: {<<: *usv, initial: {pos: [-48.83, -23.74, null], vel_body: [1.5, 0.0, 0.0]}}
  auv26: {<<: *auv, initial: {pos: [-55.52, -20.93, -14.78], vel_body: [1.5, 0.0, 0.0]}}
  usv27: {<<: *usv, initial: {pos: [-49.78, -16.25, null], vel_body: [1.5, 0.0, 0.0]}}
  auv27: {<<: *auv, initial: {pos: [-56.22, -8.97, -14.73], vel_body: [1.5, 0.0, 0.0]}}
  usv28: {<<: *usv, initial: {pos: [-48.56, -5.67, null], vel_body: [1.5, 0.0, 0.0]}}
  auv28: {<<: *auv, initial: {pos: [-54.95, 1.30, -14.60], vel_body: [1.5, 0.0, 0.0]}}
  usv29: {<<: *usv, initial: {pos: [-50.44, 4.68, null], vel_body: [1.5, 0.0, 0.0]}}
  auv29: {<<: *auv, initial: {pos: [-54.04, 11.32, -14.72], vel_body: [1.5, 0.0, 0.0]}}
  usv30: {<<: *usv, initial: {pos: [-49.97, 13.91, null], vel_body: [1.5, 0.0, 0.0]}}
  auv30: {<<: *auv, initial: {pos: [-56.23, 20.85, -14.81], vel_body: [1.5, 0.0, 0.0]}}
  usv31: {<<: *usv, initial: {pos: [-49.76, 24.57, null], vel_body: [1.5, 0.0, 0.0]}}
  auv31: {<<: *auv, initial: {pos: [-55.19, 29.84, -14.90], vel_body: [1.5, 0.0, 0.0]}}
  usv32: {<<: *usv, initial: {pos: [-49.67, 34.15, null], vel_body: [1.5, 0.0, 0.0]}}
  auv32: {<<: *auv, initial: {pos: [-55.95, 40.89, -15.19], vel_body: [1.5, 0.0, 0.0]}}
  usv33: {<<: *usv, initial: {pos: [-60.01, -34.42, null], vel_body: [1.5, 0.0, 0.0]}}
  auv33: {<<: *auv, initial: {pos: [-65.03, -31.24, -14.75], vel_body: [1.5, 0.0, 0.0]}}
  usv34: {<<: *usv, initial: {pos: [-60.17, -24.84, null], vel_body: [1.5, 0.0, 0.0]}}
  auv34: {<<: *auv, initial: {pos: [-64.52, -21.32, -15.29], vel_body: [1.5, 0.0, 0.0]}}
  usv35: {<<: *usv, initial: {pos: [-59.44, -14.40, null], vel_body: [1.5, 0.0, 0.0]}}
  auv35: {<<: *auv, initial: {pos: [-65.83, -8.61, -15.38], vel_body: [1.5, 0.0, 0.0]}}
  usv36: {<<: *usv, initial: {pos: [-60.77, -4.13, null], vel_body: [1.5, 0.0, 0.0]}}
  auv36: {<<: *auv, initial: {pos: [-64.73, 0.07, -15.14], vel_body: [1.5, 0.0, 0.0]}}
  usv37: {<<: *usv, initial: {pos: [-61.02, 5.44, null], vel_body: [1.5, 0.0, 0.0]}}
  auv37: {<<: *auv, initial: {pos: [-64.18, 8.98, -15.08], vel_body: [1.5, 0.0, 0.0]}}
  usv38: {<<: *usv, initial: {pos: [-59.63, 14.82, null], vel_body: [1.5, 0.0, 0.0]}}
  auv38: {<<: *auv, initial: {pos: [-64.88, 18.77, -15.43], vel_body: [1.5, 0.0, 0.0]}}
  usv39: {<<: *usv, initial: {pos: [-60.84, 24.05, null], vel_body: [1.5, 0.0, 0.0]}}
  auv39: {<<: *auv, initial: {pos: [-64.40, 30.87, -14.73], vel_body: [1.5, 0.0, 0.0]}}
  usv40: {<<: *usv, initial: {pos: [-58.64, 34.85, null], vel_body: [1.5, 0.0, 0.0]}}
  auv40: {<<: *auv, initial: {pos: [-64.57, 40.44, -15.30], vel_body: [1.5, 0.0, 0.0]}}
  usv41: {<<: *usv, initial: {pos: [-68.88, -34.31, null], vel_body: [1.5, 0.0, 0.0]}}
  auv41: {<<: *auv, initial: {pos: [-75.64, -30.73, -14.83], vel_body: [1.5, 0.0, 0.0]}}
  usv42: {<<: *usv, initial: {pos: [-69.06, -24.11, null], vel_body: [1.5, 0.0, 0.0]}}
  auv42: {<<: *auv, initial: {pos: [-73.82, -19.95, -15.25], vel_body: [1.5, 0.0, 0.0]}}
  usv43: {<<: *usv, initial: {pos: [-69.32, -14.19, null], vel_body: [1.5, 0.0, 0.0]}}
  auv43: {<<: *auv, initial: {pos: [-75.12, -9.66, -14.58], vel_body: [1.5, 0.0, 0.0]}}
  usv44: {<<: *usv, initial: {pos: [-70.22, -6.13, null], vel_body: [1.5, 0.0, 0.0]}}
  auv44: {<<: *auv, initial: {pos: [-74.04, 0.18, -15.03], vel_body: [1.5, 0.0, 0.0]}}
  usv45: {<<: *usv, initial: {pos: [-70.80, 6.36, null], vel_body: [1.5, 0.0, 0.0]}}
  auv45: {<<: *auv, initial: {pos: [-76.36, 8.92, -15.05], vel_body: [1.5, 0.0, 0.0]}}
  usv46: {<<: *usv, initial: {pos: [-69.75, 15.34, null], vel_body: [1.5, 0.0, 0.0]}}
  auv46: {<<: *auv, initial: {pos: [-75.96, 18.70, -14.67], vel_body: [1.5, 0.0, 0.0]}}
  usv47: {<<: *usv, initial: {pos: [-69.65, 24.58, null], vel_body: [1.5, 0.0, 0.0]}}
  auv47: {<<: *auv, initial: {pos: [-74.11, 29.96, -14.75], vel_body: [1.5, 0.0, 0.0]}}
  usv48: {<<: *usv, initial: {pos: [-69.00, 34.74, null], vel_body: [1.5, 0.0, 0.0]}}
  auv48: {<<: *auv, initial: {pos: [-74.37, 39.31, -15.26], vel_body: [1.5, 0.0, 0.0]}}

formation:
  leader: uav0
  frame: leader_heading
  source: state
  tolerance: 3.0
  evaluate_after: 40.0
  offsets:
    uav1: [-6.0, 6.0, 0.0]
    uav2: [-6.0, -6.0, 0.0]
    uav3: [-12.0, 0.0, 0.0]
    usv1: [-20.0, -35.0, -10.0]
    auv1: [-25.0, -30.0, -25.0]
    usv2: [-20.0, -25.0, -10.0]
    auv2: [-25.0, -20.0, -25.0]
    usv3: [-20.0, -15.0, -10.0]
    auv3: [-25.0, -10.0, -25.0]
    usv4: [-20.0, -5.0, -10.0]
    auv4: [-25.0, 0.0, -25.0]
    usv5: [-20.0, 5.0, -10.0]
    auv5: [-25.0, 10.0, -25.0]
    usv6: [-20.0, 15.0, -10.0]
    auv6: [-25.0, 20.0, -25.0]
    usv7: [-20.0, 25.0, -10.0]
    auv7: [-25.0, 30.0, -25.0]
    usv8: [-20.0, 35.0, -10.0]
    auv8: [-25.0, 40.0, -25.0]
    usv9: [-30.0, -35.0, -10.0]
    auv9: [-35.0, -30.0, -25.0]
    usv10: [-30.0, -25.0, -10.0]
    auv10: [-35.0, -20.0, -25.0]
    usv11: [-30.0, -15.0, -10.0]
    auv11: [-35.0, -10.0, -25.0]
    usv12: [-30.0, -5.0, -10.0]
    auv12: [-35.0, 0.0, -25.0]
    usv13: [-30.0, 5.0, -10.0]
    auv13: [-35.0, 10.0, -25.0]
    usv14: [-30.0, 15.0, -10.0]
    auv14: [-35.0, 20.0, -25.0]
    usv15: [-30.0, 25.0, -10.0]
    auv15: [-35.0, 30.0, -25.0]
    usv16: [-30.0, 35.0, -10.0]
    auv16: [-35.0, 40.0, -25.0]
    usv17: [-40.0, -35.0, -10.0]
    auv17: [-45.0, -30.0, -25.0]
    usv18: [-40.0, -25.0, -10.0]
    auv18: [-45.0, -20.0, -25.0]
    usv19: [-40.0, -15.0, -10.0]
    auv19: [-45.0, -10.0, -25.0]
    usv20: [-40.0, -5.0, -10.0]
    auv20: [-45.0, 0.0, -25.0]
    usv21: [-40.0, 5.0, -10.0]
    auv21: [-45.0, 10.0, -25.0]
    usv22: [-40.0, 15.0, -10.0]
    auv22: [-45.0, 20.0, -25.0]
    usv23: [-40.0, 25.0, -10.0]
    auv23: [-45.0, 30.0, -25.0]
    usv24: [-40.0, 35.0, -10.0]
    auv24: [-45.0, 40.0, -25.0]
    usv25: [-50.0, -35.0, -10.0]
    auv25: [-55.0, -30.0, -25.0]
    usv26: [-50.0, -25.0, -10.0]
    auv26: [-55.0, -20.0, -25.0]
    usv27: [-50.0, -15.0, -10.0]
    auv27: [-55.0, -10.0, -25.0]
    usv28: [-50.0, -5.0, -10.0]
    auv28: [-55.0, 0.0, -25.0]
    usv29: [-50.0, 5.0, -10.0]
    auv29: [-55.0, 10.0, -25.0]
    usv30: [-50.0, 15.0, -10.0]
    auv30: [-55.0, 20.0, -25.0]
    usv31: [-50.0, 25.0, -10.0]
    auv31: [-55.0, 30.0, -25.0]
    usv32: [-50.0, 35.0, -10.0]
    auv32: [-55.0, 40.0, -25.0]
    usv33: [-60.0, -35.0, -10.0]
    auv33: [-65.0, -30.0, -25.0]
    usv34: [-60.0, -25.0, -10.0]
    auv34: [-65.0, -20.0, -25.0]
    usv35: [-60.0, -15.0, -10.0]
    auv35: [-65.0, -10.0, -25.0]
    usv36: [-60.0, -5.0, -10.0]
    auv36: [-65.0, 0.0, -25.0]
    usv37: [-60.0, 5.0, -10.0]
    auv37: [-65.0, 10.0, -25.0]
    usv38: [-60.0, 15.0, -10.0]
    auv38: [-65.0, 20.0, -25.0]
    usv39: [-60.0, 25.0, -10.0]
    auv39: [-65.0, 30.0, -25.0]
    usv40: [-60.0, 35.0, -10.0]
    auv40: [-65.0, 40.0, -25.0]
    usv41: [-70.0, -35.0, -10.0]
    auv41: [-75.0, -30.0, -25.0]
    usv42: [-70.0, -25.0, -10.0]
    auv42: [-75.0, -20.0, -25.0]
    usv43: [-70.0, -15.0, -10.0]
    auv43: [-75.0, -10.0, -25.0]
    usv44: [-70.0, -5.0, -10.0]
    auv44: [-75.0, 0.0, -25.0]
    usv45: [-70.0, 5.0, -10.0]
    auv45: [-75.0, 10.0, -25.0]
    usv46: [-70.0, 15.0, -10.0]
    auv46: [-75.0, 20.0, -25.0]
    usv47: [-70.0, 25.0, -10.0]
    auv47: [-75.0, 30.0, -25.0]
    usv48: [-70.0, 35.0, -10.0]
    auv48: [-75.0, 40.0, -25.0]

communication: {topology: star, hub: uav0, directed: true, delay: 0.05, loss: 0.02}

recording: {rate: 5.0}

checks:
  - {name: "every follower within 5 m of its slot after 40 s", metric: formation_error,
     vehicles: followers, after: 40.0, statistic: max, below: 5.0}
  - {name: "vehicles keep 1 m apart", metric: separation, vehicles: all, statistic: min,
     above: 1.0}
