# expect: vehicles.usv1.initial.rpy_deg :: wrong number of values (too few)
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    controller: {type: usv_los_pid, rate: 10}
    initial: {pos: [0, 0, null], rpy_deg: [0, 0]}
