# expect: checks.0 :: 'below' or 'above'
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
checks:
  - {metric: speed}
