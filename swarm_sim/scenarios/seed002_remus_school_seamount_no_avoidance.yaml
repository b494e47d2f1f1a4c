extends: seed002_remus_school_seamount.yaml
name: seed002_remus_school_seamount_no_avoidance
description: >
  Ablation of seed002_remus_school_seamount: the same run with the obstacle potential switched
  off (gamma_OB = 0; the sonar still pings and the grids still fill). Seen: auv1 and auv3 run
  into the seamount (clearance below 0 m, hull on the terrain, for 190 s and 56 s) while
  following their leaders, so the avoidance term is what keeps the school off it. Exits 1: the
  clearance check fails.
vehicles:
  auv1: {controller: {params: {gamma_ob: 0.0}}}
  auv2: {controller: {params: {gamma_ob: 0.0}}}
  auv3: {controller: {params: {gamma_ob: 0.0}}}
