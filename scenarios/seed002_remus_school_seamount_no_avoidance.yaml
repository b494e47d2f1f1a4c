extends: seed002_remus_school_seamount.yaml
name: seed002_remus_school_seamount_no_avoidance
description: >
  Ablation of seed002_remus_school_seamount: the same run with the obstacle potential switched
  off (gamma_OB = 0; the sonar still pings and the grids still fill). It shows what the
  avoidance term does; results: docs/seed002.md.
vehicles:
  auv1: {controller: {params: {gamma_ob: 0.0}}}
  auv2: {controller: {params: {gamma_ob: 0.0}}}
  auv3: {controller: {params: {gamma_ob: 0.0}}}
