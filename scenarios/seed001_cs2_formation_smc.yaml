extends: seed001_cs2_formation.yaml
name: seed001_cs2_formation_smc
description: >
  seed001_cs2_formation with the conventional sliding-mode controller the paper compares against: the same
  integral sliding surface and equivalent control, a fixed switching gain (k_max) with sign(S),
  no disturbance observer; the paper's case otherwise unchanged. Results: docs/seed001.md.

vehicles:
  cs1: {controller: {type: conventional_smc}}
  cs2: {controller: {type: conventional_smc}}
  cs3: {controller: {type: conventional_smc}}
  cs4: {controller: {type: conventional_smc}}
