# expect: communication :: give interval
name: broken
duration: 5.0
vehicles:
  a: {model: usv, initial: {pos: [0, 0, null]}}
  b: {model: usv, initial: {pos: [10, 0, null]}}
communication: {topology: complete, tdma: true, bit_rate: 9600.0}
