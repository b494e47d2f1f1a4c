# expect: reference.speed :: required key is missing
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
reference: {type: line, start: [0, 0, 0]}
