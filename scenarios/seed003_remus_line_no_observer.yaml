extends: seed003_remus_line.yaml
name: seed003_remus_line_no_observer
description: >
  seed003_remus_line without the disturbance observer (the paper's comparison): the same law,
  gains, vehicles, link and disturbances. Results: docs/seed003.md.

vehicles:
  leader: {controller: {params: {disturbance_observer: false}}}
  follower1: {controller: {params: {disturbance_observer: false}}}
  follower2: {controller: {params: {disturbance_observer: false}}}
