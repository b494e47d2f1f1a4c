"""A search mission: targets on the water and on the seabed, the sensors that look for them (a
drone's downward camera, the AUVs' downward multibeam), the contacts those sensors confirm, their
way over the comms graph to the mission's hub, and what fraction of the area each sensor has
seen (docs/mission.md).

- :mod:`.targets`: where the targets are (placed, or drawn from the seed) and their geoms.
- :mod:`.chart`: the charted seabed height, against which sonar returns stand out.
- :mod:`.camera`, :mod:`.seabed_sonar`: one look of each sensor (a :class:`.looks.Look`).
- :mod:`.contacts`: detections clustered into contacts; each vehicle's book of known contacts.
- :mod:`.coverage`: the coverage grids.
- :mod:`.state`: the mission of one episode, updated by the runner.
"""
