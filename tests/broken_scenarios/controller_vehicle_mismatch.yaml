# expect: vehicles.uav.controller.type :: which a quadrotor
name: broken
duration: 5
vehicles:
  uav:
    model: quadrotor
    initial: {pos: [0, 0, 10]}
    controller: {type: usv_los_pid, rate: 10}
