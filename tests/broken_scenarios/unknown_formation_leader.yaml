# expect: formation.leader :: no vehicle 'boss'
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
formation:
  leader: boss
  offsets: {usv1: [0, 0, 0]}
