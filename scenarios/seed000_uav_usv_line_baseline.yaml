name: seed000_uav_usv_line_baseline
description: >
  Seed 000 in MuJoCo, variant: the LOS guidance + PID speed/heading baseline (usv_los_pid)
  steering for the same virtual leaders (the formation slots), for comparison with the paper's
  controller in seed000_uav_usv_line.yaml.
seed: 0
duration: 150.0
environment: {water_density: 1025.0}

reference: {type: line, start: [0.0, 0.0, 20.0], heading_deg: 0.0, speed: 1.5}

vehicles:
  uav:
    model: quadrotor
    keyframe: hover
    initial: {pos: [0.0, 0.0, 20.0]}
    controller: {type: quadrotor_pid, rate: 250, params: {output: rotor_speeds}}
    radius: 0.3
  usv1:
    model: usv
    initial: {pos: [-17.0, 4.0, null]}
    controller: {type: usv_los_pid, rate: 10}
    radius: 1.1
  usv2:
    model: usv
    initial: {pos: [-31.0, -3.0, null]}
    controller: {type: usv_los_pid, rate: 10}
    radius: 1.1
  usv3:
    model: usv
    initial: {pos: [-38.0, 5.0, null]}
    controller: {type: usv_los_pid, rate: 10}
    radius: 1.1
  usv4:
    model: usv
    initial: {pos: [-52.0, -4.0, null]}
    controller: {type: usv_los_pid, rate: 10}
    radius: 1.1

formation:
  leader: uav
  frame: leader_heading
  tolerance: 1.0
  evaluate_after: 20.0
  offsets:
    usv1: [-10.0, 0.0, 0.0]
    usv2: [-20.0, 0.0, 0.0]
    usv3: [-30.0, 0.0, 0.0]
    usv4: [-40.0, 0.0, 0.0]

communication: {topology: star, hub: uav, directed: true}

recording: {rate: 10.0}

checks:
  - {name: "paper: every USV within 1 m of its virtual leader from 20 s on", metric: formation_error,
     vehicles: followers, after: 20.0, statistic: max, below: 1.0}
  - {name: "the drone holds 20 m", metric: altitude, vehicles: [uav], after: 5.0, statistic: min,
     above: 19.5}
  - {name: "no two vehicles closer than 3 m", metric: separation, statistic: min, above: 3.0}
