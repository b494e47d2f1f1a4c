# expect: communication.bit_rate :: longer than its TDMA slot
name: broken
duration: 5.0
vehicles:
  a: {model: usv, initial: {pos: [0, 0, null]}}
  b: {model: usv, initial: {pos: [10, 0, null]}}
communication: {topology: complete, interval: 0.5, tdma: true, bit_rate: 300.0}
