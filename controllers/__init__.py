"""Control and guidance laws: pure Python + numpy, never MuJoCo.

A controller maps (time, own observation, neighbour messages, reference) to a command in
physical units and keeps its own state (DESIGN.md, Controllers). The baselines and the papers'
controllers land here with the scenario runner.
"""
