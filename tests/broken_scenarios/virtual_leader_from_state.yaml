# expect: formation.leader :: virtual leader
name: broken
duration: 5.0
reference: {type: line, start: [0, 0, 0], speed: 1.0}
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
formation:
  leader: null
  offsets: {usv1: [0, 0, 0]}
