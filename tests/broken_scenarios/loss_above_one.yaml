# expect: communication.loss :: less than or equal to 1
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
communication: {loss: 1.5}
