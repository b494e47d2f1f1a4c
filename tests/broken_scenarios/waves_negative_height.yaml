# expect: environment.waves.significant_height :: greater than 0
name: broken
duration: 5
environment:
  waves: {significant_height: -0.5, peak_period: 4}
vehicles:
  boat: {model: usv, initial: {pos: [0, 0, null]}}
