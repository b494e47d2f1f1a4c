# expect: formation.offsets :: cannot evaluate
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
  usv2: {model: usv, initial: {pos: [5, 0, null]}}
formation:
  leader: usv1
  offsets:
    usv2: ["-10 + import(os)", 0, 0]
