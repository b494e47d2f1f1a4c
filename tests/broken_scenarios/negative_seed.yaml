# expect: seed :: greater than or equal to 0
name: broken
seed: -1
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
