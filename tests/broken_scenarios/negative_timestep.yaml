# expect: physics.timestep :: greater than 0
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
physics: {timestep: -0.001}
