# expect: communication :: give the link keys in each network, not here (delay)
name: broken
duration: 5
vehicles:
  a: {model: usv}
  b: {model: usv}
communication:
  delay: 0.1
  networks: [{name: radio, members: [a, b]}]
