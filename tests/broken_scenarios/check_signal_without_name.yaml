# expect: checks.0 :: need 'signal
name: broken
duration: 5.0
vehicles:
  auv: {model: remus100, initial: {pos: [0, 0, -20]}}
checks:
  - {metric: signal, statistic: max, below: 1.0}
