# expect: communication.broadcast :: Zeno
name: broken
duration: 5.0
vehicles:
  a: {model: usv, initial: {pos: [0, 0, null]}}
  b: {model: usv, initial: {pos: [10, 0, null]}}
communication:
  topology: complete
  broadcast: {policy: event_triggered, threshold: 0.5}
