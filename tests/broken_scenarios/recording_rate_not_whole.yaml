# expect: recording.rate :: whole number
name: broken
duration: 5
vehicles:
  usv1: {model: usv, initial: {pos: [0, 0, null]}}
recording: {rate: 7}
