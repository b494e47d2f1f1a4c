# expect: vehicles.drone :: give 'mission'
name: broken
duration: 5
vehicles:
  drone: {model: quadrotor, camera: {fov_deg: [90, 70]}}
