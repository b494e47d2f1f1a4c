extends: seed003_remus_line.yaml
name: seed003_remus_circle
description: >
  Seed 003, case 2 (circle): as seed003_remus_line, with the leader's reference turning at
  r = 0.05 rad/s (a 40 m circle at 2 m/s; the followers 5 m inside and outside it, 1.75 and
  2.25 m/s). The paper prints 0.05 degrees; 0.05 rad/s is the circle its figures show.
  Results: docs/seed003.md.

reference: {type: segments, start: [0.0, 0.0, -10.0], heading_deg: 45.0,
            segments: [{speed: 2.0, yaw_rate: 0.05}]}
