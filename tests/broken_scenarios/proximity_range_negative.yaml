# expect: vehicles.drone.proximity.range :: greater than 0
name: broken
duration: 5
vehicles:
  drone: {model: quadrotor, proximity: {range: -1}}
