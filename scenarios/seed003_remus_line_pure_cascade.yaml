extends: seed003_remus_line.yaml
name: seed003_remus_line_pure_cascade
description: >
  seed003_remus_line with the pure cascade law (no approach angle, lookahead 0): its sway error
  has no input on a straight line (the reference does not turn), shipped to show it.
  Results: docs/seed003.md.

vehicles:
  leader: {controller: {params: {lookahead: 0.0}}}
  follower1: {controller: {params: {lookahead: 0.0}}}
  follower2: {controller: {params: {lookahead: 0.0}}}
