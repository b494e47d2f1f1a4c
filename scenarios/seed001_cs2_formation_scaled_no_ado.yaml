extends: seed001_cs2_formation_scaled.yaml
name: seed001_cs2_formation_scaled_no_ado
description: >
  The scaled case with ADO-FISMC but its disturbance observer switched off (the fuzzy switching
  term alone against the disturbances and the model mismatch): what the ADO contributes.
  Results: docs/seed001.md.

vehicles:
  cs1: {controller: {params: {disturbance_observer: false}}}
  cs2: {controller: {params: {disturbance_observer: false}}}
  cs3: {controller: {params: {disturbance_observer: false}}}
  cs4: {controller: {params: {disturbance_observer: false}}}
