extends: seed003_remus_circle.yaml
name: seed003_remus_circle_no_observer
description: >
  seed003_remus_circle without the disturbance observer (the paper's comparison).
  Results: docs/seed003.md.

vehicles:
  leader: {controller: {params: {disturbance_observer: false}}}
  follower1: {controller: {params: {disturbance_observer: false}}}
  follower2: {controller: {params: {disturbance_observer: false}}}
